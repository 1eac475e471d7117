r"""Time domain vs frequency domain for a general vehicle (issue 9, items 3 and 5).

The vehicle (tests/independent/general_vehicle.py): the preset coach with six analytic
beam modes sampled at 200 stations and imported through [[carbody.mode]], two elastically
mounted equipment items placed asymmetrically (the coupled route: no split) and vertical
dampers in series with a stiffness in both stages (one internal state each in the time
domain: 34 states). :func:`railride.timedomain.simulate.simulate` integrates it as one
first-order system; the frequency domain solves Z(ω)q = G(ω)η element by element. The two
share only the elements (railride.model.coupled).

(a) Deterministic: a track cos(2πs/λ) at speed V is, at every axle, a sinusoid of
frequency f = V/λ; after the default run-in (start-up transient decayed by 1e-8) the
simulated acceleration at the centre, above the bogies and at two more abscissae is fitted
by a cos/sin pair over whole periods, and its complex amplitude compared with −ω²H(f)
of :func:`railride.frequency.response.carbody_response` (phase relative to the
irregularity under the carbody centre). The integrator's only approximation is the cubic
Hermite input, relative error (2πf/fs)⁴/720 to leading order (docs/accuracy.md section 3);
the tolerance is 1.25 times that plus 1e-8 (the transient left by the run-in).
Measured |td/fd − 1|: 1e-9…6e-9 at 1 Hz, 3.5e-7 at 4 Hz, 1.1e-5 at 9.5 Hz (the first
bending mode), 6.9e-5 at 15 Hz, 1.0e-3…1.17e-3 at 30 Hz — each within 0.93…1.07 of the
predicted error except where it is below 1e-8.

(b) Random: the RMS acceleration over a seeded synthetic ORE B176 "high quality" profile
(wavelengths 1-200 m) against :func:`railride.pipeline.ride.ride_comfort` over the same
band, at the centre and above both bogies, with the statistical tolerance derived in
tests/independent/test_crossvalidation.py (the exact variance of a fixed-amplitude,
random-phase mean square, 4 standard errors, plus the integrator's error power-averaged
over the components, the midpoint-bin discretisation and ride_comfort's rtol); a shorter
record (600 s) keeps the test quick. Measured (seed 144, 40 m/s) td/fd − 1: +0.09 % at the
centre, −0.40 % and −0.18 % above the bogies (tolerances 1.0-2.0 %, SE 0.25-0.49 %).
"""

import numpy as np
import pytest
from general_vehicle import general_vehicle
from numpy.testing import assert_allclose

from independent.test_crossvalidation import BAND_M, FS, K_SE, RC_RTOL, exact_ms_variance
from railride.frequency.response import carbody_response
from railride.model.assembly import assemble_model
from railride.pipeline.ride import ride_comfort
from railride.timedomain.simulate import default_run_in, simulate
from railride.track.profile import synthesize_profile
from railride.track.registry import track_spectrum

SPEED = 40.0         # [m/s]
RECORD_S = 600.0     # random record [s]
X_EXTRA = (3.0, 23.0)


class Cosine:
    """The track cos(k s) [m] and its slope."""

    def __init__(self, wavenumber):
        self.k = wavenumber

    def elevation(self, s):
        return np.cos(self.k * s)

    def slope(self, s):
        return -self.k * np.sin(self.k * s)


@pytest.fixture(scope="module")
def model():
    m = assemble_model(general_vehicle(6, 200))
    assert m.route == "coupled"
    assert m.coupled.state_space()[0].shape == (34, 34)  # 2·(2 + 6 + 4 + 2) + 6 series
    return m


@pytest.mark.parametrize("f", [1.0, 4.0, 9.5, 15.0, 30.0])
def test_sinusoidal_steady_state_is_the_response_function(model, f):
    w = 2 * np.pi * f
    sim = simulate(model, Cosine(w / SPEED), SPEED, duration_s=2.0, fs_hz=FS, x_m=X_EXTRA)
    t = sim.time_s
    assert (t.size * f / FS) % 1 == pytest.approx(0.0)  # whole periods
    basis = np.stack([np.cos(w * t), -np.sin(w * t)], axis=1)
    coef = np.linalg.lstsq(basis, sim.acceleration_m_s2.T, rcond=None)[0]
    td = coef[0] + 1j * coef[1]
    fd = -(w**2) * carbody_response(model, [f], SPEED).at(sim.x_m).ravel()
    assert td.shape == fd.shape == (5,)
    predicted = (w / FS) ** 4 / 720
    err = np.abs(td / fd - 1)
    assert np.all(err <= 1.25 * predicted + 1e-8), (err, predicted)
    # and the steady state is the whole record: the residual of the fit is the same size
    residual = sim.acceleration_m_s2 - (basis @ coef).T
    assert np.max(np.abs(residual)) <= (1.25 * predicted + 1e-8) * np.max(np.abs(fd))


def test_random_track_rms_is_the_frequency_domain_rms(model):
    v = SPEED
    spectrum = track_spectrum("ore-b176-high")
    run_in = default_run_in(model)
    spread = model.vehicle.carbody.bogie_semi_spacing + model.vehicle.bogie.semi_wheelbase
    profile = synthesize_profile(spectrum, v * (run_in + RECORD_S) + 2 * spread + 2.0,
                                 wavelength_band_m=BAND_M, seed=144)
    sim = simulate(model, profile, v, duration_s=RECORD_S, fs_hz=FS,
                   start_position_m=1.0 + spread + v * run_in, run_in_s=run_in)
    band_hz = (v / BAND_M[1], v / BAND_M[0])
    fd = ride_comfort(model, v, track=spectrum, band_hz=band_hz, rtol=RC_RTOL,
                      measures=("a_rms",))
    f = v * profile.wavenumber_rad_m / (2 * np.pi)
    df = f[1] - f[0]
    resp = carbody_response(model, f, v)
    sim_err = (2 * np.pi * f / FS) ** 4 / 720
    for j, h in enumerate((resp.centre, resp.bogie1, resp.bogie2)):
        b = (profile.amplitude_m * np.abs(h) * (2 * np.pi * f) ** 2) ** 2
        td = np.sqrt(np.mean(sim.acceleration_m_s2[j] ** 2))
        ref = fd.a_rms_m_s2[0, j]
        se = np.sqrt(exact_ms_variance(b, f[0], df, RECORD_S)) / b.sum()
        disc = abs(b.sum() / 2 / ref**2 - 1) / 2
        tol = K_SE * se + np.sum(b * sim_err) / b.sum() + disc + RC_RTOL
        print(f"point {j}: td/fd - 1 = {td / ref - 1:+.4%}, tolerance {tol:.4%}, "
              f"SE {se:.4%}")
        assert_allclose(td, ref, rtol=tol, err_msg=f"a_rms point {j}")
