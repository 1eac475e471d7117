"""Figures (issue 5): each runs with and without an Axes and plots the model's values."""

import itertools

import matplotlib
import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.testing import assert_allclose

from railride.comfort import constants as cc
from railride.errors import ParameterError
from railride.frequency.geometric_filter import geometric_filter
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
    hf = geometric_filter(F, V, coach.carbody.bogie_semi_spacing, coach.bogie.semi_wheelbase)
    ax = plotting.plot_geometric_filter(hf, ax=ax_in)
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
    solved = partial_response(coach, F)
    ax = plotting.plot_partial_responses(solved, ax=ax_in)
    assert isinstance(ax, Axes) and (ax is ax_in or not given)
    partials = partial_response(coach, F).reference_partials()
    got = lines(ax)
    assert len(got) == 6
    for gid, *_ in plotting.partial_response_curves(solved):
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
    fig = plotting.plot_response_functions(carbody_response(coach, F, speeds), axes=axes_in)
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
    spectrum = track_spectrum("ore-b176-high")
    spectra = acceleration_psd(carbody_response(coach, F, V), spectrum)
    ax = plotting.plot_acceleration_psd(spectra, ax=ax_in)
    assert isinstance(ax, Axes) and (ax is ax_in or not given)
    got = lines(ax)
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
    expected = [(lo, min(hi, top_n)) for lo, hi in itertools.pairwise(edges)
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


def test_bad_inputs_are_parameter_errors():
    coach = preset()
    hf = geometric_filter(F, V, coach.carbody.bogie_semi_spacing, coach.bogie.semi_wheelbase)
    with pytest.raises(ParameterError, match="partial = 'coach': expected a PartialResponse"):
        plotting.plot_partial_responses("coach")
    with pytest.raises(ParameterError, match="ax = 3: expected a matplotlib Axes"):
        plotting.plot_geometric_filter(hf, ax=3)
    with pytest.raises(ParameterError, match=r"speed = -1\.0 m/s: expected a positive"):
        acceleration_psd(carbody_response(coach, F, -1.0), track_spectrum("ore-b176-high"))
    two = geometric_filter(F, [40.0, 50.0], 9.5, 1.28)
    with pytest.raises(ParameterError, match="expected one speed"):
        plotting.plot_geometric_filter(two)
    spectra = acceleration_psd(carbody_response(coach, F, [40.0, 50.0]),
                               track_spectrum("ore-b176-high"))
    with pytest.raises(ParameterError, match="expected one speed"):
        plotting.plot_acceleration_psd(spectra)
    with pytest.raises(ParameterError, match="scale = 'loglog': expected one of 'linear', 'log'"):
        plotting.plot_acceleration_psd(spectra, scale="loglog")
    with pytest.raises(ParameterError, match="expected 3 matplotlib Axes"):
        plotting.plot_response_functions(carbody_response(coach, F, [V]), axes=[new_axes()])
    with pytest.raises(ParameterError, match="expected a RideComfort"):
        plotting.plot_sperling_vs_speed({"wz": 1})
    with pytest.raises(ParameterError, match=r"partial = Vehicle.*expected a PartialResponse"):
        plotting.plot_partial_responses(coach)  # a vehicle is not a result
    with pytest.raises(ParameterError, match="strictly increasing"):
        partial_response(coach, [2.0, 1.0])


def test_log_psd_option_spans_only_decades_with_data():
    coach = preset()
    spectra = acceleration_psd(carbody_response(coach, F, V), track_spectrum("ore-b176-high"))
    ax = plotting.plot_acceleration_psd(spectra, scale="log")
    assert ax.get_yscale() == "log" and ax.get_xscale() == "log"
    assert_allclose(lines(ax)["centre"].get_ydata(), spectra.acceleration_psd_m2_s4_hz[0],
                    rtol=RTOL)
    assert_no_empty_decade(ax)


def assert_no_empty_decade(ax):
    """Every decade of a log ordinate holds plotted data within the x range."""
    lo_x, hi_x = ax.get_xlim()
    lo, hi = ax.get_ylim()
    values = []
    for line in ax.get_lines():
        x, y = np.asarray(line.get_xdata(), float), np.abs(np.asarray(line.get_ydata(), float))
        keep = (x >= lo_x) & (x <= hi_x) & np.isfinite(y) & (y > 0)
        values.append(y[keep])
    data = np.concatenate(values)
    assert data.size
    assert np.log10(hi) - np.log10(data.max()) < 1.0, (hi, data.max())
    assert np.log10(max(data.min(), lo)) - np.log10(lo) < 1.0, (lo, data.min())


def test_partial_response_curves_follow_the_result_fields(monkeypatch):
    """A model whose ReferencePartials has another field gets another curve, no code change."""
    import dataclasses

    solved = partial_response(preset(), F)
    partials = solved.reference_partials()
    extra = dataclasses.make_dataclass(
        "MorePartials", [(f.name, np.ndarray) for f in dataclasses.fields(partials)]
        + [("bogie_sym_bending3", np.ndarray)])
    more = extra(**{f.name: getattr(partials, f.name) for f in dataclasses.fields(partials)},
                 bogie_sym_bending3=partials.bogie_sym_bounce * 0.5)
    monkeypatch.setattr(type(solved), "reference_partials", lambda self: more)  # noqa: ARG005 (a method)
    curves = plotting.partial_response_curves(solved)
    assert [c[0] for c in curves][-1] == "bogie_sym_bending3"
    labels = {c[0]: c[2] for c in curves}
    assert labels["bogie_anti_pitch"] == "|Hcbη2⁻|  bogie, antisym. pitch input (eq 60)"
    assert "bending3 input" in labels["bogie_sym_bending3"]
    ax = plotting.plot_partial_responses(solved)
    assert_allclose(lines(ax)["bogie_sym_bending3"].get_ydata(),
                    np.abs(partials.bogie_sym_bounce) * 0.5, rtol=RTOL)
