"""The one parser of speed text (railride.speed_text), its callers' messages and limits."""

from __future__ import annotations

import numpy as np
import pytest

from railride import speed_text
from railride.cli import common
from railride.errors import ParameterError
from railride.study.spec import parse_study


def test_the_three_forms_in_m_s():
    np.testing.assert_array_equal(speed_text.speeds_m_s("72"), [20.0])
    np.testing.assert_array_equal(speed_text.speeds_m_s("36,72"), [10.0, 20.0])
    np.testing.assert_allclose(speed_text.speeds_m_s("36:72:18"), [10.0, 15.0, 20.0],
                               rtol=0, atol=1e-14)


@pytest.mark.parametrize(("text", "reason"), [
    ("80;160", "expected numbers in km/h separated by commas"),
    ("20:300", "expected START:STOP:STEP"),
    ("300:20:10", "expected finite START <= STOP and STEP > 0"),
    ("0,80", "expected a positive number"),
    ("nan", "expected a positive number"),
    ("1_60", "'1_60' in '1_60': expected numbers in km/h"),      # float() reads 160
    ("80,1_60", "'1_60' in '80,1_60': expected numbers in km/h"),
    ("20:3_00:10", "expected START:STOP:STEP"),
    ("١٦٠", "expected numbers in km/h"),                # Arabic-Indic 160
    ("2000", "expected 1 to"),
    ("1:1200:0.1", "gives 11991 speeds: expected at most 10000"),
])
def test_bad_text_is_refused_with_the_reason(text, reason):
    with pytest.raises(speed_text.SpeedTextError, match=reason) as info:
        speed_text.speeds_m_s(text)
    assert reason in info.value.message
    assert isinstance(info.value, ParameterError)


def test_the_cli_limit_is_the_library_limit():
    # written twice so that --help loads no numpy; they must agree
    assert common.MAX_SPEEDS == speed_text.MAX_SPEEDS


def test_cli_and_study_file_give_the_same_speeds_and_reasons(tmp_path):
    assert np.array_equal(common.parse_speeds("60:300:20"),
                          parse_study({"speeds": "60:300:20", "parameter": [
                              {"name": "secondary.vertical_stiffness",
                               "values": ["300 kN/m"]}]}, base_dir=tmp_path).speeds_m_s)
    import click

    with pytest.raises(click.BadParameter, match="gives 11991 speeds") as cli:
        common.parse_speeds("1:1200:0.1")
    assert cli.value.param_hint == "'--speed'"
    with pytest.raises(ParameterError, match=r"speeds = .*gives 11991 speeds"):
        parse_study({"speeds": "1:1200:0.1", "parameter": [
            {"name": "secondary.vertical_stiffness", "values": ["300 kN/m"]}]},
            base_dir=tmp_path)
