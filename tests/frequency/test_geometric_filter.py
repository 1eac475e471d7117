"""Geometric filtering (eqs 32–33) against its closed forms and its zeros."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.errors import ParameterError
from railride.frequency.geometric_filter import filter_zero_frequencies, geometric_filter
from railride.frequency.response import partial_response

AC, AB = 9.5, 1.28


@pytest.mark.parametrize("v", [10.0, 44.4, 83.3])
def test_equals_the_phasor_sums_of_eqs_32_33(v):
    # Eqs 32-33 literally: sums of the four delayed axle phasors with the signs of the
    # excitation modes (eqs 17-18), axle 1 leading at +(ac + ab).
    f = np.linspace(0, 20, 401)
    w = 2 * np.pi * f
    hf = geometric_filter(f, v, AC, AB)
    e = [np.exp(1j * w * d / v) for d in (AC + AB, AC - AB, -(AC - AB), -(AC + AB))]
    assert_allclose(hf.sym[0], e[0] + e[1] + e[2] + e[3], atol=1e-12)
    assert_allclose(hf.sym[1], e[0] - e[1] - e[2] + e[3], atol=1e-12)
    assert_allclose(hf.anti[0], e[0] + e[1] - e[2] - e[3], atol=1e-12)
    assert_allclose(hf.anti[1], e[0] - e[1] + e[2] - e[3], atol=1e-12)


def test_vectorised_over_speed():
    f = np.linspace(0, 20, 51)
    speeds = np.array([20.0, 50.0, 90.0])
    hf = geometric_filter(f, speeds, AC, AB)
    assert hf.sym.shape == (2, 3, 51)
    for i, v in enumerate(speeds):
        assert_allclose(hf.sym[:, i], geometric_filter(f, v, AC, AB).sym, rtol=1e-15)


def test_bounce_and_symmetric_bending_vanish_at_filter_zeros(coach):
    # Hf1+ = 4 cos(ω ac/V) cos(ω ab/V): at its zeros the symmetric bounce of the axles'
    # planes is filtered out; where Hf2+ (−4 sin sin) vanishes too, the carbody bounce
    # and symmetric bending get no excitation at all.
    v = 120 / 3.6
    zeros = np.sort(np.concatenate([filter_zero_frequencies(AC, v, 20, "cos"),
                                    filter_zero_frequencies(AB, v, 20, "cos")]))
    hf = geometric_filter(zeros, v, AC, AB)
    assert np.max(np.abs(hf.sym[0])) < 1e-12
    # Common zeros of both symmetric characteristics: ω ac/V = (2k+1)π/2 and ω ab/V = mπ
    # are not generic; instead check the full response where sin(ω ac/V) = 0 (Hf2+ = 0)
    # and cos(ω ab/V) = 0 (Hf1+ = 0).
    f_sin_ac = filter_zero_frequencies(AC, v, 200, "sin")
    f_cos_ab = filter_zero_frequencies(AB, v, 200, "cos")
    common = [f for f in f_cos_ab if np.min(np.abs(f_sin_ac - f)) < 1e-9 * f]
    assert common == []  # ac/ab = 7.42 not rational with small denominators
    # Use a vehicle whose ac is an odd multiple of ab to get exact common zeros.
    v2 = coach.replace(carbody__bogie_semi_spacing=3 * 1.28 * 2)  # ac = 6 ab
    f0 = v / (4 * 1.28)  # cos(ω ab/V) = 0 and sin(ω·6ab/V) = sin(3π) = 0
    pr = partial_response(v2, np.array([f0]))
    r = pr.carbody(v)
    assert abs(r.bounce[0]) < 1e-14 and abs(r.sym_bending[0]) < 1e-14
    assert abs(r.pitch[0]) > 1e-6  # the antisymmetric motions still move


def test_bad_speed_and_frequency():
    with pytest.raises(ParameterError, match=r"speed = -1\.0 m/s: expected a positive"):
        geometric_filter([1.0], -1.0, AC, AB)
    with pytest.raises(ParameterError, match="strictly increasing"):
        geometric_filter([1.0, 1.0], 10.0, AC, AB)
    with pytest.raises(ParameterError, match="expected finite values >= 0 Hz"):
        geometric_filter([np.nan], 10.0, AC, AB)
