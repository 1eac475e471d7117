"""Frequency weightings for ride comfort, analog and digital.

Each weighting is a product of first- and second-order analog sections in the Laplace
variable ``s = i 2 pi f`` [rad s⁻¹]. Named weightings (see :data:`WEIGHTING_NAMES`):

``"wa"``
    Band limiting of eq 70 of [1] (EN 12299 [2]), Q1 = 0.71 in both factors.
``"wb"``
    EN 12299 vertical comfort weighting, the paper's Wab = Wa * Hb (eqs 70-71 of [1]),
    with the quality factor of f5 that eq 71 omits (docs/slips.md, slips 3 and 4).
``"wb_iso2631"``
    Wb of ISO 2631-4 / ISO 8041 [4], [5]: same corner frequencies, other Q and K.
``"wd"``
    Wd (horizontal) of ISO 2631-1 [3] / EN 12299 [2], with band limiting.
``"wk"``
    Wk (vertical) of ISO 2631-1 [3], with band limiting.
``"sperling_vertical"``, ``"sperling_lateral"``
    Sperling's weighting factor B(f) [6], [7], realised as the stable minimum-phase
    function with the published magnitude (its phase is railride's choice).

The formulas, their normalisation and the Sperling realisation are in docs/theory.md
("Frequency weightings"). The digital realisation (:func:`digital_weighting`) is described
there; its error is returned by :func:`digital_weighting_error` and summarised in
docs/accuracy.md, section 4.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
.. [2] Railway Applications - Ride Comfort for Passengers - Measurement and Evaluation,
   EN 12299:2009, CEN, 2009, Annex A.
.. [3] Mechanical Vibration and Shock - Evaluation of Human Exposure to Whole-Body
   Vibration - Part 1: General Requirements, ISO 2631-1:1997, ISO, 1997, Annex A and
   Table 3.
.. [4] Human Response to Vibration - Measuring Instrumentation, ISO 8041:2005, ISO, 2005,
   Table 3.
.. [5] Mechanical Vibration and Shock - Evaluation of Human Exposure to Whole-Body
   Vibration - Part 4: Guidelines for the Evaluation of the Effects of Vibration and
   Rotational Motion on Passenger and Crew Comfort in Fixed-Guideway Transport Systems,
   ISO 2631-4:2001, ISO, 2001, Annex A.
.. [6] E. Sperling and C. Betzhold, "Beitrag zur Beurteilung des Fahrkomforts in
   Schienenfahrzeugen," Glasers Annalen, vol. 80, pp. 314-320, 1956.
.. [7] J. Forstberg, "Ride comfort and motion sickness in tilting trains," Ph.D.
   dissertation, KTH, Stockholm, Sweden, 2000.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal as sps
from scipy.optimize import minimize_scalar

from railride.comfort import weighting_constants as c
from railride.errors import AccuracyWarning, ParameterError, describe

__all__ = [
    "WeightingName", "WEIGHTING_NAMES", "minimum_sample_rate_hz", "weighting_response",
    "weighting_magnitude_squared", "AnalogWeighting", "analog_weighting", "DigitalWeighting",
    "digital_weighting", "WeightingError", "digital_weighting_error",
]

WeightingName = Literal[
    "wa",
    "wb",
    "wb_iso2631",
    "wd",
    "wk",
    "sperling_vertical",
    "sperling_lateral",
]
WEIGHTING_NAMES: tuple[str, ...] = get_args(WeightingName)

_TWO_PI = 2.0 * math.pi
_SPERLING_NAMES = ("sperling_vertical", "sperling_lateral")

# One analog section: (numerator, denominator) polynomial coefficients in s [rad/s],
# highest power first (numpy.polyval convention), denominator of degree 1 or 2.
_Section = tuple[np.ndarray, np.ndarray]


# --------------------------------------------------------------------------------------
# Analog sections
# --------------------------------------------------------------------------------------
def _band_limiting(f1_hz: float, f2_hz: float, q: float) -> list[_Section]:
    """High-pass f1 and low-pass f2, both 2nd order with quality factor q (eq. 70 [1])."""
    w1, w2 = _TWO_PI * f1_hz, _TWO_PI * f2_hz
    high_pass = (np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / q, w1**2]))
    low_pass = (np.array([w2**2]), np.array([1.0, w2 / q, w2**2]))
    return [high_pass, low_pass]


def _transition(f3_hz: float, f4_hz: float, q4: float) -> _Section:
    """Acceleration-velocity transition (w4^2/w3)(s + w3)/(s^2 + w4 s/q4 + w4^2)."""
    w3, w4 = _TWO_PI * f3_hz, _TWO_PI * f4_hz
    return (np.array([w4**2 / w3, w4**2]), np.array([1.0, w4 / q4, w4**2]))


def _upward_step(f5_hz: float, q5: float, f6_hz: float, q6: float, dc_gain: float) -> _Section:
    """Upward step with DC gain ``dc_gain`` (high-frequency gain dc_gain (f6/f5)^2)."""
    w5, w6 = _TWO_PI * f5_hz, _TWO_PI * f6_hz
    scale = dc_gain * w6**2 / w5**2
    return (scale * np.array([1.0, w5 / q5, w5**2]), np.array([1.0, w6 / q6, w6**2]))


def _sperling_sections(scale: float) -> list[_Section]:
    """Minimum-phase rational realisation of Sperling's B(f) times ``scale`` [6], [7].

    With p = i f = s / (2 pi): |B| = G |p (N2 p + sqrt(N1))| / |D3 p^3 + D2 p^2 + D1 p + 1|
    reproduces G sqrt((N1 f^2 + N2^2 f^4) / ((1 - D2 f^2)^2 + (D1 f - D3 f^3)^2)).
    """
    p = 1.0 / _TWO_PI  # p = s * p
    gain = scale * c.SPERLING_GAIN
    numerator = gain * np.array([c.SPERLING_N2 * p**2, math.sqrt(c.SPERLING_N1) * p, 0.0])
    denominator = np.array([c.SPERLING_D3 * p**3, c.SPERLING_D2 * p**2, c.SPERLING_D1 * p, 1.0])
    poles = np.roots(denominator)
    if np.any(poles.real >= 0.0):  # pragma: no cover - the constants give a Hurwitz cubic
        raise RuntimeError("Sperling denominator is not Hurwitz")
    real_poles = poles[np.abs(poles.imag) < 1e-9 * np.abs(poles)].real
    complex_pair = poles[poles.imag > 1e-9 * np.abs(poles)]
    lead = denominator[0]
    quadratic = np.real(np.poly([complex_pair[0], np.conj(complex_pair[0])]))
    first_order = np.array([1.0, -real_poles[0]])
    # numerator / lead over (quadratic * first_order) equals numerator / denominator
    return [(numerator / lead, quadratic), (np.array([1.0]), first_order)]


@functools.cache
def _sections(name: str) -> tuple[_Section, ...]:
    """Return the analog sections of weighting ``name`` (already validated)."""
    if name == "wa":
        return tuple(_band_limiting(c.EN12299_F1_HZ, c.EN12299_F2_HZ, c.EN12299_Q1))
    if name == "wb":
        return (
            *_band_limiting(c.EN12299_F1_HZ, c.EN12299_F2_HZ, c.EN12299_Q1),
            _transition(c.EN12299_WB_F3_HZ, c.EN12299_WB_F4_HZ, c.EN12299_WB_Q2),
            _upward_step(
                c.EN12299_WB_F5_HZ,
                c.EN12299_WB_Q3,
                c.EN12299_WB_F6_HZ,
                c.EN12299_WB_Q4,
                c.EN12299_WB_K,
            ),
        )
    if name == "wb_iso2631":
        return (
            *_band_limiting(c.ISO_F1_HZ, c.ISO_F2_HZ, c.ISO_Q1),
            _transition(c.ISO_WB_F3_HZ, c.ISO_WB_F4_HZ, c.ISO_WB_Q4),
            _upward_step(
                c.ISO_WB_F5_HZ,
                c.ISO_WB_Q5,
                c.ISO_WB_F6_HZ,
                c.ISO_WB_Q6,
                c.ISO_WB_K * (c.ISO_WB_F5_HZ / c.ISO_WB_F6_HZ) ** 2,
            ),
        )
    if name == "wd":
        return (
            *_band_limiting(c.ISO_F1_HZ, c.ISO_F2_HZ, c.ISO_Q1),
            _transition(c.ISO_WD_F3_HZ, c.ISO_WD_F4_HZ, c.ISO_WD_Q4),
        )
    if name == "wk":
        return (
            *_band_limiting(c.ISO_F1_HZ, c.ISO_F2_HZ, c.ISO_Q1),
            _transition(c.ISO_WK_F3_HZ, c.ISO_WK_F4_HZ, c.ISO_WK_Q4),
            _upward_step(
                c.ISO_WK_F5_HZ,
                c.ISO_WK_Q5,
                c.ISO_WK_F6_HZ,
                c.ISO_WK_Q6,
                c.ISO_WK_K * (c.ISO_WK_F5_HZ / c.ISO_WK_F6_HZ) ** 2,
            ),
        )
    if name == "sperling_vertical":
        return tuple(_sperling_sections(1.0))
    return tuple(_sperling_sections(c.SPERLING_LATERAL_FACTOR))


# --------------------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------------------
def _check_name(name: object) -> str:
    if not isinstance(name, str) or name not in WEIGHTING_NAMES:
        raise ParameterError(
            f"name: unknown weighting {describe(name)}; expected one of "
            + ", ".join(repr(n) for n in WEIGHTING_NAMES)
        )
    return name


def _check_frequency(frequency_hz: ArrayLike, field: str = "frequency_hz") -> np.ndarray:
    try:
        f = np.asarray(frequency_hz, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(
            f"{field}: got {describe(frequency_hz)}; expected real frequencies [Hz]"
        ) from exc
    if not np.all(np.isfinite(f)):
        raise ParameterError(
            f"{field}: got non-finite value(s) {describe(f[~np.isfinite(f)])}; "
            "expected finite frequencies >= 0 [Hz]"
        )
    if np.any(f < 0.0):
        raise ParameterError(
            f"{field}: got negative value(s) {describe(f[f < 0.0])}; "
            "expected frequencies >= 0 [Hz]"
        )
    return f


def _check_fs(fs_hz: object) -> float:
    try:
        fs = float(fs_hz)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"fs_hz: got {describe(fs_hz)}; expected a sample rate [Hz]") from exc
    if not math.isfinite(fs) or fs <= 0.0:
        raise ParameterError(f"fs_hz: got {describe(fs_hz)}; expected a finite rate > 0 [Hz]")
    return fs


def _evaluation_band(name: str) -> tuple[float, float]:
    if name in _SPERLING_NAMES:
        return c.SPERLING_EVALUATION_BAND_HZ
    return c.ISO_EVALUATION_BAND_HZ


def minimum_sample_rate_hz(name: WeightingName) -> float:
    """Lowest sample rate accepted by :func:`digital_weighting` for ``name``.

    The digital design is fitted and checked up to 0.4 fs; the rate must let it reach
    40 Hz for the EN 12299 / ISO weightings (fs >= 100 Hz) and 30 Hz, the top of
    Sperling's band, for the Sperling weightings (fs >= 75 Hz).

    Parameters
    ----------
    name : WeightingName
        Weighting name, one of :data:`WEIGHTING_NAMES`.

    Returns
    -------
    float
        Minimum sample rate [Hz].
    """
    name = _check_name(name)
    top = (
        c.SPERLING_MIN_DIGITAL_BAND_TOP_HZ
        if name in _SPERLING_NAMES
        else c.ISO_MIN_DIGITAL_BAND_TOP_HZ
    )
    return top / c.DIGITAL_BAND_FRACTION_OF_FS


# --------------------------------------------------------------------------------------
# Analog API
# --------------------------------------------------------------------------------------
def _sections_response(sections: tuple[_Section, ...], f: np.ndarray) -> np.ndarray:
    s = 1j * _TWO_PI * f
    h = np.ones_like(s)
    for b, a in sections:
        h = h * (np.polyval(b, s) / np.polyval(a, s))
    return h


def weighting_response(name: WeightingName, frequency_hz: ArrayLike) -> np.ndarray:
    """Complex frequency response of an analog weighting.

    Evaluates the product of the weighting's analog sections at ``s = i 2 pi f``
    (eqs. 70-71 of [1]; ISO 2631-1 Annex A [3]; ISO 8041 Table 3 [4]; Sperling [6]).

    Parameters
    ----------
    name : WeightingName
        Weighting name, one of :data:`WEIGHTING_NAMES`.
    frequency_hz : array_like
        Frequencies, finite and >= 0, any shape [Hz].

    Returns
    -------
    numpy.ndarray
        Complex response W(i 2 pi f), same shape as ``frequency_hz`` [-]. For the
        Sperling names the phase is that of the minimum-phase realisation (see the
        module docstring); the source defines only the magnitude.

    Raises
    ------
    ParameterError
        Unknown name, non-finite or negative frequency.

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Review 8(4) (2015) 24-31, eqs. 70-71.
    .. [3] ISO 2631-1:1997, Annex A.
    .. [4] ISO 8041:2005, Table 3.
    .. [6] E. Sperling and C. Betzhold, Glasers Annalen 80 (1956) 314-320.
    """
    name = _check_name(name)
    f = _check_frequency(frequency_hz)
    return _sections_response(_sections(name), f)


def weighting_magnitude_squared(name: WeightingName, frequency_hz: ArrayLike) -> np.ndarray:
    """Squared magnitude |W(i 2 pi f)|^2 of an analog weighting.

    This is the factor that multiplies an acceleration PSD (eq. 68 of [1]).

    Parameters
    ----------
    name : WeightingName
        Weighting name, one of :data:`WEIGHTING_NAMES`.
    frequency_hz : array_like
        Frequencies, finite and >= 0 [Hz].

    Returns
    -------
    numpy.ndarray
        Real, non-negative |W|^2, same shape as ``frequency_hz`` [-].

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Review 8(4) (2015) 24-31, eq. 68.
    """
    h = weighting_response(name, frequency_hz)
    return h.real**2 + h.imag**2


@dataclass(frozen=True)
class AnalogWeighting:
    """Analog weighting in zero-pole-gain form (scipy.signal convention).

    ``W(s) = gain * prod(s - zeros) / prod(s - poles)``.

    Attributes
    ----------
    name : str
        Weighting name [-].
    zeros : numpy.ndarray
        Zeros, complex [rad/s].
    poles : numpy.ndarray
        Poles, complex, all in the left half-plane [rad/s].
    gain : float
        Gain k of the zpk form [(rad/s)^(len(poles) - len(zeros))].
    """

    name: str
    zeros: np.ndarray
    poles: np.ndarray
    gain: float


def analog_weighting(name: WeightingName) -> AnalogWeighting:
    """Zero-pole-gain form of an analog weighting (eqs. 70-71 of [1]; ISO 8041 [4]).

    Parameters
    ----------
    name : WeightingName
        Weighting name, one of :data:`WEIGHTING_NAMES`.

    Returns
    -------
    AnalogWeighting
        Zeros and poles [rad/s] and gain, usable with ``scipy.signal.freqs_zpk``.

    References
    ----------
    .. [1] M. Dumitriu, J. Eng. Sci. Technol. Review 8(4) (2015) 24-31, eqs. 70-71.
    .. [4] ISO 8041:2005, Table 3.
    """
    name = _check_name(name)
    zeros: list[np.ndarray] = []
    poles: list[np.ndarray] = []
    gain = 1.0
    for b, a in _sections(name):
        z, p, k = sps.tf2zpk(b, a)
        zeros.append(np.asarray(z, dtype=complex))
        poles.append(np.asarray(p, dtype=complex))
        gain *= float(k)
    return AnalogWeighting(
        name=name, zeros=np.concatenate(zeros), poles=np.concatenate(poles), gain=gain
    )


# --------------------------------------------------------------------------------------
# Digital realisation
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DigitalWeighting:
    """Digital (IIR, second-order sections) realisation of a weighting.

    Attributes
    ----------
    name : str
        Weighting name [-].
    fs_hz : float
        Sample rate [Hz].
    sos : numpy.ndarray
        Second-order sections, shape (n_sections, 6), scipy.signal convention [-].
    """

    name: str
    fs_hz: float
    sos: np.ndarray

    def apply(self, signal: ArrayLike, axis: int = -1) -> np.ndarray:
        """Filter a signal causally (``scipy.signal.sosfilt``, zero initial state).

        Parameters
        ----------
        signal : array_like
            Uniformly sampled signal at ``fs_hz``, finite, e.g. acceleration [m s⁻²].
        axis : int
            Time axis [-].

        Returns
        -------
        numpy.ndarray
            Weighted signal, same shape and unit as ``signal``.
        """
        x = np.asarray(signal, dtype=float)
        if x.ndim == 0 or x.shape[axis] == 0:
            raise ParameterError(
                f"signal: got shape {x.shape}; expected at least one sample along axis {axis}"
            )
        if not np.all(np.isfinite(x)):
            raise ParameterError("signal: contains NaN or inf samples; expected finite samples")
        return sps.sosfilt(self.sos, x, axis=axis)

    def response(self, frequency_hz: ArrayLike) -> np.ndarray:
        """Complex frequency response of the digital filter (``scipy.sps.freqz_sos``).

        Parameters
        ----------
        frequency_hz : array_like
            Frequencies in [0, fs/2] [Hz].

        Returns
        -------
        numpy.ndarray
            Complex response, same shape as ``frequency_hz`` [-].
        """
        f = _check_frequency(frequency_hz)
        if np.any(f > 0.5 * self.fs_hz):
            raise ParameterError(
                f"frequency_hz: max {describe(float(f.max()))} exceeds the Nyquist frequency "
                f"{0.5 * self.fs_hz} Hz; expected 0 <= f <= fs/2 [Hz]"
            )
        _, h = sps.freqz_sos(self.sos, worN=f.ravel(), fs=self.fs_hz)
        return np.asarray(h).reshape(f.shape)


def _bilinear_section(b: np.ndarray, a: np.ndarray, fs: float, f_warp: float) -> np.ndarray:
    """Bilinear transform of one section, pre-warped to be exact at ``f_warp`` [Hz]."""
    k = _TWO_PI * f_warp / math.tan(math.pi * f_warp / fs)  # s -> k (1 - z^-1)/(1 + z^-1)
    bz, az = sps.bilinear(b, a, fs=k / 2.0)
    n = len(a) - 1
    bz = np.concatenate([np.zeros(n + 1 - len(bz)), bz]) if len(bz) < n + 1 else bz
    return np.concatenate([np.pad(bz, (0, 2 - n)), np.pad(az, (0, 2 - n))]) / az[0]


def _design_grid(name: str, fs: float) -> np.ndarray:
    f_lo, f_top = _evaluation_band(name)
    return np.geomspace(f_lo, min(f_top, c.DIGITAL_BAND_FRACTION_OF_FS * fs), 256)


@functools.lru_cache(maxsize=64)
def _design_sos(name: str, fs: float) -> np.ndarray:
    grid = _design_grid(name, fs)
    rows = []
    for b, a in _sections(name):
        target = _sections_response(((b, a),), grid)

        def cost(log_f: float, b: np.ndarray = b, a: np.ndarray = a, t: np.ndarray = target):
            row = _bilinear_section(b, a, fs, math.exp(log_f))
            _, h = sps.freqz_sos(row[None, :], worN=grid, fs=fs)
            return float(np.max(np.abs(np.log(h / t))))

        res = minimize_scalar(
            cost,
            bounds=(math.log(1e-3 * fs), math.log(0.49 * fs)),
            method="bounded",
            options={"xatol": 1e-4},
        )
        rows.append(_bilinear_section(b, a, fs, math.exp(res.x)))
    sos = np.array(rows)
    sos.setflags(write=False)
    return sos


def digital_weighting(name: WeightingName, fs_hz: float) -> DigitalWeighting:
    """Digital IIR realisation of a weighting for time-domain evaluation.

    Method: every analog section (2nd-order band limits, transition, step; the
    Sperling sections) is mapped by the bilinear transform with its own pre-warping
    frequency, chosen (bounded 1-D minimisation) to minimise that section's largest
    complex log error ``max |ln(H_d / H_a)|`` (combining dB and phase) over the design
    band, from the bottom of the evaluation band (0.4 Hz ISO/EN, 0.5 Hz Sperling) to
    0.4 fs. The sections are cascaded as second-order sections. The bilinear map sends
    the analog s = infinity to Nyquist, so sections whose corner is near fs/2 (the
    100 Hz band limit, the 16 Hz Wb / 12.5 Hz Wk transition at low fs) are the limit.

    Measured errors vs the analog weighting over 0.4 Hz - min(80 Hz, 0.4 fs)
    (:func:`digital_weighting_error`), max |magnitude error| [dB] / max |phase error|
    [deg]:

    ====== ========== ========== ========== ========== ========== ============
    fs     wa         wb         wb_iso2631 wd         wk         sperling *
    ====== ========== ========== ========== ========== ========== ============
    100    0.12 / 8.3 3.2 / 24   2.9 / 21   4.1 / 20   3.5 / 24   1.8 / 5.5
    200    1.3 / 17   4.9 / 27   4.6 / 25   5.3 / 20   5.1 / 25   0.37 / 1.2
    500    0.11 / 1.7 0.48 / 2.8 0.45 / 2.5 0.51 / 2.0 0.49 / 2.6 0.057 / 0.18
    1000   0.03 / 0.4 0.11 / 0.66 0.11 / 0.6 0.12 / 0.5 0.12 / 0.62 0.014 / 0.044
    2000   0.01 / 0.1 0.03 / 0.16 0.03 / 0.15 0.03 / 0.12 0.03 / 0.15 0.004 / 0.011
    ====== ========== ========== ========== ========== ========== ============

    (* Sperling, both directions, over 0.5 Hz - min(30 Hz, 0.4 fs).) The worst error
    sits at the top of the band (at 0.4 fs or 80 Hz). At fs = 200 Hz the design is
    tuned for the whole 0.4-80 Hz band; over 0.4-40 Hz alone Wb is then within 3.1 dB
    / 27 deg. For errors below 0.5 dB / 3 deg over 0.4-80 Hz use fs >= 500 Hz. An
    :class:`AccuracyWarning` is issued when 0.4 fs is below the top of the band.

    Parameters
    ----------
    name : WeightingName
        Weighting name, one of :data:`WEIGHTING_NAMES`.
    fs_hz : float
        Sample rate, at least :func:`minimum_sample_rate_hz` (100 Hz ISO/EN, 75 Hz
        Sperling) [Hz].

    Returns
    -------
    DigitalWeighting
        The filter (second-order sections) with ``apply`` and ``response``.

    Raises
    ------
    ParameterError
        Unknown name; non-finite, non-positive or too low ``fs_hz``.

    Warns
    -----
    AccuracyWarning
        When 0.4 fs is below the top of the weighting's evaluation band (80 Hz ISO/EN,
        30 Hz Sperling).
    """
    name = _check_name(name)
    fs = _check_fs(fs_hz)
    fs_min = minimum_sample_rate_hz(name)  # type: ignore[arg-type]
    if fs < fs_min:
        raise ParameterError(
            f"fs_hz: got {describe(fs_hz)} Hz, too low for weighting {name!r}; expected "
            f"fs_hz >= {fs_min:g} Hz (the digital filter is accurate up to 0.4 fs)"
        )
    _, f_top = _evaluation_band(name)
    if c.DIGITAL_BAND_FRACTION_OF_FS * fs < f_top:
        warnings.warn(
            f"digital weighting {name!r} at fs = {fs:g} Hz reproduces the analog weighting "
            f"only up to {c.DIGITAL_BAND_FRACTION_OF_FS * fs:g} Hz (0.4 fs), below the "
            f"{f_top:g} Hz top of its band; use fs >= {f_top / 0.4:g} Hz for the full band",
            AccuracyWarning,
            stacklevel=2,
        )
    return DigitalWeighting(name=name, fs_hz=fs, sos=np.array(_design_sos(name, fs)))


@dataclass(frozen=True)
class WeightingError:
    """Error of a digital weighting against its analog definition over a band.

    Attributes
    ----------
    name : str
        Weighting name [-].
    fs_hz : float
        Sample rate [Hz].
    band_hz : tuple of float
        Band (f_lo, f_hi) over which the error was measured [Hz].
    max_magnitude_error_db : float
        Largest |20 log10(|H_d| / |H_a|)| over the band [dB].
    frequency_of_max_magnitude_error_hz : float
        Frequency where it occurs [Hz].
    max_phase_error_deg : float
        Largest |arg(H_d / H_a)| over the band [deg].
    frequency_of_max_phase_error_hz : float
        Frequency where it occurs [Hz].
    """

    name: str
    fs_hz: float
    band_hz: tuple[float, float]
    max_magnitude_error_db: float
    frequency_of_max_magnitude_error_hz: float
    max_phase_error_deg: float
    frequency_of_max_phase_error_hz: float


def digital_weighting_error(
    name: WeightingName,
    fs_hz: float,
    band_hz: tuple[float, float] | None = None,
) -> WeightingError:
    """Measure the digital weighting's error against the analog one over a band.

    The ratio H_d / H_a is evaluated on 2000 log-spaced frequencies over the band.

    Parameters
    ----------
    name : WeightingName
        Weighting name, one of :data:`WEIGHTING_NAMES`.
    fs_hz : float
        Sample rate [Hz].
    band_hz : tuple of float, optional
        (f_lo, f_hi) with 0 < f_lo < f_hi <= fs/2. Default: the weighting's evaluation
        band (0.4-80 Hz ISO/EN, 0.5-30 Hz Sperling) cut at 0.4 fs [Hz].

    Returns
    -------
    WeightingError
        Maximum magnitude error [dB] and phase error [deg] and where they occur.
    """
    name = _check_name(name)
    fs = _check_fs(fs_hz)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        digital = digital_weighting(name, fs)  # type: ignore[arg-type]
    if band_hz is None:
        f_lo, f_top = _evaluation_band(name)
        band = (f_lo, min(f_top, c.DIGITAL_BAND_FRACTION_OF_FS * fs))
    else:
        try:
            band = (float(band_hz[0]), float(band_hz[1]))
        except (TypeError, ValueError, IndexError) as exc:
            raise ParameterError(
                f"band_hz: got {describe(band_hz)}; expected (f_lo, f_hi) [Hz]"
            ) from exc
        if not (0.0 < band[0] < band[1] <= 0.5 * fs):
            raise ParameterError(
                f"band_hz: got {describe(band_hz)}; expected 0 < f_lo < f_hi <= fs/2 = "
                f"{0.5 * fs:g} Hz"
            )
    f = np.geomspace(band[0], band[1], 2000)
    ratio = digital.response(f) / weighting_response(name, f)
    mag_db = np.abs(20.0 * np.log10(np.abs(ratio)))
    phase_deg = np.abs(np.angle(ratio, deg=True))
    i_mag, i_ph = int(np.argmax(mag_db)), int(np.argmax(phase_deg))
    return WeightingError(
        name=name,
        fs_hz=fs,
        band_hz=band,
        max_magnitude_error_db=float(mag_db[i_mag]),
        frequency_of_max_magnitude_error_hz=float(f[i_mag]),
        max_phase_error_deg=float(phase_deg[i_ph]),
        frequency_of_max_phase_error_hz=float(f[i_ph]),
    )
