"""Sampling the exact estimate over speed (railride.comfort.p95_over_speed), on known curves.

The "exact estimate" here is a closed-form function, so the interpolation error is known
everywhere: the pipeline-level accuracy is in tests/pipeline/test_ride_p95_fast.py.
"""

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from railride.comfort.p95_over_speed import (
    P95_RTOL,
    corrected_proxy,
    max_inverse_speed_step,
)
from railride.errors import ParameterError

X = np.linspace(0.0, 1.0, 801)
PROXY = np.stack([2.0 + X, 1.0 + X**2], axis=1)


def _exact_of(correction):
    truth = correction[:, None] * PROXY
    calls = []

    def exact_at(i, j):
        calls.append(i.size)
        return truth[i, j]

    return truth, exact_at, calls


def test_smooth_correction_is_interpolated_within_the_tolerance_with_few_samples():
    truth, exact_at, calls = _exact_of(1.0 + 0.01 * np.sin(9.0 * X))
    out = corrected_proxy(X, PROXY, exact_at)
    err = np.abs(out.values / truth - 1.0)
    assert err.max() <= P95_RTOL
    assert out.n_exact == sum(calls) == out.exact.sum()
    assert out.n_exact < 0.1 * truth.size            # the point of the method
    assert_array_equal(out.values[out.exact], truth[out.exact])   # sampled = exact
    assert np.all(out.error_estimate <= P95_RTOL)


def test_a_jump_falls_back_to_the_exact_value_around_it():
    # a correction that no spline resolves: the refinement ends with every speed next to
    # the jump computed exactly, and the ringing of the spline elsewhere stays below rtol
    truth, exact_at, _ = _exact_of(1.0 + 0.01 * (X > 0.5003))
    out = corrected_proxy(X, PROXY, exact_at)
    jump = int(np.searchsorted(X, 0.5003))
    assert np.all(out.exact[jump - 1 : jump + 1])
    assert np.abs(out.values / truth - 1.0).max() <= P95_RTOL


def test_the_step_bound_places_the_first_nodes():
    truth, exact_at, _ = _exact_of(np.ones(X.size))
    out = corrected_proxy(X, PROXY, exact_at, max_step=0.01)
    nodes = X[out.exact[:, 0]]
    assert np.diff(nodes).max() <= 0.01 + 1e-12
    assert_array_equal(out.values, truth)


def test_step_from_the_geometric_filter_period():
    # one period of the phase 2πf·2(a+b)/v per Δ(1/v) = 1/(2(a+b)f), NODES_PER_PERIOD nodes
    assert max_inverse_speed_step(10.0, 5.0, nodes_per_period=2.0) == pytest.approx(1 / 200)
    assert max_inverse_speed_step(10.0, 0.0) == np.inf


def test_zero_proxy_and_zero_exact_give_zero():
    proxy = np.zeros((50, 1))
    out = corrected_proxy(np.arange(50.0), proxy, lambda i, _j: np.zeros(i.size))
    assert_array_equal(out.values, 0.0)


@pytest.mark.parametrize(("x", "proxy", "match"), [
    (np.array([0.0, 1.0, 1.0]), np.ones((3, 1)), "x = "),
    (np.array([0.0, 1.0, 2.0]), -np.ones((3, 1)), "shape of proxy"),
    (np.array([0.0, 1.0, 2.0]), np.ones((2, 1)), "shape of proxy"),
])
def test_bad_input_is_refused(x, proxy, match):
    with pytest.raises(ParameterError, match=match):
        corrected_proxy(x, proxy, lambda i, _j: np.ones(i.size))


def test_a_midpoint_that_fits_by_chance_is_confirmed_by_its_halves():
    # c = 1 + 0.01 sin(2πx/16) on 17 points: the line through the ends predicts the
    # midpoint exactly, so one check accepts three nodes and misses the quarter points by
    # 1 %; with confirm_wider_than the halves are checked too and the curve is resolved
    x = np.arange(17.0)
    proxy = np.ones((17, 1))
    truth = (1.0 + 0.01 * np.sin(2.0 * np.pi * x / 16.0))[:, None]
    first = np.zeros((17, 1), dtype=bool)
    first[[0, -1]] = True

    def exact_at(i, j):
        return truth[i, j]

    once = corrected_proxy(x, proxy, exact_at, first=first)
    assert once.n_exact == 3
    assert np.abs(once.values / truth - 1.0).max() > 0.009
    confirmed = corrected_proxy(x, proxy, exact_at, first=first, confirm_wider_than=8)
    assert confirmed.n_exact > 3
    assert np.abs(confirmed.values / truth - 1.0).max() <= P95_RTOL
