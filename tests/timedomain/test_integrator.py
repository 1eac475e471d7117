"""Tests of railride.timedomain.integrator on systems that are not the vehicle's.

References: scipy.integrate.solve_ivp (DOP853, tight tolerances) on M p'' + C p' + K p =
P u' + R u written out here with the input evaluated continuously; the closed-form
φ-functions φ1(μ) = (e^μ − 1)/μ, φ2(μ) = (e^μ − 1 − μ)/μ²; the static equilibrium
K p = R u. Error model: an input at f gives a relative error (2πf/fs)⁴/720 (module notes).
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import solve_ivp

from railride.timedomain.integrator import (
    ModalRecursion,
    discretise,
    phi_functions,
    slowest_decay_time,
    state_space,
)


class System:
    """A plain second-order system: any object with the five matrices will do."""

    def __init__(self, mass, damping, stiffness, input_damping, input_stiffness):
        self.mass, self.damping, self.stiffness = mass, damping, stiffness
        self.input_damping, self.input_stiffness = input_damping, input_stiffness


def three_dof():
    """A chain of three masses on springs and dampers, one input at the base (r = 1)."""
    m = np.diag([2.0, 1.0, 0.5])
    k = np.array([[3e3, -1e3, 0.0], [-1e3, 1.5e3, -5e2], [0.0, -5e2, 5e2]])
    c = np.array([[30.0, -10.0, 0.0], [-10.0, 15.0, -5.0], [0.0, -5.0, 5.0]])
    return System(m, c, k, np.array([[20.0], [0.0], [0.0]]), np.array([[2e3], [0.0], [0.0]]))


def test_phi_functions_closed_form():
    mu = np.array([-2.0 + 3.0j, -0.5 + 0.0j, 1e-3j])
    phi = phi_functions(mu)
    assert phi.shape == (3, 4)
    # closed forms are accurate where |μ| is not small (no cancellation)
    assert_allclose(phi[:2, 0], (np.exp(mu[:2]) - 1) / mu[:2], rtol=1e-13)
    assert_allclose(phi[:2, 1], (np.exp(mu[:2]) - 1 - mu[:2]) / mu[:2] ** 2, rtol=1e-12)
    # φ_j(0) = 1/j!, and the series at small μ: φ1 = 1 + μ/2 + μ²/6 + μ³/24 + O(μ⁴)
    assert_allclose(phi[2, 0], 1 + mu[2] / 2 + mu[2] ** 2 / 6 + mu[2] ** 3 / 24, rtol=1e-13)
    assert_allclose(phi[2].real, [1.0, 1 / 2, 1 / 6, 1 / 24], rtol=1e-6)


def test_state_space_sizes_follow_the_matrices():
    a, b = state_space(three_dof())
    assert a.shape == (6, 6) and b.shape == (6, 1)
    assert_allclose(a[:3, 3:], np.eye(3), rtol=0, atol=0)


def test_three_dof_against_solve_ivp():
    system, fs = three_dof(), 200.0
    w, amp = 2 * np.pi * np.array([1.3, 4.1]), np.array([1e-3, 4e-4])

    def u(t):
        return np.sin(np.multiply.outer(t, w)) @ amp

    def u_dot(t):
        return np.cos(np.multiply.outer(t, w)) @ (amp * w)

    t = np.arange(1200) / fs
    disc = discretise(system, fs, outputs=[0, 2])
    y = ModalRecursion(disc).advance(u(t)[None, :], u_dot(t)[None, :])
    assert y.shape == (4, t.size)  # (p0, p2, p0'', p2'')
    m_inv = np.linalg.inv(system.mass)

    def rhs(time, x):
        p, v = x[:3], x[3:]
        force = system.input_damping[:, 0] * u_dot(time) + system.input_stiffness[:, 0] * u(time)
        return np.concatenate([v, m_inv @ (force - system.stiffness @ p - system.damping @ v)])

    # the integrator starts at rest in the static equilibrium under u(0) = 0: p = ṗ = 0
    x0 = np.zeros(6)
    sol = solve_ivp(rhs, (0, t[-1]), x0, t_eval=t, method="DOP853", rtol=1e-12, atol=1e-15)
    p_ref = sol.y[[0, 2]]
    acc_ref = np.array([rhs(ti, xi)[[3, 5]] for ti, xi in zip(t, sol.y.T, strict=True)]).T
    # the documented error model at the highest input frequency, twice: the start from rest
    # excites the modes through the same interpolation error (measured: 1.06 times the
    # model on the accelerations, 0.6 times on the displacements); 1e-9 for solve_ivp
    tol = 2 * (2 * np.pi * 4.1 / fs) ** 4 / 720 + 1e-9
    assert_allclose(y[:2], p_ref, rtol=0, atol=tol * np.max(np.abs(p_ref)))
    assert_allclose(y[2:], acc_ref, rtol=0, atol=tol * np.max(np.abs(acc_ref)))


def test_chunks_continue_the_recursion_and_start_static():
    system, fs = three_dof(), 100.0
    rng = np.random.default_rng(3)
    t = np.arange(500) / fs
    u = (1e-3 * np.cos(2 * np.pi * np.outer(rng.uniform(0.2, 5, 6), t)
                       + rng.uniform(0, 6, 6)[:, None]).sum(axis=0))[None, :] + 2e-3
    u_dot = np.gradient(u, axis=1) * fs  # any rate works for this comparison
    disc = discretise(system, fs)
    whole = ModalRecursion(disc).advance(u, u_dot)
    rec = ModalRecursion(disc)
    parts = [rec.advance(u[:, k:k + 37], u_dot[:, k:k + 37]) for k in range(0, 500, 37)]
    assert_allclose(np.hstack(parts), whole, rtol=1e-11, atol=1e-17)
    # first sample: the static equilibrium K p = R u(0)
    p_static = np.linalg.solve(system.stiffness, system.input_stiffness @ u[:, 0])
    assert_allclose(whole[:3, 0], p_static, rtol=1e-12)
    # keep= selects samples without changing them
    rec = ModalRecursion(disc)
    assert_allclose(rec.advance(u, u_dot, slice(100, 200)), whole[:, 100:200], rtol=0, atol=0)


def test_slowest_decay_time_of_one_oscillator():
    m, c, k = 2.0, 0.8, 50.0
    system = System(np.array([[m]]), np.array([[c]]), np.array([[k]]), np.zeros((1, 1)),
                    np.array([[k]]))
    assert_allclose(slowest_decay_time(system), 2 * m / c, rtol=1e-12)  # σ = c / 2m
    undamped = System(np.array([[m]]), np.zeros((1, 1)), np.array([[k]]), np.zeros((1, 1)),
                      np.array([[k]]))
    assert slowest_decay_time(undamped) > 1e12


def test_defective_system_warns():
    from railride.errors import AccuracyWarning

    # critically damped oscillator: a double eigenvalue with one eigenvector
    m, k = 1.0, 4.0
    system = System(np.array([[m]]), np.array([[2 * np.sqrt(k * m)]]), np.array([[k]]),
                    np.zeros((1, 1)), np.array([[k]]))
    with pytest.warns(AccuracyWarning, match=r"oscillator system: eigenvector matrix"):
        discretise(system, 100.0, name="oscillator")
