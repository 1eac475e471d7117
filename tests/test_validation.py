"""The one validation module: its checks and its one message grammar (issue 8, item 2)."""

import re

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from railride import validation as check
from railride.errors import DataFileError, ParameterError
from railride.frequency.geometric_filter import check_frequency, check_speed

# <field> = <value>[ <unit>][ at index <i>]: expected <requirement>[; <hint>]
GRAMMAR = re.compile(r"^(?P<field>[^=]+?) = (?P<value>.+?)(?: at index (?P<index>\(.*?\)|\S+))?"
                     r": expected (?P<expected>.+?)(?:; (?P<hint>.+))?$")


def message(call, *args, **kwargs):
    with pytest.raises(ParameterError) as info:
        call(*args, **kwargs)
    text = str(info.value)
    match = GRAMMAR.match(text)
    assert match is not None, f"not in the grammar: {text!r}"
    return match


@pytest.mark.parametrize(("call", "args", "field", "value", "expected"), [
    (check.positive_finite, ("carbody.mass", -3.0, "kg"), "carbody.mass", "-3.0 kg",
     "a positive, finite value in kg"),
    (check.positive_finite, ("carbody.mass", float("nan"), "kg"), "carbody.mass", "nan kg",
     "a positive, finite value in kg"),
    (check.positive_finite, ("carbody.mass", "34 t", "kg"), "carbody.mass", "'34 t'",
     "a positive, finite value in kg"),
    (check.positive_finite, ("x", True, "m"), "x", "True", "a positive, finite value in m"),
    (check.non_negative_finite, ("secondary.vertical_damping", -1, "N*s/m"),
     "secondary.vertical_damping", "-1 N s/m", "a non-negative, finite value in N s/m"),
    (check.finite, ("secondary.link_height_bogie", float("inf"), "m"),
     "secondary.link_height_bogie", "inf m", "a finite value in m"),
    (check.finite, ("ratio", 10**400, None), "ratio", None,
     "a finite value of magnitude below 1.8e308"),
    (check.number, ("n", "3", "s"), "n", "'3'", "a number in s"),
    (check.in_range, ("rtol", 2.0, None, 0.0, 1.0), "rtol", "2.0", "a finite value in [0, 1]"),
    (check.in_range, ("f", 0.0, "Hz", 0.0, 80.0), None, None, None),
    (check.integer, ("n", 1.5), "n", "1.5", "an integer"),
    (check.integer, ("n", 0), None, None, None),
    (check.boolean, ("extrapolate", 1), "extrapolate", "1", "True or False"),
    (check.one_of, ("sidedness", "single", ("one-sided", "two-sided")), "sidedness",
     "'single'", "one of 'one-sided', 'two-sided'"),
    (check.instance_of, ("spectrum", "fra-1", dict, "a dict"), "spectrum", "'fra-1'",
     "a dict"),
    (check.speed_m_s, ("speed_m_s", [1.0, 2.0]), "speed_m_s", "[1.0, 2.0]", "one speed in m/s"),
])
def test_each_check_speaks_the_grammar(call, args, field, value, expected):
    if field is None:  # accepted input: the value comes back
        call(*args)
        return
    match = message(call, *args)
    assert match["field"] == field
    if value is not None:
        assert match["value"] == value
    assert match["expected"] == expected


def test_open_interval_bounds_are_shown():
    match = message(check.in_range, "f", 0.0, "Hz", 0.0, 80.0, low_closed=False)
    assert match["expected"] == "a finite value in (0, 80] Hz"
    assert check.in_range("f", 80.0, "Hz", 0.0, 80.0) == 80.0
    with pytest.raises(ParameterError):
        check.in_range("f", 80.0, "Hz", 0.0, 80.0, high_closed=False)


def test_arrays_name_the_first_bad_element_and_its_index():
    match = message(check.speeds_m_s, "speed", [10.0, -3.0, 0.0])
    assert (match["field"], match["value"], match["index"]) == ("speed", "-3.0 m/s", "1")
    assert match["expected"] == "a positive, finite speed in m/s"
    match = message(check.speeds_m_s, "speed", [[1.0, 2.0], [3.0, np.nan]])
    assert (match["value"], match["index"]) == ("nan m/s", "(1, 1)")
    match = message(check.speeds_m_s, "speed", -1.0)
    assert (match["value"], match["index"]) == ("-1.0 m/s", None)
    match = message(check.frequencies_hz, "frequency_hz", [0.0, 1.0, 1.0])
    assert (match["value"], match["index"], match["expected"]) == (
        "1.0 Hz", "2", "strictly increasing values")
    assert match["hint"] == "the previous one is 1.0 Hz"
    match = message(check.frequencies_hz, "frequency_hz", [0.0, -1.0])
    assert match["expected"] == "finite values >= 0 Hz"
    match = message(check.frequencies_hz, "frequency_hz", [[1.0]])
    assert match["expected"] == "a non-empty 1-D array of values in Hz"
    assert match["hint"] == "got shape (1, 1)"
    match = message(check.finite_array, "x", [1.0], "m", min_size=2)
    assert match["expected"] == "an array of at least 2 values in m"
    match = message(check.number_array, "lo", [0.0, np.nan], "rad/m", allow_infinite=True)
    assert (match["value"], match["index"]) == ("nan rad/m", "1")
    match = message(check.number_array, "lo", "1, 2", "rad/m")
    assert match["expected"] == "numbers in rad/m"


def test_accepted_values_come_back_in_their_working_form():
    assert check.positive_finite("m", 3, "kg") == 3.0
    assert isinstance(check.positive_finite("m", np.float32(3), "kg"), float)
    assert check.non_negative_finite("c", 0, "N*s/m") == 0.0
    assert check.integer("n", np.int64(4), minimum=1) == 4
    assert check.boolean("b", np.bool_(True)) is True
    assert check.one_of("k", "cos", ("cos", "sin")) == "cos"
    assert check.speed_m_s("v", np.float64(30.0)) == 30.0
    assert_array_equal(check.speeds_m_s("v", [[10.0, 20.0]]), [[10.0, 20.0]])
    assert_array_equal(check.frequencies_hz("f", (0, 1, 2)), [0.0, 1.0, 2.0])
    assert_array_equal(check.number_array("w", [0.0, np.inf], allow_infinite=True),
                       [0.0, np.inf])


def test_the_error_factory_and_its_kinds():
    exc = check.error("t.csv: line 4, column 2 (PSD)", "abc", "a finite number > 0",
                      hint="it is not a number", kind=DataFileError)
    assert isinstance(exc, DataFileError)
    assert str(exc) == ("t.csv: line 4, column 2 (PSD) = 'abc': expected a finite number > 0; "
                        "it is not a number")
    assert str(check.error("carbody.mass", check.MISSING, "a value in kg")) == (
        "carbody.mass = (missing): expected a value in kg")
    long = check.error("name", "x" * 100, "a short name")
    assert str(long).startswith("name = 'xxxx") and "...: expected a short name" in str(long)


def test_unit_labels_are_written_as_the_parser_reads_them():
    assert check.unit_label("kg*m**2") == "kg m^2"
    assert check.unit_label("N*s/m") == "N s/m"
    assert check.unit_label("dimensionless") == ""
    assert check.unit_label("-") == ""
    assert check.unit_label(None) == ""


def test_geometric_filter_checks_are_thin_names():
    assert_array_equal(check_speed([10.0, 20.0]), check.speeds_m_s("speed", [10.0, 20.0]))
    assert_array_equal(check_frequency([0.0, 1.0]), [0.0, 1.0])
    with pytest.raises(ParameterError, match=r"^speed = -1.0 m/s: expected a positive"):
        check_speed(-1.0)
    with pytest.raises(ParameterError, match=r"^f_hz = 2.0 Hz at index 1: expected strictly"):
        check_frequency([3.0, 2.0], "f_hz")
