"""The light not-a-knot spline against scipy.interpolate.CubicSpline (the reference)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.interpolate import CubicSpline

from railride.comfort.cubic_spline import cubic_spline_at


@pytest.mark.parametrize("n", [2, 3, 4, 5, 9, 40])
def test_equals_scipy_cubic_spline_not_a_knot(n: int) -> None:
    rng = np.random.default_rng(n)
    x = np.sort(rng.uniform(-3.0, 5.0, n))
    y = rng.normal(size=(n, 7))
    at = np.concatenate([x, rng.uniform(x[0], x[-1], 200)])
    reference = CubicSpline(x, y, axis=0)(at)
    got = cubic_spline_at(x, y, at)
    assert got.shape == reference.shape
    assert_allclose(got, reference, rtol=1e-12, atol=1e-12 * np.abs(y).max())
    # one curve: a 1-D y gives a 1-D result, the same curve (the 3 x 3 solve of one
    # right-hand side rounds differently from that of seven)
    assert_allclose(cubic_spline_at(x, y[:, 0], at), got[:, 0], rtol=1e-13,
                    atol=1e-13 * np.abs(y).max())


def test_reproduces_a_cubic_exactly_and_interpolates_the_nodes() -> None:
    # the not-a-knot spline through samples of a cubic is that cubic (de Boor, ch. IV)
    x = np.array([0.0, 0.3, 1.1, 1.7, 2.0, 3.5])
    cubic = 0.4 * x**3 - 1.2 * x**2 + 0.7 * x - 2.0
    at = np.linspace(0.0, 3.5, 101)
    assert_allclose(cubic_spline_at(x, cubic, at),
                    0.4 * at**3 - 1.2 * at**2 + 0.7 * at - 2.0, rtol=1e-12, atol=1e-12)
    y = np.cos(x)
    assert_allclose(cubic_spline_at(x, y, x), y, rtol=1e-13, atol=1e-15)
