"""carbody.bending_modes has an upper bound (found by hand-fuzzing ``railride sweep``).

``--parameter carbody.bending_modes --values 1e300`` escaped main() with an OverflowError
(``range(2, 10**300 + 2)``), ``--values 100`` ran for minutes; a vehicle file with
``bending_modes = 100`` did the same. Both are now refused with one line naming the value.
"""

from __future__ import annotations

import dataclasses
import tomllib

import pytest

from railride.cli import main
from railride.errors import ParameterError, VehicleFileError
from railride.model.components import MAX_BENDING_MODES
from railride.model.vehicle import Vehicle, preset, preset_text


def test_the_largest_count_is_accepted_and_one_more_refused():
    assert dataclasses.replace(preset(), bending_modes=MAX_BENDING_MODES).bending_modes == 50
    for count in (MAX_BENDING_MODES + 1, 10**300):
        with pytest.raises(ParameterError, match=r"^bending_modes = \d+.*: expected an "
                                                 r"integer from 1 to 50"):
            dataclasses.replace(preset(), bending_modes=count)


def test_a_vehicle_file_with_too_many_modes_is_refused():
    data = tomllib.loads(preset_text())
    data["carbody"]["bending_modes"] = 100
    with pytest.raises(VehicleFileError, match=r"carbody\.bending_modes = 100: expected an "
                                               r"integer from 1 to 50"):
        Vehicle.from_mapping(data)


@pytest.mark.parametrize("value", ["1e300", "100"])
def test_sweep_over_a_huge_count_is_one_line(capsys, tmp_path, value):
    out = tmp_path / "sweep.csv"
    status = main(["sweep", "--parameter", "carbody.bending_modes", "--values", value,
                   "--speed", "160", "-o", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1 and not out.exists()
    assert err[0].startswith("railride: error: bending_modes = ")
    assert "expected an integer from 1 to 50" in err[0]
