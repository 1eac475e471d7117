"""Figures (issue 5): each runs with and without an Axes and plots the model's values."""

import matplotlib
import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.testing import assert_allclose

from railride.comfort import constants as cc
from railride.errors import ParameterError
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import carbody_response, partial_response
from railride.model.vehicle import preset
from railride.pipeline.ride import ride_comfort
from railride.report import plotting
from railride.track.registry import track_spectrum

matplotlib.use("Agg")

F = np.linspace(0.0, 20.0, 401)
V = 160 / 3.6
# The plotted arrays are the library's own float64 values (no resampling), so they must
# agree to round-off: rtol 1e-12 leaves room only for a different order of operations.
RTOL = 1e-12


def lines(ax):
    return {line.get_gid(): line for line in ax.get_lines()}


def new_axes():
    return Figure().add_subplot()


@pytest.fixture(scope="module")
def comfort_result():
    return ride_comfort(preset(), np.array([60.0, 160.0, 250.0]) / 3.6)


@pytest.mark.parametrize("given", [False, True])
def test_geometric_filter_plots_the_closed_forms(given):
    coach = preset()
    ax_in = new_axes() if given else None
    ax = plotting.plot_geometric_filter(coach, V, F, ax=ax_in)
    assert isinstance(ax, Axes) and (ax is ax_in or not given)
    got = lines(ax)
    assert set(got) == {"hf1_sym", "hf2_sym", "hf1_anti", "hf2_anti"}
    # independent: the product forms of eqs 32-33 written out here
    a = 2 * np.pi * F * coach.carbody.bogie_semi_spacing / V
    b = 2 * np.pi * F * coach.bogie.semi_wheelbase / V
    expected = {"hf1_sym": 4 * np.abs(np.cos(a) * np.cos(b)),
                "hf2_sym": 4 * np.abs(np.sin(a) * np.sin(b)),
                "hf1_anti": 4 * np.abs(np.sin(a) * np.cos(b)),
                "hf2_anti": 4 * np.abs(np.cos(a) * np.sin(b))}
    for gid, y in expected.items():
        assert_allclose(got[gid].get_xdata(), F, rtol=RTOL)
        assert_allclose(got[gid].get_ydata(), y, rtol=1e-9, atol=1e-12)
    assert "[Hz]" in ax.get_xlabel() and "km/h" in ax.get_title()


@pytest.mark.parametrize("given", [False, True])
def test_partial_responses_are_the_library_values(given):
    coach = preset()
    ax_in = new_axes() if given else None
    ax = plotting.plot_partial_responses(coach, F, ax=ax_in)
    assert isinstance(ax, Axes) and (ax is ax_in or not given)
    partials = partial_response(coach, F).reference_partials()
    got = lines(ax)
    assert len(got) == 6
    for gid, *_ in plotting.PARTIAL_RESPONSE_CURVES:
        assert_allclose(got[gid].get_ydata(), np.abs(getattr(partials, gid)), rtol=RTOL)
    # statics: a unit bounce input lifts the whole car by 1 (eqs 49, 57 at f = 0)
    assert_allclose(got["centre_sym_bounce"].get_ydata()[0], 1.0, rtol=1e-9)
    assert_allclose(got["bogie_sym_bounce"].get_ydata()[0], 1.0, rtol=1e-9)
    assert ax.get_yscale() == "log"


@pytest.mark.parametrize("given", [False, True])
def test_response_functions_at_several_speeds(given):
    coach = preset()
    speeds = np.array([80.0, 160.0, 250.0]) / 3.6
    axes_in = list(Figure().subplots(1, 3)) if given else None
    fig = plotting.plot_response_functions(coach, speeds, F, axes=axes_in)
    assert isinstance(fig, Figure)
    panels = fig.axes
    assert len(panels) == 3 and (not given or panels == axes_in)
    r = carbody_response(coach, F, speeds)
    for panel, point in zip(panels, ("centre", "bogie1", "bogie2"), strict=True):
        got = lines(panel)
        for i, kmh in enumerate((80, 160, 250)):
            y = got[f"{point}@{kmh}"].get_ydata()
            assert_allclose(y, np.abs(getattr(r, point)[i]), rtol=RTOL)
            # the car follows a very long wave (DESIGN.md slip 1)
            assert_allclose(y[0], 1.0, rtol=1e-9)


@pytest.mark.parametrize("given", [False, True])
def test_acceleration_psd_at_three_points(given):
    coach = preset()
    ax_in = new_axes() if given else None
    ax = plotting.plot_acceleration_psd(coach, V, "ore-b176-high", F, ax=ax_in)
    assert isinstance(ax, Axes) and (ax is ax_in or not given)
    got = lines(ax)
    spectrum = track_spectrum("ore-b176-high")
    r = carbody_response(coach, F, V)
    # independent of railride.frequency.psd: Gf = 2·ω⁴|H|²·S(ω/V)/V (eqs 64, 67; one-sided per Hz)
    omega = 2 * np.pi * F
    g = 2 * spectrum.spatial_psd(omega / V) / V
    for point in ("centre", "bogie1", "bogie2"):
        expected = omega**4 * np.abs(getattr(r, point)) ** 2 * g
        assert_allclose(got[point].get_ydata(), expected, rtol=1e-10)
    library = acceleration_psd(r, spectrum).acceleration_psd_m2_s4_hz
    assert_allclose(got["bogie1"].get_ydata(), library[1], rtol=RTOL)
    assert "(m s⁻²)²/Hz" in ax.get_ylabel()


@pytest.mark.parametrize("given", [False, True])
def test_comfort_vs_speed_with_comfort_bands(given, comfort_result):
    axes_in = list(Figure().subplots(2, 1)) if given else None
    fig = plotting.plot_comfort_vs_speed(comfort_result, axes=axes_in)
    assert isinstance(fig, Figure)
    top, bottom = fig.axes[:2]
    kmh = comfort_result.speed_m_s * 3.6
    for j, point in enumerate(("centre", "bogie1", "bogie2")):
        a = lines(top)[f"a_rms:{point}"]
        assert_allclose(a.get_xdata(), kmh, rtol=RTOL)
        assert_allclose(a.get_ydata(), comfort_result.a_rms_m_s2[:, j], rtol=RTOL)
        got = lines(bottom)
        assert_allclose(got[f"n_mv:{point}"].get_ydata(), comfort_result.n_mv[:, j], rtol=RTOL)
        assert_allclose(got[f"n_mv_en12299:{point}"].get_ydata(),
                        comfort_result.n_mv_en12299[:, j], rtol=RTOL)
    # bands: the EN 12299 classes from constants/comfort.py, up to the axis top
    top_n = bottom.get_ylim()[1]
    spans = sorted((p.get_y(), p.get_y() + p.get_height()) for p in bottom.patches)
    edges = [0.0, *cc.COMFORT_SCALE_UPPER_BOUNDS]
    expected = [(lo, min(hi, top_n)) for lo, hi in zip(edges[:-1], edges[1:], strict=True)
                if lo < top_n]
    assert_allclose(np.array(spans), np.array(expected), rtol=RTOL)
    texts = {t.get_text() for t in bottom.texts}
    assert "EN 12299: very comfortable" in texts
    assert bottom.get_xlabel() == "speed [km/h]" and "[m s⁻²]" in top.get_ylabel()


@pytest.mark.parametrize("given", [False, True])
def test_sperling_vs_speed(given, comfort_result):
    ax_in = new_axes() if given else None
    ax = plotting.plot_sperling_vs_speed(comfort_result, ax=ax_in)
    assert isinstance(ax, Axes) and (ax is ax_in or not given)
    for j, point in enumerate(("centre", "bogie1", "bogie2")):
        line = lines(ax)[point]
        assert_allclose(line.get_xdata(), comfort_result.speed_m_s * 3.6, rtol=RTOL)
        assert_allclose(line.get_ydata(), comfort_result.wz[:, j], rtol=RTOL)


def test_bad_inputs_are_parameter_errors(comfort_result):
    coach = preset()
    with pytest.raises(ParameterError, match="vehicle = 'coach': expected a railride Vehicle"):
        plotting.plot_partial_responses("coach")
    with pytest.raises(ParameterError, match="ax = 3: expected a matplotlib Axes"):
        plotting.plot_geometric_filter(coach, V, ax=3)
    with pytest.raises(ParameterError, match="speed_m_s = -1.0 m/s: expected a positive"):
        plotting.plot_acceleration_psd(coach, -1.0, "ore-b176-high")
    with pytest.raises(ParameterError, match="expected one speed"):
        plotting.plot_geometric_filter(coach, [40.0, 50.0])
    with pytest.raises(ParameterError, match="expected 3 matplotlib Axes"):
        plotting.plot_response_functions(coach, [V], axes=[new_axes()])
    with pytest.raises(ParameterError, match="expected a RideComfort"):
        plotting.plot_sperling_vs_speed({"wz": 1})
    with pytest.raises(ParameterError, match="strictly increasing"):
        plotting.plot_partial_responses(coach, [2.0, 1.0])


def test_a_solved_partial_response_is_reused_without_a_new_grid():
    coach = preset()
    f = np.linspace(0.0, 20.0, 401)
    solved = partial_response(coach, f)
    from_vehicle = plotting.plot_acceleration_psd(coach, 160 / 3.6, "ore-b176-high", f)
    from_solved = plotting.plot_acceleration_psd(solved, 160 / 3.6, "ore-b176-high")
    for a, b in zip(from_vehicle.get_lines(), from_solved.get_lines(), strict=True):
        assert_allclose(b.get_ydata(), a.get_ydata(), rtol=1e-14)
    with pytest.raises(ParameterError, match="frequency_hz: not allowed with a PartialResponse"):
        plotting.plot_partial_responses(solved, f)
