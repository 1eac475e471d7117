import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import ParameterError
from railride.pipeline.ride import ride_comfort
from railride.pipeline.sweep import parameter_sweep


def test_parameter_sweep_equals_separate_runs(coach):
    speeds = np.array([100.0, 200.0]) / 3.6
    sweep = parameter_sweep(coach, "secondary__vertical_damping", [10e3, 30e3], speeds,
                            measures=["a_rms", "n_mv"])
    n_mv = sweep.stack("n_mv")
    assert n_mv.shape == (2, 2, 3)
    one = ride_comfort(coach.replace(secondary__vertical_damping=30e3), speeds,
                       measures=["a_rms", "n_mv"])
    assert_allclose(n_mv[1], one.n_mv, rtol=1e-12)
    assert not np.allclose(n_mv[0], n_mv[1], rtol=1e-3)  # the parameter matters


def test_parameter_sweep_validates_every_value_first(coach):
    with pytest.raises(ParameterError, match=r"secondary\.vertical_damping = -1\.0"):
        parameter_sweep(coach, "secondary__vertical_damping", [1e4, -1.0], [30.0])
    with pytest.raises(ParameterError, match="unknown vehicle parameter"):
        parameter_sweep(coach, "secondary__damping", [1e4], [30.0])
