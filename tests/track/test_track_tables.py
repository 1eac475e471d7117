"""User track tables (issue 10): stated conventions, the band outside the table, bad files.

Independent reference: eq. 62 of M. Dumitriu, J. Eng. Sci. Technol. Rev. 8(4) (2015),
typed in below with the paper's printed constants, sampled into tables written in each
convention by the definitions of docs/track-tables.md (not by railride's converters).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import AccuracyWarning, DataFileError
from railride.track.registry import track_spectrum
from railride.track.spectra import track_variance

# Eq. 62 of Dumitriu (2015), high-quality track, constants as printed in the paper.
PAPER_A, PAPER_OC, PAPER_OR = 4.032e-7, 0.8246, 0.0206
TABLE_BAND_RAD_M = (0.02, 6.0)


def ore_paper(omega: np.ndarray) -> np.ndarray:
    """S(Omega) of eq. 62, variance (1/pi) int_0^inf S dOmega [m^2/(rad/m)]."""
    return PAPER_A * PAPER_OC**2 / ((omega**2 + PAPER_OR**2) * (omega**2 + PAPER_OC**2))


def table_values(convention: str, per: str, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(frequency, PSD) of eq. 62 written in ``convention`` per ``per`` (docs/track-tables.md).

    Equal variance in a band: (1/pi) S dOmega = s P dx with s = 1 (one-sided), 2
    (two-sided), 1/pi (railride); dx = dOmega (rad/m) or dOmega / (2 pi) (cycle/m).
    """
    s = ore_paper(omega)
    side = {"one-sided": 1.0, "two-sided": 2.0, "railride": 1.0 / math.pi}[convention]
    per_rad = s / (math.pi * side)  # density per rad/m
    if per == "rad/m":
        return omega, per_rad
    return omega / (2 * math.pi), per_rad * 2 * math.pi


def write_table(path: Path, convention: str | None, per: str = "rad/m",
                omega: np.ndarray | None = None, *, in_label: bool = False,
                mm2: bool = False) -> Path:
    nodes = np.geomspace(*TABLE_BAND_RAD_M, 200) if omega is None else omega
    freq, psd = table_values(convention or "one-sided", per, nodes)
    unit = ("mm^2" if mm2 else "m^2") + f"/({per})"
    lines = ["# eq. 62 of Dumitriu (2015), high-quality track"]
    if convention is not None and not in_label:
        lines.append(f"# convention: {convention}")
    label = f"psd {convention}" if in_label else "psd"
    lines.append(f"frequency [{per}], {label} [{unit}]")
    scale = 1e6 if mm2 else 1.0
    lines += [f"{float(a)!r}, {float(b) * scale!r}" for a, b in zip(freq, psd, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return path


NODES = np.geomspace(*TABLE_BAND_RAD_M, 200)


@pytest.mark.parametrize("per", ["rad/m", "cycle/m"])
@pytest.mark.parametrize("convention", ["one-sided", "two-sided", "railride"])
def test_every_convention_reads_the_same_spectrum(tmp_path: Path, convention: str,
                                                  per: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a stated convention: no warning
        table = track_spectrum(write_table(tmp_path / "t.csv", convention, per))
    # At the nodes only the conversions' round-off remains.
    assert_allclose(table.spatial_psd(NODES), ore_paper(NODES), rtol=1e-12)
    # The column-name form and mm^2 give the same.
    named = track_spectrum(write_table(tmp_path / "l.csv", convention, per, in_label=True,
                                       mm2=True))
    assert_allclose(named.spatial_psd(NODES), ore_paper(NODES), rtol=1e-12)


def test_paper_alias_and_case(tmp_path: Path) -> None:
    path = write_table(tmp_path / "t.csv", "railride")
    path.write_text(path.read_text().replace("# convention: railride", "#Convention = Paper"))
    assert_allclose(track_spectrum(path).spatial_psd(NODES), ore_paper(NODES), rtol=1e-12)


def test_unstated_convention_is_one_sided_with_a_warning(tmp_path: Path) -> None:
    stated = track_spectrum(write_table(tmp_path / "a.csv", "one-sided"))
    with pytest.warns(AccuracyWarning, match=r"b\.csv: the PSD convention is not stated; read "
                                             r"as one-sided .* sqrt\(pi\) times too high"):
        unstated = track_spectrum(write_table(tmp_path / "b.csv", None))
    assert_allclose(unstated.spatial_psd(NODES), stated.spatial_psd(NODES), rtol=0, atol=0)


def test_paper_table_read_without_convention_is_sqrt_pi_high(tmp_path: Path) -> None:
    """The issue's case: a paper-convention table, unstated, is read pi too high (warned)."""
    path = write_table(tmp_path / "t.csv", "railride")
    path.write_text(path.read_text().replace("# convention: railride\n", ""))
    with pytest.warns(AccuracyWarning, match="not stated"):
        wrong = track_spectrum(path)
    assert_allclose(wrong.spatial_psd(NODES), math.pi * ore_paper(NODES), rtol=1e-12)


# ------------------------------------------------------------- outside the table ------


def test_zero_outside_and_band_variance_of_the_covered_part(tmp_path: Path) -> None:
    table = track_spectrum(write_table(tmp_path / "t.csv", "one-sided"))
    with pytest.warns(AccuracyWarning, match=r"covers 0\.02\.\.6 rad/m \(wavelengths "
                                             r"1\.047\.\.314\.2 m\); it is evaluated at "
                                             r"wavenumbers 0\.01\.\.10 rad/m outside it"):
        values = table.spatial_psd([0.01, 0.02, 6.0, 10.0])
    assert values[0] == 0.0 and values[3] == 0.0
    assert_allclose(values[1:3], ore_paper(np.array([0.02, 6.0])), rtol=1e-12)
    # The variance over all wavelengths is the table's band: same number, bit for bit.
    inside = track_variance(table, (2 * math.pi / 6.0, 2 * math.pi / 0.02))
    with pytest.warns(AccuracyWarning, match="taken as zero"):
        everything = track_variance(table, (0.0, math.inf))
    assert everything == inside
    # ... and equals eq. 62's closed-form variance over the same band: (1/pi) A Oc^2
    # /(Oc^2-Or^2) [atan(O/Or)/Or - atan(O/Oc)/Oc] between 0.02 and 6 rad/m; the
    # log-log interpolant's error bound (h = ln 300/199, curvature <= 2) is 1.1e-4.
    def primitive(o: float) -> float:
        return (math.atan(o / PAPER_OR) / PAPER_OR - math.atan(o / PAPER_OC) / PAPER_OC)

    closed = (PAPER_A * PAPER_OC**2 / (PAPER_OC**2 - PAPER_OR**2) / math.pi
              * (primitive(6.0) - primitive(0.02)))
    assert_allclose(inside, closed, rtol=1.1e-4)


def test_extrapolate_continues_the_end_segments(tmp_path: Path) -> None:
    path = write_table(tmp_path / "t.csv", "one-sided")
    extra = track_spectrum(path, extrapolate=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        low, high = extra.spatial_psd([0.01, 12.0])
    # The end segments' power laws continued: S(O) = S_end (O / O_end)^p_end.
    p_lo = math.log(ore_paper(NODES[1]) / ore_paper(NODES[0])) / math.log(NODES[1] / NODES[0])
    p_hi = (math.log(ore_paper(NODES[-1]) / ore_paper(NODES[-2]))
            / math.log(NODES[-1] / NODES[-2]))
    assert_allclose(low, ore_paper(NODES[0]) * (0.01 / NODES[0]) ** p_lo, rtol=1e-10)
    assert_allclose(high, ore_paper(NODES[-1]) * (12.0 / NODES[-1]) ** p_hi, rtol=1e-10)


def speeds_kmh(*values: float) -> np.ndarray:
    return np.array(values) / 3.6


def test_band_coverage_warning_names_the_part_outside(tmp_path: Path) -> None:
    table = track_spectrum(write_table(tmp_path / "t.csv", "one-sided"))
    # 160 km/h: the table covers 0.1415..42.44 Hz; 0..20 Hz leaves 0..0.14 Hz (< 0.4 Hz,
    # not reported).
    assert table.band_coverage_warning((0.0, 20.0), speeds_kmh(160.0)) is None
    # An explicit fmin under the table's start is reported, and so is the top.
    text = table.band_coverage_warning((0.1, 20.0), speeds_kmh(160.0))
    assert text is not None and "the part below 0.141 Hz at 160 km/h" in text
    text = table.band_coverage_warning((0.0, 20.0), speeds_kmh(20.0, 40.0, 160.0))
    assert text is not None and ("of the band 0..20 Hz, the part above 5.31..10.6 Hz at "
                                 "20..40 km/h (2 speeds) lies outside the table") in text
    # A table starting at 0.2 rad/m leaves up to 2.65 Hz uncovered at 300 km/h: reported.
    short = track_spectrum(write_table(tmp_path / "s.csv", "one-sided",
                                       omega=np.geomspace(0.2, 6.0, 50)))
    text = short.band_coverage_warning((0.0, 20.0), speeds_kmh(100.0, 300.0))
    assert text is not None and "the part below 0.884..2.65 Hz at 100..300 km/h" in text


# ------------------------------------------------------------------ bad tables -------


HEADER = "f [rad/m], psd [m^2/(rad/m)]\n0.1, 1e-4\n1.0, 1e-6\n"


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("# convention: single\n" + HEADER,
         r"line 1 \(convention\) = 'single': expected one of one-sided \(variance = integral "
         r"from 0 to inf .*two-sided .*railride, alias paper \(variance = \(1/pi\)"),
        ("# convention:\n" + HEADER, r"line 1 \(convention\) = '': expected one of one-sided"),
        ("# convention: one-sided\n# convention: one-sided\n" + HEADER,
         r"line 2 \(convention\) = '# convention: one-sided': expected the convention stated "
         r"once; line 1 states it already"),
        ("# convention: railride\nf [rad/m], psd two-sided [m^2/(rad/m)]\n0.1, 1\n0.2, 1\n",
         r"line 2, column 2 \(PSD name\) = 'two-sided': expected the convention of line 1 "
         r"\('railride'\); the header contradicts the '# convention:' line"),
        ("f [rad/m], psd one-sided or two-sided [m^2/(rad/m)]\n0.1, 1\n0.2, 1\n",
         r"line 1, column 2 \(PSD name\) = 'psd one-sided or two-sided \[m\^2/\(rad/m\)\]': "
         r"expected at most one convention word .*; it names one-sided and two-sided"),
        # Plausibility (track/constants.py): a unit mistake, not a track.
        ("# convention: one-sided\nf [rad/m], psd [m^2/(rad/m)]\n1e-7, 1e-4\n1.0, 1e-6\n",
         r"line 3, column 1 \(spatial frequency\) = 1e-07: expected a wavenumber of "
         r"1e-06\.\.1e\+06 rad/m \(wavelengths 6\.3e-06 m to 6\.3e\+06 m\)"),
        # ORE B176 (1.556e-4 m^2/(rad/m) one-sided at 0.02 rad/m) written in mm^2 but
        # labelled m^2: S Omega / pi = 155.6 * 0.02 = 3.1 m^2.
        ("# convention: one-sided\nf [rad/m], psd [m^2/(rad/m)]\n0.02, 155.6\n0.05, 43.7\n",
         r"line 3, column 2 \(PSD\) = 155\.6: expected a PSD whose variance per unit "
         r"ln\(wavenumber\), S Omega / pi, is > 0 and <= 1 m\^2 .*; it gives 3\.112 m\^2; "
         r"check the unit"),
        ("# convention: railride\nf [cycle/m], psd [mm^2/(cycle/m)]\n1, 5e-324\n2, 1e-6\n",
         r"line 3, column 2 \(PSD\) = 5e-324: expected a PSD whose variance .* is > 0"),
    ],
)
def test_bad_tables_one_line_errors(tmp_path: Path, content: str, message: str) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(DataFileError, match=message) as info:
        track_spectrum(path)
    text = str(info.value)
    assert text.startswith(f"{path}: line ") and "\n" not in text


def test_agreeing_label_and_line_are_accepted(tmp_path: Path) -> None:
    path = tmp_path / "t.csv"
    path.write_text("# convention: two-sided\nf [rad/m], psd two-sided [m^2/(rad/m)]\n"
                    "0.1, 1e-4\n1.0, 1e-6\n")
    # Two-sided per rad/m: S = 2 pi P.
    assert_allclose(track_spectrum(path).spatial_psd([0.1, 1.0]),
                    2 * math.pi * np.array([1e-4, 1e-6]), rtol=1e-12)
