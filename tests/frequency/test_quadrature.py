"""Adaptive band integration against closed forms (issue 3: integration without tuning).

Two cases whose integrals are known exactly:

* white noise through a single-DOF oscillator: ∫₀^∞ |H(f)|² df = π fₙ/(4ζ) for
  H = 1/(1 − r² + 2iζr), r = f/fₙ (the classical result, e.g. Crandall & Mark, Random
  Vibration in Mechanical Systems, 1963, eq 2.60 in ω form: ∫|H|²dω = πωₙ/(2ζ) over ±∞);
* the ORE B176 track (eq 64, a rational spectrum) through a base-excited single-DOF
  oscillator: the variance of the absolute displacement is C·P·Cᵀ with P from the
  Lyapunov equation of the combined shaping-filter + oscillator state space.

Both integrands decay fast enough that a finite band [0, B] misses a known, negligible
tail (bounded below).
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.linalg import solve_continuous_lyapunov

from railride.errors import ParameterError
from railride.frequency.quadrature import grid, integrate_band
from railride.track.registry import track_spectrum


def sdof(f, fn, zeta):
    r = f / fn
    return 1.0 / (1 - r**2 + 2j * zeta * r)


@pytest.mark.parametrize("rtol", [1e-4, 1e-7])
def test_white_noise_through_sdof(rtol):
    cases = [(1.0, 0.02), (1.0, 0.3), (8.0, 0.05), (0.9, 0.005)]
    band = (0.0, 400.0)

    def integrand(level, f, idx):  # noqa: ARG001 (the Integrand signature)
        return np.stack([[np.abs(sdof(f, *cases[i])) ** 2] for i in idx])

    start = np.full(len(cases), 6)
    out = integrate_band(integrand, start, band, rtol=rtol, max_level=22)
    for i, (fn, zeta) in enumerate(cases):
        exact = np.pi * fn / (4 * zeta)
        tail = fn**4 / (3 * (band[1] ** 2 - fn**2) ** 1.5)  # ∫_B^∞ fn⁴/(f²−fn²)² df bound
        actual = abs(out.values[i, 0] - (exact - tail)) / exact
        assert out.converged[i]
        assert out.rel_error[i] <= rtol
        # the reported estimate bounds the true error (plus the tail's own size)
        assert actual <= out.rel_error[i] + tail / exact, (fn, zeta, actual, out.rel_error[i])
    # the lightly damped case needed a finer grid than the heavily damped one
    assert out.n_points[3] > out.n_points[1]


@pytest.mark.parametrize("speed", [10.0, 60.0])
def test_ore_track_through_base_excited_sdof(speed):
    fn, zeta = 1.1, 0.2
    wn = 2 * np.pi * fn
    track = track_spectrum("ore-b176-high")
    # ORE eq 62 constants via the spectrum itself: S(Ω) = A Ωc²/((Ω²+Ωr²)(Ω²+Ωc²))
    oc, orr = 0.8246, 0.0206
    a_coef = float(np.squeeze(track.spatial_psd(0.0))) * orr**2  # S(0) = A/Ωr²
    assert_allclose(a_coef, 4.032e-7, rtol=1e-12)  # eq 62, high-quality track
    # Temporal one-sided PSD per Hz: 2·S(ω/V)/V = |K/((iω+VΩc)(iω+VΩr))|²·q with q = 1
    k = np.sqrt(2 * a_coef * oc**2 * speed**3)
    A = np.array([
        [0, 1, 0, 0],
        [-(speed * oc) * (speed * orr), -speed * (oc + orr), 0, 0],
        [0, 0, 0, 1],
        [wn**2 * k, 2 * zeta * wn * k, -(wn**2), -2 * zeta * wn],
    ])
    B = np.array([[0.0], [1.0], [0.0], [0.0]])
    # y = k·x1 is the irregularity; the mass obeys z'' = -2ζωn(z' - y') - ωn²(z - y)
    C = np.array([[0.0, 0.0, 1.0, 0.0]])
    # one-sided white noise density q = 1 per Hz ↔ E[w(t)w(s)] = (1/2) δ(t - s)
    P = solve_continuous_lyapunov(A, -0.5 * B @ B.T)
    exact = float((C @ P @ C.T)[0, 0])

    band = (0.0, 200.0)

    def integrand(level, f, idx):  # noqa: ARG001 (the Integrand signature)
        w = 2 * np.pi * f
        g = 2 * track.spatial_psd(w / speed) / speed
        t = (wn**2 + 2j * zeta * wn * w) / (wn**2 - w**2 + 2j * zeta * wn * w)
        return (np.abs(t) ** 2 * g)[None, None, :]

    out = integrate_band(integrand, np.array([8]), band, rtol=1e-8, max_level=22)
    # tail beyond B: |T|²G ≤ (2ζ fn/f)²·(k/ω²)²… below 1e-12 relative here
    assert_allclose(out.values[0, 0], exact, rtol=max(1e-8, out.rel_error[0]))
    assert out.rel_error[0] <= 1e-8


def test_grid_levels_are_nested():
    coarse, fine = grid((0.0, 20.0), 4), grid((0.0, 20.0), 5)
    assert_allclose(fine[::2], coarse, rtol=0, atol=0)
    assert coarse.size == 17


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_integrand_raises_at_once(bad):
    # issue 10: a NaN integrand looped forever at max_level (rel_error NaN read as pending)
    calls = []

    def integrand(level, f, idx):
        calls.append(level)
        y = np.ones((idx.size, 1, f.size))
        y[:, :, f.size // 2] = bad
        return y

    with pytest.raises(ParameterError, match=r"^integrand = (nan|inf) at 0\.5 Hz .*expected a "
                                             r"finite value"):
        integrate_band(integrand, np.array([3, 3]), (0.0, 1.0), rtol=1e-6, max_level=10)
    assert calls == [3]


def test_refinement_is_bounded_by_max_level():
    # an integrand that never converges (new oscillation on every grid) stops at max_level
    calls = []

    def integrand(level, f, idx):
        calls.append(level)
        return np.stack([[np.cos(2**level * np.pi * f)] for _ in idx])

    out = integrate_band(integrand, np.array([2, 4]), (0.0, 1.0), rtol=1e-12, max_level=8)
    assert max(calls) == 8
    assert len(calls) <= 8 - 2 + 1
    assert not np.any(out.converged)
    assert np.all(np.isfinite(out.values))


def _recorder(seen, key):
    """An on_converged hook that records (converged cases, grid size, values) under key."""
    return lambda c, f, y: seen[key].append((c.copy(), f.size, y.copy()))


@pytest.mark.parametrize("max_elements", [6_000_000, 700])
def test_midpoints_reuse_the_coarse_grid_with_the_same_numbers(max_elements):
    # with ``midpoints`` a refining case is asked only for the new (odd) points: the same
    # values, converged grids and hook calls, fewer evaluations; with a small
    # max_elements only some cases keep their coarse values (bounded memory)
    cases = [(1.0, 0.02), (1.0, 0.3), (8.0, 0.05), (0.9, 0.005), (3.0, 0.1)]
    band = (0.0, 400.0)
    asked = {"full": 0, "mid": 0, "plain": 0}

    def values(f, idx):
        return np.stack([[np.abs(sdof(f, *cases[i])) ** 2, f * 0 + i] for i in idx])

    def plain(level, f, idx):  # noqa: ARG001 (the Integrand signature)
        asked["plain"] += f.size * len(idx)
        return values(f, idx)

    def full(level, f, idx):
        assert_allclose(f, grid(band, level))
        asked["full"] += f.size * len(idx)
        return values(f, idx)

    def mid(level, f, idx):
        assert np.array_equal(f, grid(band, level)[1::2])
        asked["mid"] += f.size * len(idx)
        return values(f, idx)

    seen: dict[str, list] = {"plain": [], "reuse": []}

    start = np.array([6, 6, 7, 5, 6])
    ref = integrate_band(plain, start, band, rtol=1e-7, max_level=22, max_elements=max_elements,
                         on_converged=_recorder(seen, "plain"))
    out = integrate_band(full, start, band, rtol=1e-7, max_level=22, max_elements=max_elements,
                         on_converged=_recorder(seen, "reuse"), midpoints=mid)
    for a, b in [(ref.values, out.values), (ref.rel_error, out.rel_error),
                 (ref.n_points, out.n_points)]:
        assert np.array_equal(a, b)
    assert len(seen["plain"]) == len(seen["reuse"])
    for (c1, n1, y1), (c2, n2, y2) in zip(seen["plain"], seen["reuse"], strict=True):
        assert np.array_equal(c1, c2) and n1 == n2 and np.array_equal(y1, y2)
    assert asked["mid"] > 0
    assert asked["full"] + asked["mid"] < asked["plain"]


@pytest.mark.parametrize("max_elements", [6_000_000, 700])
def test_weighted_integrands_give_the_plain_results_without_forming_them(max_elements):
    # ``weights``: the integrand is given as its common factor (nf, nb, cases) and the
    # weights (nw, nf); the values, error estimates and grids must be those of the same
    # products given whole (to the rounding of another summation order), the hook must
    # see the very products, and the kept coarse values must serve as in the plain path
    cases = [(1.0, 0.02), (1.0, 0.3), (8.0, 0.05), (0.9, 0.005), (3.0, 0.1)]
    band = (0.0, 400.0)

    def base(f, idx):  # (nf, 2, cases)
        return np.stack([np.stack([np.abs(sdof(f, *cases[i])) ** 2, np.exp(-f / (i + 1))],
                                  axis=1) for i in idx], axis=-1)

    def weights(level):
        f = grid(band, level)
        return np.stack([np.ones_like(f), 1.0 / (1.0 + (f / 5.0) ** 2), np.cos(f) ** 2])

    def plain(level, f, idx):
        w = weights(level)
        return (w[None, :, None, :] * base(f, idx).transpose(2, 1, 0)[:, None]).reshape(
            len(idx), 6, f.size)

    def factor(level, f, idx):  # noqa: ARG001 (the Integrand signature)
        return base(f, idx)

    seen: dict[str, list] = {"plain": [], "weighted": []}

    start = np.array([6, 6, 7, 5, 6])
    ref = integrate_band(plain, start, band, rtol=1e-7, max_level=22, max_elements=max_elements,
                         on_converged=_recorder(seen, "plain"))
    out = integrate_band(factor, start, band, rtol=1e-7, max_level=22,
                         max_elements=max_elements, on_converged=_recorder(seen, "weighted"),
                         midpoints=factor, weights=weights)
    assert np.array_equal(ref.n_points, out.n_points)
    # both sum their n non-negative terms one after the other in different orders: each
    # rounds by at most n·eps of the sum (Higham, Accuracy and Stability of Numerical
    # Algorithms, 2nd ed., 2002, eq 4.4); the estimate, a difference of two such sums
    # divided by one, by at most twice that
    bound = ref.n_points * np.finfo(float).eps
    assert np.all(np.abs(out.values - ref.values) <= bound[:, None] * ref.values)
    assert np.all(np.abs(out.rel_error - ref.rel_error) <= 2 * bound)
    by_case = {int(c): (n, y[k]) for c, n, y in seen["plain"] for k, c in enumerate(c)}
    got = {int(c): (n, y[k]) for c, n, y in seen["weighted"] for k, c in enumerate(c)}
    assert by_case.keys() == got.keys() == set(range(len(cases)))
    for c, (n, y) in by_case.items():
        assert got[c][0] == n and np.array_equal(got[c][1], y)


def test_weighted_non_finite_integrand_raises_at_once():
    def factor(level, f, idx):  # noqa: ARG001 (the Integrand signature)
        b = np.ones((f.size, 1, idx.size))
        b[f.size // 2] = np.nan
        return b

    with pytest.raises(ParameterError, match=r"^integrand = nan at 0\.5 Hz .*expected a "
                                             r"finite value"):
        integrate_band(factor, np.array([3, 3]), (0.0, 1.0), rtol=1e-6, max_level=10,
                       weights=lambda level: np.ones((2, 2**level + 1)))
