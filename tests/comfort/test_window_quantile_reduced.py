"""The reduced eigenvalue path of the EN 12299 engine against the full one (issue 11).

railride.comfort.window_quantile takes the leading Nyström eigenvalues from the r × r
projection on a cached band-limited basis (railride.comfort.band_limited_basis) instead of
every eigenvalue of the two 128 × 128 halves; ``method="eigvalsh"`` keeps the full solve,
the method before issue 11. These tests compare the two on vehicle spectra and on seeded
random ones, check the basis against its defining property (it reproduces the halves'
projected matrices exactly) and the a-posteriori bound against the true error. The
engine's own accuracy (closed forms, Monte Carlo) is tested in test_window_quantile.py and
test_window_quantile_narrowband.py, unchanged.

Measured (docs/accuracy.md, section 2): over the 9000 spectra the exact path computes for
1000 speeds x 3 points of the preset, the stiff-long-links-negative-hb variant and the
short car with six bending modes, the a_P95 of the two methods differ by at most 1.3e-15
(median 2.2e-16); here 1.0e-15 on the 360 vehicle spectra and on the 200 random ones.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from railride.comfort import band_limited_basis as bb
from railride.comfort import window_quantile as wq
from railride.comfort.spectral import trapezoid_weights
from railride.comfort.weighting import weighting_magnitude_squared
from railride.errors import ParameterError
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import partial_response
from railride.model.assembly import assemble_model
from railride.track.registry import track_spectrum
from vehicles import variants

T, P = 5.0, 0.95
METHOD_RTOL = 1e-14
"""The two methods' a_P95: measured at most 1.3e-15 apart (module docstring); 1e-14 leaves
a factor 8 for other BLAS kernels, far inside the 1e-6 asked by issue 11."""


def _vehicle_spectra() -> tuple[np.ndarray, np.ndarray]:
    v = variants()
    vehicles = [v["coach"], v["stiff-long-links-negative-hb"],
                dataclasses.replace(v["short-car"], name="six", bending_modes=6)]
    f = np.linspace(0.0, 20.0, 1025)
    speeds = np.linspace(20.0, 350.0, 40) / 3.6
    blocks = []
    for vehicle in vehicles:
        spectra = acceleration_psd(partial_response(assemble_model(vehicle), f)
                                   .carbody(speeds), track_spectrum("ore-b176-high"))
        g = spectra.acceleration_psd_m2_s4_hz * weighting_magnitude_squared("wb", f)
        blocks.append(g.reshape(-1, f.size))
    return f, np.concatenate(blocks)


def _random_spectra(count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Sums of 1-4 resonances (0.5-9 Hz, damping 0.01-0.3) on a floor to 25 Hz, seeded.

    Below the 12.8 Hz band of 256 nodes: narrow content above it makes the engine use more
    nodes (and the full solve), which is not what these tests are about.
    """
    rng = np.random.default_rng(seed)
    f = np.linspace(0.0, 25.0, 1281)
    g = np.empty((count, f.size))
    for row in g:
        row[:] = rng.uniform(1e-6, 1e-3)
        for _ in range(rng.integers(1, 5)):
            fn, zeta = rng.uniform(0.5, 9.0), 10.0 ** rng.uniform(-2.0, np.log10(0.3))
            r = f / fn
            row += rng.uniform(0.1, 1.0) / ((1.0 - r**2) ** 2 + (2.0 * zeta * r) ** 2)
    return f, g


@pytest.mark.parametrize("kind", ["vehicle", "random"])
def test_reduced_and_full_eigenvalue_paths_agree(kind):
    f, g = _vehicle_spectra() if kind == "vehicle" else _random_spectra(200, seed=11)
    reduced = wq.window_rms_quantile(f, g, T, P)
    full = wq._window_rms_quantile(f, g, T, P, method="eigvalsh")
    d = np.abs(reduced / full - 1.0)
    print(f"{g.shape[0]} {kind} spectra: largest {d.max():.2e}, median {np.median(d):.2e}")
    assert_allclose(reduced, full, rtol=METHOD_RTOL, atol=0.0)


def test_leading_eigenvalues_and_rest_sums_match_every_eigenvalue():
    # the kept eigenvalues against eigvalsh of the whole halves, and the closed-form sums
    # (trace, Frobenius norm from the lags) against the sums of the eigenvalues
    f, g = _random_spectra(60, seed=5)
    n = 256
    reduced = wq._reduced_summary(f, g, T, n)
    full = wq._full_summary(f, g, T, n)
    trace = full[0].sum(axis=-1) + full[1]
    # kept eigenvalues: to rounding (1e-15 of the trace measured; Ritz values, bound (2)
    # <= 1e-10 of the trace)
    assert_allclose(reduced[0], full[0], rtol=0.0, atol=1e-13 * trace.max())
    # the sums over the rest, a difference of two sums of the size of the trace (resp. of
    # Σλ²): to rounding of those (measured 2e-13 of the trace)
    sum_sq = full[3]
    assert_allclose(reduced[1], full[1], rtol=0.0, atol=1e-12 * trace.max())
    assert_allclose(reduced[2], full[2], rtol=0.0, atol=1e-12 * sum_sq.max())
    assert_allclose(reduced[3], sum_sq, rtol=1e-12)
    for got, want in zip(reduced[4:], full[4:], strict=True):         # above the band
        assert_allclose(got, want, rtol=1e-15)


def test_basis_reproduces_the_projected_halves_exactly():
    # U_rᵀ P U_r from the packed lag patterns against the product with the matrix itself
    f, g = _random_spectra(3, seed=2)
    n, m = 256, 128
    w = trapezoid_weights(f)
    low = f <= n / (4.0 * T)
    basis = bb.band_limited_basis(f[low], w[low], T, n)
    h = T / n
    lags = h * ((g[:, low] * w[low]) @ basis.cos_lags)
    i = np.arange(m)
    toeplitz = lags[:, np.abs(i[:, None] - i[None, :])]
    hankel = lags[:, (2 * m - 1) - i[:, None] - i[None, :]]
    for half, ut, packed in ((toeplitz + hankel, basis.even_t, basis.even_lags),
                             (toeplitz - hankel, basis.odd_t, basis.odd_lags)):
        direct = ut @ half @ ut.T
        lower = np.tril_indices(ut.shape[0])
        assert_allclose(lags @ packed, direct[:, lower[0], lower[1]], rtol=0.0,
                        atol=1e-14 * np.abs(direct).max())
        # and the basis is orthonormal
        assert_allclose(ut @ ut.T, np.eye(ut.shape[0]), rtol=0.0, atol=1e-13)


def test_factor_form_of_the_halves_is_exact():
    # eq (1) of band_limited_basis: P = C diag(G) Cᵀ with C = cos(2πf u)·√(2h w), built
    # independently of the engine's Toeplitz-plus-Hankel assembly
    f, g = _random_spectra(1, seed=8)
    n, m = 256, 128
    h = T / n
    w = trapezoid_weights(f)
    low = f <= n / (4.0 * T)
    u = (np.arange(m) + 0.5) * h - T / 2.0
    scale = np.sqrt(2.0 * h * w[low])
    c = np.cos(2.0 * np.pi * np.outer(u, f[low])) * scale
    s = np.sin(2.0 * np.pi * np.outer(u, f[low])) * scale
    lam_factor = np.sort(np.concatenate([np.linalg.eigvalsh(c * g[0, low] @ c.T),
                                         np.linalg.eigvalsh(s * g[0, low] @ s.T)]))[::-1]
    lam_engine = wq.karhunen_loeve_eigenvalues(f, g, T, n_nodes=n)[0]
    assert_allclose(lam_factor[:40], lam_engine[:40], rtol=0.0,
                    atol=1e-13 * lam_engine.sum())


def _full_trace_and_tail(f, g, n):
    """The full eigen-summary, each half's trace and the spectra's weight on the basis tail."""
    w = trapezoid_weights(f)
    low = f <= n / (4.0 * T)
    basis = bb.band_limited_basis(f[low], w[low], T, n)
    full = wq._full_summary(f, g, T, n)
    trace = full[0].sum(axis=-1) + full[1]
    gnu = np.maximum(g[:, low] @ basis.even_tail, g[:, low] @ basis.odd_tail)
    return full, trace, gnu


def test_error_bound_holds_and_is_small():
    # the a-posteriori bound of the kept eigenvalues against their true error, on spectra
    # with content up to the band edge n/(4T) (where the dropped basis vectors live)
    f, g = _random_spectra(40, seed=3)
    edge = np.exp(-0.5 * ((f - 12.5) / 0.2) ** 2)
    g = np.concatenate([g, g + 50.0 * edge, 1e-3 + edge[None, :]])
    n = 256
    full, trace, gnu = _full_trace_and_tail(f, g, n)
    reduced = wq._reduced_summary(f, g, T, n)
    bound = wq._reduction_bound(trace, gnu, reduced[0][:, -1])
    err = np.abs(reduced[0] - full[0]).max(axis=-1)
    print(f"error / trace: largest {(err / trace).max():.1e}; bound / trace: largest "
          f"{(bound / trace).max():.1e}, median {np.median(bound / trace):.1e}")
    assert np.all(err <= bound + 1e-14 * trace), (err / trace).max()
    # without the bump at the band edge the bound admits every spectrum to the reduction
    assert np.all(bound[:40] <= wq._REDUCTION_RTOL * trace[:40]), (bound / trace).max()


def test_spectra_outside_the_bound_are_solved_in_full():
    # a spectrum whose bound exceeds _REDUCTION_RTOL is solved by eigvalsh instead: then
    # its a_P95 is that of the full method to the last digit
    f, g = _random_spectra(4, seed=9)
    g = np.concatenate([g, np.exp(-0.5 * ((f - 12.7) / 0.02) ** 2)[None, :]])
    n = 256
    full, trace, gnu = _full_trace_and_tail(f, g, n)
    bound = wq._reduction_bound(trace, gnu, full[0][:, -1])    # θ_k <= λ_k: larger still
    assert bound[-1] > wq._REDUCTION_RTOL * trace[-1]       # the case this test is about
    reduced = wq._reduced_summary(f, g, T, n)
    for got, want in zip(reduced, full, strict=True):
        assert_allclose(got[-1], want[-1], rtol=0.0, atol=0.0)


def test_unknown_eigenvalue_method_is_refused():
    f, g = _random_spectra(1, seed=1)
    with pytest.raises(ParameterError, match=r"method = 'lanczos': expected one of "
                                             r"'reduced', 'eigvalsh'"):
        wq._window_rms_quantile(f, g, T, P, method="lanczos")  # type: ignore[arg-type]


def test_chunks_on_two_threads_give_the_numbers_of_one(monkeypatch: pytest.MonkeyPatch
                                                       ) -> None:
    import railride.threads

    if railride.threads.available_cores() < 2:
        pytest.skip("one core: no helper thread to compare with")
    rng = np.random.default_rng(7)
    f = np.linspace(0.0, 20.0, 1025)
    peaks = rng.uniform(0.5, 12.0, (600, 1))
    g = 1e-3 / (1.0 + ((f - peaks) / rng.uniform(0.2, 2.0, (600, 1))) ** 2)
    assert g.shape[0] > 2 * max(wq._REDUCED_CHUNK, wq._QUANTILE_CHUNK)
    two = wq.window_rms_quantile(f, g, 5.0, 0.95)
    monkeypatch.setattr(railride.threads, "available_cores", lambda: 1)
    one = wq.window_rms_quantile(f, g, 5.0, 0.95)
    assert_array_equal(two, one)
