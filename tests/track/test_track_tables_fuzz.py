"""Fuzz the CSV track reader (issue 10): one clear line, or a finite spectrum.

Files are built from a grammar of the lines a user writes (headers with good and bad
units, convention lines with good and bad words, rows with edge-case numbers, junk), so
most cases reach deep into the reader. Each must either raise DataFileError with one line
naming the file, or give a spectrum whose values and band variances are finite and >= 0.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from railride.errors import DataFileError
from railride.frequency.psd import track_temporal_psd
from railride.track.registry import track_spectrum

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(min_value=1e-6, max_value=1e3),
    st.sampled_from(["0", "-1", "5e-324", "1e308", "1e-300", "nan", "inf", "1,5", "0x10",
                     "1_000", "", " ", "1e", "٣", "2**3", "1/2"]),
)
CONVENTION = st.sampled_from(["one-sided", "two-sided", "railride", "paper", "One-Sided",
                              "single", "", "one sided", "one-sided two-sided"])
UNIT_F = st.sampled_from(["rad/m", "cycle/m", "1/m", "Hz", "m", "", "rad/m]"])
UNIT_P = st.sampled_from(["m^2/(rad/m)", "mm^2/(cycle/m)", "m²/(1/m)", "m^2/Hz", "m^2", ""])
VALUES = st.floats(1e-300, 1e300)


@st.composite
def table_text(draw: st.DrawFn) -> str:
    """A valid table (any convention, units, extreme but finite values), then 0-2 defects."""
    convention = draw(st.sampled_from(["one-sided", "two-sided", "railride", None]))
    per = draw(st.sampled_from(["rad/m", "cycle/m"]))
    lines = [] if convention is None else [f"# convention: {convention}"]
    lines.append(f"f [{per}], psd [{draw(st.sampled_from(['m', 'mm']))}^2/({per})]")
    extreme = draw(st.booleans())  # half the tables: any finite positive numbers
    x = np.sort(draw(st.lists(VALUES if extreme else st.floats(1e-3, 1e2), min_size=2,
                              max_size=8, unique=True)))
    y = draw(st.lists(VALUES if extreme else st.floats(1e-12, 1e-4), min_size=x.size,
                      max_size=x.size))
    sep = draw(st.sampled_from([", ", ";", "\t", " , "]))
    lines += [f"{float(a)!r}{sep}{float(b)!r}" for a, b in zip(x, y, strict=True)]
    for _ in range(draw(st.integers(0, 2))):
        where = draw(st.integers(0, len(lines)))
        defect = draw(st.sampled_from(["convention", "header", "row", "cell", "junk", "drop"]))
        if defect == "convention":
            lines.insert(where, f"# convention: {draw(CONVENTION)}")
        elif defect == "header":
            label = draw(st.sampled_from(["psd", "psd two-sided", "psd railride", "S"]))
            lines.insert(where, f"f [{draw(UNIT_F)}], {label} [{draw(UNIT_P)}]")
        elif defect == "row":
            cells = draw(st.lists(NUMBERS, min_size=1, max_size=3))
            lines.insert(where, sep.join(str(c) for c in cells))
        elif defect == "cell" and where < len(lines):
            lines[where] = f"{lines[where].split(sep)[0]}{sep}{draw(NUMBERS)}"
        elif defect == "junk":
            lines.insert(where, draw(st.text(max_size=20)))
        elif lines:
            lines.pop(min(where, len(lines) - 1))
    return "\n".join(lines) + "\n"


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(text=table_text())
def test_fuzzed_tables(tmp_path: Path, text: str) -> None:
    path = tmp_path / "fuzz.csv"
    path.write_text(text, encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            spectrum = track_spectrum(path)
        except DataFileError as exc:
            message = str(exc)
            assert message.startswith(str(path)) and "\n" not in message, message
            return
        omega = np.concatenate([spectrum.wavenumber_table_rad_m, [0.0, 1e-3, 1.0, 1e3]])
        values = spectrum.spatial_psd(omega)
        variance = spectrum.band_variance(0.0, math.inf)
        # What the pipeline evaluates, omega^4 G(omega) (eqs 64, 67), on the default band
        # at 1 and 500 km/h.
        f = np.linspace(0.0, 20.0, 41)
        acc = (2 * np.pi * f) ** 4 * track_temporal_psd(spectrum, f, np.array([1.0, 500.0])
                                                        / 3.6)
    assert np.all(np.isfinite(values)) and np.all(values >= 0), values
    assert math.isfinite(float(variance)) and variance >= 0, variance
    assert np.all(np.isfinite(acc)) and np.all(acc >= 0), acc
