"""The ride-comfort pipeline: accuracy control, speed sweeps, measures (issue 3)."""

import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import stats
from scipy.integrate import simpson

from railride.comfort import measures as comfort
from railride.comfort.weighting import weighting_magnitude_squared
from railride.errors import AccuracyWarning, ParameterError
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import partial_response
from railride.pipeline.ride import ride_comfort
from railride.track.registry import track_spectrum

REFERENCE_POINTS = 2**17 + 1  # far beyond what rtol 1e-4 needs: Simpson error ∝ h⁴


def reference(vehicle, speed, band=(0.0, 20.0), track="ore-b176-high"):
    f = np.linspace(*band, REFERENCE_POINTS)
    spectra = acceleration_psd(partial_response(vehicle, f).carbody(speed),
                               track_spectrum(track))
    acc = spectra.acceleration_psd_m2_s4_hz
    a_rms = np.sqrt(simpson(acc, x=f, axis=-1))
    a_w = np.sqrt(simpson(acc * weighting_magnitude_squared("wb", f), x=f, axis=-1))
    a_k = np.sqrt(simpson(acc * weighting_magnitude_squared("wk", f), x=f, axis=-1))
    return a_rms, a_w, a_k


@pytest.mark.parametrize("speed_kmh", [20.0, 45.0, 300.0])
@pytest.mark.parametrize("rtol", [1e-3, 1e-4])
def test_reported_error_bound_holds_against_a_fine_grid(coach, speed_kmh, rtol):
    v = speed_kmh / 3.6
    r = ride_comfort(coach, v, rtol=rtol, measures=["a_rms", "n_mv", "a_w_iso2631"])
    ref_rms, ref_w, ref_k = reference(coach, v)
    est = r.error_estimate[0]
    assert est <= rtol
    for ours, ref in ((r.a_rms_m_s2[0], ref_rms), (r.a_w_rms_m_s2[0], ref_w),
                      (r.a_w_iso2631_m_s2[0], ref_k)):
        actual = np.max(np.abs(ours / ref - 1))
        assert actual <= est, (speed_kmh, actual, est)


def test_low_speed_needs_a_finer_grid(coach):
    r = ride_comfort(coach, np.array([20.0, 300.0]) / 3.6, measures=["a_rms"])
    assert r.n_frequencies[0] > r.n_frequencies[1]


def test_warns_when_the_accuracy_cannot_be_reached(coach):
    with pytest.warns(AccuracyWarning, match=r"not the 1e-08 asked for"):
        r = ride_comfort(coach, 20 / 3.6, rtol=1e-8, max_points=1025, measures=["a_rms"])
    assert r.error_estimate[0] > 1e-8


def test_speed_sweep_equals_single_speeds(coach):
    speeds = np.array([60.0, 140.0, 220.0]) / 3.6
    many = ride_comfort(coach, speeds, measures=["a_rms", "n_mv", "wz"])
    for i, v in enumerate(speeds):
        one = ride_comfort(coach, v, measures=["a_rms", "n_mv", "wz"])
        # the same grid is chosen per speed, so the values agree to round-off
        assert_allclose(many.a_rms_m_s2[i], one.a_rms_m_s2[0], rtol=1e-12)
        assert_allclose(many.n_mv[i], one.n_mv[0], rtol=1e-12)
        assert_allclose(many.wz[i], one.wz[0], rtol=1e-12)


def test_measures_relate_as_their_definitions(coach):
    r = ride_comfort(coach, np.array([100.0, 200.0]) / 3.6, x_m=[5.0])
    assert r.point_names == ("centre", "bogie1", "bogie2", "x5")
    assert_allclose(r.x_m[:3], [13.2, 22.7, 3.7], rtol=1e-12)
    # eq 72: 6·Φ⁻¹(0.95)·a_w, the Gaussian quantile computed here (scipy.stats)
    gaussian_95 = stats.norm.ppf(0.95)
    assert_allclose(r.n_mv, 6 * gaussian_95 * r.a_w_rms_m_s2, rtol=1e-12)
    assert_allclose(r.n_mv_en12299, 6 * r.a_zp95_m_s2, rtol=1e-12)
    # EN 12299 a_P95 of a Gaussian process lies between σ and the Gaussian 1.645σ
    assert np.all(r.a_zp95_m_s2 > r.a_w_rms_m_s2)
    assert np.all(r.a_zp95_m_s2 < gaussian_95 * r.a_w_rms_m_s2)
    # Sperling's spectral form: Wz = (2·ms_B·1e4)^0.15 (cm/s²), here checked by the
    # library's own PSD route on a fine grid
    f = np.linspace(0, 20, 8193)
    acc = acceleration_psd(partial_response(coach, f).carbody(100 / 3.6),
                           track_spectrum("ore-b176-high")).acceleration_psd_m2_s4_hz[0]
    assert_allclose(r.wz[0, 0], comfort.sperling_index(f, acc), rtol=1e-4)


def test_low_quality_track_is_worse_by_the_ratio_of_a(coach):
    # S ∝ A (eq 62): every RMS value scales with √(A_low/A_high) = √(1.080e-6/4.032e-7).
    v = 160 / 3.6
    hi = ride_comfort(coach, v, track="ore-b176-high", measures=["a_rms", "n_mv"])
    lo = ride_comfort(coach, v, track="german-high-interference", measures=["a_rms", "n_mv"])
    assert_allclose(lo.a_rms_m_s2 / hi.a_rms_m_s2, np.sqrt(1.080e-6 / 4.032e-7), rtol=1e-12)


def test_bad_arguments(coach):
    with pytest.raises(ParameterError, match=r"band_hz = \(5.0, 2.0\): expected 0 <= fmin"):
        ride_comfort(coach, 30.0, band_hz=(5.0, 2.0))
    with pytest.raises(ParameterError, match="rtol = 0: expected a relative accuracy"):
        ride_comfort(coach, 30.0, rtol=0)
    with pytest.raises(ParameterError, match=r"measures = \['nmv'\]: expected a non-empty"):
        ride_comfort(coach, 30.0, measures=["nmv"])
    with pytest.raises(ParameterError, match=r"speed = -3\.0 m/s"):
        ride_comfort(coach, [10.0, -3.0])


def test_json_structure(coach):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        d = ride_comfort(coach, [30.0]).as_dict()
    assert set(d) >= {"vehicle", "track", "band_hz", "results"}
    point = d["results"][0]["points"]["centre"]
    assert set(point) >= {"x_m", "a_rms_m_s2", "a_w_rms_m_s2", "n_mv", "n_mv_en12299", "wz",
                          "a_w_iso2631_m_s2"}
    assert d["results"][0]["speed_kmh"] == pytest.approx(108.0)
