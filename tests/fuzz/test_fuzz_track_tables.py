"""Fuzz: user track spectra read from CSV tables (issue 10).

The base table is the built-in ORE B176 "high" spectrum tabulated in the documented
convention (one-sided over rad/m: PSD = S/π, railride.track.table); it is then damaged:
unsorted or repeated wavenumbers, negative, zero or non-finite PSD, unit headers spelled
every way, too few rows, other delimiters, a BOM. The property of
:func:`fuzzing.check_outcome` holds; an undamaged table reproduces the built-in track.
"""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzz.fuzzing import budget, check_outcome, run_cli
from railride.track.registry import track_spectrum

ORE = track_spectrum("ore-b176-high")
OMEGA_RAD_M = np.geomspace(0.01, 60.0, 120)
"""Wavenumbers of the base table [rad m⁻¹]: 0.17-3770 m wavelengths, the paper's band."""

HEADER = "wavenumber [rad/m], psd [m^2/(rad/m)]"


def base_rows() -> list[str]:
    psd = ORE.spatial_psd(OMEGA_RAD_M) / math.pi  # one-sided over rad/m
    return [f"{w!r}, {p!r}" for w, p in zip(OMEGA_RAD_M.tolist(), psd.tolist(), strict=True)]


HEADERS = [HEADER, "wavenumber [rad/m]; psd [m^2/(rad/m)]", "n [1/m], psd [m^2/(cycle/m)]",
           "n [cycles/m], psd [mm^2/(cycles/m)]", "Wavenumber [RAD/M], PSD [M^2/(RAD/M)]",
           "wavenumber [rad/m], psd [m²/(rad/m)]", "wavenumber [rad/m], psd [m**2/(rad/m)]",
           "wavenumber, psd", "wavenumber [rad/m]", "wavenumber [rad/s], psd [m^2/(rad/s)]",
           "wavenumber [Hz], psd [m^2/Hz]", "wavenumber [rad/m], psd [m^2/(rad/m)], extra [-]",
           "wavenumber [rad/m, psd [m^2/(rad/m)]", "[rad/m], [m^2/(rad/m)]",
           "wavenumber [rad/m], psd [m^2/(rad/m)] two-sided", "0.01, 1e-3", ""]
"""Header lines as users write them (right, other units, wrong case, missing, broken)."""

DAMAGE = ["none", "reverse", "swap", "duplicate", "negative-psd", "zero-psd", "nan-psd",
          "inf-wavenumber", "zero-wavenumber", "negative-wavenumber", "text", "one-row",
          "no-rows", "three-cells", "empty-cell", "huge-psd", "tiny-psd", "decimal-comma",
          "bom", "crlf", "comments"]


def table_text(header: str, damage: str, where: int) -> str | bytes:
    rows = base_rows()
    k = where % (len(rows) - 1)
    cells = rows[k].split(", ")
    if damage == "reverse":
        rows.reverse()
    elif damage == "swap":
        rows[k], rows[k + 1] = rows[k + 1], rows[k]
    elif damage == "duplicate":
        rows.insert(k, rows[k])
    elif damage in ("negative-psd", "zero-psd", "nan-psd", "huge-psd", "tiny-psd", "text"):
        value = {"negative-psd": "-" + cells[1], "zero-psd": "0", "nan-psd": "nan",
                 "huge-psd": "1e300", "tiny-psd": "1e-320", "text": "n/a"}[damage]
        rows[k] = f"{cells[0]}, {value}"
    elif damage in ("inf-wavenumber", "zero-wavenumber", "negative-wavenumber"):
        value = {"inf-wavenumber": "inf", "zero-wavenumber": "0",
                 "negative-wavenumber": "-" + cells[0]}[damage]
        rows[k] = f"{value}, {cells[1]}"
    elif damage == "one-row":
        rows = rows[k:k + 1]
    elif damage == "no-rows":
        rows = []
    elif damage == "three-cells":
        rows[k] += ", 1"
    elif damage == "empty-cell":
        rows[k] = f"{cells[0]},"
    elif damage == "decimal-comma":
        rows = [r.replace(", ", ";").replace(".", ",") for r in rows]
    elif damage == "comments":
        rows.insert(k, "# measured 2024")
        rows.insert(k, "")
    text = "\n".join([header, *rows]) + "\n"
    if damage == "bom":
        return b"\xef\xbb\xbf" + text.encode()
    if damage == "crlf":
        return text.replace("\n", "\r\n")
    return text


def write_table(tmp_path, content: str | bytes):
    path = tmp_path / "track.csv"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


@settings(max_examples=budget(50))
@given(header=st.sampled_from(HEADERS), damage=st.sampled_from(DAMAGE),
       where=st.integers(0, 10**6))
def test_damaged_tables_are_one_line_or_plausible(tmp_path, header, damage, where):
    """psd on a band inside the table: one line, or a finite, plausible PSD table."""
    path = write_table(tmp_path, table_text(header, damage, where))
    outcome = run_cli(["psd", "--speed", "120", "--track", str(path), "--fmin", "0.5",
                       "--fmax", "20", "--n", "5", "-o", "-"])
    check_outcome(outcome, output_format="csv")


@settings(max_examples=budget(3))
@given(speed=st.floats(min_value=60.0, max_value=250.0))
def test_a_table_of_the_builtin_track_reproduces_it(tmp_path, speed):
    """The documented convention: the ORE table gives the built-in track's comfort."""
    path = write_table(tmp_path, table_text(HEADER, "none", 0))
    common = ["comfort", "--speed", f"{speed:.6g}", "--fmin", "0.5", "--fmax", "20", "--json"]
    table, builtin = run_cli([*common, "--track", str(path)]), run_cli(common)
    check_outcome(table, output_format="json")
    check_outcome(builtin, output_format="json")
    a = json.loads(table.stdout)["results"][0]["points"]["centre"]
    b = json.loads(builtin.stdout)["results"][0]["points"]["centre"]
    # log-log interpolation on 120 nodes over 3.8 decades: h = 0.074, error <= h²/8 * 2
    # on the PSD (railride.track.table), so 2e-3 on RMS values.
    assert math.isclose(a["a_rms_m_s2"], b["a_rms_m_s2"], rel_tol=2e-3), (a, b)


@pytest.mark.parametrize("command", [
    pytest.param(["comfort", "--speed", "120", "--json"], id="comfort"),
    pytest.param(["psd", "--speed", "120", "--n", "5", "-o", "-"], id="psd"),
    pytest.param(["sweep", "--parameter", "carbody.mass", "--values", "34000", "--speed",
                  "120", "-o", "-"], id="sweep"),
    pytest.param(["simulate", "--speed", "120", "--duration", "1", "--seed", "1", "-o", "-"],
                 id="simulate"),
])
def test_a_table_works_with_the_commands_defaults(tmp_path, command):
    path = write_table(tmp_path, table_text(HEADER, "none", 0))
    outcome = run_cli([*command, "--track", str(path)])
    fmt = "json" if "--json" in command else "csv"
    check_outcome(outcome, output_format=fmt)
    assert outcome.status == 0, outcome.describe()


@pytest.mark.parametrize("command", ["comfort", "psd", "sweep", "simulate", "report"])
def test_the_help_states_the_table_convention(command):
    outcome = run_cli([command, "--help"])
    assert outcome.status == 0
    assert "one-sided" in outcome.stdout and "two-sided" in outcome.stdout, outcome.stdout
