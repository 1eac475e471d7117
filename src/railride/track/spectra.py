"""Track vertical-irregularity spectra: named models, user tables, conventions.

Implements eqs 62-64 of [1]_. One convention is used inside railride, the paper's: the
spatial PSD ``S(Omega)`` [m² (rad m⁻¹)⁻¹] over the wavenumber ``Omega >= 0`` [rad m⁻¹]
with variance ``(1/pi) * integral_0^inf S dOmega`` [m²]; the temporal PSD at speed ``V``
[m s⁻¹] is ``G(omega) = S(omega / V) / V`` [m² (rad s⁻¹)⁻¹] (eq 64; eq 63 drops the 1/V,
docs/slips.md, slip 3). Conversions between conventions and from spatial to temporal PSD
are done in one place each, :func:`psd_to_railride` / :func:`psd_from_railride` and
:func:`spatial_to_temporal_psd`; everything else calls them.

Spectra: ORE B176 (eq 62 of [1]_; high and low quality), the FRA track classes 1-6 after
[2]_, [3]_, and tabulated spectra read by :mod:`railride.track.table`. The names and the
look-up by name or path are in :mod:`railride.track.registry`. Derivation and constants:
docs/theory.md ("Track irregularities").

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
.. [2] V. K. Garg and R. V. Dukkipati, Dynamics of Railway Vehicle Systems. Toronto,
   ON, Canada: Academic Press, 1984, ch. 5.
.. [3] A. Hamid, K. Rasmussen, M. Baluja and T.-L. Yang, "Analytical descriptions of
   track geometry variations," U.S. Dept. of Transportation, Federal Railroad
   Administration, Washington, DC, USA, Rep. DOT/FRA/ORD-83/03, 1983.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Literal, get_args

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railride import validation as check
from railride.errors import AccuracyWarning
from railride.track.constants import TABLE_MIN_RELATIVE_STEP

__all__ = [
    "DEFAULT_WAVELENGTH_BAND_M",
    "FraSpectrum",
    "FrequencyUnit",
    "OreB176Spectrum",
    "Sidedness",
    "TabulatedSpectrum",
    "TrackSpectrum",
    "UNCOVERED_LOW_BAND_NEGLIGIBLE_HZ",
    "psd_from_railride",
    "psd_to_railride",
    "spatial_to_temporal_psd",
    "to_wavenumber_rad_m",
    "track_variance",
    "wavelength_band_to_wavenumbers",
]


FrequencyUnit = Literal["rad/m", "cycle/m"]
"""Spatial-frequency variable of a PSD: wavenumber [rad/m] or cycles per metre [1/m]."""

Sidedness = Literal["one-sided", "two-sided", "railride"]
"""Variance convention of a PSD ``P(x)`` over its frequency variable ``x``:
``"one-sided"``: variance = int_0^inf P dx; ``"two-sided"``: variance =
int_-inf^inf P dx = 2 int_0^inf P dx; ``"railride"``: variance = (1/pi) int_0^inf P dx."""

FREQUENCY_UNITS: tuple[str, ...] = get_args(FrequencyUnit)
SIDEDNESS_OPTIONS: tuple[str, ...] = get_args(Sidedness)

DEFAULT_WAVELENGTH_BAND_M: tuple[float, float] = (1.0, 200.0)
"""Default wavelength band (shortest, longest) of variances and synthetic profiles [m]."""

_TWO_PI = 2.0 * math.pi

UNCOVERED_LOW_BAND_NEGLIGIBLE_HZ: float = 0.4
"""Below this frequency a band left uncovered by a table (the part below its first
wavenumber, for a band starting at 0 Hz) is not reported: it is the lower corner of the
band-limiting filter of the EN 12299 weightings (EN 12299:2009, annex A), under every
carbody mode, and the acceleration PSD there is ∝ ω⁴ [Hz]."""

_TABLE_EDGE_RTOL = 1e-12


# The one place where PSD conventions and the spatial -> temporal change are converted


def _psd_factor(frequency_unit: FrequencyUnit, sidedness: Sidedness) -> float:
    """Return ``c`` such that ``S_railride(Omega) = c * P(x(Omega))``.

    Equal variances in a band, ``(1/pi) int S dOmega = s * int P dx`` with ``s = 1``
    (one-sided), ``s = 2`` (two-sided, even P) or ``s = 1/pi`` (railride) and
    ``dx = dOmega / j`` (``j = 1`` for rad/m, ``j = 2 pi`` for cycle/m), give
    ``c = pi * s / j``.
    """
    check.one_of("frequency_unit", frequency_unit, FREQUENCY_UNITS)
    check.one_of("sidedness", sidedness, SIDEDNESS_OPTIONS)
    side = {"one-sided": 1.0, "two-sided": 2.0, "railride": 1.0 / math.pi}[sidedness]
    jacobian = 1.0 if frequency_unit == "rad/m" else _TWO_PI
    return math.pi * side / jacobian


def psd_to_railride(
    psd_value: ArrayLike, *, frequency_unit: FrequencyUnit, sidedness: Sidedness
) -> NDArray[np.float64]:
    """Convert a spatial PSD from another convention to railride's.

    The density is converted so that the variance in any band is unchanged:
    ``S = pi * s / j * P`` with ``s`` = 1 (one-sided), 2 (two-sided) or 1/pi (railride),
    and ``j`` = 1 (P per rad/m) or 2 pi (P per cycle/m). The abscissa is converted
    separately by :func:`to_wavenumber_rad_m` (``Omega = 2 pi n``). Length units are
    not touched: convert cm^2 or mm^2 to m^2 before.

    Parameters
    ----------
    psd_value : array_like
        PSD ``P`` in the source convention, per unit of ``frequency_unit``
        [m^2/(rad/m)] or [m^2/(cycle/m)].
    frequency_unit : {"rad/m", "cycle/m"}
        Frequency variable ``P`` is a density over [-].
    sidedness : {"one-sided", "two-sided", "railride"}
        Variance convention of ``P`` (see :data:`Sidedness`) [-].

    Returns
    -------
    numpy.ndarray
        ``S`` with variance = (1/pi) int_0^inf S dOmega, eq. 62 and 68 of [1]_
        [m^2/(rad/m)].

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Rev., vol. 8, no. 4, pp. 24-31, 2015.
    """
    factor = _psd_factor(frequency_unit, sidedness)
    return _as_float_array(psd_value, "psd_value") * factor


def psd_from_railride(
    spatial_psd_value: ArrayLike, *, frequency_unit: FrequencyUnit, sidedness: Sidedness
) -> NDArray[np.float64]:
    """Convert a railride spatial PSD to another convention (inverse of psd_to_railride).

    Parameters
    ----------
    spatial_psd_value : array_like
        ``S`` in railride's convention, variance = (1/pi) int_0^inf S dOmega
        [m^2/(rad/m)].
    frequency_unit : {"rad/m", "cycle/m"}
        Frequency variable of the returned density [-].
    sidedness : {"one-sided", "two-sided", "railride"}
        Variance convention of the returned density [-].

    Returns
    -------
    numpy.ndarray
        PSD in the requested convention [m^2/(rad/m)] or [m^2/(cycle/m)].
    """
    factor = _psd_factor(frequency_unit, sidedness)
    return _as_float_array(spatial_psd_value, "spatial_psd_value") / factor


def to_wavenumber_rad_m(frequency: ArrayLike, frequency_unit: FrequencyUnit) -> NDArray[np.float64]:
    """Convert a spatial frequency to the wavenumber ``Omega = 2 pi / wavelength``.

    Parameters
    ----------
    frequency : array_like
        Spatial frequency in ``frequency_unit`` [rad/m] or [cycle/m].
    frequency_unit : {"rad/m", "cycle/m"}
        Unit of ``frequency`` [-].

    Returns
    -------
    numpy.ndarray
        Wavenumber ``Omega`` [rad/m].
    """
    check.one_of("frequency_unit", frequency_unit, FREQUENCY_UNITS)
    values = _as_float_array(frequency, "frequency")
    return values * (_TWO_PI if frequency_unit == "cycle/m" else 1.0)


def spatial_to_temporal_psd(spatial_psd_value: ArrayLike,
                            speed_m_s: ArrayLike) -> NDArray[np.float64]:
    """Convert a spatial PSD sample to the temporal PSD at speed ``V``.

    With ``omega = V * Omega``, equal variance in corresponding bands gives
    ``G(omega) = S(omega / V) / V`` (eq. 64 of [1]_; eq. 63 omits the 1/V). Pass
    ``S`` already evaluated at ``Omega = omega / V``. Both keep the 1/pi convention.

    Parameters
    ----------
    spatial_psd_value : array_like
        ``S(omega / V)`` [m^2/(rad/m)].
    speed_m_s : float or array_like
        Vehicle speed ``V`` > 0 [m/s]; an array broadcasts against ``spatial_psd_value``.

    Returns
    -------
    numpy.ndarray
        ``G(omega)`` [m^2/(rad/s)].

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Rev., vol. 8, no. 4, pp. 24-31, 2015.
    """
    if np.ndim(speed_m_s) == 0:
        speed: float | NDArray[np.float64] = check.positive_finite(
            "speed_m_s", speed_m_s, "m/s", what="speed")
    else:
        speed = check.speeds_m_s("speed_m_s", speed_m_s)
    return _as_float_array(spatial_psd_value, "spatial_psd_value") / speed


# Validation helpers


def _as_float_array(value: ArrayLike, field_name: str) -> NDArray[np.float64]:
    """Numbers of any shape, NaN refused, ±inf allowed (an open bin edge)."""
    return check.number_array(field_name, value, allow_infinite=True)


def _wavenumbers(value: ArrayLike, field_name: str) -> NDArray[np.float64]:
    return check.number_array(field_name, value, "rad/m", allow_infinite=True, minimum=0.0,
                              what="wavenumbers", hint="S is even: give |Omega|")


def wavelength_band_to_wavenumbers(
    wavelength_band_m: tuple[float, float], field_name: str = "wavelength_band_m"
) -> tuple[float, float]:
    """Validate a wavelength band and return the wavenumber band ``(2 pi/lmax, 2 pi/lmin)``.

    Parameters
    ----------
    wavelength_band_m : tuple of float
        ``(lmin, lmax)`` with ``0 <= lmin < lmax <= inf``; ``lmin = 0`` means up to
        infinite wavenumber, ``lmax = inf`` down to zero wavenumber [m].
    field_name : str
        Name used in error messages [-].

    Returns
    -------
    tuple of float
        ``(Omega_lo, Omega_hi)`` [rad/m].
    """
    expected = "a pair (shortest, longest) of wavelengths in m, 0 <= shortest < longest"
    try:
        lmin, lmax = (float(v) for v in wavelength_band_m)
    except (TypeError, ValueError, OverflowError):
        raise check.error(field_name, wavelength_band_m, expected) from None
    if math.isnan(lmin) or math.isnan(lmax) or not (0.0 <= lmin < lmax):
        raise check.error(field_name, wavelength_band_m, expected)
    omega_lo = 0.0 if math.isinf(lmax) else _TWO_PI / lmax
    omega_hi = math.inf if lmin == 0.0 else _TWO_PI / lmin
    return omega_lo, omega_hi


def _lorentz_integral(
    lo: NDArray[np.float64], hi: NDArray[np.float64], r: float
) -> NDArray[np.float64]:
    """Return ``int_lo^hi dOmega / (Omega^2 + r^2)`` without cancellation (hi may be inf)."""
    with np.errstate(invalid="ignore"):
        finite = (1.0 / r) * np.arctan2(r * (hi - lo), r * r + lo * hi)
    to_inf = (1.0 / r) * np.arctan2(r, lo)
    return np.where(np.isinf(hi), to_inf, finite)


# Spectra


@dataclass(frozen=True)
class TrackSpectrum:
    """Base class of a spatial PSD of the track vertical irregularity.

    Subclasses implement ``_evaluate`` (``S`` at validated wavenumbers) and, where a
    closed form exists, ``_integral`` (``int S dOmega`` over bins).

    Attributes
    ----------
    name : str
        Canonical name of the spectrum, or ``"file:<path>"`` for a table [-].
    wavenumber_range_rad_m : tuple of float or None
        Wavenumber range over which the spectrum is defined by its source; ``None``
        if the formula holds for every ``Omega >= 0`` [rad/m].
    """

    name: str
    wavenumber_range_rad_m: tuple[float, float] | None

    def spatial_psd(self, wavenumber_rad_m: ArrayLike) -> NDArray[np.float64]:
        """Evaluate the spatial PSD ``S(Omega)`` (railride convention, eq. 62 of Dumitriu [1]).

        Parameters
        ----------
        wavenumber_rad_m : array_like
            Wavenumber ``Omega >= 0`` [rad/m].

        Returns
        -------
        numpy.ndarray
            ``S(Omega)``, variance = (1/pi) int_0^inf S dOmega [m^2/(rad/m)].
        """
        omega = _wavenumbers(wavenumber_rad_m, "wavenumber_rad_m")
        self._check_range(omega)
        return self._evaluate(omega)

    def temporal_psd(self, omega_rad_s: ArrayLike, speed_m_s: float) -> NDArray[np.float64]:
        """Evaluate the temporal PSD ``G(omega) = S(omega / V) / V`` (eq. 64 of Dumitriu [1]).

        Parameters
        ----------
        omega_rad_s : array_like
            Angular frequency ``omega >= 0`` [rad/s].
        speed_m_s : float
            Vehicle speed ``V`` > 0 [m/s].

        Returns
        -------
        numpy.ndarray
            ``G(omega)``, variance = (1/pi) int_0^inf G domega [m^2/(rad/s)].
        """
        speed = check.positive_finite("speed_m_s", speed_m_s, "m/s", what="speed")
        omega = check.number_array("omega_rad_s", omega_rad_s, "rad/s", allow_infinite=True,
                                   minimum=0.0, what="angular frequencies")
        return spatial_to_temporal_psd(self.spatial_psd(omega / speed), speed)

    def band_variance(
        self, wavenumber_lo_rad_m: ArrayLike, wavenumber_hi_rad_m: ArrayLike
    ) -> NDArray[np.float64]:
        """Return the variance in wavenumber bins, ``(1/pi) int_lo^hi S dOmega``.

        Closed forms are used where the spectrum has one (all built-in spectra); a
        user subclass without one is integrated with ``scipy.integrate.quad``.

        Parameters
        ----------
        wavenumber_lo_rad_m : array_like
            Lower bin edges ``>= 0`` [rad/m].
        wavenumber_hi_rad_m : array_like
            Upper bin edges ``>= lo``, may be ``inf`` [rad/m].

        Returns
        -------
        numpy.ndarray
            Variance of the irregularity in each bin (eq. 68 convention of Dumitriu [1]) [m^2].
        """
        lo = _wavenumbers(wavenumber_lo_rad_m, "wavenumber_lo_rad_m")
        hi = _wavenumbers(wavenumber_hi_rad_m, "wavenumber_hi_rad_m")
        try:
            lo, hi = np.broadcast_arrays(lo, hi)
        except ValueError:
            raise check.error("wavenumber_hi_rad_m", hi,
                              f"an array that broadcasts with wavenumber_lo_rad_m {lo.shape}",
                              hint=f"its shape is {hi.shape}") from None
        if (hi < lo).any():
            index = tuple(int(i) for i in np.argwhere(hi < lo)[0])
            raise check.error("wavenumber_hi_rad_m", hi[index].item(),
                              "upper bin edges >= the lower ones (wavenumber_lo_rad_m)",
                              unit="rad/m", index=index,
                              hint=f"the lower edge is {lo[index].item()!r} rad/m")
        edges = np.concatenate([lo.ravel(), hi.ravel()])
        self._check_range(edges[np.isfinite(edges)])
        if np.isinf(hi).any():
            self._check_range(np.array([np.inf]))
        return self._integral(lo, hi) / math.pi

    def band_coverage_warning(
        self, band_hz: tuple[float, float], speed_m_s: NDArray[np.float64]
    ) -> str | None:
        """Return the warning due when a frequency band needs wavenumbers outside the range.

        At speed ``V`` the band ``f`` [Hz] needs ``Omega = 2 pi f / V`` (eq 64 of
        Dumitriu [1]). For a fitted formula, below the range the acceleration PSD
        (∝ omega⁴) is negligible, so only the top, or a bottom reached with
        ``band_hz[0] > 0``, is reported.

        Parameters
        ----------
        band_hz : tuple of float
            ``(fmin, fmax)`` of the integration band [Hz].
        speed_m_s : numpy.ndarray
            Speeds ``V`` > 0 [m s⁻¹].

        Returns
        -------
        str or None
            The message of the AccuracyWarning, or None if the band is covered.
        """
        rng = self.wavenumber_range_rad_m
        if rng is None:
            return None
        lo = _TWO_PI * band_hz[0] / np.max(speed_m_s)
        hi = _TWO_PI * band_hz[1] / np.min(speed_m_s)
        if not (hi > rng[1] or (lo < rng[0] and band_hz[0] > 0)):
            return None
        return (
            f"track spectrum {self.name!r} is defined for {rng[0]:.3g}..{rng[1]:.3g} rad/m "
            f"(wavelengths {_TWO_PI / rng[1]:.3g}..{_TWO_PI / rng[0]:.3g} m); the band "
            f"{band_hz[0]:g}..{band_hz[1]:g} Hz at these speeds needs "
            f"{lo:.3g}..{hi:.3g} rad/m, so part of the result extrapolates the spectrum")

    # -- hooks for subclasses ----------------------------------------------------------

    def _evaluate(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        raise NotImplementedError(f"{type(self).__name__} does not implement _evaluate")

    def _integral(self, lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.float64]:
        from scipy import integrate  # only a user subclass without a closed form needs it

        def integrand(x: float) -> float:
            return float(self._evaluate(np.array([x]))[0])

        out = np.empty(lo.shape)
        for index in np.ndindex(lo.shape):
            value, _ = integrate.quad(integrand, float(lo[index]), float(hi[index]), limit=200)
            out[index] = value
        return out

    def _check_range(self, omega: NDArray[np.float64]) -> None:
        rng = self.wavenumber_range_rad_m
        if rng is None or omega.size == 0:
            return
        if (omega < rng[0]).any() or (omega > rng[1]).any():
            warnings.warn(
                f"track spectrum {self.name!r} is evaluated at wavenumbers "
                f"{omega.min():.4g}..{omega.max():.4g} rad/m, outside its source range "
                f"{rng[0]:.4g}..{rng[1]:.4g} rad/m; the values there are an extrapolation "
                "of the fitted formula",
                AccuracyWarning,
                stacklevel=3,
            )


@dataclass(frozen=True)
class OreB176Spectrum(TrackSpectrum):
    """ORE B176 spectrum, eq. 62 of [1]_: ``S = A Oc^2 / ((O^2+Or^2)(O^2+Oc^2))``.

    Attributes
    ----------
    a_rad_m : float
        Track-quality coefficient ``A`` [rad m].
    omega_c_rad_m : float
        Cut-off wavenumber ``Omega_c`` [rad/m].
    omega_r_rad_m : float
        Cut-off wavenumber ``Omega_r`` [rad/m].

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Rev., vol. 8, no. 4, pp. 24-31, 2015.
    """

    a_rad_m: float
    omega_c_rad_m: float
    omega_r_rad_m: float

    def _evaluate(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        o2 = omega * omega
        oc2 = self.omega_c_rad_m**2
        return self.a_rad_m * oc2 / ((o2 + self.omega_r_rad_m**2) * (o2 + oc2))

    def _integral(self, lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.float64]:
        # Partial fractions: Oc^2/((O^2+Or^2)(O^2+Oc^2)) = Oc^2/(Oc^2-Or^2) *
        # [1/(O^2+Or^2) - 1/(O^2+Oc^2)].
        oc, orr = self.omega_c_rad_m, self.omega_r_rad_m
        scale = self.a_rad_m * oc * oc / (oc * oc - orr * orr)
        return scale * (_lorentz_integral(lo, hi, orr) - _lorentz_integral(lo, hi, oc))


@dataclass(frozen=True)
class FraSpectrum(TrackSpectrum):
    """FRA vertical-profile spectrum of [1]_ in railride's convention.

    The source gives ``S_v(O) = k A_v Oc^2 / (O^2 (O^2 + Oc^2))`` in cm^2/(rad/m) with
    ``A_v`` in cm^2 rad/m, one-sided over the wavenumber (variance = int_0^inf S_v dO).
    The conversion (the only one, done in :func:`track_spectrum`) is
    ``S = psd_to_railride(1e-4 S_v, frequency_unit="rad/m", sidedness="one-sided")
    = pi * 1e-4 * S_v`` [m^2/(rad/m)]; ``coefficient_m2_rad_m`` holds
    ``pi * 1e-4 * k * A_v``.

    Attributes
    ----------
    track_class : int
        FRA track class 1-6 [-].
    coefficient_m2_rad_m : float
        ``pi * 1e-4 * k * A_v``, the numerator constant in railride's convention
        [m^2 rad/m].
    omega_c_rad_m : float
        Critical wavenumber ``Omega_c`` [rad/m].

    References
    ----------
    .. [1] V. K. Garg and R. V. Dukkipati, Dynamics of Railway Vehicle Systems.
       Academic Press, 1984, ch. 5.
    """

    track_class: int
    coefficient_m2_rad_m: float
    omega_c_rad_m: float

    def _evaluate(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        o2 = omega * omega
        oc2 = self.omega_c_rad_m**2
        with np.errstate(divide="ignore"):
            return self.coefficient_m2_rad_m * oc2 / (o2 * (o2 + oc2))

    def _integral(self, lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.float64]:
        # Oc^2/(O^2 (O^2+Oc^2)) = 1/O^2 - 1/(O^2+Oc^2); int 1/O^2 = (hi-lo)/(lo hi).
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = np.where(np.isinf(hi), 1.0 / lo, (hi - lo) / (lo * hi))
        inv = np.where(hi == lo, 0.0, inv)
        return self.coefficient_m2_rad_m * (inv - _lorentz_integral(lo, hi, self.omega_c_rad_m))


@dataclass(frozen=True, eq=False)
class TabulatedSpectrum(TrackSpectrum):
    """Spatial PSD interpolated log-log from a table (railride convention).

    Between nodes ``S`` is a power law, ``S = S_i (O / O_i)^p_i`` (linear in
    log-log). Outside the table's range ``S = 0`` by default: a measured spectrum says
    nothing outside its band, so the band the table covers is the band of the results,
    and an AccuracyWarning names the wavenumbers (or, from the pipeline, the part of the
    frequency band at each speed) that fall outside (docs/track-tables.md). With
    ``extrapolate`` true the first / last segment's power law is continued instead
    (log-log linear extrapolation of the end segments). Band variances are integrated
    exactly over the power-law segments (and over the continued end segments).

    Attributes
    ----------
    wavenumber_table_rad_m : numpy.ndarray
        Strictly increasing table wavenumbers > 0 [rad m⁻¹].
    psd_table_m2_rad_m : numpy.ndarray
        ``S`` at the table wavenumbers, railride convention [m² (rad m⁻¹)⁻¹].
    extrapolate : bool
        Continue the end segments beyond the table instead of taking ``S = 0`` there [-].
    """

    wavenumber_table_rad_m: NDArray[np.float64] = field(repr=False)
    psd_table_m2_rad_m: NDArray[np.float64] = field(repr=False)
    extrapolate: bool = False

    def __post_init__(self) -> None:
        check.boolean("extrapolate", self.extrapolate)
        x = check.finite_array("wavenumber_table_rad_m", self.wavenumber_table_rad_m, "rad/m",
                               minimum=0.0, strict=True, ndim=1, min_size=2, increasing=True,
                               what="wavenumbers")
        y = check.finite_array("psd_table_m2_rad_m", self.psd_table_m2_rad_m, "m^2/(rad/m)",
                               minimum=0.0, strict=True, ndim=1, min_size=2, what="PSD values")
        if x.shape != y.shape:
            raise check.error("psd_table_m2_rad_m", self.psd_table_m2_rad_m,
                              f"as many PSD values as wavenumbers ({x.size})",
                              hint=f"got {y.size}")
        close = x[1:] <= x[:-1] * (1.0 + TABLE_MIN_RELATIVE_STEP)  # a log-log slope overflows
        if close.any():
            i = int(np.argmax(close)) + 1
            raise check.error("wavenumber_table_rad_m", float(x[i]),
                              f"wavenumbers each more than a relative {TABLE_MIN_RELATIVE_STEP:g}"
                              " above the previous", unit="rad/m", index=(i,),
                              hint=f"the previous is {float(x[i - 1])!r} rad/m")
        x, y = x.copy(), y.copy()
        x.setflags(write=False)
        y.setflags(write=False)
        object.__setattr__(self, "wavenumber_table_rad_m", x)
        object.__setattr__(self, "psd_table_m2_rad_m", y)
        object.__setattr__(self, "wavenumber_range_rad_m", (float(x[0]), float(x[-1])))
        slopes = np.diff(np.log(y)) / np.diff(np.log(x))
        seg = self._segment_integral(np.arange(x.size - 1), x[1:])
        object.__setattr__(self, "_slopes", slopes)
        object.__setattr__(self, "_cumulative", np.concatenate([[0.0], np.cumsum(seg)]))

    def _outside(self, omega: NDArray[np.float64]) -> NDArray[np.bool_]:
        # A relative tolerance keeps the end nodes inside despite unit-conversion round-off.
        lo, hi = self.wavenumber_table_rad_m[0], self.wavenumber_table_rad_m[-1]
        tol = _TABLE_EDGE_RTOL
        return (omega < lo * (1 - tol)) | (omega > hi * (1 + tol))

    def _table_band_text(self) -> str:
        lo, hi = self.wavenumber_table_rad_m[0], self.wavenumber_table_rad_m[-1]
        return (f"the table of track spectrum {self.name!r} covers {lo:.4g}..{hi:.4g} rad/m "
                f"(wavelengths {_TWO_PI / hi:.4g}..{_TWO_PI / lo:.4g} m)")

    def _check_range(self, omega: NDArray[np.float64]) -> None:
        if self.extrapolate or omega.size == 0:
            return
        outside = self._outside(omega)
        if outside.any():
            warnings.warn(
                f"{self._table_band_text()}; it is evaluated at wavenumbers "
                f"{omega[outside].min():.4g}..{omega[outside].max():.4g} rad/m outside it, "
                "where the spectrum is taken as zero (extrapolate=True continues the end "
                "segments log-log instead)",
                AccuracyWarning,
                stacklevel=3,
            )

    def band_coverage_warning(
        self, band_hz: tuple[float, float], speed_m_s: NDArray[np.float64]
    ) -> str | None:
        """Return the warning due when a frequency band reaches outside the table.

        At speed ``V`` the table covers ``f = V Omega / (2 pi)`` for ``Omega`` in its range
        (eq 64 of Dumitriu [1]); outside, ``S = 0``. The part below the table is reported
        when the band was asked to start above 0 Hz or the uncovered part reaches above
        :data:`UNCOVERED_LOW_BAND_NEGLIGIBLE_HZ` (EN 12299's band-limiting corner); the
        part above the table always. With ``extrapolate`` the fitted-formula rule of
        :meth:`TrackSpectrum.band_coverage_warning` applies.

        Parameters
        ----------
        band_hz : tuple of float
            ``(fmin, fmax)`` of the integration band [Hz].
        speed_m_s : numpy.ndarray
            Speeds ``V`` > 0 [m s⁻¹].

        Returns
        -------
        str or None
            The message of the AccuracyWarning, or None if the band is covered.
        """
        if self.extrapolate:
            return super().band_coverage_warning(band_hz, speed_m_s)
        fmin, fmax = float(band_hz[0]), float(band_hz[1])
        speeds = np.sort(np.unique(np.asarray(speed_m_s, dtype=float).ravel()))
        f_lo = speeds * self.wavenumber_table_rad_m[0] / _TWO_PI
        f_hi = speeds * self.wavenumber_table_rad_m[-1] / _TWO_PI
        low = (fmin < f_lo * (1 - _TABLE_EDGE_RTOL)) & (
            (fmin > 0.0) | (np.minimum(f_lo, fmax) > UNCOVERED_LOW_BAND_NEGLIGIBLE_HZ))
        high = fmax > f_hi * (1 + _TABLE_EDGE_RTOL)
        parts = []
        if low.any():
            parts.append(f"below {_speeds_hz(speeds[low], f_lo[low])}")
        if high.any():
            parts.append(f"above {_speeds_hz(speeds[high], f_hi[high])}")
        if not parts:
            return None
        return (f"{self._table_band_text()}; of the band {fmin:g}..{fmax:g} Hz, the part "
                + " and the part ".join(parts) + " lies outside the table, where the "
                "spectrum is taken as zero (docs/track-tables.md)")

    def _segment_index(self, omega: NDArray[np.float64]) -> NDArray[np.intp]:
        x = self.wavenumber_table_rad_m
        index = np.searchsorted(x, omega, side="right") - 1
        return np.clip(index, 0, x.size - 2)

    def _evaluate(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        index = self._segment_index(omega)
        x, y = self.wavenumber_table_rad_m, self.psd_table_m2_rad_m
        slopes: NDArray[np.float64] = self._slopes  # type: ignore[attr-defined]
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            value = np.array(y[index] * np.power(omega / x[index], slopes[index]),
                             dtype=np.float64)
            # a steep segment from a tiny value (5e-324 to 1e-12 over a factor 2: slope
            # 1034) overflows the power though the product is representable: in logs there
            overflow = np.isinf(value) | np.isnan(value)
            if overflow.any():
                i = index[overflow]
                value[overflow] = np.exp(np.log(y[i]) + slopes[i] * np.log(omega[overflow]
                                                                           / x[i]))
        if self.extrapolate:
            return value
        return np.where(self._outside(omega), 0.0, value)

    def _segment_integral(
        self, index: NDArray[np.intp], omega: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Return ``int_{x_i}^{omega} S dO`` on the power law of segment ``i``."""
        x, y = self.wavenumber_table_rad_m, self.psd_table_m2_rad_m
        slopes = np.diff(np.log(y)) / np.diff(np.log(x))
        q = slopes[index] + 1.0
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            log_r = np.log(omega / x[index])
            small = np.abs(q) < 1e-12
            q_safe = np.where(small, 1.0, q)
            # (r^q - 1)/q, and ln r in the limit q -> 0.
            ratio = np.where(small, log_r, np.expm1(q_safe * log_r) / q_safe)
            area = np.array(y[index] * x[index] * ratio, dtype=np.float64)
            # as in _evaluate: r^q overflowing while y x r^q / q is representable (a steep
            # segment from a tiny value), y x (r^q - 1)/q evaluated in logs
            overflow = ~np.isfinite(area) & np.isfinite(log_r) & ~small
            if overflow.any():
                i = index[overflow]
                scale = y[i] * x[i]
                area[overflow] = (np.exp(q[overflow] * log_r[overflow] + np.log(scale))
                                  - scale) / q[overflow]
        return area

    def _antiderivative(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        index = self._segment_index(omega)
        cumulative: NDArray[np.float64] = self._cumulative  # type: ignore[attr-defined]
        return cumulative[index] + self._segment_integral(index, omega)

    def _integral(self, lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.float64]:
        if not self.extrapolate:  # S = 0 outside: integrate over the part inside the table
            x = self.wavenumber_table_rad_m
            lo, hi = np.clip(lo, x[0], x[-1]), np.clip(hi, x[0], x[-1])
        with np.errstate(invalid="ignore"):
            result = self._antiderivative(hi) - self._antiderivative(lo)
        return np.where(hi == lo, 0.0, result)



def _speeds_hz(speed: NDArray[np.float64], freq: NDArray[np.float64]) -> str:
    """``"1.2 Hz at 20 km/h"`` or ``"1.2..4.5 Hz at 20..80 km/h (3 speeds)"``."""
    kmh = speed * 3.6
    if speed.size == 1:
        return f"{freq[0]:.3g} Hz at {kmh[0]:.4g} km/h"
    return (f"{freq[0]:.3g}..{freq[-1]:.3g} Hz at {kmh[0]:.4g}..{kmh[-1]:.4g} km/h "
            f"({speed.size} speeds)")


# Variance


def track_variance(
    spectrum: TrackSpectrum, wavelength_band_m: tuple[float, float] = DEFAULT_WAVELENGTH_BAND_M
) -> float:
    """Return the irregularity variance in a wavelength band, ``(1/pi) int S dOmega``.

    The band ``(lmin, lmax)`` maps to ``Omega`` in ``[2 pi/lmax, 2 pi/lmin]``; the
    1/pi is that of eqs. 62 and 68 of [1]_. Built-in spectra use closed forms.

    Parameters
    ----------
    spectrum : TrackSpectrum
        Track spectrum [m^2/(rad/m)].
    wavelength_band_m : tuple of float, optional
        ``(lmin, lmax)``, ``0 <= lmin < lmax <= inf`` [m].

    Returns
    -------
    float
        Variance of the vertical irregularity in the band [m^2].

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Rev., vol. 8, no. 4, pp. 24-31, 2015.
    """
    check.instance_of("spectrum", spectrum, TrackSpectrum,
                      "a TrackSpectrum, e.g. the result of track_spectrum()")
    lo, hi = wavelength_band_to_wavenumbers(wavelength_band_m)
    return float(spectrum.band_variance(np.array(lo), np.array(hi)))
