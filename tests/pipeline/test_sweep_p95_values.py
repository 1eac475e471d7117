"""The EN 12299 estimate of a parameter sweep, sampled across the values (issue 11, item 4).

The reference is ride_comfort's exact window-quantile estimate at every value and speed
(``en12299_method="exact"``), computed here one value at a time; the bound is issue 11's
1e-3 (relative). Every other measure must be the per-value ride_comfort's, bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.model.vehicle import Vehicle
from railride.pipeline import p95_over_values
from railride.pipeline.ride import ride_comfort
from railride.pipeline.sweep import sweep_results

ISSUE_RTOL = 1e-3
OTHERS = ("a_rms_m_s2", "a_wb_rms_m_s2", "n_mv_eq72", "wz", "a_w_iso2631_m_s2")


def _exact(coach: Vehicle, parameter: str, values: np.ndarray, speeds: np.ndarray
           ) -> np.ndarray:
    # every measure, as the sweep: the grids converge on all of them (the EN 12299 spectra
    # then being those of the sweep's)
    return np.stack([ride_comfort(coach.replace(**{parameter: float(v)}), speeds,
                                  en12299_method="exact").a_zp95_m_s2 for v in values])


@pytest.mark.parametrize(("parameter", "low", "high"), [
    ("secondary__vertical_stiffness", 200e3, 398e3),
    # the harder one: the first bending frequency moves across the filter's notches
    ("carbody__bending_stiffness", 2e9, 8e9),
])
def test_a_zp95_within_1e_3_of_the_exact_estimate_at_every_value(
        coach: Vehicle, parameter: str, low: float, high: float) -> None:
    values = np.linspace(low, high, 20)
    speeds = np.linspace(20.0, 317.0, 9) / 3.6
    swept = np.stack([r.a_zp95_m_s2 for _, r in sweep_results(coach, parameter, values,
                                                               speeds)])
    exact = _exact(coach, parameter, values, speeds)
    assert_allclose(swept, exact, rtol=ISSUE_RTOL, atol=0.0)
    # the end values are always sampled: there the estimate is the exact one
    assert_allclose(swept[[0, -1]], exact[[0, -1]], rtol=1e-13, atol=0.0)
    # and it is an interpolation somewhere (not every value computed exactly)
    assert np.any(np.abs(swept / exact - 1.0) > 1e-12)


def test_other_measures_are_the_per_value_results_bit_for_bit(coach: Vehicle) -> None:
    values = np.linspace(250e3, 350e3, 11)
    speeds = np.array([60.0, 200.0]) / 3.6
    swept = dict(sweep_results(coach, "secondary__vertical_stiffness", values, speeds))
    for v in values:
        one = ride_comfort(coach.replace(secondary__vertical_stiffness=float(v)), speeds)
        for name in OTHERS:
            assert_allclose(swept[float(v)].values[name], one.values[name], rtol=0, atol=0,
                            err_msg=name)
        assert_allclose(swept[float(v)].n_frequencies, one.n_frequencies, rtol=0)
        assert_allclose(swept[float(v)].a_zp95_m_s2, one.a_zp95_m_s2, rtol=ISSUE_RTOL)


def test_order_and_repeats_of_the_values_do_not_change_a_result(coach: Vehicle) -> None:
    values = np.linspace(250e3, 350e3, 10)
    shuffled = np.concatenate([values[::-1], values[[3, 7]]])
    speeds = np.array([100.0]) / 3.6
    ordered = [r.a_zp95_m_s2 for _, r in sweep_results(
        coach, "secondary__vertical_stiffness", values, speeds)]
    again = [(v, r.a_zp95_m_s2) for v, r in sweep_results(
        coach, "secondary__vertical_stiffness", shuffled, speeds)]
    assert [v for v, _ in again] == [float(v) for v in shuffled]
    for v, a in again:
        assert_allclose(a, ordered[int(np.flatnonzero(values == v)[0])], rtol=0, atol=0)


@pytest.mark.parametrize(("parameter", "values", "options"), [
    # moves the wheelsets: the filter's notches sweep along it as along 1/v
    ("bogie__semi_wheelbase", np.linspace(1.2, 1.4, 10), {}),
    # fewer distinct values than MIN_VALUES
    ("secondary__vertical_stiffness", np.linspace(250e3, 350e3, 9), {}),
    # asked for the exact estimate
    ("secondary__vertical_stiffness", np.linspace(250e3, 350e3, 10),
     {"en12299_method": "exact"}),
])
def test_each_value_on_its_own_where_sharing_does_not_apply(
        coach: Vehicle, parameter: str, values: np.ndarray, options: dict[str, str]) -> None:
    speeds = np.array([120.0]) / 3.6
    assert not p95_over_values.shares_over_values(parameter, values, speeds.size, options)
    for v, r in sweep_results(coach, parameter, values, speeds, **options):
        one = ride_comfort(coach.replace(**{parameter: v}), speeds, **options)
        assert_allclose(r.a_zp95_m_s2, one.a_zp95_m_s2, rtol=0, atol=0)


def test_sharing_applies_to_a_smooth_parameter_with_enough_values() -> None:
    values = np.linspace(250e3, 350e3, p95_over_values.MIN_VALUES)
    assert p95_over_values.shares_over_values("secondary__vertical_stiffness", values, 100, {})
    assert not p95_over_values.shares_over_values(
        "secondary__vertical_stiffness", values, 100, {"measures": ["a_rms", "n_mv"]})
    assert not p95_over_values.shares_over_values(
        "secondary__vertical_stiffness", values, p95_over_values.MAX_SPEEDS + 1, {})


def test_two_threads_give_the_numbers_of_one(coach: Vehicle, monkeypatch: pytest.MonkeyPatch
                                             ) -> None:
    # the values' passes (and the engine's chunks of spectra) run on two threads where two
    # cores are free; with one core everything runs in the caller, in order
    import railride.threads

    if railride.threads.available_cores() < 2:
        pytest.skip("one core: no helper thread to compare with")
    values = np.linspace(250e3, 350e3, 12)
    speeds = np.linspace(40.0, 300.0, 6) / 3.6
    two = [r for _, r in sweep_results(coach, "secondary__vertical_stiffness", values, speeds)]
    monkeypatch.setattr(railride.threads, "available_cores", lambda: 1)
    one = [r for _, r in sweep_results(coach, "secondary__vertical_stiffness", values, speeds)]
    for a, b in zip(two, one, strict=True):
        for name, v in a.values.items():
            assert_allclose(v, b.values[name], rtol=0, atol=0, err_msg=name)
