"""The pipeline's real-arithmetic integrand against the straightforward one (issue 11).

``ride_comfort`` no longer forms the complex response functions: it integrates
ω⁴·|Hc(x)|²·Gᶠ built from speed-independent real factors of the filter products
(:class:`railride.frequency.response.PointResponse`) and sums the weighted Simpson rule as
one matrix product. The reference here is the obvious computation from the partial
responses alone, written without any of that: the geometric filter of eqs 32–33 as the sum
of the four delayed axle phasors (not the closed-form products the code uses), the
carbody coordinates of eqs 42–45 as the complex products Hp±·η± for every row (no
symmetry bookkeeping), Hc(x) of eq 46 with the mode shapes, |Hc|² as ``abs(...)**2``,
eq 64 for the track, and ``scipy.integrate.simpson`` for the integral on the grid the
pipeline reports.

Tolerances: both sides round differently (the reference sums four complex phasors and the
coordinates in another order); each term is O(1) relative to the largest, so the absolute
rounding of Hc is a few 1e-16 of its peak and that of |Hc|² a few 1e-16 of the peak of
|Hc|² — asserted at 1e-13 of each spectrum's peak. The integrals are sums of non-negative
terms, so their relative rounding is of the same order: asserted at 1e-12. Measured
(preset / six bending modes / off-centre equipment): integrand 3.6e-15 / 2.6e-15 / 2.8e-15
of the peak, a_rms and a_wb 1.6e-15 / 1.3e-15 / 2.3e-15 relative.
"""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy.integrate import simpson

from railride.comfort.weighting import weighting_magnitude_squared
from railride.frequency.geometric_filter import (
    ANTISYMMETRIC_MODE_SIGNS,
    SYMMETRIC_MODE_SIGNS,
    axle_positions,
)
from railride.frequency.psd import point_acceleration_psd
from railride.frequency.response import partial_response
from railride.model.assembly import assemble_model
from railride.model.components import Equipment
from railride.pipeline.ride import ride_comfort
from railride.track.registry import track_spectrum
from vehicles import variants

SPEEDS = np.array([25.0, 140.0, 333.0]) / 3.6
EXTRA_X = (1.0, 7.3)


def _vehicles():
    v = variants()
    coach = v["coach"]
    length = coach.carbody.length
    return {
        "coach": coach,
        "short-six-modes": dataclasses.replace(v["short-car"], name="six", bending_modes=6),
        # off-centre equipment: the whole coupled model (rows excited by both η⁺ and η⁻)
        "equipment-off-centre": dataclasses.replace(
            coach, name="equipment", bending_modes=4,
            equipment=(Equipment("transformer", 2500.0, length / 2 + 3.0, 2.0e6, 3e3),)),
    }


VEHICLES = _vehicles()


def _points(model):
    length = model.vehicle.carbody.length
    l1, l2 = model.bogie_abscissae
    return np.array([length / 2, l1, l2, *EXTRA_X])


def straightforward_acceleration_psd(model, f, speeds, track):
    """ω⁴·|Hc(x)|²·Gᶠ (eqs 32-33, 42-46, 64, 67) the obvious way, shape (npts, speeds, nf)."""
    pr = partial_response(model, f)
    vehicle = model.vehicle
    d = axle_positions(vehicle.carbody.bogie_semi_spacing, vehicle.bogie.semi_wheelbase)
    omega = 2 * np.pi * f
    x = _points(model)
    shapes = model.carbody_shapes(x)                       # (npts, 2 + N)
    size = shapes.shape[1]
    out = np.empty((x.size, speeds.size, f.size))
    for i, v in enumerate(speeds):
        phasors = np.exp(1j * omega[:, None] * d / v)      # axle j leads by d_j / V (eq 28)
        eta_sym = phasors @ SYMMETRIC_MODE_SIGNS.T / 4     # η⁺/η0 (eqs 17, 30, 32)
        eta_anti = phasors @ ANTISYMMETRIC_MODE_SIGNS.T / 4
        q = (np.einsum("frc,fc->rf", pr.sym[:, :size], eta_sym)
             + np.einsum("frc,fc->rf", pr.anti[:, :size], eta_anti))  # eqs 42-45
        hc = shapes @ q                                     # eq 46, (npts, nf)
        g = 2 * track.spatial_psd(omega / v) / v            # eq 64, one-sided per Hz
        out[:, i] = omega**4 * np.abs(hc) ** 2 * g
    return out


@pytest.mark.parametrize("name", list(VEHICLES))
def test_integrand_equals_the_straightforward_acceleration_psd(name):
    model = assemble_model(VEHICLES[name])
    track = track_spectrum("ore-b176-high")
    f = np.linspace(0.0, 20.0, 513)
    ref = straightforward_acceleration_psd(model, f, SPEEDS, track)
    points = partial_response(model, f).points(_points(model))
    ours = np.moveaxis(point_acceleration_psd(points, track, SPEEDS), 0, -1)  # (npts, v, nf)
    peak = ref.max(axis=-1, keepdims=True)
    assert np.all(peak > 0)
    err = np.abs(ours - ref) / peak
    assert err.max() <= 1e-13, (name, err.max())


@pytest.mark.parametrize("name", list(VEHICLES))
def test_mean_squares_equal_simpson_of_the_straightforward_integrand(name):
    model = assemble_model(VEHICLES[name])
    track = track_spectrum("ore-b176-high")
    r = ride_comfort(model, SPEEDS, x_m=EXTRA_X, measures=["a_rms", "n_mv"])
    for i, v in enumerate(SPEEDS):
        # the grid the pipeline converged on for this speed (its own accuracy control)
        f = np.linspace(0.0, 20.0, int(r.n_frequencies[i]))
        acc = straightforward_acceleration_psd(model, f, np.array([v]), track)[:, 0]
        a_rms = np.sqrt(simpson(acc, x=f, axis=-1))
        a_wb = np.sqrt(simpson(acc * weighting_magnitude_squared("wb", f), x=f, axis=-1))
        assert_allclose(r.a_rms_m_s2[i], a_rms, rtol=1e-12, atol=0)
        assert_allclose(r.a_wb_rms_m_s2[i], a_wb, rtol=1e-12, atol=0)


def test_a_speed_gets_the_same_numbers_whatever_is_asked_with_it(coach):
    # the nested grids reuse a speed's coarse values and the EN 12299 passes its kept
    # spectra: the integrand of one speed must not depend on the other speeds asked for,
    # nor on the grid (every other point of a finer grid gives the coarser grid's numbers)
    model = assemble_model(coach)
    track = track_spectrum("ore-b176-high")
    x = _points(model)
    fine = partial_response(model, np.linspace(0.0, 20.0, 1025)).points(x)
    coarse = partial_response(model, np.linspace(0.0, 20.0, 513)).points(x)
    speeds = np.linspace(20.0, 350.0, 37) / 3.6
    many = point_acceleration_psd(fine, track, speeds)
    for k in (0, 17, 36):
        alone = point_acceleration_psd(fine, track, speeds[k])[:, :, 0]
        assert_array_equal(alone, many[:, :, k])
        pair = point_acceleration_psd(fine, track, speeds[[k, (k + 5) % speeds.size]])
        assert_array_equal(pair[:, :, 0], many[:, :, k])
    assert_array_equal(point_acceleration_psd(fine.subgrid(slice(None, None, 2)), track,
                                              speeds), point_acceleration_psd(coarse, track,
                                                                              speeds))
    odd = point_acceleration_psd(fine.subgrid(slice(1, None, 2)), track, speeds)
    assert_array_equal(odd, many[1::2])
