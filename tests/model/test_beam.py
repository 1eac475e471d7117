"""Beam modes against closed forms (eqs 2, 3, 11)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import brentq

from railride.errors import ParameterError
from railride.model import beam

L = 26.4
MASS = 34000.0


def free_free_root(n):
    """βₙL from a second formulation of eq 3, computed here (not copied from the docs).

    cos z·cosh z = 1 factorises into tan(z/2) + tanh(z/2) = 0 (symmetric modes, n even)
    and tan(z/2) − tanh(z/2) = 0 (antisymmetric modes, n odd); neither is the form that
    railride.model.beam solves.
    """
    sign = 1.0 if n % 2 == 0 else -1.0
    centre = (n - 0.5) * np.pi
    return brentq(lambda z: np.tan(z / 2) + sign * np.tanh(z / 2), centre - 0.5, centre + 0.5,
                  xtol=1e-15, rtol=4 * np.finfo(float).eps)


def test_eigenvalues_solve_frequency_equation():
    # Published to 9 digits (Blevins, Formulas for natural frequency and mode shape,
    # Table 8-1): 4.730040745, 7.853204624.
    assert_allclose(beam.eigenvalue(2), 4.730040745, rtol=1e-9)
    assert_allclose(beam.eigenvalue(3), 7.853204624, rtol=1e-9)
    # and to round-off against the second formulation computed here
    for n in (2, 3, 4, 5):
        assert_allclose(beam.eigenvalue(n), free_free_root(n), rtol=1e-13)
    for n in (2, 3, 4):
        z = beam.eigenvalue(n)
        assert abs(np.cos(z) * np.cosh(z) - 1) < 1e-12 * np.cosh(z)


def test_free_free_boundary_conditions_and_symmetry():
    # Free ends: zero bending moment X'' and shear X''' at x = 0 and x = L.
    for n in (2, 3):
        h = 1e-4
        for end in (0.0, L):
            assert abs(beam.mode_shape(n, end, L, derivative=2)) < 1e-9
        # Shear X''' by a one-sided difference of X'' (truncation ~ β·h/2 ≈ 2e-5 relative
        # to the scale β³·|X(0)|).
        beta = beam.eigenvalue(n) / L
        scale = beta**3 * abs(float(beam.mode_shape(n, 0.0, L)))
        d2 = beam.mode_shape(n, np.array([0.0, h, L - h, L]), L, derivative=2)
        assert abs(d2[1] - d2[0]) / h < 1e-4 * scale
        assert abs(d2[3] - d2[2]) / h < 1e-4 * scale
    x = np.linspace(0, L, 11)
    assert_allclose(beam.mode_shape(2, x, L), beam.mode_shape(2, L - x, L), rtol=1e-12)
    assert_allclose(beam.mode_shape(3, x, L), -beam.mode_shape(3, L - x, L), atol=1e-12)


@pytest.mark.parametrize("n", [2, 3])
def test_modal_mass_closed_form(n):
    # For a free-free mode, ∫0^L X² dx = L·X(0)²/4 (Blevins' φ has φ(0) = 2, ∫φ² = L).
    x0 = float(beam.mode_shape(n, 0.0, L))
    assert_allclose(beam.modal_mass(n, MASS, L), MASS * x0**2 / 4, rtol=1e-12)


@pytest.mark.parametrize("n", [2, 3])
def test_modal_stiffness_is_omega_squared_times_mass(n):
    ei = 4.9e9
    omega = 2 * np.pi * beam.natural_frequency(n, ei, MASS, L)
    assert_allclose(beam.modal_stiffness(n, ei, L), omega**2 * beam.modal_mass(n, MASS, L),
                    rtol=1e-12)


def test_bending_frequency_round_trip_and_damping_ratio():
    ei = beam.bending_stiffness_from_frequency(10.0, MASS, L)
    assert_allclose(beam.natural_frequency(2, ei, MASS, L), 10.0, rtol=1e-13)
    mu = beam.bending_damping_from_ratio(0.02, ei, MASS, L)
    for n, ratio in ((2, 0.02), (3, 0.02 * beam.natural_frequency(3, ei, MASS, L) / 10.0)):
        c = beam.modal_damping(n, ei, mu, L)
        omega = 2 * np.pi * beam.natural_frequency(n, ei, MASS, L)
        assert_allclose(c / (2 * beam.modal_mass(n, MASS, L) * omega), ratio, rtol=1e-12)
    # The antisymmetric mode sits at (β3L/β2L)^2 = 2.7566 times the first.
    assert_allclose(beam.natural_frequency(3, ei, MASS, L),
                    10.0 * (free_free_root(3) / free_free_root(2)) ** 2, rtol=1e-9)


def test_bad_mode_index():
    with pytest.raises(ParameterError, match="n = 1: expected a bending-mode index"):
        beam.eigenvalue(1)
    with pytest.raises(ParameterError, match="derivative = 3"):
        beam.mode_shape(2, 0.0, L, derivative=3)
