"""Synthetic track vertical-irregularity profiles drawn from a track spectrum.

A profile is a sum of cosines with deterministic amplitudes and random phases [1]_, [2]_,
``eta(s) = sum_k a_k cos(Omega_k s + phi_k)`` on a uniform wavenumber grid; each amplitude
carries the exact variance of its bin in railride's convention (eq 68 of [3]_), so the
profile's variance equals :func:`railride.track.spectra.track_variance` over the band to
round-off, and by default it does not repeat over the requested length.
:meth:`TrackProfile.elevation` evaluates it exactly (no interpolation) at any position, by
FFTs done once per profile and a short Taylor series per position.

The construction, the choice of the number of components and the fast evaluation are in
docs/theory.md ("Synthetic profiles"); their tests in docs/accuracy.md, section 5.

References
----------
.. [1] M. Shinozuka and C.-M. Jan, "Digital simulation of random processes and its
   applications," J. Sound Vib., vol. 25, no. 1, pp. 111-128, 1972.
.. [2] M. Shinozuka and G. Deodatis, "Simulation of stochastic processes by spectral
   representation," Appl. Mech. Rev., vol. 44, no. 4, pp. 191-204, 1991.
.. [3] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Literal, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railride.errors import AccuracyWarning, ParameterError
from railride.track.spectra import (
    DEFAULT_WAVELENGTH_BAND_M,
    TrackSpectrum,
    wavelength_band_to_wavenumbers,
)
from railride.track.uniform_sum import uniform_harmonic_sums
from railride.validation import (
    error,
    finite_array,
    instance_of,
    integer,
    positive_finite,
)

__all__ = ["MAX_COMPONENTS", "TrackProfile", "TrackProfileLike", "synthesis_band",
           "synthesize_profile"]

MAX_COMPONENTS = 20_000_000
"""Most harmonic components of one synthetic profile (~1 GB of tables) [-]."""

_TAYLOR_TERMS = 18  # (pi/4)^18 / 18! < 1e-17: truncation below double round-off (most terms)
_CHUNK_POSITIONS = 4096  # positions per chunk of the fast evaluation (~1.2 MB of table rows)
_DIRECT_CHUNK_ELEMENTS = 2**22  # positions x components per chunk of the direct sum

_Derivative = Literal[0, 1]


@runtime_checkable
class TrackProfileLike(Protocol):
    """Any vertical track profile: elevation η(s) [m] and slope dη/ds [-] at positions s [m]."""

    def elevation(self, position_m: ArrayLike) -> NDArray[np.float64]:
        """Vertical irregularity η at positions ``position_m`` [m]."""
        ...

    def slope(self, position_m: ArrayLike) -> NDArray[np.float64]:
        """Slope dη/ds at positions ``position_m`` [-]."""
        ...


@dataclass(frozen=True, eq=False)
class TrackProfile:
    """One realisation of the track vertical irregularity (sum of cosines).

    ``eta(s) = sum_k amplitude_m[k] * cos(wavenumber_rad_m[k] * s + phase_rad[k])``.

    Attributes
    ----------
    wavenumber_rad_m : numpy.ndarray
        Component wavenumbers ``Omega_k`` (bin centres) [rad/m].
    amplitude_m : numpy.ndarray
        Component amplitudes ``a_k``, ``a_k^2/2`` = variance of bin k [m].
    phase_rad : numpy.ndarray
        Component phases ``phi_k`` in [0, 2 pi) [rad].
    length_m : float
        Track length the profile was drawn for (does not repeat over it) [m].
    wavelength_band_m : tuple of float
        ``(lmin, lmax)`` wavelength band the components cover [m].
    spectrum_name : str
        Name of the track spectrum drawn from [-].
    seed : int or None
        Seed of ``numpy.random.default_rng`` that drew the phases; None if unseeded [-].
    """

    wavenumber_rad_m: NDArray[np.float64] = field(repr=False)
    amplitude_m: NDArray[np.float64] = field(repr=False)
    phase_rad: NDArray[np.float64] = field(repr=False)
    length_m: float
    wavelength_band_m: tuple[float, float]
    spectrum_name: str
    seed: int | None
    _cache: dict[int, NDArray[np.float64]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        arrays = []
        for name in ("wavenumber_rad_m", "amplitude_m", "phase_rad"):
            unit = {"wavenumber_rad_m": "rad/m", "amplitude_m": "m", "phase_rad": "rad"}[name]
            array = finite_array(name, getattr(self, name), unit, ndim=1, min_size=1).copy()
            array.setflags(write=False)
            object.__setattr__(self, name, array)
            arrays.append(array)
        if not arrays[0].shape == arrays[1].shape == arrays[2].shape:
            raise ParameterError(
                "wavenumber_rad_m, amplitude_m and phase_rad have shapes "
                f"{arrays[0].shape}, {arrays[1].shape}, {arrays[2].shape}; expected equal"
            )

    @property
    def variance_m2(self) -> float:
        """Variance of the profile, ``sum a_k^2 / 2`` [m^2]."""
        return float(0.5 * np.sum(self.amplitude_m**2))

    @property
    def period_m(self) -> float | None:
        """Repetition length ``2 pi / dOmega`` of the envelope (uniform grid), else None [m]."""
        grid = self._uniform_grid()
        return None if grid is None else 2.0 * math.pi / grid[1]

    def elevation(self, position_m: ArrayLike) -> NDArray[np.float64]:
        """Evaluate the irregularity ``eta(s)`` exactly at arbitrary positions.

        Parameters
        ----------
        position_m : array_like
            Positions ``s`` along the track, any finite floats (the axle inputs are
            ``s + d_j``) [m].

        Returns
        -------
        numpy.ndarray
            Vertical irregularity ``eta(s)``, same shape as ``position_m`` [m].
        """
        return self._evaluate(position_m, (0,))[0]

    def slope(self, position_m: ArrayLike) -> NDArray[np.float64]:
        """Evaluate the slope ``d eta / ds = -sum a_k Omega_k sin(Omega_k s + phi_k)``.

        Parameters
        ----------
        position_m : array_like
            Positions ``s`` along the track, any finite floats [m].

        Returns
        -------
        numpy.ndarray
            Slope of the irregularity, same shape as ``position_m`` [-].
        """
        return self._evaluate(position_m, (1,))[0]

    def elevation_and_slope(
        self, position_m: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Evaluate ``eta(s)`` and ``d eta / ds`` together (the cost of about one of them).

        The same numbers as :meth:`elevation` and :meth:`slope`; the time-domain
        simulation needs both at every axle position.

        Parameters
        ----------
        position_m : array_like
            Positions ``s`` along the track, any finite floats [m].

        Returns
        -------
        tuple of numpy.ndarray
            Elevation ``eta(s)`` [m] and slope [-], each of the shape of ``position_m``.
        """
        elevation, slope = self._evaluate(position_m, (0, 1))
        return elevation, slope

    def elevation_and_slope_on_grid(
        self, start_m: ArrayLike, step_m: float, count: int
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Evaluate ``eta`` and ``d eta / ds`` at ``start_m[j] + n step_m``, n = 0 … count−1.

        What the time-domain simulation needs: each axle j sees the profile at
        ``b_j + n V/fs``. On the uniform wavenumber grid this is a chirp z-transform
        (:func:`railride.track.uniform_sum.uniform_harmonic_sums`), its phases exact for the
        positions ``b_j + n ds`` in exact arithmetic on the given floats, so it does not
        carry the round-off of the positions ``b_j + n ds`` computed in float64 (≈ 1e-16
        of the distance, about 1e-12 of the slope's RMS after 50 km) that
        :meth:`elevation_and_slope` is given. A non-uniform grid (or a single component)
        evaluates :meth:`elevation_and_slope` at those float64 positions.

        Parameters
        ----------
        start_m : array_like
            First position of each row ``b_j``, shape (J,) [m].
        step_m : float
            Position step ``ds`` > 0 [m].
        count : int
            Positions per row N ≥ 1 [-].

        Returns
        -------
        tuple of numpy.ndarray
            Elevation ``eta`` [m] and slope [-], each of shape (J, N).
        """
        starts = finite_array("start_m", start_m, "m", ndim=1, min_size=1)
        step = positive_finite("step_m", step_m, "m")
        n = integer("count", count, minimum=1)
        grid = self._uniform_grid()
        # the chirp's integers (≤ 2(N + 4K) + 2^21) squared must stay below 2^54 (turns)
        reach = 2 * (n + 4 * self.wavenumber_rad_m.size) + 2**21
        if grid is None or reach**2 >= 2**54:
            positions = starts[:, None] + step * np.arange(n)
            return self.elevation_and_slope(positions)
        coefficients = self.amplitude_m * np.exp(1j * self.phase_rad)
        return uniform_harmonic_sums(coefficients, grid[0], grid[1], starts, step, n)

    # -- evaluation ----------------------------------------------------------------------

    def _uniform_grid(self) -> tuple[float, float] | None:
        omega = self.wavenumber_rad_m
        if omega.size < 2:
            return None
        step = (omega[-1] - omega[0]) / (omega.size - 1)
        ideal = omega[0] + step * np.arange(omega.size)
        tolerance = 8.0 * np.finfo(np.float64).eps * float(np.max(np.abs(omega)))
        if step <= 0.0 or np.max(np.abs(omega - ideal)) > tolerance:
            return None
        return float(omega[0]), float(step)

    def _evaluate(self, position_m: ArrayLike,
                  derivatives: tuple[_Derivative, ...]) -> list[NDArray[np.float64]]:
        s = finite_array("position_m", position_m, "m", what="positions")
        flat = s.ravel()
        out = np.empty((len(derivatives), flat.size))
        grid = self._uniform_grid()
        if grid is None:
            for row, derivative in zip(out, derivatives, strict=True):
                self._evaluate_direct(flat, derivative, row)
        else:
            self._evaluate_fast(flat, derivatives, grid, out)
        return [row.reshape(s.shape) for row in out]

    def _evaluate_direct(
        self, s: NDArray[np.float64], derivative: _Derivative, out: NDArray[np.float64]
    ) -> None:
        omega, a, phi = self.wavenumber_rad_m, self.amplitude_m, self.phase_rad
        chunk = max(1, _DIRECT_CHUNK_ELEMENTS // omega.size)
        for start in range(0, s.size, chunk):
            arg = np.outer(s[start : start + chunk], omega) + phi
            if derivative == 0:
                out[start : start + chunk] = np.cos(arg) @ a
            else:
                out[start : start + chunk] = -(np.sin(arg) @ (a * omega))

    def _tables(self, step: float) -> NDArray[np.float64]:
        """Return ``F[p, (Re, Im), m]`` of ``sum_k c_k (i mu_k)^p / p! exp(2 pi i k m / Q)``.

        One FFT per Taylor term p (docs/theory.md, "Synthetic profiles"), stored as real
        and imaginary rows so that the evaluation works on contiguous real arrays. Q is
        the smallest power of two >= 2K, so that |mu_k| <= pi/4; where Q > 2K the |mu_k|
        are smaller and fewer terms reach the same truncation (:func:`_taylor_terms`).
        """
        if 0 in self._cache:
            return self._cache[0]
        k_count = self.wavenumber_rad_m.size
        q = 1 << max(1, (2 * k_count - 1).bit_length())  # power of two >= 2K
        half_width = math.pi / (q * step)  # w/2
        mu = (np.arange(k_count) - 0.5 * (k_count - 1)) * step * half_width  # |mu| <= pi/4
        terms = _taylor_terms(float(np.max(np.abs(mu))))
        taylor = np.empty((terms, k_count), dtype=np.complex128)
        taylor[0] = self.amplitude_m * np.exp(1j * self.phase_rad)
        for p in range(1, terms):
            taylor[p] = taylor[p - 1] * (1j * mu) / p
        by_term = np.fft.ifft(taylor, n=q, axis=1, norm="forward")  # Q · ifft: no 1/Q
        del taylor
        tables = np.stack([by_term.real, by_term.imag], axis=1)
        self._cache[0] = tables
        return tables

    def _evaluate_fast(
        self,
        s: NDArray[np.float64],
        derivatives: tuple[_Derivative, ...],
        grid: tuple[float, float],
        out: NDArray[np.float64],
    ) -> None:
        """Elevation and slope from the tables: one Horner pass gives P(x) and P'(x).

        ``eta(s) = Re[exp(i phi) P(x)]`` with ``phi = Omega_0 s + (Omega_c - Omega_0) t``,
        ``P(x) = sum_p F[p, m] x^p``, block m = round(s/w), t = s - m w, x = 2t/w; the slope
        is ``Re[exp(i phi)(i Omega_c P(x) + (2/w) P'(x))]`` (the coefficients
        i Omega_k c_k with Omega_k = Omega_c + 2 mu_k / w). Complex numbers are carried as
        (Re, Im) rows: the same products and sums as complex arithmetic.
        """
        omega_0, step = grid
        tables = self._tables(step)
        q = tables.shape[2]
        width = 2.0 * math.pi / (q * step)
        centre_offset = 0.5 * (self.wavenumber_rad_m.size - 1) * step  # Omega_c - Omega_0
        omega_c = omega_0 + centre_offset
        scale = 1.0 / (0.5 * width)
        want_slope = 1 in derivatives
        for start in range(0, s.size, _CHUNK_POSITIONS):
            stop = start + _CHUNK_POSITIONS
            pos = s[start:stop]
            block = np.rint(pos / width)
            t = pos - block * width
            x = t / (0.5 * width)
            terms = np.take(tables, np.mod(block, q).astype(np.intp), axis=2)  # (p, 2, n)
            value = terms[-1].copy()
            rate = np.zeros_like(value)
            for p in range(terms.shape[0] - 2, -1, -1):
                if want_slope:
                    rate *= x
                    rate += value
                value *= x
                value += terms[p]
            phase = omega_0 * pos + centre_offset * t
            cos, sin = np.cos(phase), np.sin(phase)
            for row, derivative in zip(out, derivatives, strict=True):
                if derivative == 0:
                    row[start:stop] = cos * value[0] - sin * value[1]
                else:
                    re = scale * rate[0] - omega_c * value[1]
                    im = scale * rate[1] + omega_c * value[0]
                    row[start:stop] = cos * re - sin * im


def _taylor_terms(mu_max: float) -> int:
    """Fewest Taylor terms P with mu_max^P / P! <= (pi/4)^18 / 18! ≈ 2e-18, at most 18 [-].

    The first omitted term bounds the truncation (|x| <= 1); (pi/4)^18/18! is the bound of
    18 terms at the largest |mu| = pi/4, below double round-off.
    """
    bound = (math.pi / 4) ** _TAYLOR_TERMS / math.factorial(_TAYLOR_TERMS)
    for count in range(1, _TAYLOR_TERMS):
        if mu_max**count / math.factorial(count) <= bound:
            return count
    return _TAYLOR_TERMS


def _check_seed(seed: object) -> int | None:
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise error("seed", seed, "an integer >= 0 or None")
    return int(seed)


def synthesis_band(wavelength_band_m: tuple[float, float]) -> tuple[float, float]:
    """Check a band a profile can be drawn over; return its wavenumbers (Ω_lo, Ω_hi).

    Parameters
    ----------
    wavelength_band_m : tuple of float
        ``(lmin, lmax)``, ``0 < lmin < lmax < inf`` [m].

    Returns
    -------
    tuple of float
        ``(2 pi/lmax, 2 pi/lmin)`` [rad m⁻¹].
    """
    omega_lo, omega_hi = wavelength_band_to_wavenumbers(wavelength_band_m)
    if omega_lo <= 0.0 or math.isinf(omega_hi):
        raise error("wavelength_band_m", wavelength_band_m,
                    "a finite band 0 < shortest < longest < inf in m")
    return omega_lo, omega_hi


def synthesize_profile(
    spectrum: TrackSpectrum,
    length_m: float,
    *,
    wavelength_band_m: tuple[float, float] = DEFAULT_WAVELENGTH_BAND_M,
    seed: int | None = None,
    n_components: int | None = None,
) -> TrackProfile:
    """Draw a seeded random-phase realisation of the track irregularity.

    Spectral representation [1]_: ``K`` components at the centres of equal bins of the
    band ``[2 pi/lmax, 2 pi/lmin]``, amplitude ``a_k = sqrt(2 v_k)`` with ``v_k`` the
    variance of the bin (``(1/pi) int S dOmega``, eq. 68 convention of [2]_), phase
    uniform in [0, 2 pi) from ``numpy.random.default_rng(seed)``. The profile's variance
    equals ``track_variance(spectrum, wavelength_band_m)``; its sample variance over a
    length scatters about it (chiefly the sum-frequency terms) by a fraction of order
    ``1 / (length * Omega_lo)``.

    Parameters
    ----------
    spectrum : TrackSpectrum
        Track spectrum to draw from [m^2/(rad/m)].
    length_m : float
        Length over which the profile must not repeat [m].
    wavelength_band_m : tuple of float, optional
        ``(lmin, lmax)``, ``0 < lmin < lmax < inf`` [m].
    seed : int or None, optional
        Seed of the phases; None draws fresh entropy (not reproducible) [-].
    n_components : int or None, optional
        Number of components ``K``; default ``ceil((Omega_hi - Omega_lo) length / 2 pi)``
        (the fewest for which the profile does not repeat over ``length_m``). Fewer
        raise an AccuracyWarning [-].

    Returns
    -------
    TrackProfile
        The realisation, to be evaluated with ``elevation`` / ``slope`` [m].

    References
    ----------
    .. [1] M. Shinozuka and G. Deodatis, Appl. Mech. Rev., vol. 44, no. 4, 1991.
    .. [2] M. Dumitriu, J. Eng. Sci. Technol. Rev., vol. 8, no. 4, pp. 24-31, 2015.
    """
    instance_of("spectrum", spectrum, TrackSpectrum,
                "a TrackSpectrum, the result of railride.track.registry.track_spectrum()")
    length = positive_finite("length_m", length_m, "m")
    omega_lo, omega_hi = synthesis_band(wavelength_band_m)
    band = (float(wavelength_band_m[0]), float(wavelength_band_m[1]))
    needed = max(1, math.ceil((omega_hi - omega_lo) * length / (2.0 * math.pi) - 1e-9))
    if n_components is None:
        count = needed
    else:
        count = integer("n_components", n_components, minimum=1)
        if count < needed:
            warnings.warn(
                f"n_components={count} < {needed}: the profile repeats every "
                f"{2 * math.pi * count / (omega_hi - omega_lo):.4g} m, shorter than "
                f"length_m={length:.4g} m",
                AccuracyWarning,
                stacklevel=2,
            )
    seed_value = _check_seed(seed)
    if count > MAX_COMPONENTS:
        raise ParameterError(
            f"length_m = {length!r} m: expected a profile of at most {MAX_COMPONENTS} "
            f"components; the band {band[0]:g}-{band[1]:g} m over this length needs {count:.4g}"
            "; synthesise shorter profiles or a narrower band")
    step = (omega_hi - omega_lo) / count
    edges = omega_lo + step * np.arange(count + 1)
    edges[-1] = omega_hi
    centres: NDArray[np.float64] = omega_lo + step * (np.arange(count, dtype=np.float64) + 0.5)
    variance = spectrum.band_variance(edges[:-1], edges[1:])
    rng = np.random.default_rng(seed_value)
    phases = rng.uniform(0.0, 2.0 * math.pi, size=count)
    return TrackProfile(
        wavenumber_rad_m=centres,
        amplitude_m=np.sqrt(2.0 * variance),
        phase_rad=phases,
        length_m=length,
        wavelength_band_m=band,
        spectrum_name=spectrum.name,
        seed=seed_value,
    )
