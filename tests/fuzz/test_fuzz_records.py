"""Fuzz: acceleration records for ``railride evaluate`` (issue 10).

A record is a seeded sum of sines (carbody-like, RMS about 0.1 m s⁻², 100 Hz, 10 s: two
EN 12299 windows), written as CSV and then damaged the way real files are: text cells,
NaN cells, non-uniform or unsorted time, units in headers, BOM, empty or one-line files,
huge values, other delimiters. The property of :func:`fuzzing.check_outcome` holds, and a
constant offset (gravity, a sensor bias) must not change the result.
"""

import json
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from fuzz.fuzzing import budget, check_outcome, run_cli

FS_HZ = 100.0
DURATION_S = 10.0


def signal_m_s2(seed: int, n: int | None = None) -> np.ndarray:
    """A carbody-like vertical acceleration: sines at 1-12 Hz, RMS ≈ 0.1 m s⁻²."""
    rng = np.random.default_rng(seed)
    t = np.arange(n or int(FS_HZ * DURATION_S)) / FS_HZ
    f = rng.uniform(1.0, 12.0, size=6)
    phase = rng.uniform(0, 2 * np.pi, size=6)
    return 0.06 * np.sin(2 * np.pi * f[:, None] * t + phase[:, None]).sum(axis=0)


def record_text(az: np.ndarray, *, header: str = "time_s,az", delimiter: str = ",",
                time: np.ndarray | None = None, fmt: str = "%.9g") -> str:
    t = np.arange(az.size) / FS_HZ if time is None else time
    rows = "\n".join(f"{fmt % a}{delimiter}{fmt % b}" for a, b in zip(t, az, strict=True))
    return f"{header.replace(',', delimiter)}\n{rows}\n"


def evaluate(tmp_path, text: str | bytes, *extra: str, name: str = "rec.csv"):
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return run_cli(["evaluate", str(path), "--json", *extra])


def measures(outcome) -> dict[str, float]:
    """The numeric top-level measures of ``evaluate --json``."""
    data = json.loads(outcome.stdout)
    flat = data.get("measures", data)
    return {k: float(v) for k, v in flat.items()
            if isinstance(v, (int, float)) and not isinstance(v, bool)}


DAMAGE = ["text-cell", "nan-cell", "inf-cell", "empty-cell", "swap-times", "repeat-time",
          "drop-row", "jitter", "ragged", "header-number", "no-header", "duplicate-header",
          "empty", "only-comments", "one-row", "two-rows", "huge", "tiny", "semicolon", "tab",
          "crlf", "bom", "latin1", "trailing-comma", "comment-lines", "decimal-comma",
          "thousands"]
"""Ways a record file goes wrong (each gives one line or a plausible result)."""


def damaged(kind: str, seed: int, where: int) -> str | bytes:
    az = signal_m_s2(seed)
    text = record_text(az)
    lines = text.splitlines()
    k = 1 + where % (len(lines) - 2)
    if kind == "text-cell":
        lines[k] = lines[k].split(",")[0] + ",abc"
    elif kind in ("nan-cell", "inf-cell", "empty-cell"):
        lines[k] = lines[k].split(",")[0] + "," + {"nan-cell": "nan", "inf-cell": "-inf",
                                                  "empty-cell": ""}[kind]
    elif kind == "swap-times":
        lines[k], lines[k + 1] = lines[k + 1], lines[k]
    elif kind == "repeat-time":
        lines[k + 1] = lines[k].split(",")[0] + "," + lines[k + 1].split(",")[1]
    elif kind == "drop-row":
        del lines[k]
    elif kind == "jitter":
        t, a = lines[k].split(",")
        lines[k] = f"{float(t) + 0.3 / FS_HZ:.9g},{a}"
    elif kind == "ragged":
        lines[k] += ",1"
    elif kind == "header-number":
        lines[0] = "0,1"
    elif kind == "no-header":
        del lines[0]
    elif kind == "duplicate-header":
        lines[0] = "az,az"
    elif kind == "empty":
        return ""
    elif kind == "only-comments":
        return "# a comment\n\n# another\n"
    elif kind == "one-row":
        return "\n".join(lines[:2]) + "\n"
    elif kind == "two-rows":
        return "\n".join(lines[:3]) + "\n"
    elif kind == "huge":
        return record_text(az * 1e300)
    elif kind == "tiny":
        return record_text(az * 1e-300)
    elif kind == "semicolon":
        return record_text(az, delimiter=";")
    elif kind == "tab":
        return record_text(az, delimiter="\t")
    elif kind == "crlf":
        return "\r\n".join(lines) + "\r\n"
    elif kind == "bom":
        return b"\xef\xbb\xbf" + text.encode()
    elif kind == "latin1":
        return ("# Beschleunigung m/s\u00b2\n" + text).encode("latin-1")
    elif kind == "trailing-comma":
        lines = [line + "," for line in lines]
    elif kind == "comment-lines":
        lines.insert(k, "# pause")
        lines.insert(k, "")
    elif kind == "decimal-comma":
        return record_text(az, delimiter=";").replace(".", ",")
    elif kind == "thousands":
        lines[k] = lines[k].split(",")[0] + ',"1,000"'
    return "\n".join(lines) + "\n"


@settings(max_examples=budget(50))
@given(kind=st.sampled_from(DAMAGE), seed=st.integers(0, 3), where=st.integers(0, 10**6))
def test_damaged_records_are_one_line_or_plausible(tmp_path, kind, seed, where):
    outcome = evaluate(tmp_path, damaged(kind, seed, where), "--column", "az=az")
    check_outcome(outcome, output_format="json")


@settings(max_examples=budget(15))
@given(fs=st.one_of(st.floats(min_value=1.0, max_value=1000.0),
                    st.sampled_from([0.0, -100.0, math.nan, math.inf, -math.inf])),
       with_time=st.booleans())
def test_fs_option_is_one_line_or_plausible(tmp_path, fs, with_time):
    """--fs with and without a time column (disagreeing, absurd, non-finite rates)."""
    az = signal_m_s2(0)
    text = (record_text(az) if with_time
            else "az\n" + "\n".join(f"{a:.9g}" for a in az) + "\n")
    outcome = evaluate(tmp_path, text, "--fs", repr(fs), "--column", "az=az")
    check_outcome(outcome, output_format="json")


@pytest.mark.parametrize("fs", [
    1e308,
    1e300, 1e-320])
def test_absurd_sampling_rates_are_one_line(tmp_path, fs):
    text = "az\n" + "\n".join(f"{a:.9g}" for a in signal_m_s2(0)) + "\n"
    check_outcome(evaluate(tmp_path, text, "--fs", repr(fs), "--column", "az=az"),
                  output_format="json")


OFFSETS = [9.80665, -9.81, 0.5, 2e-3, 100.0]
"""DC offsets: gravity either way up, a sensor bias, an unzeroed channel [m s⁻²]."""


@settings(max_examples=budget(8))
@given(offset=st.sampled_from(OFFSETS), seed=st.integers(0, 3))
@example(offset=9.80665, seed=0)
def test_an_offset_does_not_change_the_result(tmp_path, offset, seed):
    az = signal_m_s2(seed)
    plain = evaluate(tmp_path, record_text(az), "--column", "az=az", name="plain.csv")
    shifted = evaluate(tmp_path, record_text(az + offset), "--column", "az=az",
                       name="shifted.csv")
    check_outcome(plain, output_format="json")
    check_outcome(shifted, output_format="json")
    a, b = measures(plain), measures(shifted)
    for key in ("n_mvz", "a_zp95_m_s2", "wz", "a_w_iso2631_m_s2"):
        if key in a:
            assert math.isclose(b[key], a[key], rel_tol=0.02, abs_tol=1e-4), (
                f"{key}: {b[key]!r} with an offset of {offset} m/s², {a[key]!r} without")


def test_a_constant_record_gives_no_vibration(tmp_path):
    outcome = evaluate(tmp_path, record_text(np.full(1000, 9.81)), "--column", "az=az")
    check_outcome(outcome, output_format="json")
    values = measures(outcome)
    assert outcome.status == 2 or values.get("a_w_iso2631_m_s2", 0.0) < 1e-3, values


UNIT_HEADERS = {"az [g]": 9.80665, "az [m/s^2]": 1.0, "az [m/s²]": 1.0, "az [mm/s^2]": 1e-3,
                "az (g)": 9.80665, "az_g": 9.80665, "az [furlong]": None}
"""A vertical column named with its unit, and the factor to m s⁻² (None: not an acceleration)."""


@settings(max_examples=budget(8))
@given(header=st.sampled_from(sorted(UNIT_HEADERS)))
@example(header="az [g]")
def test_a_unit_in_a_header_is_honoured_or_refused(tmp_path, header):
    factor = UNIT_HEADERS[header]
    az = signal_m_s2(1) / 9.80665  # a plausible record in g
    outcome = evaluate(tmp_path, record_text(az, header=f"time_s,{header}"), "--column",
                       f"az={header}", name="units.csv")
    check_outcome(outcome, output_format="json")
    if outcome.status != 0:
        return
    assert factor is not None, f"{header!r}: not an acceleration unit, yet read"
    reference = evaluate(tmp_path, record_text(az * factor), "--column", "az=az",
                         name="si.csv")
    a, b = measures(outcome), measures(reference)
    assert math.isclose(a["n_mvz"], b["n_mvz"], rel_tol=1e-6), (header, a, b)


def test_an_unused_text_column_is_ignored(tmp_path):
    az = signal_m_s2(2)
    body = "\n".join(f"{k / FS_HZ:.9g},{a:.9g},run-{k % 3}" for k, a in enumerate(az))
    outcome = evaluate(tmp_path, f"time_s,az,note\n{body}\n", "--column", "az=az")
    check_outcome(outcome, output_format="json")
    assert outcome.status == 0, outcome.describe()


def test_a_simulated_record_evaluates_plausibly(tmp_path):
    """The round trip simulate -> evaluate: finite, plausible measures."""
    out = tmp_path / "run.csv"
    check_outcome(run_cli(["simulate", "--speed", "160", "--duration", "10", "--fs", "100",
                           "--seed", "3", "-o", str(out)]), output=out, output_format="csv")
    check_outcome(run_cli(["evaluate", str(out), "--json"]), output_format="json")
