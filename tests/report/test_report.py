"""The main job, ``railride report`` (issue 5): files, embedding, folder rules, CLI."""

import base64
import csv
import os
import re
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from independent.test_full_model import full_model_matrices
from railride.cli import main
from railride.cli.reporting import parse_speeds
from railride.comfort import constants as cc
from railride.errors import ParameterError
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import carbody_response, partial_response
from railride.model.modal import modal_analysis
from railride.model.vehicle import preset
from railride.pipeline.ride import ride_comfort
from railride.report import build as report_module
from railride.report.build import MARKER_NAME, compute_report, long_wave_limits, write_report
from railride.track.registry import track_spectrum

SPEEDS = np.array([60.0, 120.0, 200.0]) / 3.6  # a short sweep keeps the tests quick
# CSV files carry 12 significant digits (railride.io.files.write_csv): rtol 1e-10 allows the
# rounding of the last digit; atol for values that are zero up to round-off.
RTOL, ATOL = 1e-10, 1e-15
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class Tags(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


def parse(path):
    parser = Tags()
    parser.feed(path.read_text(encoding="utf-8"))
    return parser.tags


def read_csv(path):
    with path.open(encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.fixture(scope="module")
def computed():
    return compute_report(preset(), speeds_m_s=SPEEDS)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    folder = tmp_path_factory.mktemp("reports") / "coach-report"
    return write_report(preset(), folder, speeds_m_s=SPEEDS)


def test_every_image_is_embedded_and_every_figure_has_its_files(written):
    folder = written.path_index.parent
    tags = parse(written.path_index)
    images = [attrs for tag, attrs in tags if tag == "img"]
    assert len(images) == len(written.figures) == 7  # issue 9 added mode_contributions
    for attrs, fig in zip(images, written.figures, strict=True):
        prefix = "data:image/png;base64,"
        assert attrs["src"].startswith(prefix)
        png = base64.b64decode(attrs["src"][len(prefix):], validate=True)
        assert png.startswith(PNG_SIGNATURE)
        assert png == fig.png.read_bytes()  # the embedded picture is the PNG file
        assert fig.png.parent == folder and fig.png.name == f"{fig.name}.png"
        root = ET.parse(fig.svg).getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
        header, data = read_csv(fig.csv)
        assert data.shape[0] > 1 and data.shape[1] == len(header)
        for cell in header:  # every column names its unit
            assert re.fullmatch(r"[^\[\]]+ \[[^\[\]]+\]", cell), cell
    assert (folder / MARKER_NAME).is_file()
    for table in written.tables:
        assert table.is_file() and table.parent == folder


def test_index_html_fetches_nothing(written):
    text = written.path_index.read_text(encoding="utf-8")
    assert "http://" not in text and "https://" not in text
    assert "<script" not in text.lower()
    folder = written.path_index.parent
    for tag, attrs in parse(written.path_index):
        assert tag not in ("link", "iframe", "object", "embed", "source", "video", "audio")
        if "src" in attrs:
            assert attrs["src"].startswith("data:image/png;base64,")
        if "href" in attrs:
            href = attrs["href"]
            # in-page anchors or files of the report folder itself
            assert href.startswith("#") or (folder / href).is_file(), href
    assert "url(" not in text  # no CSS that loads anything


def test_figure_csvs_equal_the_library_values(written):
    coach = preset()
    folder = written.path_index.parent
    _, gf = read_csv(folder / "geometric_filter.csv")
    f, v = gf[:, 0], 160 / 3.6
    # closed forms of eqs 32-33 (|Hf1+| = 4|cos(ω ac/V) cos(ω ab/V)| ...), written out here
    a = 2 * np.pi * f * coach.carbody.bogie_semi_spacing / v
    b = 2 * np.pi * f * coach.bogie.semi_wheelbase / v
    assert_allclose(gf[:, 1], 4 * np.abs(np.cos(a) * np.cos(b)), rtol=RTOL, atol=1e-12)
    assert_allclose(gf[:, 4], 4 * np.abs(np.cos(a) * np.sin(b)), rtol=RTOL, atol=1e-12)

    header, pr = read_csv(folder / "partial_responses.csv")
    partials = partial_response(coach, pr[:, 0]).reference_partials()
    assert header[3] == "abs_bogie_sym_bounce [-]"
    assert_allclose(pr[:, 3], np.abs(partials.bogie_sym_bounce), rtol=RTOL, atol=ATOL)
    assert_allclose(pr[:, 6], np.abs(partials.bogie_anti_pitch), rtol=RTOL, atol=ATOL)

    header, rf = read_csv(folder / "response_functions.csv")
    r = carbody_response(coach, rf[:, 0], np.array([80.0, 160.0, 250.0]) / 3.6)
    assert header[5] == "abs_bogie1_at_160_kmh [m/m]"
    assert_allclose(rf[:, 5], np.abs(r.bogie1[1]), rtol=RTOL, atol=ATOL)
    assert_allclose(rf[:, 9], np.abs(r.bogie2[2]), rtol=RTOL, atol=ATOL)

    header, ap = read_csv(folder / "acceleration_psd.csv")
    spectra = acceleration_psd(carbody_response(coach, ap[:, 0], v),
                               track_spectrum("ore-b176-high"))
    assert header[1] == "centre_acceleration_psd [(m s^-2)^2/Hz]"
    assert_allclose(ap[:, 1:4].T, spectra.acceleration_psd_m2_s4_hz, rtol=RTOL, atol=ATOL)

    # the comfort sweep, computed again from scratch
    again = ride_comfort(coach, SPEEDS)
    header, cs = read_csv(folder / "comfort_vs_speed.csv")
    assert header[:3] == ["speed [km/h]", "speed [m/s]", "centre_a_rms [m s^-2]"]
    assert_allclose(cs[:, 0], [60.0, 120.0, 200.0], rtol=RTOL)
    assert_allclose(cs[:, 2], again.a_rms_m_s2[:, 0], rtol=RTOL)
    assert_allclose(cs[:, 3], again.n_mv[:, 0], rtol=RTOL)
    assert_allclose(cs[:, 10], again.n_mv_en12299[:, 2], rtol=RTOL)
    _, sp = read_csv(folder / "sperling_vs_speed.csv")
    assert_allclose(sp[:, 2:], again.wz, rtol=RTOL)
    header, table = read_csv(folder / "comfort.csv")
    assert_allclose(table[:, header.index("bogie1_a_zp95 [m s^-2]")],
                    again.a_zp95_m_s2[:, 1], rtol=RTOL)


def test_tables_hold_the_vehicle_and_its_modes(written):
    coach = preset()
    folder = written.path_index.parent
    with (folder / "vehicle.csv").open(encoding="utf-8") as fh:
        rows = {(r["section"], r["key"]): r for r in csv.DictReader(fh)}
    assert float(rows[("carbody", "mass")]["value"]) == 34000.0
    assert rows[("carbody", "mass")]["unit"] == "kg"
    assert_allclose(float(rows[("carbody", "bending_stiffness")]["value"]),
                    coach.carbody.bending_stiffness, rtol=RTOL)
    assert_allclose(float(rows[("derived", "first_bending_frequency")]["value"]), 10.0,
                    rtol=RTOL)
    with (folder / "modes.csv").open(encoding="utf-8") as fh:
        modes = list(csv.DictReader(fh))
    assert_allclose([float(m["frequency [Hz]"]) for m in modes],
                    [m.frequency_hz for m in modal_analysis(coach)], rtol=RTOL)
    text = written.path_index.read_text(encoding="utf-8")
    for needle in ("Vehicle parameters", "Modes of vibration", "EN 12299", "eq 72",
                   "not taken from a publication", "no longitudinal degree of freedom",
                   "Eq 46 prints (L/2 − x)", "Eq 71 omits", "Eq 63 drops"):
        assert needle in text, needle


def test_long_wave_limits_follow_the_track_with_reduced_pitch():
    limits = long_wave_limits(preset(), 160 / 3.6)
    # |Hc| → 1 (DESIGN.md slip 1); at 1e-3 Hz the quasi-static error is O(f²) ~ 1e-6
    for key in ("abs_h_centre", "abs_h_bogie1", "abs_h_bogie2"):
        assert_allclose(limits[key], 1.0, rtol=1e-4)
    # the longitudinal links act as a pitch spring: the car pitches less than the slope.
    # Reference computed here, not copied from the docs: the static equilibrium of the
    # 8-DOF system assembled spring by spring (tests/independent/test_full_model.py, no
    # ± split) under the axle inputs ηj = dj of a unit slope; same O(f²) ~ 1e-6
    # quasi-static error as above -> rtol 1e-4
    coach = preset()
    _, _, stiffness, input_stiffness, _, _ = full_model_matrices(coach)
    ac, ab = coach.carbody.bogie_semi_spacing, coach.bogie.semi_wheelbase
    axle_positions = np.array([ac + ab, ac - ab, -ac + ab, -ac - ab])
    static = np.linalg.solve(stiffness, -input_stiffness @ axle_positions)
    assert_allclose(limits["pitch_per_slope"], static[1], rtol=1e-4)
    assert abs(static[1] - 1.0) > 0.1   # visibly not the full slope
    # without the links' lever arms (hc = hb = 0) the car pitches with the slope
    free = preset().replace(secondary__link_height_carbody=0.0,
                            secondary__link_height_bogie=0.0)
    assert_allclose(long_wave_limits(free, 160 / 3.6)["pitch_per_slope"], 1.0, rtol=1e-4)


def test_refuses_a_foreign_folder_and_leaves_it_untouched(tmp_path):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("my notes\n")
    (folder / "index.html").write_text("<p>my page</p>\n")
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    with pytest.raises(ParameterError, match=r"output folder '.*mine' is not empty and was not "
                                             r"created by railride report.*--force"):
        write_report(preset(), folder, speeds_m_s=SPEEDS)
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before


def test_cli_refusal_is_one_line_exit_2(tmp_path, capsys):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("my notes\n")
    assert main(["report", "--speeds", "100,200", "-o", str(folder)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not created by railride report" in err
    assert sorted(p.name for p in folder.iterdir()) == ["notes.txt"]


def test_force_writes_into_a_foreign_folder_and_deletes_nothing(tmp_path, capsys):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("my notes\n")
    code = main(["report", "--speeds", "100,200", "-o", str(folder), "--force"])
    assert code == 0
    assert (folder / "notes.txt").read_text() == "my notes\n"
    assert (folder / "index.html").is_file() and (folder / MARKER_NAME).is_file()
    out = capsys.readouterr().out
    assert f"wrote {folder / 'index.html'}" in out and re.search(r"in \d+\.\d s", out)


def test_rerun_into_its_own_folder(tmp_path):
    folder = tmp_path / "rep"
    first = write_report(preset(), folder, speeds_m_s=SPEEDS[:1])
    (folder / "my-notes.txt").write_text("kept\n")
    second = write_report(preset(), folder, speeds_m_s=SPEEDS[1:])
    assert second.path_index == first.path_index
    assert (folder / "my-notes.txt").read_text() == "kept\n"
    _, data = read_csv(folder / "comfort_vs_speed.csv")
    assert_allclose(data[:, 0], [120.0, 200.0], rtol=RTOL)  # replaced by the second run


def test_other_folder_cases(tmp_path, computed):
    # the folder rules need no new computation: write one computed report three ways
    empty = tmp_path / "empty"
    empty.mkdir()
    assert computed.write(empty).path_index.is_file()
    nested = tmp_path / "a" / "b"
    assert computed.write(nested).path_index.is_file()
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    with pytest.raises(ParameterError, match=r"output folder '.*file\.txt' is a file"):
        computed.write(a_file)
    with pytest.raises(ParameterError, match=r"output folder '.*file\.txt' is a file"):
        write_report(preset(), a_file, speeds_m_s=SPEEDS[:1])  # refused before computing


def test_a_failure_leaves_no_half_written_index(tmp_path, monkeypatch):
    def broken(*args, **kwargs):  # noqa: ARG001 (stands in for a plot function)
        raise RuntimeError("disk full while drawing")

    monkeypatch.setattr(report_module.plotting, "plot_sperling_vs_speed", broken)
    folder = tmp_path / "rep"
    with pytest.raises(RuntimeError, match="disk full"):
        write_report(preset(), folder, speeds_m_s=SPEEDS[:1])
    assert not (folder / "index.html").exists()
    assert not folder.exists()  # no folder holding only a marker
    assert list(tmp_path.iterdir()) == []  # and no hidden staging folder or .part file


def test_default_folder_and_speed_parsing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["report", "--speeds", "150", "--response-speeds", "100,200"]) == 0
    assert Path("railride-report/index.html").is_file()
    assert "wrote railride-report/index.html" in capsys.readouterr().out
    assert_allclose(parse_speeds("20:300:10"), np.arange(20, 301, 10) / 3.6, rtol=1e-12)
    assert_allclose(parse_speeds("80, 160,250"), np.array([80, 160, 250]) / 3.6, rtol=1e-12)


@pytest.mark.parametrize(("value", "message"), [
    ("fast", "expected numbers in km/h"),
    ("0,100", "0 km/h: expected a positive number"),
    ("300:20:10", "expected finite START <= STOP and STEP > 0"),
    ("20:300:0", "expected finite START <= STOP and STEP > 0"),
    ("1:100000:1", "expected at most 1000"),
])
def test_bad_speeds_exit_2(tmp_path, capsys, value, message):
    assert main(["report", "--speeds", value, "-o", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "'--speeds'" in err and message in err
    assert not (tmp_path / "r").exists()


def test_bad_track_exit_2(tmp_path, capsys):
    assert main(["report", "--track", "cobbles", "-o", str(tmp_path / "r")]) == 2
    assert "'ore-b176-high'" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_files_are_readable_like_any_new_file(written):
    mask = os.umask(0)
    os.umask(mask)
    assert (written.path_index.stat().st_mode & 0o777) == (0o666 & ~mask)


def test_the_same_input_gives_the_same_bytes_in_every_file(computed):
    again = compute_report(preset(), speeds_m_s=SPEEDS)
    first, second = computed.files(), again.files()
    assert sorted(first) == sorted(second) == sorted(computed.file_names())
    for name in first:
        assert first[name] == second[name], name
    svg = first["comfort_vs_speed.svg"].decode("utf-8")
    assert "<dc:date>" not in svg and 'id="' in svg


def test_compute_writes_nothing_and_write_writes_the_files(computed, tmp_path):
    assert list(tmp_path.iterdir()) == []
    result = computed.write(tmp_path / "rep")
    files = computed.files()
    for name, data in files.items():
        assert (tmp_path / "rep" / name).read_bytes() == data, name
    assert result.path_index == tmp_path / "rep" / "index.html"
    assert [f.name for f in result.figures] == [f.spec.name for f in computed.figures]


def test_every_figure_plots_the_arrays_its_csv_holds(computed):
    for figure in computed.figures:
        table = dict(zip(figure.table.header, figure.table.columns, strict=True))
        drawn = figure.draw()
        n_lines = 0
        for ax in drawn.axes:
            for line in ax.get_lines():
                y = np.asarray(line.get_ydata(), dtype=float)
                matches = [k for k, v in table.items()
                           if len(v) == len(y) and np.array_equal(np.asarray(v, float), y,
                                                                  equal_nan=True)]
                assert matches, (figure.spec.name, line.get_gid())
                n_lines += 1
        assert n_lines >= len(table) - 2, figure.spec.name  # every data column is drawn


def _overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_legends_cover_no_axes_and_stay_in_the_figure(computed):
    for figure in computed.figures:
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        fig = figure.draw()
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        renderer = canvas.get_renderer()
        page = fig.bbox
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            box = legend.get_window_extent(renderer)
            assert page.x0 - 1 <= box.x0 and box.x1 <= page.x1 + 1, figure.spec.name
            assert page.y0 - 1 <= box.y0 and box.y1 <= page.y1 + 1, figure.spec.name
            for other in fig.axes:
                assert not _overlap(box, other.get_window_extent(renderer)), figure.spec.name


def test_log_axes_show_no_empty_decade(computed):
    from test_plotting import assert_no_empty_decade

    logs = [ax for f in computed.figures for ax in f.draw().axes if ax.get_yscale() == "log"]
    assert len(logs) >= 5  # partial responses, 3 response panels, the log PSD
    for ax in logs:
        assert ax.get_xscale() == "log"  # resonances readable: log frequency axis
        assert_no_empty_decade(ax)


def test_a_one_speed_report_draws_every_series_it_lists():
    one = compute_report(preset(), speeds_m_s=SPEEDS[1:2])
    for figure in one.figures:
        for ax in figure.draw().axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            labelled = {line.get_label(): line for line in ax.get_lines()}
            for text in legend.get_texts():
                line = labelled[text.get_text()]
                finite = np.isfinite(np.asarray(line.get_ydata(), dtype=float)).sum()
                assert finite >= 1, text.get_text()
                assert finite >= 2 or line.get_marker() not in ("None", None, ""), \
                    (figure.spec.name, text.get_text())


def test_sperling_figure_draws_the_scale_as_bands_with_its_source(computed):
    figure = next(f for f in computed.figures if f.spec.name == "sperling_vs_speed")
    ax = figure.draw().axes[0]
    texts = {t.get_text() for t in ax.texts}
    assert "just noticeable" in texts and "clearly noticeable" in texts
    bottom, top = ax.get_ylim()
    edges = sorted({p.get_y() for p in ax.patches} | {p.get_y() + p.get_height()
                                                      for p in ax.patches})
    expected = sorted({bottom, top} | {b for b in (0.0, *cc.SPERLING_SCALE_LOWER_BOUNDS)
                                       if bottom < b < top})
    assert len(expected) >= 3  # at least two bands for the coach
    assert_allclose(edges, expected, rtol=1e-12)
    assert "Sperling & Betzhold (1956)" in ax.get_title()
    assert "Sperling and C. Betzhold" in computed.files()["index.html"].decode("utf-8")


def test_comfort_table_has_consistent_significant_figures(computed):
    from railride.report.tables import comfort_page_table, significant

    assert [significant(v) for v in (0.1, 0.0547, 1.0, 0.9996, 12.34, 0.0)] == \
        ["0.100", "0.0547", "1.00", "1.00", "12.3", "0"]
    text = comfort_page_table(computed.comfort)
    cells = re.findall(r'<td class="num[^"]*"(?: title="[^"]*")?>([^<]*)</td>', text)
    numbers = [c for i, c in enumerate(cells) if i % 13 != 0]  # skip the speed column
    assert numbers
    for cell in numbers:
        digits = cell.replace(".", "").lstrip("0")
        assert len(digits) == 3 or cell == "0", cell
