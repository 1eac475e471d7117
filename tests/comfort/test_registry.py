"""The registry of comfort measures: complete, consistent, and its two forms agree.

Known answers used:
* a sinusoid of amplitude A at f₀ has mean square A²/2 and, as a one-sided line spectrum,
  G = (A²/2)·δ(f − f₀); a weighting W scales both by |W(f₀)|²;
* a zero-mean Gaussian process with a line spectrum at f₀, over a window holding a whole
  number of periods, has window mean square m = σ²·E with E ~ Exp(1) (χ²(2)/2), so its
  95 % window-RMS quantile is σ·sqrt(−ln 0.05) (closed form).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.comfort import measures as cm
from railride.comfort import registry
from railride.comfort.weighting import WEIGHTING_NAMES, weighting_magnitude_squared
from railride.errors import ParameterError
from railride.pipeline.ride import MEASURES, RideComfort, ride_comfort
from railride.timedomain.evaluate import EvaluationResult, evaluate_acceleration

FS = 200.0
F0 = 2.0                       # on the 0.2 Hz bins of the 5 s Sperling blocks
AMPLITUDE = 0.3                # [m s⁻²]
DURATION = 60.0                # whole number of periods and of 5 s windows
GRID = np.linspace(0.0, 40.0, 4001)   # 0.01 Hz: F0 is a node


def sine_record() -> np.ndarray:
    t = np.arange(int(DURATION * FS)) / FS
    return AMPLITUDE * np.sin(2 * np.pi * F0 * t)


def line_psd(f0: float = F0, amplitude: float = AMPLITUDE) -> np.ndarray:
    """Trapezoid-exact line: one node of height (A²/2)/Δf at f0."""
    psd = np.zeros_like(GRID)
    k = int(np.argmin(np.abs(GRID - f0)))
    assert GRID[k] == pytest.approx(f0, abs=1e-12)
    psd[k] = amplitude**2 / 2 / (GRID[1] - GRID[0])
    return psd


# ----------------------------------------------------------------------------- completeness
def test_names_are_unique_and_aliases_do_not_shadow_canonical_names():
    names = [m.name for m in registry.MEASURES]
    assert len(names) == len(set(names))
    for m in registry.MEASURES:
        for result, alias in m.aliases.items():
            assert result in ("ride", "record")
            assert registry.measure(alias, result) is m
    # "n_mv" is the one key with two meanings (0.1): eq 72 in ride, EN 12299 N_MV in record
    assert registry.measure("n_mv", "ride").name == "n_mv_eq72"
    assert registry.measure("n_mv", "record").name == "n_mv_xyz"
    with pytest.raises(ParameterError, match="expected one of a_rms_m_s2"):
        registry.measure("n_mv_paper")


@pytest.mark.parametrize("m", registry.MEASURES, ids=lambda m: m.name)
def test_every_measure_is_complete(m):
    assert m.unit in ("m s⁻²", "-")
    assert m.name.endswith("_m_s2") == (m.unit == "m s⁻²")
    assert m.symbol and m.label and m.standard and m.ascii_summary
    # both forms exist for every measure (the pipeline is vertical only, but the PSD form
    # of an x or y measure applies to an x or y PSD)
    assert m.psd_form and m.record_form
    assert m.kind in ("mean_square", "window_p95", "derived")
    if m.kind == "derived":
        assert m.sources and m.weighting is None
        earlier = [x.name for x in registry.MEASURES[:registry.MEASURES.index(m)]]
        assert all(s in earlier for s in m.sources)   # sources come first (table order)
    else:
        assert not m.sources
        assert m.weighting is None or m.weighting in WEIGHTING_NAMES
    assert set(m.selectors) <= set(MEASURES)


def test_ride_and_record_results_hold_every_measure_of_the_registry(coach):
    ride = ride_comfort(coach, 30.0, measures=["a_rms"])
    assert list(ride.values) == [m.name for m in registry.ride_measures()]
    record = evaluate_acceleration(sine_record(), FS)
    assert list(record.values) == [m.name for m in registry.MEASURES]
    # every measure also reads as an attribute of its result (the report uses them)
    for m in registry.ride_measures():
        assert isinstance(getattr(RideComfort, m.name), property)
    for m in registry.MEASURES:
        assert isinstance(getattr(EvaluationResult, m.name), property)
    assert registry.RIDE_SELECTORS == ("a_rms", "n_mv", "n_mv_en12299", "wz", "a_w_iso2631")
    # the vertical pipeline computes every z measure whose sources are all z
    assert registry.ride_measures() == registry.record_measures(("z",))


def test_n_mvz_is_six_a_zp95_in_one_place():
    m = registry.measure("n_mvz")
    assert m.formula is cm.n_mvz_from_a_zp95
    assert_allclose(cm.n_mvz_from_a_zp95([0.1, 0.2]), [0.6, 1.2], rtol=1e-15)


def test_help_lists_every_measure():
    text = registry.measures_help()
    assert all(f"{m.name} [{m.ascii_unit}]" in text for m in registry.MEASURES)


# ----------------------------------------------------------------------------- forms
def test_psd_form_equals_the_library_functions():
    f = GRID
    psd = np.stack([line_psd(), line_psd(7.0, 0.1) + 1e-4])
    expected = {
        "a_rms_m_s2": cm.weighted_rms(f, psd, None),
        "a_wb_rms_m_s2": cm.weighted_rms(f, psd, "wb"),
        "n_mv_eq72": cm.nmv_gaussian_quantile(cm.weighted_rms(f, psd, "wb")),
        "a_zp95_m_s2": cm.window_rms_p95(f, psd, "wb"),
        "n_mvz": cm.mean_comfort_standard(f, psd).n_mvz,
        "wz": cm.sperling_index(f, psd, "vertical"),
        "wz_lateral": cm.sperling_index(f, psd, "lateral"),
        "a_w_iso2631_m_s2": cm.iso2631_weighted_rms(f, psd),
        "a_xp95_m_s2": cm.window_rms_p95(f, psd, "wd"),
    }
    for name, value in expected.items():
        # same operations in the same order: equal to round-off
        assert_allclose(registry.measure(name).from_psd(f, psd), value, rtol=1e-14,
                        err_msg=name)
    both = cm.mean_comfort_standard(f, psd, psd_x=psd, psd_y=psd)
    assert_allclose(registry.measure("n_mv_xyz").from_psd(f, psd), both.n_mv, rtol=1e-14)


@pytest.mark.parametrize("name", ["a_rms_m_s2", "a_wb_rms_m_s2", "n_mv_eq72", "wz",
                                  "a_w_iso2631_m_s2"])
def test_psd_form_and_record_form_agree_on_a_sine(name):
    m = registry.measure(name)
    psd_value = float(m.from_psd(GRID, line_psd()))
    record_value = evaluate_acceleration(sine_record(), FS).value(name)
    weighting = m.weighting or (registry.measure(m.sources[0]).weighting if m.sources else None)
    w2 = 1.0 if weighting is None else float(weighting_magnitude_squared(weighting, F0))
    ms = w2 * AMPLITUDE**2 / 2
    if name == "a_rms_m_s2":
        # unweighted: both exact (whole periods; trapezoid-exact line)
        assert_allclose([psd_value, record_value], math.sqrt(ms), rtol=1e-9)
    elif name == "wz":
        # F0 is on a bin of the 5 s periodogram: the record form is exact as well
        expected = float(cm.sperling_from_weighted_mean_square(ms))
        assert_allclose([psd_value, record_value], expected, rtol=1e-9)
    else:
        assert_allclose(psd_value, float(m.formula(math.sqrt(ms))) if m.kind == "derived"
                        else math.sqrt(ms), rtol=1e-12)
        # the record is weighted by digital filters, whose end-to-end error is below
        # 0.05 dB (0.6 % in amplitude) over 0.5-10 Hz (timedomain.evaluate notes); the
        # causal filter's start-up transient adds < 0.1 % over 60 s -> rtol 7e-3
        assert_allclose(record_value, psd_value, rtol=7e-3)


def test_window_p95_forms_have_their_known_answers_on_a_line():
    m = registry.measure("a_zp95_m_s2")
    sigma_w = math.sqrt(float(weighting_magnitude_squared("wb", F0)) * AMPLITUDE**2 / 2)
    # PSD form: the Gaussian process with this line spectrum (closed form, module notes);
    # the Nyström sums of a cosine over whole periods are exact up to round-off
    assert_allclose(m.from_psd(GRID, line_psd()), sigma_w * math.sqrt(-math.log(0.05)),
                    rtol=1e-9)
    # record form: a sinusoid's 5 s RMS is constant, so its 95th percentile is sigma_w
    # (within the digital weighting's 0.6 % and the transient, as above)
    record = evaluate_acceleration(sine_record(), FS)
    assert_allclose(record.a_zp95_m_s2, sigma_w, rtol=7e-3)
    assert_allclose(record.n_mvz, 6 * record.a_zp95_m_s2, rtol=1e-15)


def test_from_mean_square_refuses_other_kinds():
    with pytest.raises(ParameterError, match="expected a 'mean_square' measure"):
        registry.measure("n_mvz").from_mean_square(1.0)
    with pytest.raises(ParameterError, match="expected a 'window_p95' measure"):
        registry.measure("wz").from_weighted_psd(GRID, line_psd())
