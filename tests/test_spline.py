"""railride.spline.NotAKnotSpline against scipy.interpolate.CubicSpline (the reference).

Also: a cubic reproduced exactly (de Boor, ch. IV), the nodes interpolated, the dense and
the banded slope solve (beyond DENSE_SOLVE_NODES) agreeing with scipy alike.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.interpolate import CubicSpline

from railride.spline import DENSE_SOLVE_NODES, NotAKnotSpline, cubic_spline_at


@pytest.mark.parametrize("n", [2, 3, 4, 5, 9, 40, DENSE_SOLVE_NODES, DENSE_SOLVE_NODES + 1,
                               3000])
def test_equals_scipy_cubic_spline_not_a_knot(n: int) -> None:
    rng = np.random.default_rng(n)
    x = np.sort(rng.uniform(-3.0, 5.0, n))
    y = rng.normal(size=(n, 7))
    at = np.concatenate([x, rng.uniform(x[0], x[-1], 200)])
    reference = CubicSpline(x, y, axis=0)
    ours = NotAKnotSpline(x, y)
    got = ours(at)
    assert got.shape == reference(at).shape
    assert_allclose(got, reference(at), rtol=1e-12, atol=1e-12 * np.abs(y).max())
    slope = reference(at, 1)
    assert_allclose(ours(at, 1), slope, rtol=1e-12, atol=1e-12 * np.abs(slope).max())
    # beyond the nodes the end cubics extend, as CubicSpline's (relative to their values:
    # a cubic of intervals down to 1e-6 grows large half a unit outside)
    outside = np.array([x[0] - 0.5, x[-1] + 0.5])
    for nu in (0, 1):
        want = reference(outside, nu)
        assert_allclose(ours(outside, nu), want, rtol=1e-9, atol=1e-12 * np.abs(want).max())
    # one curve: a 1-D y gives a 1-D result, the same curve (the 3 x 3 solve of one
    # right-hand side rounds differently from that of seven)
    assert_allclose(cubic_spline_at(x, y[:, 0], at), got[:, 0], rtol=1e-13,
                    atol=1e-13 * np.abs(y).max())
    assert_allclose(cubic_spline_at(x, y, at), got, rtol=0, atol=0)


def test_reproduces_a_cubic_exactly_and_interpolates_the_nodes() -> None:
    # the not-a-knot spline through samples of a cubic is that cubic (de Boor, ch. IV)
    x = np.array([0.0, 0.3, 1.1, 1.7, 2.0, 3.5])
    cubic = 0.4 * x**3 - 1.2 * x**2 + 0.7 * x - 2.0
    at = np.linspace(0.0, 3.5, 101)
    spline = NotAKnotSpline(x, cubic)
    assert_allclose(spline(at), 0.4 * at**3 - 1.2 * at**2 + 0.7 * at - 2.0,
                    rtol=1e-12, atol=1e-12)
    assert_allclose(spline(at, 1), 1.2 * at**2 - 2.4 * at + 0.7, rtol=1e-12, atol=1e-12)
    y = np.cos(x)
    assert_allclose(cubic_spline_at(x, y, x), y, rtol=1e-13, atol=1e-15)


def test_a_cubic_on_many_nodes_by_the_banded_solve() -> None:
    x = np.linspace(0.0, 50.0, 4 * DENSE_SOLVE_NODES)
    spline = NotAKnotSpline(x, 0.01 * x**3 - x)
    at = np.array([0.1, 17.3, 49.9])
    assert_allclose(spline(at), 0.01 * at**3 - at, rtol=1e-11, atol=1e-11)
    assert_allclose(spline(at, 1), 0.03 * at**2 - 1.0, rtol=1e-10, atol=1e-10)


def test_shapes_and_bad_order() -> None:
    spline = NotAKnotSpline([0.0, 1.0, 2.0, 4.0], np.ones((4, 2)))
    assert spline(np.zeros((3, 5))).shape == (3, 5, 2)
    assert spline(1.5).shape == (2,)
    assert not spline.x.flags.writeable
    with pytest.raises(ValueError, match="nu = 2: expected 0 or 1"):
        spline(1.0, 2)
