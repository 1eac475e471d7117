"""Ride comfort of the carbody on a random track: the pipeline of §§5-6 of [1].

For every speed and every reference point :func:`ride_comfort` integrates the carbody
acceleration PSD (eq 67) to the RMS acceleration (eq 68), the Wa·Wb-weighted RMS and the
paper's comfort index N_MV (eqs 69-72), and adds the measures engineers use beside it: the
EN 12299 [2] standard-method N_MV = 6·a_ZP95 (vertical only; see
:func:`railride.comfort.measures.window_rms_p95` and docs/slips.md, slip 5), Sperling's Wz
and the ISO 2631-1 [3] a_w (Wk).

The integration needs no tuning: each speed is refined on nested Simpson grids until a
conservative error estimate meets ``rtol`` for every measure and point, the partial
response functions are solved once on the finest grid and shared by all speeds, and an
:class:`railride.errors.AccuracyWarning` reports the accuracy reached when ``max_points``
stops the refinement. The strategy and its tests are in docs/accuracy.md, section 1.

The EN 12299 estimate, a Karhunen-Loève eigen-decomposition per spectrum, is by default
computed exactly at sampled speeds only and interpolated in between with an error check
(:mod:`railride.comfort.p95_over_speed`; ``en12299_method="exact"`` computes it at every
speed). Speeds are processed in blocks of bounded memory, whatever their number.

The measures are those of :func:`railride.comfort.registry.ride_measures`: the pipeline
integrates one weighted mean square per weighting they need, then applies each measure's
PSD form (:class:`railride.comfort.registry.Measure`), vectorised over speeds and points.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
.. [2] Railway Applications - Ride Comfort for Passengers - Measurement and Evaluation,
   EN 12299:2009, CEN, 2009.
.. [3] Mechanical Vibration and Shock - Evaluation of Human Exposure to Whole-Body
   Vibration - Part 1: General Requirements, ISO 2631-1:1997, ISO, 1997.
"""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from railride import validation
from railride.comfort import constants as cc
from railride.comfort import measures as comfort
from railride.comfort import p95_over_speed, registry
from railride.comfort import window_quantile as wq
from railride.comfort.spectral import trapezoid_weights
from railride.comfort.weighting import WeightingName, weighting_magnitude_squared
from railride.errors import AccuracyWarning, ParameterError
from railride.frequency import quadrature as integration
from railride.frequency.geometric_filter import check_speed
from railride.frequency.psd import (
    point_acceleration_psd,
    reference_abscissae,
    track_wavenumber_warning,
)
from railride.frequency.response import PartialResponse, PointResponse, partial_response
from railride.io.files import write_csv
from railride.model.assembly import VehicleModel, assemble_model
from railride.model.vehicle import Vehicle
from railride.progress import progress_bar
from railride.threads import one_blas_thread
from railride.track.registry import track_spectrum
from railride.track.spectra import TrackSpectrum

__all__ = ["EN12299_METHODS", "EXACT_BELOW", "MAX_BAND_HZ", "MAX_POINTS", "MEASURES",
           "MIN_BAND_WIDTH_HZ", "MIN_POINTS", "POINTS_PER_PERIOD", "EN12299Method", "Measure",
           "RideComfort", "ride_comfort"]

Measure = Literal["a_rms", "n_mv", "n_mv_en12299", "wz", "a_w_iso2631"]
MEASURES: tuple[str, ...] = registry.RIDE_SELECTORS
"""The ``measures=`` options of :func:`ride_comfort` (all by default); each computes the
measures of :mod:`railride.comfort.registry` that list it as a selector."""

POINTS_PER_PERIOD = 16
"""Initial grid: points per period of the geometric-filter oscillation |Hf|² [-]."""

MIN_POINTS = 257
"""Smallest grid [-] (resolves the resonances of any sensible suspension at 0–20 Hz)."""

MAX_POINTS = 2**17 + 1
"""Largest grid before giving up with an AccuracyWarning [-]."""

MAX_BAND_HZ = 1000.0
"""Highest band end [Hz], as ``railride frf --fmax``: ride comfort ends at 80 Hz (EN 12299
band limiting) and the model's rigid contact and bogie frames do not hold far above it; at
1e300 Hz the equations of motion overflowed and the error blamed the vehicle."""

MIN_BAND_WIDTH_HZ = 1e-6
"""Narrowest band [Hz]: with fmax <= MAX_BAND_HZ, MAX_POINTS distinct frequencies still fit
(a band 1e-13 Hz wide gave repeated grid points and an error about ``frequency_hz``)."""

EN12299Method = Literal["interpolated", "exact"]
EN12299_METHODS: tuple[str, ...] = ("interpolated", "exact")
"""The ``en12299_method=`` options of :func:`ride_comfort`."""

EXACT_BELOW = 2 * p95_over_speed.INITIAL_NODES
"""Fewer distinct speeds than this: the exact EN 12299 estimate at every one (sampling
would cost as much) [-]."""

_BLOCK_ELEMENTS = 3_000_000
"""Bound on the doubles of one integrand block, cases × quantities × frequencies (24 MB;
with the response and PSD arrays behind it the process peaks at about 220 MB for 1001
speeds and 270 MB for 10,000, JSON of ``comfort`` included: measured) [-]."""

_SPECTRA_CACHE_ELEMENTS = 6_000_000
"""Bound on the doubles of the converged EN 12299 spectra kept from the pass over every
speed for the exact estimates at the sampled speeds (48 MB; 1001 speeds × 3 points need
about 3.1 million), so that those speeds' spectra are not computed a second time [-]."""

_SPECTRA_CACHE_MAX_SPEEDS = 2048
"""More (distinct) speeds than this: no spectra kept for the sampled EN 12299 speeds and no
coarse-grid integrands kept for a refining speed (the bound of issue 11 on memory is for
any number of speeds: with both, 10,000 speeds peaked at 308 MB, measured) [-]."""



@dataclass(frozen=True)
class RideComfort:
    """Ride-comfort measures at every speed and reference point.

    Arrays have shape (n_speeds, n_points); a measure not asked for is NaN. The measures
    are held in :attr:`values` under the canonical names of
    :mod:`railride.comfort.registry` (a measure added there appears here, in
    :meth:`as_dict` and in :meth:`to_table` without a change to this class); each also
    reads as an attribute, and the names of railride 0.1 (``a_w_rms_m_s2``, ``n_mv``,
    ``n_mv_en12299``) remain as read-only aliases.

    Attributes
    ----------
    vehicle_name, track_name : str
        What was computed.
    band_hz : tuple of float
        Integration band [Hz].
    speed_m_s : numpy.ndarray
        Speeds (n_speeds,) [m s⁻¹].
    x_m : numpy.ndarray
        Abscissae of the points from the rear end (n_points,) [m].
    point_names : tuple of str
        "centre", "bogie1" (leading), "bogie2", then "x<m>" for extra points.
    values : mapping of str to numpy.ndarray
        Every measure of :func:`railride.comfort.registry.ride_measures` by canonical
        name: a_rms_m_s2 (eq 68 of [1]) [m s⁻²], a_wb_rms_m_s2 (Wa·Wb, eqs 70–71) [m s⁻²],
        n_mv_eq72 (6·1.645·a_w, eq 72) [-], a_zp95_m_s2 (EN 12299 a_ZP95 from the PSD)
        [m s⁻²], n_mvz (6·a_ZP95) [-], wz (Sperling, vertical) [-], a_w_iso2631_m_s2 (Wk)
        [m s⁻²].
    rtol : float
        Relative accuracy asked for (RMS-type values) [-].
    error_estimate : numpy.ndarray
        Estimated relative error of the RMS-type values, per speed (n_speeds,) [-].
    n_frequencies : numpy.ndarray
        Grid size used per speed (n_speeds,) [-].
    measures : tuple of str
        The ``measures=`` options computed.
    """

    vehicle_name: str
    track_name: str
    band_hz: tuple[float, float]
    speed_m_s: np.ndarray
    x_m: np.ndarray
    point_names: tuple[str, ...]
    values: Mapping[str, np.ndarray]
    rtol: float
    error_estimate: np.ndarray
    n_frequencies: np.ndarray
    measures: tuple[str, ...] = field(default=MEASURES)

    @property
    def a_rms_m_s2(self) -> np.ndarray:
        """RMS vertical acceleration, eq 68 [m s⁻²]."""
        return self.values["a_rms_m_s2"]

    @property
    def a_wb_rms_m_s2(self) -> np.ndarray:
        """RMS of the Wa·Wb-weighted acceleration, eqs 70–71 [m s⁻²]."""
        return self.values["a_wb_rms_m_s2"]

    @property
    def n_mv_eq72(self) -> np.ndarray:
        """The paper's comfort index of eq 72, 6·1.645·a_w [-]."""
        return self.values["n_mv_eq72"]

    @property
    def a_zp95_m_s2(self) -> np.ndarray:
        """EN 12299 a_ZP95 estimated from the PSD [m s⁻²]."""
        return self.values["a_zp95_m_s2"]

    @property
    def n_mvz(self) -> np.ndarray:
        """EN 12299 N_MVZ = 6·a_ZP95, vertical only [-]."""
        return self.values["n_mvz"]

    @property
    def wz(self) -> np.ndarray:
        """Sperling's ride index, vertical [-]."""
        return self.values["wz"]

    @property
    def a_w_iso2631_m_s2(self) -> np.ndarray:
        """ISO 2631-1 Wk-weighted RMS [m s⁻²]."""
        return self.values["a_w_iso2631_m_s2"]

    @property
    def a_w_rms_m_s2(self) -> np.ndarray:
        """Alias of :attr:`a_wb_rms_m_s2` (railride 0.1 name) [m s⁻²]."""
        return self.a_wb_rms_m_s2

    @property
    def n_mv(self) -> np.ndarray:
        """Alias of :attr:`n_mv_eq72` (railride 0.1 name) [-]."""
        return self.n_mv_eq72

    @property
    def n_mv_en12299(self) -> np.ndarray:
        """Alias of :attr:`n_mvz` (railride 0.1 name) [-]."""
        return self.n_mvz

    def value(self, name: str) -> np.ndarray:
        """A measure by canonical name or ride alias, shape (n_speeds, n_points).

        Parameters
        ----------
        name : str
            E.g. ``"n_mvz"`` or its alias ``"n_mv_en12299"``.

        Returns
        -------
        numpy.ndarray
            The values [unit of the measure].
        """
        m = registry.measure(name, "ride")
        if m.name not in self.values:
            raise validation.error("measure", name, "one of " + ", ".join(self.values),
                                   hint="not computed by ride_comfort")
        return self.values[m.name]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready structure (speeds in km/h, as on the command line).

        Per point: ``x_m``, every measure under its railride 0.1 key (the verdict
        ``comfort_en12299`` after N_MVZ), then the canonical names that differ from those
        keys (:mod:`railride.comfort.registry`).
        """
        def num(value: float) -> float | None:
            return None if not math.isfinite(value) else float(value)

        ride = registry.ride_measures()
        results = []
        for i, v in enumerate(self.speed_m_s):
            points = {}
            for j, name in enumerate(self.point_names):
                point: dict[str, Any] = {"x_m": float(self.x_m[j])}
                for m in ride:
                    point[m.key("ride")] = num(self.values[m.name][i, j])
                    if m.name == "n_mvz":
                        n = self.n_mvz[i, j]
                        point["comfort_en12299"] = (comfort.comfort_verdict(n)
                                                    if math.isfinite(n) else None)
                for m in ride:
                    if m.key("ride") != m.name:
                        point[m.name] = num(self.values[m.name][i, j])
                points[name] = point
            results.append({"speed_kmh": float(v * 3.6), "points": points,
                            "error_estimate": float(self.error_estimate[i]),
                            "n_frequencies": int(self.n_frequencies[i])})
        return {"vehicle": self.vehicle_name, "track": self.track_name,
                "band_hz": [float(self.band_hz[0]), float(self.band_hz[1])],
                "rtol": self.rtol, "results": results}

    def to_table(self, *, legacy_names: bool = False) -> dict[str, np.ndarray]:
        """Long-format table: one row per (speed, point), columns named with their units.

        Columns ``speed_kmh``, ``point_x_m``, then every measure of
        :func:`railride.comfort.registry.ride_measures` under its canonical name (or its
        railride 0.1 name with ``legacy_names``).

        Parameters
        ----------
        legacy_names : bool, optional
            Use the 0.1 column names (``a_w_rms_m_s2``, ``n_mv``, ``n_mv_en12299``).

        Returns
        -------
        dict of str to numpy.ndarray
            Equal-length columns in order [unit in the column name].
        """
        n_speeds, n_points = self.a_rms_m_s2.shape
        table = {"speed_kmh": np.repeat(self.speed_m_s * 3.6, n_points),
                 "point_x_m": np.tile(self.x_m, n_speeds)}
        for m in registry.ride_measures():
            table[m.key("ride") if legacy_names else m.name] = self.values[m.name].ravel()
        return table

    def to_csv(self, path: str | Path, *, overwrite: bool = False,
               legacy_names: bool = False) -> None:
        """Write :meth:`to_table` as CSV (:func:`railride.io.files.write_csv`, %.12g).

        Parameters
        ----------
        path : str or Path
            Output file; must not exist unless ``overwrite``.
        overwrite : bool, optional
            Replace an existing file.
        legacy_names : bool, optional
            As in :meth:`to_table`.
        """
        table = self.to_table(legacy_names=legacy_names)
        write_csv(path, table, overwrite=overwrite)


def _check_band(band_hz: Sequence[float]) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in band_hz)
    except (TypeError, ValueError):
        raise validation.error("band_hz", band_hz, "(fmin, fmax) in Hz") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
        raise validation.error("band_hz", band_hz, "0 <= fmin < fmax (finite, Hz)")
    hint = ("the model is a low-frequency ride model (rigid wheel-rail contact and bogie "
            "frames); ride comfort ends at 80 Hz")
    if hi > MAX_BAND_HZ:
        raise validation.error("band_hz", band_hz, f"fmax <= {MAX_BAND_HZ:g} Hz", hint=hint)
    if hi - lo < MIN_BAND_WIDTH_HZ:
        raise validation.error("band_hz", band_hz, f"fmax - fmin >= {MIN_BAND_WIDTH_HZ:g} Hz",
                               hint="a narrower band leaves no room for the integration grid")
    return lo, hi


def _check_rtol(rtol: float) -> float:
    if not (isinstance(rtol, (int, float)) and math.isfinite(rtol) and 0 < rtol < 1):
        raise validation.error("rtol", rtol, "a relative accuracy in (0, 1)")
    return float(rtol)


def _initial_level(band: tuple[float, float], speed: np.ndarray, spread_m: float) -> np.ndarray:
    """Smallest k with 2ᵏ + 1 points giving POINTS_PER_PERIOD points per |Hf|² period."""
    period_hz = speed / (2 * spread_m)
    with np.errstate(divide="ignore", over="ignore"):
        need = POINTS_PER_PERIOD * (band[1] - band[0]) / period_hz
    # bounded (a speed near 0 needs an unbounded grid; max_points caps it later)
    need = np.clip(np.nan_to_num(need, nan=2.0**62, posinf=2.0**62), MIN_POINTS - 1, 2.0**62)
    return np.ceil(np.log2(need)).astype(int)


def _interleave(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Merge values on a grid (a) with values at its midpoints (b) along axis 0."""
    out = np.empty((a.shape[0] + b.shape[0], *a.shape[1:]), dtype=a.dtype)
    out[0::2], out[1::2] = a, b
    return out


def _solve(model: VehicleModel, frequency_hz: np.ndarray) -> PartialResponse:
    """:func:`partial_response`, with a singular system reported as a ParameterError."""
    try:
        return partial_response(model, frequency_hz)
    except np.linalg.LinAlgError as exc:
        raise ParameterError(
            f"vehicle {model.vehicle.name!r}: the equations of motion are singular ({exc}) "
            f"between {frequency_hz[0]:.6g} and {frequency_hz[-1]:.6g} Hz; expected "
            "stiffnesses, masses and dampings of comparable orders of magnitude") from None


class _NestedGrid:
    """Hp± on nested uniform grids of 2ᵏ + 1 points, refined by adding midpoints only.

    Also Hc at the pipeline's points as filter factors (:meth:`points_at_level`), refined
    the same way.
    """

    def __init__(self, model: VehicleModel, band: tuple[float, float], level: int) -> None:
        self.model = model
        self.level = level
        with one_blas_thread():  # as in _MeanSquares.run
            self.partial = _solve(model, integration.grid(band, level))
        self._points: PointResponse | None = None

    def at_level(self, level: int) -> PartialResponse:
        """Hp± on the grid of ``level`` (solving only the frequencies not seen before)."""
        while self.level < level:
            f = self.partial.frequency_hz
            mid = _solve(self.model, 0.5 * (f[1:] + f[:-1]))
            self.partial = PartialResponse(
                model=self.model, frequency_hz=_interleave(f, mid.frequency_hz),
                sym=_interleave(self.partial.sym, mid.sym),
                anti=_interleave(self.partial.anti, mid.anti))
            if self._points is not None:
                # a frequency's factors do not depend on the grid: the new points only
                new = mid.points(self._points.x_m)
                self._points = PointResponse(
                    model=self.model, frequency_hz=self.partial.frequency_hz,
                    x_m=self._points.x_m, factors=_interleave(self._points.factors,
                                                              new.factors))
            self.level += 1
        stride = 2 ** (self.level - level)
        p = self.partial
        return PartialResponse(model=self.model, frequency_hz=p.frequency_hz[::stride],
                               sym=p.sym[::stride], anti=p.anti[::stride])

    def points_at_level(self, level: int, x_m: np.ndarray) -> PointResponse:
        """Hc at abscissae ``x_m`` [m] on the grid of ``level``, as filter factors.

        Formed once on the finest grid reached and shared by every coarser level (a
        frequency's factors do not depend on the grid: :meth:`PartialResponse.points`).
        """
        if self._points is None or not np.array_equal(self._points.x_m, x_m):
            self._points = self.partial.points(x_m)
        self.at_level(level)
        return self._points.subgrid(slice(None, None, 2 ** (self.level - level)))


def _check_finite(values: Mapping[str, np.ndarray], speeds: np.ndarray,
                  names: Sequence[str]) -> None:
    """Refuse a computed measure that is NaN or infinite (a failed computation, not a value)."""
    for name, v in values.items():
        bad = ~np.isfinite(v)
        if np.any(bad):
            i, j = (int(k[0]) for k in np.nonzero(bad))
            raise ParameterError(
                f"{name} = {float(v[i, j])!r} at {speeds[i] * 3.6:.6g} km/h, point "
                f"{names[j]}: expected a finite value; the computation overflowed or lost "
                "all accuracy for this vehicle and speed")


_WEIGHTINGS_CACHED_UP_TO = 12
"""Finest level whose weighting tables are kept across calls (a sweep's vehicles share them;
at most 4097 points × 5 weightings × 8 bytes each) [-]."""


@functools.lru_cache(maxsize=32)
def _weightings_cached(weights: tuple[WeightingName | None, ...], band: tuple[float, float],
                       level: int) -> np.ndarray:
    out = _weightings(weights, band, level)
    out.flags.writeable = False
    return out


def _weightings(weights: tuple[WeightingName | None, ...], band: tuple[float, float],
                level: int) -> np.ndarray:
    full = integration.grid(band, level)
    return np.stack([np.ones_like(full) if w is None else weighting_magnitude_squared(w, full)
                     for w in weights])


def _weightings_on_grid(weights: tuple[WeightingName | None, ...], band: tuple[float, float],
                        level: int) -> np.ndarray:
    """|W(f)|² of each weighting (ones for None) on the grid of ``level``, (nw, nf) [-]."""
    if level <= _WEIGHTINGS_CACHED_UP_TO:
        return _weightings_cached(weights, band, level)
    return _weightings(weights, band, level)


class _MeanSquares:
    """Weighted mean squares per (weighting, point) on each speed's converged grid.

    Shared by the pass over every requested speed and the passes over the speeds where the
    exact EN 12299 estimate is sampled: the same Hp± grid, the same weightings and the same
    per-speed refinement, so a speed gets the same spectrum in every pass.
    """

    def __init__(self, grid: _NestedGrid, spectrum: TrackSpectrum, extra: np.ndarray,
                 weights: Sequence[WeightingName | None], band: tuple[float, float], rtol: float,
                 max_level: int, spread_m: float) -> None:
        self.grid, self.spectrum, self.extra, self.weights = grid, spectrum, extra, weights
        self.band, self.rtol, self.max_level, self.spread_m = band, rtol, max_level, spread_m
        self.npts = 3 + extra.size
        self.weight_cache: dict[int, np.ndarray] = {}
        self.labels: dict[str, Any] = {}

    def run(self, speeds: np.ndarray, hook: Callable[[np.ndarray, np.ndarray, np.ndarray],
                                                       None] | None,
            on_progress: Callable[[int], object] | None = None) -> integration.BandIntegrals:
        """Integrate at ``speeds`` [m s⁻¹], each speed on its own converged grid.

        ``hook(cases, f, y)`` sees the converged integrands |W|²·PSD as y, shape
        (cases, weighting, point, nf) [(m s⁻²)² Hz⁻¹].
        """
        nw, npts = len(self.weights), self.npts
        level = np.minimum(_initial_level(self.band, speeds, self.spread_m), self.max_level)
        x_all, names = reference_abscissae(self.grid.model, self.extra)
        self.labels["x"], self.labels["names"] = x_all, names

        def weights(lvl: int) -> np.ndarray:
            if lvl not in self.weight_cache:
                self.weight_cache[lvl] = _weightings_on_grid(tuple(self.weights), self.band,
                                                             lvl)
            return self.weight_cache[lvl]

        # the integrand |W|²·PSD is given as the acceleration PSD (eq 67), frequency-major
        # (nf, npts, cases), and the weightings: the quadrature forms the products only for
        # the hook
        def integrand(lvl: int, _f: np.ndarray, cases: np.ndarray) -> np.ndarray:
            return point_acceleration_psd(self.grid.points_at_level(lvl, x_all),
                                          self.spectrum, speeds[cases])

        def midpoints(lvl: int, _f: np.ndarray, cases: np.ndarray) -> np.ndarray:
            points = self.grid.points_at_level(lvl, x_all).subgrid(slice(1, None, 2))
            return point_acceleration_psd(points, self.spectrum, speeds[cases])

        def converged(cases: np.ndarray, f: np.ndarray, y: np.ndarray) -> None:
            assert hook is not None
            hook(cases, f, y.reshape(cases.size, nw, npts, f.size))

        # bounded memory: the integrand block (cases × quantities × nf) and the arrays
        # behind it stay within about _BLOCK_ELEMENTS doubles, whatever the number of speeds
        # one BLAS thread: the products are small, and threads spin on the shared cores
        with one_blas_thread():
            return integration.integrate_band(
                integrand, level, self.band, rtol=2 * self.rtol, max_level=self.max_level,
                max_elements=max(1, _BLOCK_ELEMENTS // (nw * npts)),
                on_converged=converged if hook is not None else None,
                on_progress=on_progress, midpoints=midpoints,
                max_kept=0 if speeds.size > _SPECTRA_CACHE_MAX_SPEEDS else None,
                weights=weights)


def _content_top_hz(f: np.ndarray, psd: np.ndarray) -> float:
    """Highest frequency below which CONTENT_FRACTION of any spectrum's variance lies [Hz]."""
    cum = np.cumsum(psd * trapezoid_weights(f), axis=-1)
    top = np.argmax(cum >= p95_over_speed.CONTENT_FRACTION * cum[..., -1:], axis=-1)
    return float(f[top].max()) if top.size else 0.0


def _exact_in_new_pass(sums: _MeanSquares, speeds: np.ndarray, m: registry.Measure,
                       want: np.ndarray) -> np.ndarray:
    """The exact EN 12299 estimate of ``m`` where ``want`` (speeds, points) holds [m s⁻²].

    One pass of ``sums`` over ``speeds`` [m s⁻¹] (each speed on the grid it converges on,
    as in the first pass: the same spectra); NaN where not wanted.
    """
    got = np.full(want.shape, np.nan)
    block = sums.weights.index(m.weighting)

    def hook(done: np.ndarray, f: np.ndarray, y: np.ndarray) -> None:
        sel = want[done]
        part = np.full(sel.shape, np.nan)
        part[sel] = m.from_weighted_psd(f, y[:, block][sel])
        got[done] = part

    sums.run(speeds, hook)
    return got


def _p95_interpolated(sums: _MeanSquares, speeds: np.ndarray, m: registry.Measure,
                      proxy: np.ndarray, top_hz: float,
                      cached: Mapping[int, tuple[np.ndarray, np.ndarray]]
                      ) -> p95_over_speed.CorrectedProxy:
    """The EN 12299 estimate of measure ``m`` at every speed, exact at sampled speeds.

    :func:`railride.comfort.p95_over_speed.corrected_proxy` in 1/v; ``proxy`` is the
    moment-matched estimate at every speed [m s⁻²], ``top_hz`` bounds the weighted
    content [Hz]; ``cached`` maps an index into ``speeds`` to the converged grid [Hz] and
    weighted spectra (points, nf) [(m s⁻²)² Hz⁻¹] kept from the first pass.
    """
    unique, first, inverse = np.unique(speeds, return_index=True, return_inverse=True)
    unique, first = unique[::-1], first[::-1]          # 1/v ascending
    inverse = unique.size - 1 - inverse

    def exact_at(speed_index: np.ndarray, point_index: np.ndarray) -> np.ndarray:
        cases, inv = np.unique(speed_index, return_inverse=True)
        want = np.zeros((cases.size, sums.npts), dtype=bool)
        want[inv, point_index] = True
        got = np.full(want.shape, np.nan)
        # spectra kept from the first pass (the same grid and numbers as a new pass): one
        # engine call per grid size, the rest through a new pass
        held = np.array([int(first[c]) in cached for c in cases], dtype=bool)
        by_size: dict[int, list[int]] = {}
        for k in np.flatnonzero(held):
            by_size.setdefault(cached[int(first[cases[k]])][0].size, []).append(int(k))
        for rows in by_size.values():
            f = cached[int(first[cases[rows[0]]])][0]
            y = np.stack([cached[int(first[cases[k]])][1] for k in rows])
            sel = want[rows]
            part = np.full(sel.shape, np.nan)
            part[sel] = m.from_weighted_psd(f, y[sel])
            got[rows] = part
        rest = np.flatnonzero(~held)
        if rest.size:
            got[rest] = _exact_in_new_pass(sums, unique[cases[rest]], m, want[rest])
        return got[inv, point_index]

    step = p95_over_speed.max_inverse_speed_step(sums.spread_m, top_hz)
    out = p95_over_speed.corrected_proxy(1.0 / unique, proxy[first], exact_at,
                                              max_step=step)
    return p95_over_speed.CorrectedProxy(
        values=out.values[inverse], exact=out.exact[inverse],
        error_estimate=out.error_estimate, n_exact=out.n_exact)


def ride_comfort(vehicle: Vehicle | VehicleModel, speed_m_s: ArrayLike, *,
                 track: str | TrackSpectrum = "ore-b176-high",
                 band_hz: Sequence[float] = (0.0, 20.0), rtol: float = 1e-4,
                 x_m: ArrayLike = (), measures: Sequence[str] = MEASURES,
                 max_points: int = MAX_POINTS, progress: bool = False,
                 en12299_method: EN12299Method = "interpolated") -> RideComfort:
    """RMS acceleration and comfort indices at the reference points, for many speeds.

    Parameters
    ----------
    vehicle : Vehicle or VehicleModel
        The vehicle.
    speed_m_s : float or array_like
        Speed(s) [m/s]; any number, solved with one shared frequency grid, in chunks of
        bounded memory.
    track : str or TrackSpectrum, optional
        Track spectrum name (see :data:`railride.track.spectra.TRACK_NAMES`), CSV path or object.
    band_hz : (float, float), optional
        Integration band [Hz]; the paper uses 0–20 Hz.
    rtol : float, optional
        Relative accuracy of the RMS-type results [-].
    x_m : array_like, optional
        Extra abscissae from the rear end [m].
    measures : sequence of str, optional
        Subset of :data:`MEASURES`; the EN 12299 estimate is the costly one.
    max_points : int, optional
        Largest frequency grid allowed [-].
    progress : bool, optional
        Show a progress bar over speeds (on a terminal only).
    en12299_method : {"interpolated", "exact"}, optional
        How the EN 12299 a_ZP95 is obtained at many speeds: ``"exact"`` runs the
        window-quantile engine (:func:`railride.comfort.measures.window_rms_p95`) on every
        spectrum; ``"interpolated"`` (default) runs it at sampled speeds and interpolates its
        ratio to the moment-matched approximation in between, refining until a held-out
        error estimate meets :data:`railride.comfort.p95_over_speed.P95_RTOL` (2e-4) and
        falling back to the exact estimate where it does not
        (:mod:`railride.comfort.p95_over_speed`; measured accuracy in docs/accuracy.md,
        section 2). With fewer than :data:`EXACT_BELOW` distinct speeds both are exact.

    Returns
    -------
    RideComfort

    Raises
    ------
    ParameterError
        For invalid arguments, and when the computation fails instead of returning a
        non-finite number: a singular system, a PSD or integral that overflows, a measure
        that comes out NaN or infinite.
    """
    run = _RidePass(vehicle, speed_m_s, track=track, band_hz=band_hz, rtol=rtol, x_m=x_m,
                    measures=measures, max_points=max_points, progress=progress,
                    en12299=en12299_method)
    if run.interpolate:
        run.interpolate_over_speed()
    return run.result()


EN12299Pass = Literal["interpolated", "exact", "proxy", "both"]
"""What the pass over every speed computes of the EN 12299 estimate: ``"exact"`` the
estimate itself; ``"interpolated"`` the moment-matched proxy (and the spectra and content
top that :meth:`_RidePass.interpolate_over_speed` needs), the exact estimate following at
sampled speeds; ``"proxy"`` the proxy only; ``"both"`` the proxy and the exact estimate
(at the speeds of ``exact_speeds``, all by default)."""


class _RidePass:
    """One ride-comfort computation: the pass over every speed, then the EN 12299 estimate.

    :func:`ride_comfort` is this pass followed by :meth:`result`; a parameter sweep
    (:mod:`railride.pipeline.p95_over_values`) runs it for many vehicles with the proxy
    only, releases each (:meth:`release`), and asks :meth:`exact_window_p95` for the exact
    estimates it samples across the values.
    """

    def __init__(self, vehicle: Vehicle | VehicleModel, speed_m_s: ArrayLike, *,
                 track: str | TrackSpectrum, band_hz: Sequence[float], rtol: float,
                 x_m: ArrayLike, measures: Sequence[str], max_points: int, progress: bool,
                 en12299: EN12299Pass, exact_speeds: np.ndarray | None = None) -> None:
        model = vehicle if isinstance(vehicle, VehicleModel) else assemble_model(vehicle)
        spectrum = track if isinstance(track, TrackSpectrum) else track_spectrum(track)
        band = _check_band(band_hz)
        rtol = _check_rtol(rtol)
        speeds = np.atleast_1d(check_speed(speed_m_s)).astype(float).ravel()
        unknown = [m for m in measures if m not in MEASURES]
        if unknown or not measures:
            raise validation.error("measures", list(measures),
                                   f"a non-empty subset of {list(MEASURES)}")
        if en12299 not in (*EN12299_METHODS, "proxy", "both"):
            raise validation.error("en12299_method", en12299,
                                   "one of " + ", ".join(EN12299_METHODS))
        wanted = registry.ride_measures(list(measures))
        # the PSD forms' inputs: one integrated mean square per weighting (None = unweighted)
        weights = sorted({m.weighting for m in wanted if m.kind != "derived"}, key=str)
        quantiles = [m for m in wanted if m.kind == "window_p95"]
        track_wavenumber_warning(spectrum, band, speeds)
        interpolate = (en12299 == "interpolated" and np.unique(speeds).size >= EXACT_BELOW)
        mode = "exact" if en12299 == "interpolated" and not interpolate else en12299

        vehicle_ = model.vehicle
        spread = vehicle_.carbody.bogie_semi_spacing + vehicle_.bogie.semi_wheelbase
        max_level = int(np.floor(np.log2(max(max_points - 1, 4))))
        level = np.minimum(_initial_level(band, speeds, spread), max_level)
        self.model, self.spectrum, self.band, self.rtol = model, spectrum, band, rtol
        self.speeds, self.measures, self.wanted = speeds, tuple(measures), wanted
        self.weights, self.quantiles, self.interpolate = weights, quantiles, interpolate
        self._extra = np.atleast_1d(np.asarray(x_m, dtype=float))
        self._grid_level, self._max_level, self._spread = int(level.min()), max_level, spread
        self.sums: _MeanSquares | None = self._new_sums()
        sums = self.sums
        npts = sums.npts
        # exact: the a_P95 itself; interpolated/proxy: the moment-matched proxy
        self.p95 = {m.name: np.full((speeds.size, npts), np.nan) for m in quantiles}
        # "both": the exact a_P95 beside the proxy
        self.p95_exact = ({m.name: np.full((speeds.size, npts), np.nan) for m in quantiles}
                          if mode == "both" else {})
        self.top_hz = {m.name: 0.0 for m in quantiles}
        kept: dict[str, dict[int, tuple[np.ndarray, np.ndarray]]] = {
            m.name: {} for m in quantiles}
        self.kept = kept
        kept_elements = [0]
        keep = interpolate and np.unique(speeds).size <= _SPECTRA_CACHE_MAX_SPEEDS

        def window_quantiles(cases: np.ndarray, f: np.ndarray, y: np.ndarray) -> None:
            # y holds |W|²·PSD per (weighting, point), on the converged grid of each case.
            for m in quantiles:
                block = y[:, weights.index(m.weighting)]
                if mode == "exact":
                    self.p95[m.name][cases] = m.from_weighted_psd(f, block)
                    continue
                self.p95[m.name][cases] = wq.window_rms_quantile_gamma(
                    f, block, cc.EN12299_WINDOW_S, cc.EN12299_PERCENTILE / 100.0,
                    n_nodes=wq.MAX_NODES)
                if mode == "both":
                    sel = (np.ones(cases.size, dtype=bool) if exact_speeds is None
                           else exact_speeds[cases])
                    if np.any(sel):
                        self.p95_exact[m.name][cases[sel]] = m.from_weighted_psd(f, block[sel])
                if interpolate:
                    self.top_hz[m.name] = max(self.top_hz[m.name], _content_top_hz(f, block))
                    if keep and kept_elements[0] + block.size <= _SPECTRA_CACHE_ELEMENTS:
                        kept_elements[0] += block.size
                        for k, case in enumerate(cases):
                            kept[m.name][int(case)] = (f, block[k].copy())

        bar = progress_bar(speeds.size, progress, unit="speed", desc="ride comfort")
        self.integrals = sums.run(speeds, window_quantiles if quantiles else None,
                                  on_progress=bar.update)
        bar.close()
        result = self.integrals
        err = 0.5 * result.rel_error  # relative error of an RMS value is half its square's
        if not np.all(result.converged):
            worst = int(np.argmax(err))
            warnings.warn(
                f"ride_comfort: relative accuracy {err[worst]:.2g} reached at "
                f"{speeds[worst] * 3.6:.4g} km/h with {result.n_points[worst]} frequencies, "
                f"not the {rtol:g} asked for; raise max_points or relax rtol",
                AccuracyWarning, stacklevel=3)
        self.error_estimate = err
        self.x_m, self.point_names = sums.labels["x"], tuple(sums.labels["names"])

    def _new_sums(self) -> _MeanSquares:
        """The mean squares' engine on a new nested grid (the same grids as the first pass)."""
        grid = _NestedGrid(self.model, self.band, self._grid_level)
        return _MeanSquares(grid, self.spectrum, self._extra, self.weights, self.band,
                            self.rtol, self._max_level, self._spread)

    def release(self) -> None:
        """Drop the response functions and spectra held for later passes (memory)."""
        self.sums = None
        self.kept = {}

    def interpolate_over_speed(self) -> None:
        """Replace each proxy by the spline-corrected estimate over speed (exact at nodes)."""
        sums = self.sums if self.sums is not None else self._new_sums()
        for m in self.quantiles:
            self.p95[m.name] = _p95_interpolated(sums, self.speeds, m, self.p95[m.name],
                                                 self.top_hz[m.name],
                                                 self.kept.pop(m.name, {})).values

    def exact_window_p95(self, m: registry.Measure, speed_index: np.ndarray,
                         point_index: np.ndarray) -> np.ndarray:
        """The exact EN 12299 estimate of ``m`` at (speed, point) index pairs [m s⁻²].

        A new pass over the speeds asked for, on the same grids as the first pass (so the
        same spectra), after :meth:`release` on a new nested grid.
        """
        sums = self.sums if self.sums is not None else self._new_sums()
        cases, inv = np.unique(speed_index, return_inverse=True)
        want = np.zeros((cases.size, sums.npts), dtype=bool)
        want[inv, point_index] = True
        return _exact_in_new_pass(sums, self.speeds[cases], m, want)[inv, point_index]

    def result(self, p95: Mapping[str, np.ndarray] | None = None) -> RideComfort:
        """The measures as a :class:`RideComfort` (``p95``: EN 12299 values to use)."""
        p95 = self.p95 if p95 is None else p95
        speeds, integrals = self.speeds, self.integrals
        npts = len(self.point_names)
        ms = {w: integrals.values[:, k * npts:(k + 1) * npts]
              for k, w in enumerate(self.weights)}
        values: dict[str, np.ndarray] = {}
        for m in self.wanted:              # registry order: sources before derived measures
            if m.kind == "mean_square":
                values[m.name] = m.from_mean_square(ms[m.weighting])
            elif m.kind == "window_p95":
                values[m.name] = p95[m.name]
            else:
                values[m.name] = m.formula(*(values[src] for src in m.sources))
        _check_finite(values, speeds, self.point_names)
        nan = np.full((speeds.size, npts), np.nan)
        return RideComfort(
            vehicle_name=self.model.vehicle.name, track_name=self.spectrum.name,
            band_hz=self.band, speed_m_s=speeds, x_m=np.asarray(self.x_m),
            point_names=self.point_names,
            values={m.name: values.get(m.name, nan) for m in registry.ride_measures()},
            rtol=self.rtol, error_estimate=self.error_estimate,
            n_frequencies=integrals.n_points, measures=self.measures,
        )
