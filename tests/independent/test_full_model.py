"""Second formulation: the full 8-DOF system assembled spring by spring.

Independent of railride.model.assembly / railride.frequency.response: the stiffness, damping and
input
matrices are built from each element's connection vector (virtual work, δ = b·q − e·η,
K = Σ k b bᵀ), in the physical coordinates q = [zc, θc, T2, T3, zb1, θb1, zb2, θb2], and
solved directly for the four delayed axle inputs, without the ± decomposition. The beam
modes are evaluated here from the textbook free-free form (Blevins)
φ = cosh βx + cos βx − σ(sinh βx + sin βx), normalised differently from eq 2 of the
paper: the physical response must not depend on the normalisation. Its eigenvalues are
found here independently too.
"""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.optimize import brentq

from railride.frequency.response import partial_response
from vehicles import variants


def blevins_mode(k, length):
    """k-th free-free bending mode (k = 1, 2, …): value, slope, modal mass per ρ, βL."""
    bl = brentq(lambda z: np.cos(z) * np.cosh(z) - 1, (k + 0.5) * np.pi - 0.3,
                (k + 0.5) * np.pi + 0.3)
    sigma = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    beta = bl / length

    def phi(x):
        bx = beta * x
        return np.cosh(bx) + np.cos(bx) - sigma * (np.sinh(bx) + np.sin(bx))

    def dphi(x):
        bx = beta * x
        return beta * (np.sinh(bx) - np.sin(bx) - sigma * (np.cosh(bx) + np.cos(bx)))

    integral = quad(lambda x: phi(x) ** 2, 0, length, limit=200, epsabs=0, epsrel=1e-13)[0]
    return phi, dphi, integral, bl


def full_model_matrices(vehicle, count=2):
    """M, C, K and the input matrices Ke, Ce (n×4), assembled element by element.

    ``count`` bending modes (k = 1 … count, paper n = k + 1); q = [zc, θc, T…, zb1, θb1,
    zb2, θb2], n = 6 + count (8 for the paper's two modes).
    """
    body, bog, sec, pri = vehicle.carbody, vehicle.bogie, vehicle.secondary, vehicle.primary
    L, ac, ab = body.length, body.bogie_semi_spacing, bog.semi_wheelbase
    hc, hb = sec.link_height_carbody, sec.link_height_bogie
    rho = body.mass / L
    modes = [blevins_mode(k, L) for k in range(1, count + 1)]
    n = 6 + count
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    Ke = np.zeros((n, 4))
    Ce = np.zeros((n, 4))
    mass = [body.mass, body.pitch_inertia]
    for _phi, _dphi, integral, _bl in modes:
        mass.append(rho * integral)
    mass += [bog.mass, bog.pitch_inertia, bog.mass, bog.pitch_inertia]
    M = np.diag(mass)
    for j, (_phi, _dphi, _integral, bl) in enumerate(modes):
        omega_n2 = bl**4 / L**4 * body.bending_stiffness / rho
        K[2 + j, 2 + j] += omega_n2 * mass[2 + j]
        C[2 + j, 2 + j] += body.bending_damping / body.bending_stiffness * omega_n2 * mass[2 + j]

    def element(b, k, c, e=None):
        nonlocal K, C, Ke, Ce
        K += k * np.outer(b, b)
        C += c * np.outer(b, b)
        if e is not None:
            Ke += k * np.outer(b, e)
            Ce += c * np.outer(b, e)

    bogie_x = [L / 2 + ac, L / 2 - ac]
    for i, xb in enumerate(bogie_x):
        zb, tb = 2 + count + 2 * i, 3 + count + 2 * i
        # two vertical secondary springs: elongation w(l_i) - z_bi
        b = np.zeros(n)
        b[0], b[1] = 1.0, xb - L / 2
        b[2:2 + count] = [phi(xb) for phi, _, _, _ in modes]
        b[zb] = -1.0
        element(b, 2 * sec.vertical_stiffness, 2 * sec.vertical_damping)
        # two longitudinal links: hc * slope of the carbody + hb * bogie pitch
        b = np.zeros(n)
        b[1] = hc
        b[2:2 + count] = [hc * dphi(xb) for _, dphi, _, _ in modes]
        b[tb] = hb
        element(b, 2 * sec.longitudinal_stiffness, 2 * sec.longitudinal_damping)
        # two primary springs per axle: z_bi ± ab θ_bi − η_j
        for sign, axle in ((+1.0, 2 * i), (-1.0, 2 * i + 1)):
            b = np.zeros(n)
            b[zb], b[tb] = 1.0, sign * ab
            e = np.zeros(4)
            e[axle] = -1.0
            element(b, 2 * pri.vertical_stiffness, 2 * pri.vertical_damping, e)
    return M, C, K, Ke, Ce, modes


def full_model_response(vehicle, frequency_hz, speed_m_s, x_points, count=2):
    M, C, K, Ke, Ce, modes = full_model_matrices(vehicle, count)
    L = vehicle.carbody.length
    ac, ab = vehicle.carbody.bogie_semi_spacing, vehicle.bogie.semi_wheelbase
    d = np.array([ac + ab, ac - ab, -ac + ab, -ac - ab])
    out = []
    for f in frequency_hz:
        w = 2 * np.pi * f
        eta = np.exp(1j * w * d / speed_m_s)
        # element force −k·b·(b·q − e·η): the input enters as −(Ke + iωCe)·η with e = −1
        q = np.linalg.solve(-(w**2) * M + 1j * w * C + K, -(Ke + 1j * w * Ce) @ eta)
        row = [q[0] + (x - L / 2) * q[1] + sum(m[0](x) * q[2 + j] for j, m in enumerate(modes))
               for x in x_points]
        out.append(row)
    return np.array(out).T


FREQ = np.concatenate([[0.0, 1e-3], np.linspace(0.05, 25.0, 137)])


@pytest.mark.parametrize("name", list(variants()))
@pytest.mark.parametrize("speed_kmh", [40.0, 160.0, 300.0])
def test_decoupled_path_matches_full_assembly(name, speed_kmh):
    vehicle = variants()[name]
    v = speed_kmh / 3.6
    L = vehicle.carbody.length
    xs = [0.0, 3.1, L / 2 - vehicle.carbody.bogie_semi_spacing, L / 2, 17.0,
          L / 2 + vehicle.carbody.bogie_semi_spacing, L]
    reference = full_model_response(vehicle, FREQ, v, xs)
    resp = partial_response(vehicle, FREQ).carbody(v)
    ours = resp.at(np.array(xs))
    # Both are exact solutions of the same linear system, so only round-off separates
    # them; the issue asks for agreement to 1e-10 relative at every point and frequency
    # (measured: 1.5e-12 at worst).
    assert_allclose(ours, reference, rtol=1e-10, atol=0)
    assert_allclose(resp.centre, reference[3], rtol=1e-10, atol=0)
    assert_allclose(resp.bogie1, reference[5], rtol=1e-10, atol=0)
    assert_allclose(resp.bogie2, reference[2], rtol=1e-10, atol=0)


@pytest.mark.parametrize("name", list(variants()))
@pytest.mark.parametrize(("count", "rtol"), [(3, 1e-10), (4, 1e-9)])
def test_more_bending_modes_match_the_full_assembly(name, count, rtol):
    # bending_modes = count through the ± systems, against the same second formulation with
    # `count` Blevins modes. The textbook form cosh βx − σ sinh βx loses e^{βL}/2 of
    # precision (βL = 11.0 and 14.1 for the third and fourth modes: 3e4 and 7e5 × 1e-16),
    # hence 1e-10 with three modes and 1e-9 with four (measured 6e-12 and 3e-11).
    vehicle = dataclasses.replace(variants()[name], bending_modes=count)
    v = 160.0 / 3.6
    L = vehicle.carbody.length
    xs = [0.0, 3.1, L / 2 - vehicle.carbody.bogie_semi_spacing, L / 2, 17.0,
          L / 2 + vehicle.carbody.bogie_semi_spacing, L]
    reference = full_model_response(vehicle, FREQ, v, xs, count)
    ours = partial_response(vehicle, FREQ).carbody(v).at(np.array(xs))
    assert_allclose(ours, reference, rtol=rtol, atol=0)
