"""Fuzz: vehicle files (issue 10) — one clear line, or a vehicle read as the user meant.

Each case is the preset's own file (``railride vehicle --template``) with one value, key
or byte changed the way a user errs; the property of :func:`fuzzing.check_outcome` holds,
and a unit string is refused or read as the value it names, never as another number.
"""

import json
import math

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from fuzz.fuzzing import budget, check_outcome, run_cli, run_isolated
from railride.model.vehicle import preset_text

BASE = preset_text()

# key as in the file, line in the preset, SI value, and unit strings naming that value
QUANTITIES = {
    "carbody.mass": ("mass = 34000.0", 34000.0,
                     ["34000 kg", "34 t", "34e3 kg", "34E+3 kg", "3.4e4", " 34000 kg ",
                      "34000kg", "34000.0 kilogram", "34 Mg"]),
    "carbody.length": ("length = 26.4", 26.4, ["26.4 m", "26400 mm", "2640 cm", "0.0264 km"]),
    "carbody.first_bending_frequency": (
        "first_bending_frequency = 10.0", 10.0,
        ["10 Hz", "0.01 kHz", "600 rpm", "62.83185307179586 rad/s", "10 1/s"]),
    "carbody.first_bending_damping_ratio": ("first_bending_damping_ratio = 0.02", 0.02,
                                            ["0.02", "2e-2", "2 %", "2 percent"]),
    "secondary.vertical_stiffness": ("vertical_stiffness = 0.3e6", 0.3e6,
                                     ["300 kN/m", "0.3 MN/m", "300000 N/m", "300 N/mm"]),
    "primary.vertical_damping": ("vertical_damping = 10e3", 10e3,
                                 ["10 kN*s/m", "10 kN s/m", "10000 N*s/m"]),
}
"""Parameters fuzzed, each with the preset's line, its value and spellings of that value."""


DIMENSIONLESS = ("", "%", "percent")
"""Units a repeated unit keeps dimensionless (``2 % %``: see the test of its own below)."""


def typos(text: str) -> list[str]:
    """Ways a user mistypes the unit string ``text`` (each must be refused or read right).

    Only slips whose meaning is still ``text``'s value: a different valid value (``1e2 %``)
    is not a typo.
    """
    number, _, unit = text.strip().partition(" ")
    return [
        f"{number.replace('.', ',')} {unit}",         # decimal comma
        f"{number},5 {unit}", f"{number}.000,5 {unit}", f"{number}.000.5 {unit}",
        f"{number[:1]} {number[1:]} {unit}",          # thousands separator (space)
        f"{number[:1]},{number[1:]} {unit}",          # thousands separator (comma)
        f"{number} {unit.upper()}", f"{number} {unit.lower()}", f"{number} {unit.title()}",
        f"{number} {unit}, 2", f"{number} {unit}*2", f"2*{number} {unit}",
        f"{number} + 1 {unit}", f"({number}) {unit}",
        f"\u2212{number} {unit}", f"{number}\u00a0{unit}", f"{number}\t{unit}",
        f"{number} furlongs", f"{number} {unit}s", f"{number}e {unit}", f"{number}e+ {unit}",
        *([f"{number} {unit} {unit}"] if unit not in DIMENSIONLESS else []),
        f"{unit} {number}", f"{number}{unit}{number}",
        "", " ", "kg", "nan kg", "inf kg", "-inf", "1e999 kg", "0x10", "1_000",
        "9**9**9 kg", "9^9^9 kg", "1" * 250, f"{number} " + "k" * 300 + "g",
    ]


def vehicle_file(tmp_path, old_line: str, new_line: str, name: str = "car.toml"):
    text = BASE.replace(old_line, new_line, 1)
    assert text != BASE or old_line == new_line
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def read_value(stdout: str, key: str) -> float:
    """The SI value of ``key`` in the output of ``railride vehicle --json``."""
    data = json.loads(stdout)
    section, name = key.split(".")
    if name in data["parameters"].get(section, {}):
        return data["parameters"][section][name]["value"]
    return data["derived"][name]["value"]


def toml_string(text: str) -> str:
    return json.dumps(text, ensure_ascii=False)  # a JSON string is a TOML basic string


quantity = st.sampled_from(sorted(QUANTITIES))


@settings(max_examples=budget(120))
@given(key=quantity, data=st.data())
@example(key="carbody.mass", data=None).via("issue 10: '1,5 t' read as 15 t")
def test_unit_strings_are_refused_or_read_right(tmp_path, key, data):
    """Unit strings: each spelling is read as its value, each typo refused (never misread)."""
    old_line, value, spellings = QUANTITIES[key]
    if data is None:
        text, intended = "1,5 t", 1500.0
    else:
        base = data.draw(st.sampled_from(spellings), label="spelling")
        text = data.draw(st.sampled_from([base, *typos(base)]), label="unit string")
        intended = value
    path = vehicle_file(tmp_path, old_line, f"{old_line.split(' = ')[0]} = {toml_string(text)}")
    outcome = run_cli(["vehicle", "--json", str(path)])
    check_outcome(outcome, output_format="json" if outcome.status == 0 else None)
    if outcome.status == 0:
        got = read_value(outcome.stdout, key)
        assert math.isclose(got, intended, rel_tol=1e-4), (
            f"{key} = {text!r} read as {got!r}, meant {intended!r}\n{outcome.describe()}")


@settings(max_examples=budget(40))
@given(key=quantity, text=st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)),
                                  max_size=40))
def test_any_string_is_refused_or_read(tmp_path, key, text):
    """Arbitrary text as a value: one line, or a vehicle (then it must run)."""
    old_line = QUANTITIES[key][0]
    path = vehicle_file(tmp_path, old_line, f"{old_line.split(' = ')[0]} = {toml_string(text)}")
    outcome = run_cli(["modes", "--json", str(path)])
    check_outcome(outcome, output_format="json")


WRONG_TYPES = ["[1, 2]", "[]", "{a = 1}", "{}", "true", "false", "1979-05-27",
               "1979-05-27T07:32:00Z", "07:32:00", '"""34000"""', "'34000 kg'", "9" * 309,
               "-" + "9" * 400, "0x7fffffffffffffff", "0o777", "0b1", "+inf", "-nan",
               "[[1], [2]]", '["34000 kg"]', "[" * 30 + "]" * 30]
"""TOML values of the wrong type (a string ``'34000 kg'`` is a literal string, valid)."""


@settings(max_examples=budget(40))
@given(key=quantity, value=st.sampled_from(WRONG_TYPES))
def test_wrong_toml_types_are_one_line(tmp_path, key, value):
    """Arrays, tables, booleans, dates, huge integers, nesting: refused in one line."""
    old_line = QUANTITIES[key][0]
    path = vehicle_file(tmp_path, old_line, f"{old_line.split(' = ')[0]} = {value}")
    check_outcome(run_cli(["modes", "--json", str(path)]), output_format="json")


@pytest.mark.parametrize("depth", [1000, 5000])
def test_deeply_nested_arrays_are_one_line(tmp_path, depth):
    path = vehicle_file(tmp_path, "mass = 34000.0", "mass = " + "[" * depth + "]" * depth)
    check_outcome(run_cli(["modes", str(path)]))


EXTREMES = [0.0, -0.0, -1.0, 5e-324, 1e-320, 1e-300, 1e-12, 1e-9, 1e6, 1e9, 1e15, 1e25, 1e100,
            1e300, 1.7976931348623157e308, math.nan, math.inf, -math.inf]
"""Magnitudes a vehicle value may be given (from the issue's campaign)."""

KEYS_AND_LINES = [
    ("mass", "mass = 34000.0"), ("pitch_inertia", "pitch_inertia = 1.97e6"),
    ("length", "length = 26.4"), ("bogie_semi_spacing", "bogie_semi_spacing = 9.5"),
    ("first_bending_frequency", "first_bending_frequency = 10.0"),
    ("first_bending_damping_ratio", "first_bending_damping_ratio = 0.02"),
    ("mass", "mass = 3200.0"), ("pitch_inertia", "pitch_inertia = 2500.0"),
    ("semi_wheelbase", "semi_wheelbase = 1.28"),
    ("vertical_stiffness", "vertical_stiffness = 0.3e6"),
    ("vertical_damping", "vertical_damping = 15e3"),
    ("longitudinal_stiffness", "longitudinal_stiffness = 5e6"),
    ("longitudinal_damping", "longitudinal_damping = 20e3"),
    ("link_height_carbody", "link_height_carbody = 1.3"),
    ("link_height_bogie", "link_height_bogie = 0.2"),
    ("vertical_stiffness", "vertical_stiffness = 1.0e6"),
    ("vertical_damping", "vertical_damping = 10e3"),
]
"""Every line of the preset's file that holds a number."""


def toml_float(value: float) -> str:
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return repr(value)


@settings(max_examples=budget(60))
@given(line=st.sampled_from(KEYS_AND_LINES), value=st.sampled_from(EXTREMES),
       scale=st.sampled_from([1.0, 0.5, 3.0]))
@example(line=("mass", "mass = 34000.0"), value=1e-300, scale=1.0)
@example(line=("mass", "mass = 34000.0"), value=5e-324, scale=1.0)
def test_extreme_values_are_refused_or_give_plausible_comfort(tmp_path, line, value, scale):
    """Extreme magnitudes of any value: refused (or warned), never implausible comfort."""
    key, old_line = line
    path = vehicle_file(tmp_path, old_line, f"{key} = {toml_float(value * scale)}")
    for args in (["modes", "--json"], ["comfort", "--speed", "120", "--json", "--rtol", "1e-3"]):
        outcome = run_cli([*args, str(path)])
        check_outcome(outcome, output_format="json")
        if outcome.status == 2:
            break




@pytest.mark.parametrize("changes", [
    pytest.param({"length = 26.4": "length = 1e15"}, id="length-1e15"),
    pytest.param({"semi_wheelbase = 1.28": "semi_wheelbase = 1e-9"},
                 id="wheelbase-1e-9"),
    pytest.param({"bogie_semi_spacing = 9.5": "bogie_semi_spacing = 13.0"},
                 id="axles-beyond-ends"),
    pytest.param({"semi_wheelbase = 1.28": "semi_wheelbase = 9.5"}, id="axles-at-centre"),
    pytest.param({"link_height_carbody = 1.3": "link_height_carbody = 1e6"},
                 id="link-1e6"),
    pytest.param({"first_bending_damping_ratio = 0.02": "first_bending_damping_ratio = 1.5"},
                 id="damping-1.5"),
])
def test_implausible_vehicles_are_refused_or_warned(tmp_path, changes):
    """Each vehicle no rail vehicle could be: exit 2, or exit 0 with a warning."""
    text = BASE
    for old, new in changes.items():
        text = text.replace(old, new, 1)
    path = tmp_path / "car.toml"
    path.write_text(text)
    outcome = run_cli(["modes", "--json", str(path)])
    check_outcome(outcome, output_format="json")
    assert outcome.status == 2 or "railride: warning:" in outcome.stderr, outcome.describe()


@settings(max_examples=budget(30))
@given(edit=st.sampled_from(["unknown", "missing", "duplicate", "section", "both", "neither"]),
       line=st.sampled_from(KEYS_AND_LINES))
def test_unknown_missing_and_repeated_keys_are_one_line(tmp_path, edit, line):
    """Unknown, missing or repeated keys, unknown sections, both/neither of an "or" pair."""
    key, old_line = line
    new_line = {
        "unknown": f"{old_line}\n{key}_typo = 1.0",
        "missing": "",
        "duplicate": f"{old_line}\n{old_line}",
        "section": f"{old_line}\n[wheelset]\nmass = 1500.0",
        "both": f"{old_line}\nbending_stiffness = 1e9" if key == "first_bending_frequency"
        else f"{old_line}\nbending_damping = 1e7",
        "neither": "",
    }[edit]
    if edit == "neither":
        path = vehicle_file(tmp_path, "first_bending_frequency = 10.0", "")
    else:
        path = vehicle_file(tmp_path, old_line, new_line)
    outcome = run_cli(["modes", "--json", str(path)])
    check_outcome(outcome)
    assert outcome.status == 2, outcome.describe()


@pytest.mark.parametrize("content", [b"", b"\x00\x01\x02", b"\xff\xfe" + "mass".encode("utf-16"),
                                     b"name = ", b"[carbody", b"name = 'x'\n[carbody]\n",
                                     "name = \"caf\u00e9\"\n".encode("latin-1")])
def test_broken_files_are_one_line(tmp_path, content):
    path = tmp_path / "car.toml"
    path.write_bytes(content)
    outcome = run_cli(["modes", str(path)])
    check_outcome(outcome)
    assert outcome.status == 2, outcome.describe()


def test_a_utf8_bom_is_read(tmp_path):
    path = tmp_path / "car.toml"
    path.write_bytes(b"\xef\xbb\xbf" + BASE.encode())
    outcome = run_cli(["vehicle", "--json", str(path)])
    check_outcome(outcome, output_format="json")
    assert outcome.status == 0, outcome.describe()


@pytest.mark.parametrize("text", ["2 % %", "2 percent percent", "2 % percent"])
def test_a_repeated_dimensionless_unit_is_refused_or_read_right(tmp_path, text):
    path = vehicle_file(tmp_path, "first_bending_damping_ratio = 0.02",
                        f"first_bending_damping_ratio = {toml_string(text)}")
    outcome = run_cli(["vehicle", "--json", str(path)])
    check_outcome(outcome, output_format="json" if outcome.status == 0 else None)
    assert outcome.status == 2 or math.isclose(
        read_value(outcome.stdout, "carbody.first_bending_damping_ratio"), 0.02), \
        outcome.describe()


def test_a_huge_power_is_refused_not_evaluated(tmp_path):
    """``9**9**9 kg`` must be refused at once; run in a subprocess (an int power in C cannot
    be interrupted), killed after 15 s."""
    path = vehicle_file(tmp_path, "mass = 34000.0", 'mass = "9**9**9 kg"')
    outcome = run_isolated(["modes", str(path)])
    check_outcome(outcome)
    assert outcome.status == 2
