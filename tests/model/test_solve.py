"""The one batched solve over frequency says when it fails or loses accuracy (issue 10)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import AccuracyWarning, ParameterError
from railride.model.solve import CONDITION_WARNING, solve_over_frequency

OMEGA = np.array([0.0, 2 * np.pi, 4 * np.pi])


def test_a_regular_system_is_solved_without_a_word():
    z = np.array([[[2.0, 1.0], [1.0, 3.0]]] * 3)
    g = np.ones((3, 2, 1))
    h = solve_over_frequency(z, g, OMEGA, "test")
    assert_allclose(np.einsum("fij,fjk->fik", z, h), g, rtol=1e-14)


def test_a_singular_system_is_refused_naming_the_frequency():
    z = np.array([np.eye(2)] * 3)
    z[1, 1, 1] = 0.0  # singular at the second frequency, 1 Hz
    with pytest.raises(ParameterError,
                       match=r"test: the equations of motion are singular .* at 1 Hz"):
        solve_over_frequency(z, np.ones((3, 2, 1)), OMEGA, "test")


def test_an_ill_conditioned_system_warns_how_many_digits_may_be_lost():
    z = np.array([np.eye(2)] * 3)
    z[:, 1, 1] = 1.0 / (CONDITION_WARNING * 100)  # condition number 1e14
    with pytest.warns(AccuracyWarning, match=r"condition number 1e\+14: up to 14 of 16"):
        solve_over_frequency(z, np.ones((3, 2, 1)), OMEGA, "test")


def test_an_overflowing_result_is_refused():
    z = np.array([np.eye(2)] * 3) * 1e-300  # well conditioned, but H = 1e600 overflows
    with pytest.raises(ParameterError, match="singular or overflow"):
        solve_over_frequency(z, np.full((3, 2, 1), 1e300), OMEGA, "test")
