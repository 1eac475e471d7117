"""A sum of harmonics on a uniform wavenumber grid at uniformly spaced positions.

``Z_j[n] = sum_k c_k exp(i (Omega_0 + k dOmega) (b_j + n ds))``, k = 0 … K−1, n = 0 … N−1,
is a chirp z-transform in n [1]_: with ``beta = dOmega ds``, ``kn = (k² + n² − (n − k)²)/2``
(Bluestein's identity [2]_) turns ``sum_k u_k exp(i beta k n)`` into a convolution of
``u_k exp(i beta k²/2)`` with ``exp(−i beta m²/2)``, done by FFTs of a length L ≥ N + K − 1.
A plain inverse DFT would need ``beta`` to be 2π/L for an integer L, which a profile's
grid and a run's sample step do not give. It is what :meth:`railride.track.profile
.TrackProfile.elevation_and_slope_on_grid` computes for the time-domain simulation: every
axle sees the profile at ``b_j + n V/fs``.

The phases are where a long record loses accuracy: ``beta m²/2`` reaches 10⁶ rad over a
20-minute run, and any float64 product carries 10⁻¹⁰ rad there. Every phase is therefore
computed in turns as ``frac(M · r)`` for an integer M (k, n, k² or n²) and an exact
rational r (:class:`fractions.Fraction` of the float64 inputs and a 50-digit π), with the
products split so that each is exact in float64 (:func:`turns`): the phases are exact to
~1e-15 rad for the exact positions ``b_j + n ds`` of the given float64 ``b_j`` and ``ds``.
The FFT round-off is ~1e-15 of the sum's RMS.

References
----------
.. [1] L. R. Rabiner, R. W. Schafer and C. M. Rader, "The chirp z-transform algorithm,"
   IEEE Trans. Audio Electroacoust., vol. 17, no. 2, pp. 86-92, 1969.
.. [2] L. I. Bluestein, "A linear filtering approach to the computation of discrete
   Fourier transform," IEEE Trans. Audio Electroacoust., vol. 18, no. 4, pp. 451-455, 1970.
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import partial

import numpy as np
from numpy.typing import NDArray

from railride.threads import in_two_threads

__all__ = ["MAX_FFT_LENGTH", "fft_length", "turns", "uniform_harmonic_sums"]

MAX_FFT_LENGTH = 1 << 20
"""Longest FFT of one block of outputs, unless 4K needs more (~17 MB per complex array) [-]."""

_PI = Fraction("3.14159265358979323846264338327950288419716939937510582097494459")
"""π to 63 digits: the phases' exact rationals are then good to far below 1e-30 [-]."""

_FFT_OUT = int(np.__version__.split(".")[0]) >= 2
"""numpy.fft takes ``out=`` (numpy 2.0 and later): the transforms then reuse one array."""

_DIGIT_BITS = 18
"""Bits per digit of the integers in :func:`turns` (three digits cover 0 … 2^54) [-]."""

_PIECE_BITS = 53 - _DIGIT_BITS
"""Bits per piece of the ratio: a digit times a piece is exact in float64 [-]."""


def turns(integers: NDArray[np.int64], ratio: Fraction) -> NDArray[np.float64]:
    """Fractional part of ``integers · ratio`` [turns], in [0, 1), to ~1e-16 turns.

    ``integers`` (0 ≤ M < 2^54) is split into three 18-bit digits and ``ratio mod 1`` into
    pieces of 35 bits (and a remainder below 2^-70), so that every product of a digit and a
    piece is exact in float64 and so is its fractional part; only the sum of the nine
    fractional parts rounds.

    Parameters
    ----------
    integers : numpy.ndarray
        Non-negative integers below 2^54 [-].
    ratio : fractions.Fraction
        Turns per unit of the integers (any sign) [turns].

    Returns
    -------
    numpy.ndarray
        ``frac(integers · ratio)``, same shape as ``integers`` [turns].
    """
    f = ratio - math.floor(ratio)
    pieces = []
    for _ in range(2):
        piece = Fraction(math.floor(f * 2**_PIECE_BITS), 2**_PIECE_BITS)
        pieces.append(float(piece))  # exact: at most 35 significant bits
        f = (f - piece) * 2**_PIECE_BITS
    pieces.append(float(f))  # the remainder, < 1: scaled back below
    scales = [1.0, 2.0**-_PIECE_BITS, 2.0 ** (-2 * _PIECE_BITS)]
    m = np.asarray(integers, dtype=np.int64)
    mask = (1 << _DIGIT_BITS) - 1
    # in place, in four work arrays (fresh temporaries at each step page-faulted ~10 MB
    # per call for a run's chirp); the same arithmetic
    total = np.zeros(m.shape)
    digit = np.empty(m.shape)
    product = np.empty(m.shape)
    whole = np.empty(m.shape)
    bits = whole.view(np.int64)  # the digit's integer, before whole is needed
    for d in range(3):
        np.right_shift(m, _DIGIT_BITS * d, out=bits)
        np.bitwise_and(bits, mask, out=bits)
        digit[...] = bits
        digit *= 2.0 ** (_DIGIT_BITS * d)
        if not digit.any():
            continue
        for part, scale in zip(pieces, scales, strict=True):
            np.multiply(digit, part * scale, out=product)  # exact for the first two pieces
            product -= np.floor(product, out=whole)        # its fractional part, exact
            total += product
    total -= np.floor(total, out=whole)
    return total


def _unit(turn: NDArray[np.float64], sign: float = 1.0) -> NDArray[np.complex128]:
    """exp(±2πi·turn), the turn folded to [−1/2, 1/2) first (a smaller argument) [-].

    ``sign=-1`` gives the exact complex conjugate (cos is even and sin odd in libm too).
    """
    angle = np.add(turn, 0.5)
    np.floor(angle, out=angle)
    np.subtract(turn, angle, out=angle)
    angle *= sign * 2.0 * math.pi
    out = np.empty(angle.shape, dtype=np.complex128)
    np.cos(angle, out=out.real)
    np.sin(angle, out=out.imag)
    return out


def fft_length(n: int) -> int:
    """Smallest 2^a 3^b 5^c ≥ n (a fast FFT length for numpy.fft) [-]."""
    best = 1 << max(0, (n - 1).bit_length())
    five = 1
    while five < best:
        three = five
        while three < best:
            two = three
            while two < n:
                two *= 2
            best = min(best, two)
            three *= 3
        five *= 5
    return best


def uniform_harmonic_sums(
    coefficients: NDArray[np.complex128],
    omega_0: float,
    step: float,
    starts_m: NDArray[np.float64],
    sample_step_m: float,
    count: int,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Real parts of a harmonic sum and of its derivative at uniformly spaced positions.

    ``eta_j[n] = Re sum_k c_k exp(i Omega_k s)`` and ``slope_j[n] = Re sum_k i Omega_k c_k
    exp(i Omega_k s)`` at ``s = b_j + n ds``, ``Omega_k = Omega_0 + k dOmega`` (exact
    arithmetic on the given floats), by the chirp z-transform of the module notes.

    Parameters
    ----------
    coefficients : numpy.ndarray
        ``c_k = a_k exp(i phi_k)``, shape (K,) [m].
    omega_0 : float
        Wavenumber of the first component ``Omega_0`` [rad m⁻¹].
    step : float
        Wavenumber step ``dOmega`` > 0 [rad m⁻¹].
    starts_m : numpy.ndarray
        First positions ``b_j``, shape (J,) [m].
    sample_step_m : float
        Position step ``ds`` > 0 [m].
    count : int
        Positions per row N ≥ 1 [-].

    Returns
    -------
    tuple of numpy.ndarray
        ``eta`` [m] and ``slope`` [-], each of shape (J, N).
    """
    k_count = coefficients.size
    starts = np.asarray(starts_m, dtype=np.float64).ravel()
    eta = np.empty((starts.size, count))
    slope = np.empty((starts.size, count))
    two_pi = 2 * _PI
    half_chirp = Fraction(step) * Fraction(sample_step_m) / (2 * two_pi)  # β/2 in turns
    per_sample = Fraction(omega_0) * Fraction(sample_step_m) / two_pi  # Ω₀ ds in turns
    k = np.arange(k_count, dtype=np.int64)
    wavenumber = omega_0 + step * k.astype(np.float64)  # Ω_k for the slope's factor
    length = fft_length(count + k_count - 1)
    if length > max(MAX_FFT_LENGTH, fft_length(4 * k_count)):
        length = max(MAX_FFT_LENGTH, fft_length(4 * k_count))
    block = length - k_count + 1

    def row_inputs() -> list[NDArray[np.complex128]]:
        """u_k exp(iβk²/2) per row: c_k exp(iΩ_k b_j) without the n-dependent factors."""
        chirp_k = _unit(turns(k * k, half_chirp))
        inputs = []
        for b in starts:
            start = Fraction(float(b))
            offset = _unit(turns(k, Fraction(step) * start / two_pi))
            offset *= complex(np.exp(2j * math.pi * float(
                (Fraction(omega_0) * start / two_pi) % 1)))
            u = coefficients * offset
            u *= chirp_k
            inputs.append(u)
        return inputs

    def kernel_spectrum(n0: int) -> NDArray[np.complex128]:
        """FFT of exp(−iβm²/2), m = n0 − (K − 1) … n0 + block − 1, at index m − n0 mod L."""
        m = np.arange(n0, n0 + length, dtype=np.int64)  # m in the order of index m − n0
        m[length - (k_count - 1):] -= length
        m *= m
        kernel = _unit(turns(m, half_chirp), -1.0)
        return np.fft.fft(kernel, out=kernel) if _FFT_OUT else np.fft.fft(kernel)

    def output_phase(n0: int, n1: int) -> NDArray[np.complex128]:
        """exp(i(βn²/2 + Ω₀ n ds)) at the block's outputs n0 … n1 − 1."""
        n = np.arange(n0, n1, dtype=np.int64)
        return _unit(turns(n * n, half_chirp) + turns(n, per_sample))

    slope_factor = 1j * wavenumber
    inputs: list[NDArray[np.complex128]] = []
    for n0 in range(0, count, block):
        n1 = min(n0 + block, count)

        def phases(n0: int = n0, n1: int = n1) -> NDArray[np.complex128]:
            if not inputs:
                inputs.extend(row_inputs())
            return output_phase(n0, n1)

        # the kernel's transform beside the inputs' and outputs' phases (independent)
        kernel, out_phase = in_two_threads(partial(kernel_spectrum, n0), phases)

        def convolve(rows: range, n0: int = n0, n1: int = n1, kernel: NDArray[np.complex128]
                     = kernel, out_phase: NDArray[np.complex128] = out_phase) -> None:
            # one work array per thread, transformed in place where numpy allows (2.0 and
            # later): fresh arrays for each transform were ~40 MB of page faults per run
            work = np.empty(length, dtype=np.complex128)
            weighted = np.empty(k_count, dtype=np.complex128)
            for row in rows:
                np.multiply(inputs[row], slope_factor, out=weighted)
                for target, u in ((eta, inputs[row]), (slope, weighted)):
                    if _FFT_OUT:
                        work[:k_count] = u
                        work[k_count:] = 0.0
                        np.fft.fft(work, out=work)
                        work *= kernel
                        y = np.fft.ifft(work, out=work)[: n1 - n0]
                    else:
                        spectrum = np.fft.fft(u, n=length)
                        spectrum *= kernel
                        y = np.fft.ifft(spectrum)[: n1 - n0]
                    y *= out_phase
                    target[row, n0:n1] = y.real

        # the rows are independent: the second half on a helper thread
        first, second = range(starts.size // 2), range(starts.size // 2, starts.size)
        in_two_threads(partial(convolve, first), partial(convolve, second))
    return eta, slope
