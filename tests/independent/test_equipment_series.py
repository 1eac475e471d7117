"""Equipment and series-stiffness dampers against closed forms and limits (issue 9, item 5).

(c) Equipment: with a rigid carbody, the carbody bounce, its equipment on the centre and the
secondary springs form the classical two-degree-of-freedom absorber (base motion: the
bogies' bounce); a vanishing mount stiffness, or a vanishing equipment mass, leaves the
vehicle as it was.

(d) Series damper: an infinite series stiffness gives the ideal (Kelvin–Voigt) damper back;
a vanishing one removes the damper.
"""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import PlausibilityWarning
from railride.frequency.response import partial_response
from railride.model.components import Equipment
from railride.model.elements import DynamicStiffness
from vehicles import variants

F = np.concatenate([[0.0, 1e-3], np.linspace(0.05, 25.0, 181)])
SPEEDS = np.array([11.0, 42.0, 83.0])


def points(vehicle):
    L, ac = vehicle.carbody.length, vehicle.carbody.bogie_semi_spacing
    return np.array([0.0, L / 2 - ac, L / 2, L / 2 + ac, L])


def relative_error(a, b):
    """Largest |a − b| relative to the peak of |b| over frequency, per point and speed."""
    return np.max(np.abs(a - b) / np.abs(b).max(axis=-1, keepdims=True))


@pytest.mark.filterwarnings("ignore::railride.errors.PlausibilityWarning")  # f2 = 10 kHz
def test_rigid_carbody_with_equipment_is_the_two_dof_absorber(coach):
    # A stiff beam (f2 = 10 kHz): the bending coordinates are O((f/f2)²) = 4e-6 of the rigid
    # motion at 20 Hz, so the bounce equation is m_c z̈c + 4s_z(zc − zb⁺) + s_e(zc − z_e) = 0
    # and m_e z̈e + s_e(z_e − zc) = 0, giving zc/zb⁺ = 4s_z/(−ω²m_c + 4s_z + s_e − s_e²/(s_e
    # − ω²m_e)) with s = k + iωc per element.
    item = Equipment("transformer", 2500.0, coach.carbody.length / 2, 2.0e6, 3e3)
    with pytest.warns(PlausibilityWarning, match="first_bending_frequency"):  # on purpose
        vehicle = dataclasses.replace(coach.replace(carbody__first_bending_frequency=1e4),
                                      equipment=(item,))
    pr = partial_response(vehicle, F)
    assert pr.model.route == "split"
    names = pr.model.coordinates
    zc = pr.sym[:, names.index("carbody bounce zc [m]"), 0]
    zb = pr.sym[:, names.index("bogie 1 bounce zb1 [m]"), 0]
    ze = pr.sym[:, names.index("equipment transformer bounce [m]"), 0]
    w = 2 * np.pi * F
    sec = coach.secondary
    s_z = sec.vertical_stiffness + 1j * w * sec.vertical_damping
    s_e = item.stiffness + 1j * w * item.damping
    absorber = s_e - s_e**2 / (s_e - w**2 * item.mass)
    ratio = 4 * s_z / (-(w**2) * coach.carbody.mass + 4 * s_z + absorber)
    # measured 5e-6 (the (f/f2)² left by the stiff beam); asserted at 1e-4
    assert_allclose(zc / zb, ratio, rtol=1e-4)
    # the equipment's own transmissibility from the carbody at its mount (exact: the mount
    # point's w includes X2(L/2)·T2, a (f/f2)² correction, hence the same tolerance)
    assert_allclose(ze / zc, s_e / (s_e - w**2 * item.mass), rtol=1e-4)
    # the absorber's signature: at √(k_e/m_e) the carbody bounces less than without it
    bare = partial_response(dataclasses.replace(vehicle, equipment=()), F)
    bare_ratio = bare.sym[:, 0, 0] / bare.sym[:, names.index("bogie 1 bounce zb1 [m]"), 0]
    tuned = np.argmin(np.abs(F - np.sqrt(item.stiffness / item.mass) / (2 * np.pi)))
    assert abs(zc[tuned] / zb[tuned]) < 0.5 * abs(bare_ratio[tuned])


@pytest.mark.parametrize("name", list(variants()))
@pytest.mark.parametrize("what", ["stiffness", "mass"])
# A vanishing mount leaves the equipment mass nearly free: the solve rightly warns that the
# dynamic stiffness at 0 Hz is ill-conditioned (condition ~1e15); the comparison below is of
# the carbody, which that mass no longer moves.
@pytest.mark.filterwarnings("ignore::railride.errors.AccuracyWarning")
def test_vanishing_mount_or_mass_leaves_the_vehicle_unchanged(name, what):
    base = variants()[name]
    L = base.carbody.length
    # one item off-centre: the general model goes the coupled route
    item = (Equipment("tank", 1500.0, 0.3 * L, 1e-6, 0.0) if what == "stiffness"
            else Equipment("tank", 1e-9, 0.3 * L, 2e6, 15e3))
    vehicle = dataclasses.replace(base, equipment=(item,))
    pr = partial_response(vehicle, F)
    assert pr.model.route == "coupled"
    ref = partial_response(base, F).carbody(SPEEDS).at(points(base))
    got = pr.carbody(SPEEDS).at(points(base))
    # The mount force is s_e·(zc − z_e) ≈ 1e-6 N/m·zc (or m_e ω²·zc ≈ 2e-5 N/m·zc) against
    # the carbody's impedance of 1e5-1e7 N/m: 1e-10 relative at most, asserted at 1e-9.
    assert relative_error(got, ref) < 1e-9


@pytest.mark.parametrize("name", list(variants()))
def test_infinite_series_stiffness_is_the_ideal_damper(name):
    base = variants()[name]
    vehicle = dataclasses.replace(base, secondary_damper_series_stiffness=1e14,
                                  primary_damper_series_stiffness=1e14)
    pr = partial_response(vehicle, F)
    assert pr.model.route == "split"  # the general model, not the paper's path
    ref = partial_response(base, F).carbody(SPEEDS).at(points(base))
    # each damper's s(ω) differs from iωc by (ωc)²/ks relative ≈ ωc/ks ≤ 2e-8 at 25 Hz
    assert relative_error(pr.carbody(SPEEDS).at(points(base)), ref) < 1e-6


@pytest.mark.parametrize("name", list(variants()))
def test_vanishing_series_stiffness_removes_the_damper(name):
    base = variants()[name]
    vehicle = dataclasses.replace(base, secondary_damper_series_stiffness=1e-6,
                                  primary_damper_series_stiffness=1e-6)
    undamped = base.replace(secondary__vertical_damping=0.0, primary__vertical_damping=0.0)
    ref = partial_response(undamped, F).carbody(SPEEDS).at(points(base))
    got = partial_response(vehicle, F).carbody(SPEEDS).at(points(base))
    # The damper pair now acts as a spring ks·(1 + O(ks/ωc)) = 2e-6 N/m beside 6e5 N/m,
    # amplified at the undamped vehicle's bounce resonance (0.9 Hz): measured 4.3e-10,
    # proportional to ks (4.3e-7 with ks = 1e-3 N/m); asserted at 1e-8.
    assert relative_error(got, ref) < 1e-8


def test_series_dynamic_stiffness_closed_form():
    law = DynamicStiffness(3e5, 2e4, 1.5e6)
    w = 2 * np.pi * np.array([0.0, 1.0, 10.0])
    # Maxwell: 1/s_d = 1/(iωc) + 1/ks  # noqa: ERA001 (a formula, not code)
    assert_allclose(law.at(w)[1:], 3e5 + 1 / (1 / (1j * w[1:] * 2e4) + 1 / 1.5e6),
                    rtol=1e-14)
    assert law.at(w)[0] == 3e5
    assert DynamicStiffness(3e5, 2e4).is_ideal and not law.is_ideal
