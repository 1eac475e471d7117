"""``railride report`` for a general vehicle (issue 9): ten imported modes, two equipment
items, series-stiffness dampers — figures that do not apply are named, not drawn, and the
mode-contribution figure holds each carbody coordinate's term of the acceleration PSD."""

import csv
import importlib.util
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.cli import main
from railride.frequency.psd import acceleration_psd
from railride.frequency.response import carbody_response
from railride.model.vehicle import load_vehicle, preset
from railride.report.build import compute_report
from railride.report.contributions import mode_contributions
from railride.track.registry import track_spectrum

GENERAL = Path(__file__).parent / "data" / "general.toml"
SPEEDS = np.array([60.0, 200.0]) / 3.6
F = np.linspace(0.0, 20.0, 401)
RTOL = 1e-10  # the CSVs carry 12 significant digits; rounding of the last digit


@pytest.fixture(scope="module")
def general():
    return load_vehicle(GENERAL)


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """The report written by the CLI (one run: rendering the figures is what costs)."""
    folder = tmp_path_factory.mktemp("general") / "report"
    assert main(["report", str(GENERAL), "-o", str(folder), "--speeds", "60,200"]) == 0
    return folder


def read_csv(path):
    with path.open(encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array(rows[1:], dtype=float)


def test_the_fixture_is_the_vehicle_of_the_issue(general):
    assert len(general.carbody_modes) == 10 and len(general.equipment) == 2
    assert general.secondary_damper_series_stiffness == 1.2e6
    assert general.primary_damper_series_stiffness == 5e6


def test_the_fixture_is_what_its_script_writes():
    spec = importlib.util.spec_from_file_location("make_general", GENERAL.with_name(
        "make_general.py"))
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert GENERAL.read_text(encoding="utf-8") == script.general_text()


def test_asymmetric_vehicle_skips_the_partial_responses_with_a_reason(written):
    names = {p.stem for p in written.glob("*.png")}
    assert names == {"geometric_filter", "response_functions", "acceleration_psd",
                     "mode_contributions", "comfort_vs_speed", "sperling_vs_speed"}
    assert not (written / "partial_responses.csv").exists()
    page = (written / "index.html").read_text(encoding="utf-8")
    assert "Not shown for this vehicle" in page and "not symmetric about the carbody" in page
    # the note stands where the figure would be, between the filter and the response functions
    assert (page.index('id="geometric_filter"') < page.index('id="partial_responses"')
            < page.index('id="response_functions"'))
    assert "Eigenvalues of the symmetric and antisymmetric 4-DOF" not in page


def test_symmetric_general_vehicle_keeps_the_partial_responses():
    report = compute_report(preset().replace(carbody__bending_modes=4), speeds_m_s=SPEEDS[:1],
                            frequency_hz=F)
    assert report.skipped == ()
    assert "partial_responses" in [f.spec.name for f in report.figures]


def test_contributions_csv_holds_every_carbody_coordinate_and_the_total(general, written):
    header, data = read_csv(written / "mode_contributions.csv")
    keys = ["bounce", "pitch", *(f"T{n}" for n in range(2, 12))]
    unit = " [(m s^-2)^2/Hz]"
    expected = ["frequency [Hz]"]
    for point in ("centre", "bogie1", "bogie2"):
        expected += [f"{point}_{k}{unit}" for k in keys]
        expected += [f"{point}_total{unit}", f"{point}_sum_of_terms{unit}"]
    assert header == expected
    columns = dict(zip(header, data.T, strict=True))
    # the total is the acceleration PSD of eq 67, as in acceleration_psd.csv
    spectra = acceleration_psd(carbody_response(general, data[:, 0], 160 / 3.6),
                               track_spectrum("ore-b176-high"))
    for j, point in enumerate(("centre", "bogie1", "bogie2")):
        assert_allclose(columns[f"{point}_total{unit}"], spectra.acceleration_psd_m2_s4_hz[j],
                        rtol=RTOL, atol=1e-300)
        terms = sum(columns[f"{point}_{k}{unit}"] for k in keys)
        assert_allclose(columns[f"{point}_sum_of_terms{unit}"], terms, rtol=1e-9)
    # the pitch term vanishes at the centre (arm x − L/2 = 0); not above the bogies
    assert np.all(columns[f"centre_pitch{unit}"] == 0.0)
    assert np.max(columns[f"bogie1_pitch{unit}"]) > 1e-3


def test_terms_sum_to_the_total_when_added_as_complex_numbers(general):
    response = carbody_response(general, F, 160 / 3.6)
    spectrum = track_spectrum("ore-b176-high")
    c = mode_contributions(response, spectrum)
    # |Σₖ hₖ|²ω⁴G is the total; Σₖ|hₖ|²ω⁴G is not (cross terms): both checked
    x = np.array([13.2, *response.model.bogie_abscissae])
    h = response.contributions(x).sum(axis=0)
    assert_allclose(h, response.at(x), rtol=1e-12, atol=1e-18)
    cross = c.total_m2_s4_hz - c.sum_of_terms_m2_s4_hz
    assert np.max(np.abs(cross[1])) > 1e-3 * np.max(c.total_m2_s4_hz[1])  # not negligible
    assert c.terms_m2_s4_hz.shape == (12, 3, F.size)


def test_vehicle_table_lists_the_new_parameters(written):
    with (written / "vehicle.csv").open(encoding="utf-8") as fh:
        rows = {(r["section"], r["key"]): r for r in csv.DictReader(fh)}
    assert float(rows[("carbody", "mode")]["value"]) == 10
    assert float(rows[("secondary", "vertical_damper_series_stiffness")]["value"]) == 1.2e6
    assert float(rows[("primary", "vertical_damper_series_stiffness")]["value"]) == 5e6
    assert float(rows[("equipment.transformer", "mass")]["value"]) == 2500.0
    assert float(rows[("equipment.tank", "position")]["value"]) == 17.5
    assert rows[("equipment.tank", "damping")]["unit"] == "N*s/m"
    assert ("carbody", "bending_stiffness") not in rows  # EI does not enter imported modes
    page = (written / "index.html").read_text(encoding="utf-8")
    assert "total vertical stiffness of its mounts" in page


def test_beam_vehicle_with_more_modes_lists_bending_modes():
    from railride.report.tables import vehicle_rows

    rows = {(s, k): v for s, k, _, v, _ in vehicle_rows(preset().replace(
        carbody__bending_modes=6))}
    assert rows[("carbody", "bending_modes")] == 6
    assert ("carbody", "bending_modes") not in {(s, k) for s, k, *_ in vehicle_rows(preset())}
