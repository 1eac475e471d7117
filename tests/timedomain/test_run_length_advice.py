"""The advice of a run too long for memory (found by hand-fuzzing ``railride simulate``).

``--fs 1e6`` (or 1e300) gave "split the record into runs of at most 0 s": the run-in alone
exceeds :data:`railride.timedomain.simulate.MAX_SAMPLES` (4e6 steps) at that rate. The
advice is now the rate below which the run-in fits, 4e6 / run-in.
"""

from __future__ import annotations

import pytest

from railride.cli import main
from railride.errors import ParameterError
from railride.timedomain.simulate import check_samples


def test_a_run_in_too_long_for_the_rate_asks_for_a_lower_rate():
    # 4e6 steps / 27.13 s = 147438.26 Hz
    with pytest.raises(ParameterError) as info:
        check_samples(5.0, 27.13, 1e6)
    message = str(info.value)
    assert message.endswith("the run-in alone is too long: lower fs_hz below 147438 Hz")
    assert "runs of at most" not in message


def test_a_long_record_still_asks_for_shorter_runs():
    # 4e6 steps / 200 Hz - 27.13 s = 19972.87 s
    with pytest.raises(ParameterError, match=r"split the record into runs of at most "
                                             r"19972\.9 s with different seeds"):
        check_samples(1e5, 27.13, 200.0)


def test_the_command_line_gives_the_rate(capsys):
    status = main(["simulate", "--speed", "160", "--duration", "5", "--fs", "1e300", "-o", "-"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1
    assert "the run-in alone is too long: lower fs_hz below " in err[0]
