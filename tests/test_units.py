"""Strict quantity strings (issue 10: unit strings are no longer evaluated as expressions)."""

import math
import signal
from contextlib import contextmanager

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from railride.errors import ParameterError, VehicleFileError
from railride.model.vehicle import Vehicle, preset_text
from railride.units import MAX_QUANTITY_LENGTH, to_si

FIELD = "carbody.some_field"
DEADLINE_MS = 1000  # per example; the pint registry is built once below, not in a test
to_si(FIELD, "1 kg", "kg")

# (unit as typed, SI unit, factor to SI), factors written out by hand, not taken from pint.
UNITS = [
    ("", "kg", 1.0),
    ("kg", "kg", 1.0),
    ("t", "kg", 1000.0),
    ("g", "kg", 1e-3),
    ("kN/m", "N/m", 1e3),
    ("MN/m", "N/m", 1e6),
    ("N/mm", "N/m", 1e3),
    ("kN*s/m", "N*s/m", 1e3),
    ("kN s/m", "N*s/m", 1e3),
    ("N/(m/s)", "N*s/m", 1.0),
    ("kg*m^2", "kg*m**2", 1.0),
    ("kg m**2", "kg*m**2", 1.0),
    ("t·m²", "kg*m**2", 1000.0),
    ("m s⁻²", "m/s**2", 1.0),
    ("mm", "m", 1e-3),
    ("Hz", "Hz", 1.0),
    ("kHz", "Hz", 1e3),
    ("/minute", "Hz", 1 / 60),
    ("rad/s", "Hz", 1 / (2 * math.pi)),
    ("rpm", "Hz", 1 / 60),
    ("deg/s", "Hz", 1 / 360),
    ("%", "dimensionless", 0.01),
    ("km/h", "m/s", 1 / 3.6),
]


@contextmanager
def time_limit(seconds):
    """Fail instead of hanging: a SIGALRM after ``seconds``."""
    def alarm(signum, frame):  # noqa: ARG001 (signal API)
        raise TimeoutError(f"to_si took more than {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def to_si_or_error(value, si_unit):
    """Return to_si's float, or None after checking its ParameterError names the field."""
    with time_limit(2.0):
        try:
            result = to_si(FIELD, value, si_unit)
        except ParameterError as exc:
            # a helper for property tests, where both outcomes are valid: no pytest.raises
            assert str(exc).startswith(f"{FIELD} = "), str(exc)  # noqa: PT017
            assert ": expected " in str(exc), str(exc)  # noqa: PT017
            return None
    assert isinstance(result, float) and math.isfinite(result)
    return result


numbers = st.one_of(
    st.integers(-10**6, 10**6).map(str),
    st.floats(allow_nan=False, allow_infinity=False, width=64).map(repr),
    st.decimals(allow_nan=False, allow_infinity=False, places=4).map(str),
)


@settings(max_examples=300, deadline=DEADLINE_MS)
@given(number=numbers, unit=st.sampled_from(UNITS), space=st.sampled_from(["", " ", "  "]))
def test_number_with_unit_is_the_number_times_the_factor(number, unit, space):
    typed, si_unit, factor = unit
    text = f"{number}{space if typed else ''}{typed}"
    result = to_si_or_error(text, si_unit)
    expected = float(number) * factor
    if not math.isfinite(expected):
        assert result is None
    else:
        assert result is not None, text
        assert_allclose(result, expected, rtol=1e-12, atol=0.0)


ALPHABET = "0123456789.,eE+-*/^()·²⁻ _'kKgNmMsHzradt%πx;"


@settings(max_examples=500, deadline=DEADLINE_MS)
@given(text=st.text(alphabet=ALPHABET, max_size=40),
       si_unit=st.sampled_from(["kg", "N/m", "Hz", "dimensionless", "kg*m**2"]))
def test_any_string_gives_a_float_or_a_parameter_error(text, si_unit):
    to_si_or_error(text, si_unit)


@settings(max_examples=200, deadline=DEADLINE_MS)
@given(value=st.one_of(st.none(), st.booleans(), st.integers(), st.floats(),
                       st.lists(st.integers(), max_size=3), st.binary(max_size=5),
                       st.text(max_size=300), st.dictionaries(st.text(max_size=2),
                                                              st.integers(), max_size=2)))
def test_any_value_gives_a_float_or_a_parameter_error(value):
    to_si_or_error(value, "N/m")


@pytest.mark.parametrize(("text", "si_unit", "hint"), [
    ("1,5 t", "kg", "did you mean '1.5 t'?"),
    ("0,02", "dimensionless", "did you mean '0.02'?"),
    ("34.000.5 kg", "kg", "without thousands separators"),
    ("300 kN/m, 2", "N/m", "give one value, not a list"),
    ("34 000 kg", "kg", "did you mean '34000 kg'?"),
    ("1,500 kg", "kg", "did you mean '1.500 kg' or '1500 kg'?"),
    ("1'000 kg", "kg", "did you mean '1000 kg'?"),
    ("9**9**9 kg", "kg", "a power (^9) must follow a unit name; arithmetic is not read"),
    ("62.83 rad/s", "N/m", "it has units of rad/s (1 / [time])"),
    ("1 rad", "Hz", "it has units of rad (dimensionless)"),
    ("1 sr", "dimensionless", "with an angle (radian^2)"),
    ("2*3 kg", "kg", "expected a number with an optional unit convertible to kg"),
    ("300 kg", "N/m", "it has units of kg"),
    ("0.02 rad", "dimensionless", "with an angle"),
    ("inf kg", "kg", "expected a finite value in kg"),
    ("nan", "kg", "expected a finite value in kg"),
    ("-Infinity", "kg", "expected a finite value in kg"),
    ("1e999 kg", "kg", "expected a finite value in kg"),
    ("1 (((((m)))))", "m", "more than 4 nested parentheses"),
    ("1 m^123", "m", "more than 2 digits"),
    ("1 kilogrammes", "kg", "'kilogrammes' is not a unit pint knows"),
    ("١٢ kg", "kg", "expected a number with an optional unit convertible to kg"),
    ("three hundred", "N/m", "expected a number with an optional unit convertible to N/m"),
])
def test_refused_strings_name_field_value_and_expectation(text, si_unit, hint):
    with time_limit(2.0), pytest.raises(ParameterError) as info:
        to_si(FIELD, text, si_unit)
    message = str(info.value)
    assert message.startswith(f"{FIELD} = {text!r}: expected "), message
    assert hint in message


def test_length_is_checked_before_parsing():
    text = "1" * (MAX_QUANTITY_LENGTH + 1) + " kg"
    with pytest.raises(ParameterError, match=r"at most 200 characters.*; it has 204"):
        to_si(FIELD, text, "kg")
    with time_limit(1.0), pytest.raises(ParameterError, match="at most 200 characters"):
        to_si(FIELD, "9**" * 100_000 + "9 kg", "kg")


@pytest.mark.parametrize(("value", "hint"), [
    (True, "true/false is not a number"),
    (10**309, "this integer is too large for a floating-point number"),
    (float("nan"), "expected a finite value in kg"),
    (float("-inf"), "expected a finite value in kg"),
    ([1.0], "expected a number in kg or a quantity string"),
    (None, "expected a number in kg or a quantity string"),
])
def test_non_string_values(value, hint):
    with pytest.raises(ParameterError) as info:
        to_si(FIELD, value, "kg")
    assert str(info.value).startswith(f"{FIELD} = ") and hint in str(info.value)


def test_bare_number_is_si():
    assert to_si(FIELD, 34000, "kg") == 34000.0
    assert to_si(FIELD, "34000", "kg") == 34000.0
    assert to_si(FIELD, " 3.4e4 ", "kg") == 34000.0
    assert to_si(FIELD, ".5", "m") == 0.5
    assert to_si(FIELD, "-1.", "m") == -1.0


def test_accepted_forms():
    assert to_si(FIELD, "300 kN/m", "N/m") == pytest.approx(3e5, rel=1e-15)
    assert to_si(FIELD, "15 kN*s/m", "N*s/m") == pytest.approx(1.5e4, rel=1e-15)
    assert to_si(FIELD, "15 N/(m/s)", "N*s/m") == pytest.approx(15.0, rel=1e-15)
    assert to_si(FIELD, "1.97e6 kg*m^2", "kg*m**2") == pytest.approx(1.97e6, rel=1e-15)
    assert to_si(FIELD, "9.81 m s⁻²", "m/s**2") == pytest.approx(9.81, rel=1e-15)
    assert to_si(FIELD, "34 t", "kg") == pytest.approx(34000.0, rel=1e-15)
    assert to_si(FIELD, "2 %", "dimensionless") == pytest.approx(0.02, rel=1e-15)


def test_angular_frequency_is_converted_to_hz():
    # 2π rad per cycle: 62.83 rad/s is 10 Hz to 5 digits, 600 rpm is exactly 10 Hz.
    assert_allclose(to_si(FIELD, "62.83185307179586 rad/s", "Hz"), 10.0, rtol=1e-15)
    assert_allclose(to_si(FIELD, "62.83 rad/s", "Hz"), 62.83 / (2 * math.pi), rtol=1e-15)
    assert_allclose(to_si(FIELD, "600 rpm", "Hz"), 10.0, rtol=1e-15)
    assert_allclose(to_si(FIELD, "600 revolution/minute", "Hz"), 10.0, rtol=1e-15)
    assert_allclose(to_si(FIELD, "10 cycle/s", "Hz"), 10.0, rtol=1e-15)
    assert_allclose(to_si(FIELD, "3600 deg/s", "Hz"), 10.0, rtol=1e-15)
    assert_allclose(to_si(FIELD, "10 Hz", "rad/s"), 20 * math.pi, rtol=1e-15)
    assert_allclose(to_si(FIELD, "600 /minute", "Hz"), 10.0, rtol=1e-15)


def test_angular_units_in_a_vehicle_file_give_the_same_vehicle():
    base = Vehicle.from_mapping(_toml(preset_text()))
    for text in ('"62.83185307179586 rad/s"', '"600 rpm"', '"10 Hz"'):
        data = _toml(preset_text().replace("first_bending_frequency = 10.0",
                                           f"first_bending_frequency = {text}"))
        v = Vehicle.from_mapping(data)
        assert_allclose(v.carbody.first_bending_frequency, 10.0, rtol=1e-14)
        assert_allclose(v.carbody.bending_stiffness, base.carbody.bending_stiffness, rtol=1e-14)


@pytest.mark.parametrize(("line", "message"), [
    ("mass = 34000.0", r"carbody.mass = '1,5 t': expected a number .*did you mean '1.5 t'\?"),
    ("first_bending_damping_ratio = 0.02",
     r"carbody.first_bending_damping_ratio = '0,02': expected a number .*did you mean '0.02'"),
])
def test_vehicle_file_errors_are_one_clear_line(line, message):
    key = line.split(" = ")[0]
    bad = {"mass": '"1,5 t"', "first_bending_damping_ratio": '"0,02"'}[key]
    data = _toml(preset_text().replace(line, f"{key} = {bad}", 1))
    with pytest.raises(VehicleFileError, match=message):
        Vehicle.from_mapping(data, source="car.toml")


def test_huge_toml_integer_is_a_clear_error():
    data = _toml(preset_text().replace("mass = 34000.0", "mass = " + "9" * 309, 1))
    with pytest.raises(VehicleFileError, match=r"carbody.mass = 9{20}.*too large"):
        Vehicle.from_mapping(data, source="car.toml")


def _toml(text):
    import tomllib
    return tomllib.loads(text)
