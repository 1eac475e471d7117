"""Fuzz: command-line values (issue 10) — one clear line, or finite and plausible output.

Speeds in every form (one value, lists, ranges, typos), the frequency grid (--fmin,
--fmax, --n), the band of the comfort estimate, the time-domain run (--duration, --fs,
--length), sweep value lists and track names. Work is kept small (--n ≤ 50, runs of a
few seconds) so that each case takes milliseconds when the input is refused or sound.
"""

import math

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from fuzz.fuzzing import budget, check_outcome, run_cli

FINITE_SPEEDS = st.floats(min_value=1.0, max_value=400.0, allow_nan=False)


def spellings(value: float) -> list[str]:
    """Ways a user writes (or mistypes) one speed [km/h]."""
    text = f"{value:g}"
    return [text, f"{value:.3f}", f"{value:e}", f" {text} ", f"{text}km/h", f"{text} km/h",
            f"{text},", f",{text}", f"{text},,{text}", f"{text}:{text}", f"{text}::1",
            text.replace(".", ","), f"\u2212{text}", f"+{text}", f"{text}e", f"0x{int(value)}",
            f"{text};{text}", f"{text} {text}", f"{text}:{value + 50:g}:10",
            f"{value + 50:g}:{text}:10", f"{text}:{value + 50:g}:0", f"{text}:{value + 50:g}:-5",
            f"{text}:{value + 50:g}", f"{text}:{value + 50:g}:10:1", "", " ", "nan", "inf",
            "-inf", "0", "-0", f"-{text}", "1_000", "١٦٠", "１６０", "1" * 400]


@settings(max_examples=budget(50))
@given(value=FINITE_SPEEDS, data=st.data())
def test_speed_syntax_is_one_line_or_a_table(value, data):
    """Every spelling of --speed: refused in one line, or a finite response table."""
    text = data.draw(st.sampled_from(spellings(value)), label="--speed")
    outcome = run_cli(["frf", "--speed", text, "--n", "3", "-o", "-"])
    check_outcome(outcome, output_format="csv")


@settings(max_examples=budget(8))
@given(value=FINITE_SPEEDS, data=st.data())
def test_single_speed_commands_refuse_lists(value, data):
    """psd and simulate run at one speed: lists and ranges are refused in one line."""
    text = data.draw(st.sampled_from([f"{value:g},{value + 10:g}",
                                      f"{value:g}:{value + 30:g}:10"]), label="--speed")
    command = data.draw(st.sampled_from([["psd", "--n", "3", "-o", "-"],
                                         ["simulate", "--duration", "0.1", "-o", "-"]]))
    outcome = run_cli([command[0], "--speed", text, *command[1:]])
    check_outcome(outcome)
    assert outcome.status == 2, outcome.describe()


@settings(max_examples=budget(10))
@given(speed=st.sampled_from(["5000", "1e4", "1e6", "1e308", "1e-320", "1e-300", "1e-9"]))
@example(speed="5000")
def test_implausible_speeds_are_refused_or_warned(speed):
    outcome = run_cli(["comfort", "--speed", speed, "--json", "--rtol", "1e-3"])
    check_outcome(outcome, output_format="json")
    assert outcome.status == 2 or "railride: warning:" in outcome.stderr, outcome.describe()


BAND_EDGES = st.one_of(st.floats(min_value=0.0, max_value=100.0),
                       st.sampled_from([-1.0, -0.0, math.nan, math.inf, -math.inf]))


@settings(max_examples=budget(40))
@given(fmin=BAND_EDGES, fmax=BAND_EDGES, n=st.integers(min_value=-3, max_value=50),
       command=st.sampled_from(["frf", "psd"]))
def test_frequency_grid_is_one_line_or_a_finite_table(fmin, fmax, n, command):
    """--fmin, --fmax, --n of a written table (within 100 Hz): one line or finite CSV."""
    outcome = run_cli([command, "--speed", "120", "--fmin", repr(fmin), "--fmax", repr(fmax),
                       "--n", str(n), "-o", "-"])
    check_outcome(outcome, output_format="csv")


@settings(max_examples=budget(10))
@given(fmax=st.sampled_from([1e300, 1e200, 1e155, 1e308]),
       command=st.sampled_from(["frf", "psd"]))
@example(fmax=1e300, command="frf")
def test_extreme_frequencies_write_nothing_non_finite(fmax, command):
    outcome = run_cli([command, "--speed", "120", "--fmax", repr(fmax), "--n", "3", "-o", "-"])
    check_outcome(outcome, output_format="csv")


@pytest.mark.parametrize("args", [
    ["frf", "--speed", "100", "--n", "1000000000", "-o", "-"],
    ["psd", "--speed", "100", "--n", "1000000000", "-o", "-"],
    ["simulate", "--speed", "100", "--duration", "1", "--fs", "1e9", "-o", "-"],
    ["simulate", "--speed", "100", "--length", "1e300", "-o", "-"],
], ids=["frf-n-1e9", "psd-n-1e9", "simulate-fs-1e9", "simulate-length-1e300"])
def test_unbounded_work_is_refused_up_front(args):
    check_outcome(run_cli(args, timeout_s=10), output_format="csv")


@settings(max_examples=budget(8))
@given(fmin=st.floats(min_value=0.0, max_value=5.0), width=st.floats(min_value=3.0,
                                                                        max_value=80.0),
       speed=st.floats(min_value=20.0, max_value=300.0))
def test_comfort_on_wide_bands_is_plausible(fmin, width, speed):
    """Bands at least 3 Hz wide: finite, plausible comfort (the paper's band is 0-20 Hz)."""
    outcome = run_cli(["comfort", "--speed", f"{speed:.6g}", "--fmin", f"{fmin:.6g}",
                       "--fmax", f"{fmin + width:.6g}", "--json", "--rtol", "1e-3"])
    check_outcome(outcome, output_format="json")


@settings(max_examples=budget(15))
@given(fmax=st.floats(min_value=2.0, max_value=20.0),
       width=st.sampled_from([1e-2, 1e-3, 1e-5, 1e-7]))
@example(fmax=20.0, width=1e-2)
def test_comfort_on_narrow_bands_is_right_or_refused(fmax, width):
    outcome = run_cli(["comfort", "--speed", "160", "--fmin", f"{fmax - width:.12g}",
                       "--fmax", f"{fmax:.12g}", "--json"])
    check_outcome(outcome, output_format="json")
    text = run_cli(["comfort", "--speed", "160", "--fmin", f"{fmax - width:.12g}",
                    "--fmax", f"{fmax:.12g}"])
    check_outcome(text)


@settings(max_examples=budget(25))
@given(duration=st.one_of(st.floats(min_value=0.01, max_value=2.0),
                          st.sampled_from([0.0, -1.0, math.nan, math.inf])),
       fs=st.one_of(st.floats(min_value=20.0, max_value=400.0),
                    st.sampled_from([0.0, -200.0, math.nan, math.inf, 1.0])),
       by_length=st.booleans())
def test_simulate_run_is_one_line_or_a_plausible_record(duration, fs, by_length):
    """--duration or --length (a few seconds' run) and --fs: one line or a finite record."""
    run = ["--length", repr(duration * 30.0)] if by_length else ["--duration", repr(duration)]
    outcome = run_cli(["simulate", "--speed", "108", *run, "--fs", repr(fs), "--seed", "1",
                       "--wavelengths", "1:60", "-o", "-"])
    check_outcome(outcome, output_format="csv")


SWEEP_PARAMETERS = {
    "carbody.mass": ["30000", "30 t", "40000 kg", "3e4"],
    "secondary.vertical_stiffness": ["300 kN/m", "2e5", "0.4 MN/m"],
    "carbody.first_bending_frequency": ["8 Hz", "12", "600 rpm"],
}


@settings(max_examples=budget(8))
@given(parameter=st.sampled_from(sorted(SWEEP_PARAMETERS)), data=st.data())
def test_sweep_value_lists_are_one_line_or_plausible(parameter, data):
    """--values lists: valid values, separators and typos; one line or a plausible CSV."""
    good = SWEEP_PARAMETERS[parameter]
    items = data.draw(st.lists(st.sampled_from(good), min_size=1, max_size=2), label="values")
    joiner = data.draw(st.sampled_from([",", ", ", ";", " ", ",,"]), label="separator")
    text = joiner.join(items)
    if data.draw(st.booleans(), label="typo"):
        text = data.draw(st.sampled_from([text + ",", "," + text, text.replace(" ", ""),
                                          text.replace(".", ","), text + " x", "9**9**9",
                                          "1" * 300, "", "nan", "inf"]), label="typo form")
    outcome = run_cli(["sweep", "--parameter", parameter, "--values", text, "--speed", "150",
                       "--rtol", "1e-3", "-o", "-"])
    check_outcome(outcome, output_format="csv")


@pytest.mark.parametrize("values", ["1e-300", "1e-300,34000", "1e15"])
def test_sweep_of_implausible_values_is_refused_or_warned(values):
    outcome = run_cli(["sweep", "--parameter", "carbody.mass", "--values", values,
                       "--speed", "150", "--rtol", "1e-3", "-o", "-"])
    check_outcome(outcome, output_format="csv")
    assert outcome.status == 2 or "railride: warning:" in outcome.stderr, outcome.describe()


@settings(max_examples=budget(8))
@given(name=st.sampled_from(["ore-b176-high", "ore-b176-low", "fra-6", "fra-5"]),
       typo=st.sampled_from(["swap", "upper", "drop", "space", "none", "suffix"]))
def test_track_names_with_typos_are_one_line(name, typo):
    """--track: a typo of a known name is refused in one line (the name alone runs)."""
    wrong = {"swap": name[:-2] + name[-1] + name[-2], "upper": name.upper(), "drop": name[:-1],
             "space": f" {name}", "none": name, "suffix": name + ".csv"}[typo]
    outcome = run_cli(["comfort", "--speed", "120", "--track", wrong, "--json",
                       "--rtol", "1e-3"])
    check_outcome(outcome, output_format="json")
