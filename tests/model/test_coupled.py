"""The general model: element-by-element assembly, coupled and split routes, the paper's
decoupled path as its special case, and modal analysis of a general vehicle (issue 9)."""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import ParameterError
from railride.frequency.response import partial_response
from railride.model import beam
from railride.model.assembly import assemble_model, derived_parameters
from railride.model.components import Equipment, TabulatedMode
from railride.model.modal import modal_analysis
from vehicles import variants

F = np.concatenate([[0.0, 1e-3], np.linspace(0.05, 25.0, 181)])
SPEEDS = np.array([11.0, 42.0, 83.0])


def points(vehicle):
    L, ac = vehicle.carbody.length, vehicle.carbody.bogie_semi_spacing
    return np.array([0.0, 2.9, L / 2 - ac, L / 2, L / 2 + ac, 17.3, L])


def general(base, **changes):
    """A symmetric general vehicle: 6 beam modes, a mirrored pair of equipment items and
    one on the centre, series dampers in both stages."""
    L = base.carbody.length
    items = (Equipment("left", 1800.0, 7.0, 1.6e6, 12e3),
             Equipment("right", 1800.0, L - 7.0, 1.6e6, 12e3),
             Equipment("middle", 2500.0, L / 2, 2.0e6, 15e3))
    fields = dict(bending_modes=6, equipment=items, secondary_damper_series_stiffness=1.2e6,
                  primary_damper_series_stiffness=5e6)
    fields.update(changes)
    return dataclasses.replace(base, **fields)


@pytest.mark.parametrize("name", list(variants()))
@pytest.mark.parametrize("modes", [2, 5])
def test_paper_decoupled_path_is_the_general_model(name, modes):
    # The ± systems of eqs 21-22 (explicit entries) against the element-by-element model,
    # solved whole and split: the same linear system, so round-off only (measured 2e-13;
    # asserted at the 1e-10).
    vehicle = dataclasses.replace(variants()[name], bending_modes=modes)
    model = assemble_model(vehicle)
    assert model.route == "decoupled" and model.carbody_size == 2 + modes
    ref = partial_response(model, F).carbody(SPEEDS).at(points(vehicle))
    for route in ("coupled", "split"):
        other = partial_response(model, F, route=route).carbody(SPEEDS).at(points(vehicle))
        assert_allclose(other, ref, rtol=1e-10, atol=0)


@pytest.mark.parametrize("name", list(variants()))
def test_split_route_agrees_with_the_coupled_route(name):
    vehicle = general(variants()[name])
    model = assemble_model(vehicle)
    assert model.route == "split"
    coupled = partial_response(model, F, route="coupled")
    split = partial_response(model, F)
    assert_allclose(split.sym, coupled.sym, rtol=1e-10, atol=1e-10 * np.abs(coupled.sym).max())
    assert_allclose(split.anti, coupled.anti, rtol=1e-10,
                    atol=1e-10 * np.abs(coupled.anti).max())
    a = split.carbody(SPEEDS).at(points(vehicle))
    b = coupled.carbody(SPEEDS).at(points(vehicle))
    assert_allclose(a, b, rtol=1e-10, atol=0)


def test_mirror_is_a_symmetry_of_the_assembled_matrices(coach):
    coupled = assemble_model(general(coach)).coupled
    r = coupled.mirror
    _laws, stiff, force = coupled._groups()
    for b in stiff:
        assert_allclose(r.T @ b @ r, b, atol=1e-12 * np.abs(b).max())
    for g in force:  # the axles swap as 1 ↔ 4, 2 ↔ 3 under x → L − x
        assert_allclose(r.T @ g[:, ::-1], g, atol=1e-12 * np.abs(g).max())
    assert_allclose(r.T @ coupled.mass @ r, coupled.mass, rtol=0, atol=0)


def test_asymmetric_vehicle_takes_the_coupled_route(coach):
    vehicle = general(coach, equipment=(Equipment("tank", 900.0, 6.0, 1e6, 5e3),))
    model = assemble_model(vehicle)
    assert model.route == "coupled" and model.coupled.mirror is None
    with pytest.raises(ParameterError, match="not symmetric"):
        partial_response(model, F, route="split")
    assert model.symmetric is None and model.antisymmetric is None
    with pytest.raises(ParameterError, match="± systems of eqs 21–22 exist only"):
        model.decoupled()
    # an offset mass couples bounce and pitch: η⁻ now moves the carbody centre
    pr = partial_response(model, F)
    assert np.abs(pr.anti[:, 0, :]).max() > 1e-4
    assert np.isfinite(pr.carbody(SPEEDS).centre).all()


def test_speed_enters_only_through_the_axle_delays(coach):
    # Per-axle partial responses H (nf, nq, 4): Σⱼ Hⱼ·exp(iωdⱼ/V) is the carbody response.
    vehicle = general(coach, equipment=(Equipment("tank", 900.0, 6.0, 1e6, 5e3),))
    model = assemble_model(vehicle)
    omega = 2 * np.pi * F
    h = model.coupled.axle_partials(omega)
    ac, ab = coach.carbody.bogie_semi_spacing, coach.bogie.semi_wheelbase
    d = np.array([ac + ab, ac - ab, -ac + ab, -ac - ab])
    x = points(vehicle)
    shapes = model.carbody_shapes(x)
    resp = partial_response(model, F).carbody(SPEEDS)
    for i, v in enumerate(SPEEDS):
        q = np.einsum("fqj,fj->qf", h, np.exp(1j * omega[:, None] * d / v))
        direct = shapes @ q[: model.carbody_size]
        assert_allclose(resp.at(x)[:, i], direct, rtol=1e-12, atol=1e-15)


def test_modal_analysis_labels_every_mode_of_a_general_vehicle(coach):
    vehicle = general(coach, secondary_damper_series_stiffness=float("inf"),
                      primary_damper_series_stiffness=float("inf"))
    modes = modal_analysis(vehicle)
    oscillating = [m for m in modes if not m.overdamped]
    labels = {m.dominant_coordinate for m in oscillating}
    for name in ("carbody bounce zc [m]", "carbody pitch θc [rad]",
                 "symmetric bending T2 [-]", "antisymmetric bending T3 [-]",
                 "symmetric bending T4 [-]", "antisymmetric bending T7 [-]",
                 "equipment middle bounce [m]",
                 # a symmetric vehicle: the half-sums and half-differences of eqs 15-16
                 "bogie bounce, in phase (zb1+zb2)/2 [m]", "bogie bounce, opposed (zb1−zb2)/2 [m]",
                 "bogie pitch, opposed (θb1−θb2)/2 [rad]",
                 "equipment left bounce and equipment right bounce, opposed [m]"):
        assert name in labels, name
    assert {m.symmetry for m in modes} <= {"symmetric", "antisymmetric"}
    # the state matrix's eigenvalues: every root of the 2·nq system is accounted for
    nq = len(assemble_model(vehicle).coordinates)
    assert 2 * sum(1 for m in modes) == 2 * nq
    for m in modes:
        assert_allclose(sum(m.energy_share), 1.0, rtol=1e-12)


def test_modal_analysis_with_series_dampers_adds_relaxation_roots(coach):
    vehicle = general(coach)
    model = assemble_model(vehicle)
    a, nq = model.coupled.free_state_matrix()
    assert a.shape[0] == 2 * nq + 6  # two secondary and four primary damper pairs
    modes = modal_analysis(vehicle)
    lam = np.linalg.eigvals(a)
    osc = np.sort(np.abs(lam[lam.imag > 1e-9 * np.abs(lam)]) / (2 * np.pi))
    assert_allclose(sorted(m.frequency_hz for m in modes if not m.overdamped), osc,
                    rtol=1e-9)


def test_derived_parameters_list_every_mode(coach):
    rows = {p.key: p.value for p in derived_parameters(dataclasses.replace(coach,
                                                                           bending_modes=4))}
    model = assemble_model(dataclasses.replace(coach, bending_modes=4))
    for n, mm in zip((2, 3, 4, 5), model.modal_mass, strict=True):
        assert rows[f"modal_mass_{n}"] == mm
    assert rows["bending_frequency_5"] > rows["bending_frequency_4"] > 10.0


def test_abscissae_outside_the_imported_stations_are_refused(coach):
    L = coach.carbody.length
    x = np.linspace(1.0, L - 1.0, 30)
    mode = TabulatedMode(9.8, 0.02, 1.0, tuple(x), tuple(beam.mode_shape(2, x, L)))
    vehicle = dataclasses.replace(coach, carbody_modes=(mode,))
    resp = partial_response(vehicle, F[:5]).carbody(30.0)
    assert np.isfinite(resp.at(np.array([1.0, L / 2, L - 1.0]))).all()
    with pytest.raises(ParameterError, match=r"x = 0.5 m: expected an abscissa within the "
                                             r"stations of the imported mode T2, \[1.0, 25.4"):
        resp.at(0.5)
