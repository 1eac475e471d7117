"""Tests of railride.track.spectra: spectra, conventions, CSV tables.

Independent references used here:
- eq. 62 of M. Dumitriu, J. Eng. Sci. Technol. Rev. 8(4) (2015), typed in below, and its
  variance integral in closed form (partial fractions, derived in the test);
- the FRA vertical-profile table of V. K. Garg and R. V. Dukkipati, "Dynamics of Railway
  Vehicle Systems", Academic Press 1984, ch. 5, transcribed below;
- numerical quadrature (scipy.integrate.quad) as a second method.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import integrate

from railride.errors import AccuracyWarning, DataFileError, ParameterError
from railride.track.registry import TRACK_NAMES, track_spectrum
from railride.track.spectra import (
    psd_from_railride,
    psd_to_railride,
    spatial_to_temporal_psd,
    to_wavenumber_rad_m,
    track_variance,
)

# Eq. 62 of Dumitriu (2015), constants as printed in the paper.
PAPER_OC, PAPER_OR = 0.8246, 0.0206
PAPER_A = {"ore-b176-high": 4.032e-7, "ore-b176-low": 1.080e-6}

# Garg & Dukkipati (1984), ch. 5: FRA vertical profile S_v = k A_v Oc^2/(O^2 (O^2+Oc^2))
# [cm^2/(rad/m)], A_v [cm^2 rad/m], k = 0.25, Oc = 0.8245 rad/m, one-sided over rad/m.
GARG_DUKKIPATI_A_V = {1: 1.2107, 2: 1.0181, 3: 0.6816, 4: 0.5376, 5: 0.2095, 6: 0.0339}
GARG_DUKKIPATI_K, GARG_DUKKIPATI_OC = 0.25, 0.8245


def ore_paper(omega: np.ndarray, a: float) -> np.ndarray:
    return a * PAPER_OC**2 / ((omega**2 + PAPER_OR**2) * (omega**2 + PAPER_OC**2))


# ---------------------------------------------------------------------- ORE B176 ------


@pytest.mark.parametrize("name", ["ore-b176-high", "ore-b176-low"])
def test_ore_psd_matches_eq62(name: str) -> None:
    omega = np.geomspace(1e-3, 20.0, 50)
    # Same formula evaluated independently: only round-off differences.
    assert_allclose(track_spectrum(name).spatial_psd(omega), ore_paper(omega, PAPER_A[name]),
                    rtol=1e-14)


@pytest.mark.parametrize("name", ["ore-b176-high", "ore-b176-low"])
def test_ore_total_variance_closed_form_and_quad(name: str) -> None:
    a = PAPER_A[name]
    # (1/pi) int_0^inf A Oc^2/((O^2+Or^2)(O^2+Oc^2)) dO
    #   = (1/pi) A Oc^2/(Oc^2-Or^2) * (pi/2) (1/Or - 1/Oc) = A Oc / (2 Or (Oc + Or)).
    closed = a * PAPER_OC / (2.0 * PAPER_OR * (PAPER_OC + PAPER_OR))
    spectrum = track_spectrum(name)
    # The library's closed form, evaluated differently (arctan2 form): round-off only.
    assert_allclose(track_variance(spectrum, (0.0, math.inf)), closed, rtol=1e-12)
    # Second method: adaptive quadrature, split at the corners; quad's error estimate is
    # < 1e-9 relative here, so 1e-8 is a safe bound.
    def integrand(x: float) -> float:
        return float(spectrum.spatial_psd(x)) / math.pi

    parts = [(0, PAPER_OR), (PAPER_OR, PAPER_OC), (PAPER_OC, 50.0), (50.0, math.inf)]
    numeric = sum(integrate.quad(integrand, lo, hi, limit=200)[0] for lo, hi in parts)
    assert_allclose(numeric, closed, rtol=1e-8)


def test_ore_band_variance_quad() -> None:
    spectrum = track_spectrum("ore-b176-low")
    band = (1.0, 200.0)
    lo, hi = 2 * math.pi / band[1], 2 * math.pi / band[0]
    numeric = integrate.quad(lambda x: float(spectrum.spatial_psd(x)), lo, hi, limit=200)[0]
    # quad error estimate ~1e-12 relative; 1e-9 leaves room.
    assert_allclose(track_variance(spectrum, band), numeric / math.pi, rtol=1e-9)
    # Bins add up to the band (closed forms are additive): round-off only.
    edges = np.linspace(lo, hi, 1001)
    bins = spectrum.band_variance(edges[:-1], edges[1:])
    assert_allclose(bins.sum(), track_variance(spectrum, band), rtol=1e-12)


def test_aliases_equal_canonical() -> None:
    assert track_spectrum("german-low-interference") == track_spectrum("ore-b176-high")
    assert track_spectrum("german-high-interference") == track_spectrum("ore-b176-low")
    assert track_spectrum("German-Low-Interference").name == "ore-b176-high"


@pytest.mark.parametrize("speed_m_s", [20.0, 200.0 / 3.6])
def test_temporal_psd_eq64_and_same_variance(speed_m_s: float) -> None:
    spectrum = track_spectrum("ore-b176-high")
    v, a = speed_m_s, PAPER_A["ore-b176-high"]
    omega = np.geomspace(0.01, 500.0, 60)
    # Eq. 64: G = A Oc^2 V^3 / ((w^2 + V^2 Oc^2)(w^2 + V^2 Or^2)); round-off only.
    eq64 = a * PAPER_OC**2 * v**3 / ((omega**2 + (v * PAPER_OC) ** 2) *
                                      (omega**2 + (v * PAPER_OR) ** 2))
    assert_allclose(spectrum.temporal_psd(omega, v), eq64, rtol=1e-13)
    # Change of variable w = V O: (1/pi) int G dw over [V O_lo, V O_hi] = band variance.
    band = (1.0, 200.0)
    lo, hi = v * 2 * math.pi / band[1], v * 2 * math.pi / band[0]
    numeric = integrate.quad(lambda w: float(spectrum.temporal_psd(w, v)), lo, hi, limit=200)[0]
    assert_allclose(numeric / math.pi, track_variance(spectrum, band), rtol=1e-9)


def test_spatial_to_temporal_is_s_over_v() -> None:
    assert_allclose(spatial_to_temporal_psd([2.0, 4.0], 8.0), [0.25, 0.5], rtol=0)
    with pytest.raises(ParameterError,
                       match=r"speed_m_s = 0\.0 m/s: expected a positive, finite speed in m/s"):
        spatial_to_temporal_psd(1.0, 0.0)
    with pytest.raises(ParameterError, match=r"speed_m_s = -1 m/s: expected a positive, finite"):
        track_spectrum("ore-b176-high").temporal_psd(1.0, -1)


# ----------------------------------------------------------------------------- FRA ------


@pytest.mark.parametrize("track_class", range(1, 7))
def test_fra_constants_vs_garg_dukkipati(track_class: int) -> None:
    from railride.track import constants as const

    assert const.FRA_A_V_CM2_RAD_M[track_class] == GARG_DUKKIPATI_A_V[track_class]
    assert const.FRA_K == GARG_DUKKIPATI_K
    assert const.FRA_OMEGA_C_RAD_M == GARG_DUKKIPATI_OC
    spectrum = track_spectrum(f"fra-{track_class}")
    omega = np.geomspace(0.03, 4.0, 30)
    source_cm2 = (GARG_DUKKIPATI_K * GARG_DUKKIPATI_A_V[track_class] * GARG_DUKKIPATI_OC**2
                  / (omega**2 * (omega**2 + GARG_DUKKIPATI_OC**2)))
    # cm^2 -> m^2 is 1e-4; one-sided over rad/m -> railride's (1/pi) convention is pi.
    assert_allclose(spectrum.spatial_psd(omega), math.pi * 1e-4 * source_cm2, rtol=1e-14)


def test_fra_variance_keeps_source_convention() -> None:
    # The source's variance is int S_v dO (one-sided) in cm^2; ours must be the same
    # number of m^2 x 1e-4, whatever the density convention.
    band = (1.524, 304.8)
    lo, hi = 2 * math.pi / band[1], 2 * math.pi / band[0]

    def source(x: float) -> float:
        return GARG_DUKKIPATI_K * 0.5376 * GARG_DUKKIPATI_OC**2 / (x**2 * (x**2 + 0.8245**2))

    numeric_cm2 = integrate.quad(source, lo, hi, limit=200)[0]
    # quad error ~1e-12 relative.
    assert_allclose(track_variance(track_spectrum("fra-4"), band), 1e-4 * numeric_cm2, rtol=1e-9)


def test_fra_classes_ordered_and_warn_outside_source_range() -> None:
    omega = np.array([0.1, 1.0])
    values = [track_spectrum(f"fra-{c}").spatial_psd(omega) for c in range(1, 7)]
    assert all((values[i] > values[i + 1]).all() for i in range(5))
    with pytest.warns(AccuracyWarning, match=r"outside its source range"):
        track_variance(track_spectrum("fra-6"), (0.5, 200.0))


# ------------------------------------------------------------------- conventions ------


@pytest.mark.parametrize(
    ("unit", "side", "factor"),
    [("rad/m", "one-sided", math.pi), ("cycle/m", "one-sided", 0.5),
     ("rad/m", "two-sided", 2 * math.pi), ("cycle/m", "two-sided", 1.0),
     ("rad/m", "railride", 1.0), ("cycle/m", "railride", 1 / (2 * math.pi))],
)
def test_convention_factors_round_trip(unit: str, side: str, factor: float) -> None:
    p = np.array([1.0, 3.0])
    assert_allclose(psd_to_railride(p, frequency_unit=unit, sidedness=side), factor * p,
                    rtol=1e-15)
    back = psd_from_railride(psd_to_railride(p, frequency_unit=unit, sidedness=side),
                             frequency_unit=unit, sidedness=side)
    assert_allclose(back, p, rtol=1e-15)


def test_one_sided_cycles_conversion_preserves_variance() -> None:
    # Independent check: the one-sided density over n [cycle/m] integrated over n must
    # give the railride band variance.
    spectrum = track_spectrum("ore-b176-high")
    n_lo, n_hi = 1 / 200.0, 1 / 1.0

    def one_sided(n: float) -> float:
        return float(psd_from_railride(spectrum.spatial_psd(2 * math.pi * n),
                                       frequency_unit="cycle/m", sidedness="one-sided"))

    numeric = integrate.quad(one_sided, n_lo, n_hi, limit=200)[0]
    assert_allclose(numeric, track_variance(spectrum, (1.0, 200.0)), rtol=1e-9)
    assert_allclose(to_wavenumber_rad_m(0.5, "cycle/m"), math.pi, rtol=1e-15)


def test_option_and_name_errors_list_valid_values() -> None:
    with pytest.raises(ParameterError, match=r"sidedness = 'single': expected one "
                                             r"of 'one-sided', 'two-sided', 'railride'"):
        psd_to_railride(1.0, frequency_unit="rad/m", sidedness="single")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match=r"frequency_unit = 'Hz': expected one "
                                             r"of 'rad/m', 'cycle/m'"):
        to_wavenumber_rad_m(1.0, "Hz")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match=r"track = 'ore-b176': expected a track spectrum "
                                             r"name, one of 'ore-b176-high'.*'fra-6', or the "
                                             r"path of a .csv file"):
        track_spectrum("ore-b176")
    with pytest.raises(ParameterError, match=r"wavenumber_rad_m = -1.0 rad/m at index 0: expected "
                                             r"wavenumbers >= 0 rad/m"):
        track_spectrum("fra-1").spatial_psd([-1.0, 1.0])
    with pytest.raises(ParameterError, match=r"wavelength_band_m = \(5.0, 1.0\): expected a pair"):
        track_variance(track_spectrum("fra-1"), (5.0, 1.0))
    assert len(TRACK_NAMES) == 10


# ------------------------------------------------------------------------ CSV ---------


def write_ore_table_cycles(path: Path, scale: float = 1.0, unit: str = "m^2/(cycle/m)") -> None:
    """ORE high quality as a one-sided table over n [cycle/m].

    One-sided over rad/m is S/pi; per cycle/m the density is 2 pi times that: P = 2 S(2 pi n).
    """
    n = np.geomspace(1e-3, 10.0, 400)
    p = 2.0 * ore_paper(2 * np.pi * n, PAPER_A["ore-b176-high"]) * scale
    lines = ["# ORE B176 high quality, written by the test", "# convention: one-sided",
             f"n [1/m], psd [{unit}]"]
    lines += [f"{float(a)!r}, {float(b)!r}" for a, b in zip(n, p, strict=True)]
    path.write_text("\n".join(lines) + "\n")


def test_csv_cycles_reproduces_ore(tmp_path: Path) -> None:
    path = tmp_path / "track_ore.csv"
    write_ore_table_cycles(path)
    table = track_spectrum(path)
    nodes = 2 * np.pi * np.geomspace(1e-3, 10.0, 400)
    # At the nodes: only the conversions' round-off.
    assert_allclose(table.spatial_psd(nodes[1:-1]), ore_paper(nodes[1:-1], 4.032e-7), rtol=1e-12)
    # Between nodes, log-log interpolation error <= h^2/8 * max|d^2 lnS/d(lnO)^2| with
    # h = ln(1e4)/399 = 0.0231 and curvature <= 2 (two terms ln(O^2+c^2), each <= 1):
    # 1.3e-4 relative, so 2e-4.
    mid = np.sqrt(nodes[1:] * nodes[:-1])
    assert_allclose(table.spatial_psd(mid), ore_paper(mid, 4.032e-7), rtol=2e-4)
    # Exact power-law integration of the interpolant: same bound on the band variance.
    ore = track_spectrum("ore-b176-high")
    assert_allclose(track_variance(table, (1.0, 200.0)), track_variance(ore, (1.0, 200.0)),
                    rtol=2e-4)


def test_csv_mm2_and_rad_units(tmp_path: Path) -> None:
    write_ore_table_cycles(tmp_path / "a.csv")
    write_ore_table_cycles(tmp_path / "b.csv", scale=1e6, unit="mm² / (cycles/m)")
    a, b = track_spectrum(tmp_path / "a.csv"), track_spectrum(tmp_path / "b.csv")
    omega = np.geomspace(0.01, 60.0, 30)
    assert_allclose(b.spatial_psd(omega), a.spatial_psd(omega), rtol=1e-12)  # round-off
    # One-sided over rad/m: P = S/pi; the file gives back S.
    omega_nodes = np.geomspace(0.01, 60.0, 50)
    rows = [f"{float(o)!r}; {float(ore_paper(o, 4.032e-7)) / math.pi!r}" for o in omega_nodes]
    (tmp_path / "c.csv").write_text("wavenumber [rad/m]; S one-sided [m^2/(rad/m)]\n"
                                    + "\n".join(rows))
    c = track_spectrum(str(tmp_path / "c.csv"))
    assert_allclose(c.spatial_psd(omega_nodes), ore_paper(omega_nodes, 4.032e-7), rtol=1e-12)


def test_csv_range_and_extrapolation(tmp_path: Path) -> None:
    (tmp_path / "t.csv").write_text("# convention: one-sided\n"
                                    "f [rad/m], S [m^2/(rad/m)]\n0.1, 1e-4\n1.0, 1e-6\n")
    # Issue 10: outside the table the spectrum is zero (it used to raise), with a warning
    # that names the table's band.
    with pytest.warns(AccuracyWarning, match=r"covers 0\.1\.\.1 rad/m \(wavelengths "
                                             r"6\.283\.\.62\.83 m\); it is evaluated at "
                                             r"wavenumbers 2\.\.2 rad/m outside it, where the "
                                             r"spectrum is taken as zero"):
        assert track_spectrum(tmp_path / "t.csv").spatial_psd(2.0) == 0.0
    extra = track_spectrum(tmp_path / "t.csv", extrapolate=True)
    # Slope -2 from one segment; table values are S/pi... x pi: continuation S ~ O^-2.
    assert_allclose(extra.spatial_psd([0.01, 10.0]), math.pi * np.array([1e-2, 1e-8]),
                    rtol=1e-12)
    # Exact integral of the power law pi*1e-6*O^-2 from 1 to 10: pi*1e-6*(1 - 0.1).
    assert_allclose(extra.band_variance(1.0, 10.0), 1e-6 * 0.9, rtol=1e-12)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("", r"header line = \(missing\): expected a header naming the units"),
        ("f, S\n1, 2\n", r"line 1, column 1 \(header\) = 'f': expected a column name with its "
                         r"unit in square brackets"),
        ("f [Hz], S [m^2/(rad/m)]\n", r"line 1, column 1 \(spatial-frequency unit\) = 'hz': "
                                      r"expected one of 'rad/m', 'cycle/m'"),
        ("f [rad/m], S [m^2/Hz]\n", r"line 1, column 2 \(PSD unit\) = 'm\^2/hz': expected "
                                    r"one of 'm\^2/\(rad/m\)'"),
        ("# c\nf [rad/m], S [m^2/(rad/m)]\n0.1, 1\n0.2, abc\n",
         r"line 4, column 2 \(PSD\) = 'abc': expected a finite number > 0; it is not a number"),
        ("f [rad/m], S [m^2/(rad/m)]\n0, 1\n0.2, 1\n",
         r"line 2, column 1 \(spatial frequency\) = '0': expected a finite number > 0"),
        ("f [rad/m], S [m^2/(rad/m)]\n0.1, -1\n0.2, 1\n",
         r"line 2, column 2 \(PSD\) = '-1': expected a finite number > 0"),
        ("f [rad/m], S [m^2/(rad/m)]\n0.2, 1\n0.1, 1\n",
         r"line 3, column 1 \(spatial frequency\) = '0.1': expected strictly increasing "
         r"frequencies, each more than a relative 1e-06 above the previous; it is below the "
         r"previous value 0.2 \(line 2\)"),
        ("f [rad/m], S [m^2/(rad/m)]\n0.1, 1\n0.1, 2\n",
         r"line 3, column 1 \(spatial frequency\) = '0.1': expected strictly increasing "
         r"frequencies, each more than a relative 1e-06 above the previous; it duplicates "
         r"the previous value"),
        ("f [rad/m], S [m^2/(rad/m)]\n0.1, 1\n", r"data rows = 1: expected at least 2"),
        ("f [rad/m], S [m^2/(rad/m)]\n0.1, 1, 3\n", r"line 2 = '0.1, 1, 3': expected 2 cells "
                                                    r"\(spatial frequency, PSD\); it has 3"),
    ],
)
def test_csv_errors(tmp_path: Path, content: str, message: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(DataFileError, match=message) as info:
        track_spectrum(path)
    assert str(path) in str(info.value)


def test_csv_missing_file(tmp_path: Path) -> None:
    with pytest.raises(DataFileError,
                       match=r"nope\.csv = \(missing\): expected an existing CSV file"):
        track_spectrum(str(tmp_path / "nope.csv"))
