"""A constant in a record (gravity, a sensor bias) must not change any comfort measure.

The weighting filters start in the steady state of the first sample (railride.timedomain.
evaluate, "How the filters start"), done by filtering x - x₀; so x + c and x give the same
measures in exact arithmetic, and the only difference is rounding. Tolerance derived from
it: forming (x_k + c) - (x₀ + c) instead of x_k - x₀ perturbs each sample by at most
ε·(|c| + max|x|) (ε = 2.2e-16, two roundings of at most ε/2 of the larger operand); the
linear chain (oversampling FIR, weighting with gain ≤ 1.3) passes at most that, times the
gain, to the weighted signal, so an RMS σ changes by at most ≈ 1.3·ε·(|c| + max|x|)/σ
relative (Sperling's Wz = (...)^0.15 even less). The tests allow 10 times that bound.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import butter, sosfilt

from railride.timedomain import evaluate

FS = 200.0
GRAVITY = 9.81
BIAS = 0.3
EPS = np.finfo(float).eps


def record(duration_s: float, rms: float, seed: int, fs: float = FS) -> np.ndarray:
    """Seeded band-limited (0.5-20 Hz) Gaussian vertical acceleration [m s⁻²]."""
    rng = np.random.default_rng(seed)
    sos = butter(2, [0.5, 20.0], btype="bandpass", fs=fs, output="sos")
    x = sosfilt(sos, rng.standard_normal(int(round(duration_s * fs))))
    return rms * x / np.std(x)


def rtol_for(x: np.ndarray, offset: float, sigma: float) -> float:
    """10 × the rounding bound of the module notes, relative to a weighted RMS sigma."""
    return 10.0 * 1.3 * EPS * (abs(offset) + float(np.max(np.abs(x)))) / sigma


@pytest.mark.parametrize("offset", [GRAVITY, BIAS, -GRAVITY + BIAS])
@pytest.mark.parametrize("axes", ["z", "xyz"])
def test_every_measure_is_independent_of_an_offset(offset, axes):
    z = record(60.0, 0.05, seed=11)
    kw = {} if axes == "z" else {"ax": record(60.0, 0.03, 12), "ay": record(60.0, 0.04, 13)}
    ref = evaluate.evaluate_acceleration(z, FS, **kw)
    kw_off = {k: v + offset for k, v in kw.items()}
    shifted = evaluate.evaluate_acceleration(z + offset, FS, **kw_off)
    sigma = min(v for v in ref.values.values() if v is not None)
    tol = rtol_for(z, offset, sigma)
    assert tol < 1e-11                      # the bound is far below any filter error
    for name, value in ref.values.items():
        if value is None:
            assert shifted.values[name] is None
        else:
            assert shifted.values[name] == pytest.approx(value, rel=tol, abs=0), name
    np.testing.assert_allclose(shifted.window_rms_z_m_s2, ref.window_rms_z_m_s2,
                               rtol=rtol_for(z, offset, float(ref.window_rms_z_m_s2.min())))


def test_a_constant_record_has_zero_measures():
    # x - x₀ is exactly 0 in floating point for a constant, so the bound is 0
    res = evaluate.evaluate_acceleration(np.full(int(60 * FS), GRAVITY), FS,
                                         ax=np.full(int(60 * FS), BIAS),
                                         ay=np.full(int(60 * FS), -BIAS))
    for name, value in res.values.items():
        assert value == 0.0, name


@pytest.mark.parametrize(("duration_s", "rms"), [(20.0, 0.0175), (300.0, 0.05)])
def test_the_issue_cases_20_s_and_300_s(duration_s, rms):
    """Issue 10: +9.81 m/s² gave N_MVZ 4.09 instead of 0.104 (20 s), a_w 0.128 vs 0.045."""
    z = record(duration_s, rms, seed=int(duration_s))
    ref = evaluate.evaluate_acceleration(z, FS)
    grav = evaluate.evaluate_acceleration(z + GRAVITY, FS)
    tol = rtol_for(z, GRAVITY, min(ref.a_w_m_s2, ref.a_zp95_m_s2))
    assert grav.n_mvz == pytest.approx(ref.n_mvz, rel=tol)
    assert grav.a_w_m_s2 == pytest.approx(ref.a_w_m_s2, rel=tol)
    assert grav.wz == pytest.approx(ref.wz, rel=tol)
    # and the record without offset is not shifted by the start: the first window's RMS
    # is within the spread of the others (a step of 9.81 m/s² would put it 10-100× above)
    w = ref.window_rms_z_m_s2
    assert w[0] < 2.0 * np.max(w[1:])


def test_weight_signal_starts_in_the_steady_state_of_the_first_sample():
    # sample by sample the bound is ‖g‖₁·ε·(|c| + max|x|), ‖g‖₁ the ℓ1 norm of the impulse
    # response of the chain (oversampling FIR and weighting), measured here
    z = record(20.0, 0.05, seed=5)
    impulse = np.zeros(z.size)
    impulse[100] = 1.0
    for name in ("wb", "wd", "wk"):
        l1 = float(np.sum(np.abs(evaluate.weight_signal(impulse, FS, name))))
        a = evaluate.weight_signal(z, FS, name)
        b = evaluate.weight_signal(z + GRAVITY, FS, name)
        bound = l1 * EPS * (GRAVITY + float(np.max(np.abs(z))))
        np.testing.assert_allclose(b, a, rtol=0, atol=10 * bound)
