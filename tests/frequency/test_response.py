"""Response functions: physical limits and the paper's alternative routes (eqs 46–61)."""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import ParameterError
from railride.frequency.geometric_filter import geometric_filter
from railride.frequency.response import carbody_response, partial_response
from vehicles import variants


@pytest.mark.parametrize("name", list(variants()))
def test_long_wave_is_followed_at_every_point(name):
    # DESIGN.md slip 1: with the 1/4 of eqs 30-31, |Hc(ω→0)| → 1 everywhere, and the
    # deviation is of second order in ω (a factor 100 per decade of frequency).
    vehicle = variants()[name]
    L = vehicle.carbody.length
    x = np.linspace(0, L, 9)
    f = np.array([0.0, 1e-4, 1e-3])
    for v in (5.0, 30.0, 90.0):
        h = carbody_response(vehicle, f, v).at(x)
        assert_allclose(np.abs(h[:, 0]), 1.0, rtol=1e-13)
        dev = np.abs(np.abs(h[:, 1:]) - 1)
        assert np.all(dev[:, 1] < 1e-3)
        assert_allclose(dev[:, 1] / dev[:, 0], 100.0, rtol=0.02)


def test_long_wave_phase_is_the_pure_delay_without_longitudinal_links(coach):
    # With the longitudinal links removed, a long wave is followed with the delay of the
    # point: Hc(x) = exp(iω(x − L/2)/V) + O(ω²). (With the links, the paper's model has no
    # longitudinal degree of freedom, so hc·θc + hb·θb stretches them and they act as a
    # pitch spring: the car pitches less than the track slope, a first-order phase
    # deficit that is a property of the model, not of this code.)
    free = coach.replace(secondary__longitudinal_stiffness=1e-9,
                         secondary__longitudinal_damping=0.0)
    L = coach.carbody.length
    x = np.linspace(0, L, 9)
    f = np.array([1e-4, 1e-3])
    for v in (5.0, 30.0, 90.0):
        h = carbody_response(free, f, v).at(x)
        err = np.abs(h / np.exp(1j * 2 * np.pi * f * (x[:, None] - L / 2) / v) - 1)
        assert np.all(err[:, 1] < 1e-4)
        assert_allclose(err[:, 1] / err[:, 0], 100.0, rtol=0.02)
    linked = carbody_response(coach, f, 5.0).at(0.0)
    assert abs(np.angle(linked[1]) - 2 * np.pi * f[1] * (-L / 2) / 5.0) > 1e-3


def test_speed_sweep_reuses_one_solve(coach):
    f = np.linspace(0, 20, 201)
    pr = partial_response(coach, f)
    speeds = np.array([15.0, 40.0, 70.0, 97.0])
    many = pr.carbody(speeds)
    assert many.centre.shape == (4, 201)
    for i, v in enumerate(speeds):
        one = carbody_response(coach, f, v)
        assert_allclose(many.centre[i], one.centre, rtol=1e-14)
        assert_allclose(many.bogie1[i], one.bogie1, rtol=1e-14)
    assert many.at([1.0, 2.0]).shape == (2, 4, 201)


@pytest.mark.parametrize("v", [20.0, 55.0])
def test_reference_points_by_partial_functions(coach, v):
    # Eqs 48 and 61 (partial functions times Hf/4) against eq 46 evaluated at the points.
    f = np.linspace(0, 20, 301)
    pr = partial_response(coach, f)
    rp = pr.reference_partials()
    hf = geometric_filter(f, v, coach.carbody.bogie_semi_spacing, coach.bogie.semi_wheelbase)
    s, a = hf.sym / 4, hf.anti / 4
    r = pr.carbody(v)
    centre = rp.centre_sym_bounce * s[0] + rp.centre_sym_pitch * s[1]
    sym = rp.bogie_sym_bounce * s[0] + rp.bogie_sym_pitch * s[1]
    anti = rp.bogie_anti_bounce * a[0] + rp.bogie_anti_pitch * a[1]
    assert_allclose(r.centre, centre, rtol=1e-12)
    assert_allclose(r.bogie1, sym + anti, rtol=1e-12)
    assert_allclose(r.bogie2, sym - anti, rtol=1e-12)
    # At ω = 0 the carbody follows a unit symmetric bounce exactly.
    assert_allclose(rp.centre_sym_bounce[0], 1.0, rtol=1e-12)


@pytest.mark.filterwarnings("ignore::railride.errors.PlausibilityWarning")  # EI -> inf is meant
def test_rigid_carbody_limit(coach):
    # EI → ∞: the bending coordinates are not excited (their response ∝ 1/EI), and the
    # rigid-body responses converge.
    f = np.linspace(0.1, 20, 120)
    v = 150 / 3.6
    base = carbody_response(coach, f, v)
    stiff = [carbody_response(coach.replace(carbody__first_bending_frequency=fb), f, v)
             for fb in (1e3, 1e4)]
    for r, factor in zip(stiff, (1e-4, 1e-6), strict=True):
        # modal stiffness scales with fb²: 1e4 and 1e6 times the 10 Hz car
        assert np.max(np.abs(r.sym_bending)) < 10 * factor * np.max(np.abs(base.sym_bending))
        assert np.max(np.abs(r.anti_bending)) < 10 * factor * np.max(np.abs(base.anti_bending))
    # The rigid-body responses converge as the bending recedes (∝ 1/fb²).
    for attr in ("bounce", "pitch"):
        a, b = getattr(stiff[0], attr), getattr(stiff[1], attr)
        assert np.max(np.abs(a - b)) < 1e-3 * np.max(np.abs(b))


def test_bending_resonance_shows_at_the_centre(coach):
    # Near the first bending frequency (≈10 Hz) the symmetric bending dominates the
    # centre response at a speed where the bogie-spacing filter does not cancel it.
    f = np.linspace(8, 12, 401)
    r = carbody_response(coach, f, 200 / 3.6)
    peak = f[np.argmax(np.abs(r.sym_bending))]
    assert 9.5 < peak < 10.5


def test_abscissa_outside_carbody(coach):
    r = carbody_response(coach, [1.0], 10.0)
    with pytest.raises(ParameterError, match=r"x = 27.0 m: expected an abscissa between 0"):
        r.at(27.0)


def test_mode_contributions_sum_to_the_response(coach):
    vehicle = dataclasses.replace(coach, bending_modes=4)
    resp = partial_response(vehicle, np.linspace(0, 20, 41)).carbody([20.0, 50.0])
    x = np.array([3.7, 13.2, 22.7])
    terms = resp.contributions(x)
    assert terms.shape == (6, 3, 2, 41)
    assert_allclose(terms.sum(axis=0), resp.at(x), rtol=1e-13, atol=1e-15)
    # the antisymmetric terms vanish at the centre of a symmetric carbody
    assert np.abs(terms[1, 1]).max() == 0.0 and np.abs(terms[3, 1]).max() < 1e-12
    assert_allclose(resp.contributions(13.2).sum(axis=0), resp.centre, rtol=1e-13)
