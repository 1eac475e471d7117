"""Track tables at the edges the fuzz test found (railride.track.spectra, track.table).

References: the table's own values at its nodes; for the band variance, the log-log
interpolant written independently (``numpy.interp`` on ln Omega, ln S) and integrated by
``scipy.integrate.quad`` in ln Omega (S Omega d ln Omega), segment by segment.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad

from railride.errors import DataFileError, ParameterError
from railride.track.registry import track_spectrum
from railride.track.spectra import TabulatedSpectrum


def _table(x, y, extrapolate=False):
    return TabulatedSpectrum(name="t", wavenumber_range_rad_m=None,
                             wavenumber_table_rad_m=np.asarray(x, dtype=float),
                             psd_table_m2_rad_m=np.asarray(y, dtype=float),
                             extrapolate=extrapolate)


def _variance_by_quad(x, y):
    """(1/pi) int S dOmega of the log-log interpolant, by quad in ln Omega per segment."""
    lx, ly = np.log(x), np.log(y)

    def integrand(t):
        return math.exp(t + float(np.interp(t, lx, ly)))  # S(Omega) Omega, Omega = e^t

    total = sum(quad(integrand, a, b, epsabs=0.0, epsrel=1e-12, limit=200)[0]
                for a, b in itertools.pairwise(lx))
    return total / math.pi


@pytest.mark.parametrize(("x", "y"), [
    ([1.0, 2.0], [5e-324, 1e-12]),                   # slope 1034: the power overflowed
    ([1.0, 2.0, 3.0], [5e-324, 1.6e-5, 1e-12]),
    ([0.5, 0.75, 1.0, 2.0, 3.0], [6.1e-5, 6.6e-5, 3.1e-5, 5e-324, 4.3e-5]),
    ([1e-3, 1e-2, 1e-1], [1e-300, 1e-4, 1e-300]),
])
def test_steep_segments_from_tiny_values_stay_finite_and_exact(x, y):
    spectrum = _table(x, y)
    values = spectrum.spatial_psd(np.asarray(x))
    assert_allclose(values, y, rtol=1e-12, atol=0)           # the nodes themselves
    inside = np.sqrt(np.asarray(x[:-1]) * np.asarray(x[1:]))  # mid-segment, geometric
    assert np.all(np.isfinite(spectrum.spatial_psd(inside)))
    variance = float(spectrum.band_variance(x[0], x[-1]))  # the table's band: no warning
    assert math.isfinite(variance) and variance > 0.0
    assert_allclose(variance, _variance_by_quad(np.asarray(x), np.asarray(y)), rtol=1e-8)


@pytest.mark.parametrize("second", [0.0010000000000000002, 0.001 * (1 + 5e-7)])
def test_wavenumbers_closer_than_a_millionth_are_refused(tmp_path, second):
    with pytest.raises(ParameterError, match=r"wavenumber_table_rad_m = .* at index 1: "
                       r"expected wavenumbers each more than a relative 1e-06 above"):
        _table([0.001, second], [3.9e-5, 7.1e-5])
    path = tmp_path / "near.csv"
    path.write_text("# convention: one-sided\nf [rad/m], psd [m^2/(rad/m)]\n"
                    f"0.001, 3.9e-5\n{second!r}, 7.1e-5\n", encoding="utf-8")
    with pytest.raises(DataFileError, match=r"line 4, column 1 .* expected strictly "
                       r"increasing frequencies, each more than a relative 1e-06 above the "
                       r"previous; it is within a relative 1e-06 of the previous value 0\.001"):
        track_spectrum(path)


def test_a_millionth_and_more_apart_is_read():
    spectrum = _table([0.001, 0.001 * (1 + 2e-6)], [3.9e-5, 7.1e-5])
    assert np.all(np.isfinite(spectrum.spatial_psd(np.array([0.001, 0.001 * (1 + 1e-6)]))))
