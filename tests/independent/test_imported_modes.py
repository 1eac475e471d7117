"""Imported carbody modes against independent references (issue 9, item 5).

(a) The analytic free–free beam modes of eq 2, sampled at stations and imported as
[[carbody.mode]] tables, reproduce ``bending_modes = N``: only the cubic spline's
interpolation error separates the two.

(b) A finite-element beam written here (Euler–Bernoulli Hermite elements, consistent mass,
stiffness-proportional damping) for a non-uniform, asymmetric carbody: its first N
flexible modes imported into railride converge, as N grows, to a direct solve of the FE
beam with the bogies and suspensions attached at its nodes (no modal truncation).
"""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.interpolate import CubicSpline
from scipy.linalg import eigh

from railride.frequency.response import partial_response
from railride.model import beam
from railride.model.carbody import beam_mode_indices
from railride.model.components import TabulatedMode
from railride.model.vehicle import preset

F = np.linspace(0.0, 25.0, 401)
SPEEDS = [20.0, 60.0]


def sampled_beam(vehicle, count, stations):
    """The beam modes n = 2 … count + 1 of ``vehicle`` as tables at ``stations`` points."""
    body = vehicle.carbody
    x = np.linspace(0.0, body.length, stations)
    modes = []
    for n in beam_mode_indices(count):
        mm = beam.modal_mass(n, body.mass, body.length)
        km = beam.modal_stiffness(n, body.bending_stiffness, body.length)
        cm = beam.modal_damping(n, body.bending_stiffness, body.bending_damping, body.length)
        omega = np.sqrt(km / mm)
        modes.append(TabulatedMode(omega / (2 * np.pi), cm / (2 * mm * omega), mm, tuple(x),
                                   tuple(beam.mode_shape(n, x, body.length))))
    return dataclasses.replace(vehicle, carbody_modes=tuple(modes))


@pytest.mark.parametrize("count", [2, 4, 6])
@pytest.mark.parametrize("stations", [34, 67, 265])
def test_sampled_beam_modes_reproduce_bending_modes(count, stations):
    vehicle = preset()
    L, ac = vehicle.carbody.length, vehicle.carbody.bogie_semi_spacing
    xs = np.array([0.0, L / 2 - ac, L / 2, L / 2 + ac, L])
    reference = partial_response(dataclasses.replace(vehicle, bending_modes=count), F)
    imported = partial_response(sampled_beam(vehicle, count, stations), F)
    assert imported.model.route == "split"  # the sampled shapes are found (anti)symmetric
    ref = reference.carbody(SPEEDS).at(xs)
    got = imported.carbody(SPEEDS).at(xs)
    # Tolerance: the spline's own interpolation error (values and slopes, relative to the
    # mode's largest value/slope) at the pivots and the centre, where the model samples the
    # shapes. The response error is measured at 0.2x-0.002x of it.
    x = np.linspace(0.0, L, stations)
    spline_error = 0.0
    for n in beam_mode_indices(count):
        spline = CubicSpline(x, beam.mode_shape(n, x, L))
        for d in (0, 1):
            exact = beam.mode_shape(n, xs[1:4], L, d)
            scale = np.abs(beam.mode_shape(n, x, L, d)).max()
            spline_error = max(spline_error, np.abs(spline(xs[1:4], d) - exact).max() / scale)
    error = np.max(np.abs(got - ref) / np.abs(ref).max(axis=-1, keepdims=True))
    assert error <= spline_error, (error, spline_error)
    if stations == 265:
        assert error < 1e-9


# ---------------------------------------------------------------------------------------
# (b) an independent finite-element beam

STATIONS = 41  # equally spaced nodes, plus the two bogie pivots (3.7 m, 22.7 m)


def hermite_element(length, ei, rho):
    """Stiffness and consistent mass of one Euler–Bernoulli element, DOFs (w1, w1′, w2, w2′)."""
    h = length
    k = ei / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                              [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]])
    m = rho * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                                  [54, 13 * h, 156, -22 * h],
                                  [-13 * h, -3 * h**2, -22 * h, 4 * h**2]])
    return k, m


def fe_carbody(vehicle):
    """Non-uniform, asymmetric beam: heavier and stiffer cab end at the front, a softer door
    zone at the rear; the density is balanced so that the centre of mass is at L/2 (the
    rigid bounce and pitch about the centre then decouple, as the schema assumes)."""
    L, ac = vehicle.carbody.length, vehicle.carbody.bogie_semi_spacing
    x = np.unique(np.concatenate([np.linspace(0.0, L, STATIONS), [L / 2 - ac, L / 2 + ac]]))
    mid = 0.5 * (x[1:] + x[:-1])
    front = np.exp(-(((mid - 23.5) / 1.5) ** 2))
    rear = np.exp(-(((mid - 6.0) / 3.0) ** 2))
    ei = 3.0e9 * (1.0 + 0.8 * front) * (1.0 - 0.35 * np.exp(-(((mid - 5.0) / 1.2) ** 2)))
    ei *= 1.0 + 0.2 * mid / L
    rho0 = vehicle.carbody.mass / L
    # choose the rear's extra mass so that ∫ρ(x)(x − L/2) dx = 0 over the elements
    h = np.diff(x)
    s_front = np.sum(h * front * (mid - L / 2))
    s_rear = np.sum(h * rear * (mid - L / 2))
    alpha = -0.6 * s_front / s_rear
    rho = rho0 * (1.0 + 0.6 * front + alpha * rear)
    ndof = 2 * x.size
    kg, mg = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    for e in range(x.size - 1):
        k, m = hermite_element(x[e + 1] - x[e], ei[e], rho[e])
        sl = slice(2 * e, 2 * e + 4)
        kg[sl, sl] += k
        mg[sl, sl] += m
    return x, kg, mg


def fe_vehicle_and_modes(count):
    """The FE carbody's vehicle (rigid properties from the FE mass) and its modes."""
    base = preset()
    L = base.carbody.length
    x, kg, mg = fe_carbody(base)
    bounce = np.zeros(kg.shape[0])
    bounce[0::2] = 1.0
    pitch = np.zeros(kg.shape[0])
    pitch[0::2], pitch[1::2] = x - L / 2, 1.0
    mass, inertia = bounce @ mg @ bounce, pitch @ mg @ pitch
    assert abs(bounce @ mg @ pitch) < 1e-9 * np.sqrt(mass * inertia)
    lam, vec = eigh(kg, mg)
    flexible = slice(2, 2 + count)  # two zero roots: rigid bounce and pitch
    omega = np.sqrt(lam[flexible])
    zeta1 = 0.02
    beta = 2 * zeta1 / omega[0]  # C = βK: ζₙ = βωₙ/2
    modes = tuple(
        TabulatedMode(w / (2 * np.pi), beta * w / 2, float(v @ mg @ v), tuple(x),
                      tuple(v[0::2]))
        for w, v in zip(omega, vec[:, flexible].T, strict=True))
    body = dataclasses.replace(base.carbody, mass=float(mass), pitch_inertia=float(inertia))
    vehicle = dataclasses.replace(base, carbody=body, carbody_modes=modes)
    return vehicle, (x, kg, mg, beta)


def direct_fe_response(vehicle, fe, frequency_hz, speeds, x_out):
    """The FE beam with both bogies and every suspension element, solved without modes."""
    x, kg, mg, beta = fe
    bog, sec, pri = vehicle.bogie, vehicle.secondary, vehicle.primary
    L, ac, ab = vehicle.carbody.length, vehicle.carbody.bogie_semi_spacing, bog.semi_wheelbase
    hc, hb = sec.link_height_carbody, sec.link_height_bogie
    nb = kg.shape[0]
    n = nb + 4
    M = np.zeros((n, n))
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    M[:nb, :nb], K[:nb, :nb], C[:nb, :nb] = mg, kg, beta * kg
    M[nb:, nb:] = np.diag([bog.mass, bog.pitch_inertia, bog.mass, bog.pitch_inertia])
    Ke, Ce = np.zeros((n, 4)), np.zeros((n, 4))
    for i, xb in enumerate((L / 2 + ac, L / 2 - ac)):
        node = int(np.argmin(np.abs(x - xb)))
        assert abs(x[node] - xb) < 1e-9
        zb, tb = nb + 2 * i, nb + 2 * i + 1
        b = np.zeros(n)
        b[2 * node], b[zb] = 1.0, -1.0
        K += 2 * sec.vertical_stiffness * np.outer(b, b)
        C += 2 * sec.vertical_damping * np.outer(b, b)
        b = np.zeros(n)
        b[2 * node + 1], b[tb] = hc, hb
        K += 2 * sec.longitudinal_stiffness * np.outer(b, b)
        C += 2 * sec.longitudinal_damping * np.outer(b, b)
        for sign, axle in ((1.0, 2 * i), (-1.0, 2 * i + 1)):
            b = np.zeros(n)
            b[zb], b[tb] = 1.0, sign * ab
            K += 2 * pri.vertical_stiffness * np.outer(b, b)
            C += 2 * pri.vertical_damping * np.outer(b, b)
            Ke[:, axle] += 2 * pri.vertical_stiffness * b
            Ce[:, axle] += 2 * pri.vertical_damping * b
    omega = 2 * np.pi * frequency_hz
    z = -(omega**2)[:, None, None] * M + 1j * omega[:, None, None] * C + K
    h = np.linalg.solve(z, Ke + 1j * omega[:, None, None] * Ce)  # (nf, n, 4)
    d = np.array([ac + ab, ac - ab, -ac + ab, -ac - ab])
    nodes = [int(np.argmin(np.abs(x - xo))) for xo in x_out]
    out = []
    for v in speeds:
        q = np.einsum("fnj,fj->nf", h, np.exp(1j * omega[:, None] * d / v))
        out.append(q[[2 * k for k in nodes]])
    return np.stack(out, axis=1)  # (points, speeds, nf)


FE_F = np.linspace(0.0, 25.0, 121)


@pytest.mark.parametrize(("links", "tolerance"), [("with", 1e-3), ("without", 3e-5)])
def test_fe_modes_converge_to_the_direct_fe_solve(links, tolerance):
    L = 26.4
    x_out = np.array([0.0, L / 2 - 9.5, L / 2, L / 2 + 9.5, L])
    vehicle, fe = fe_vehicle_and_modes(16)
    if links == "without":
        vehicle = vehicle.replace(secondary__longitudinal_stiffness=1e-3,
                                  secondary__longitudinal_damping=0.0)
    direct = direct_fe_response(vehicle, fe, FE_F, SPEEDS, x_out)
    scale = np.abs(direct).max(axis=-1, keepdims=True)
    errors = {}
    for count in (2, 4, 8, 16):
        sub = dataclasses.replace(vehicle, carbody_modes=vehicle.carbody_modes[:count])
        resp = partial_response(sub, FE_F)
        assert resp.model.route == "coupled"  # an asymmetric carbody: no split
        errors[count] = np.max(np.abs(resp.carbody(SPEEDS).at(x_out) - direct) / scale)
    # Modal truncation error (0-25 Hz, relative to the peak at each point), measured:
    # with the longitudinal links 2.4e-3, 2.0e-3, 9.6e-4, 5.3e-4 for N = 2, 4, 8, 16 —
    # the links put a point moment on the beam at the pivots, whose modal series (slopes
    # Xₙ′ ~ n) converges only as about 1/N; without them 2.3e-3, 7.7e-4, 5.9e-5, 1.1e-5.
    assert errors[2] > errors[4] > errors[8] > errors[16], errors
    assert errors[16] < tolerance, errors


def test_fe_modes_are_found_asymmetric_and_mass_normalised_as_given():
    vehicle, _ = fe_vehicle_and_modes(3)
    modes = partial_response(vehicle, F[:3]).model.modes
    assert all(m.symmetry == 0 for m in modes)
    assert_allclose([m.modal_mass for m in modes],
                    [t.modal_mass for t in vehicle.carbody_modes], rtol=0)
