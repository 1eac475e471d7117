"""simulate on a general vehicle (issue 9, item 3): the first-order system with series-damper
states, a second formulation against the paper's ± systems, and the command line.

References: :meth:`railride.model.coupled.CoupledModel.axle_partials` (the frequency
domain, the same elements); the decoupled route of eqs 21–22 (the paper's vehicle run
through the general path must give the same record); the general vehicle file of
tests/independent/general_vehicle.py (10 imported modes, two equipment items, series
dampers in both stages).
"""

import csv
import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

import railride.timedomain.simulate as sim
from independent.general_vehicle import general_vehicle, general_vehicle_toml
from railride.cli import main
from railride.model.assembly import assemble_model
from railride.model.vehicle import load_vehicle, preset
from railride.timedomain.general import general_system
from railride.timedomain.random_track import simulate_on_track
from railride.timedomain.simulate import (
    default_run_in,
    simulate_axle_inputs,
    slowest_decay_time,
)

FS = 200.0


def multisine(n, seed=1, freqs=(0.7, 1.3, 4.1, 8.9, 12.0, 21.0)):
    """Independent multi-sine irregularities under the four axles and their rates."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS
    eta, rate = np.zeros((4, n)), np.zeros((4, n))
    for j in range(4):
        for f in freqs:
            w, ph = 2 * np.pi * f, rng.uniform(0, 2 * np.pi)
            eta[j] += 1e-3 * np.sin(w * t + ph)
            rate[j] += 1e-3 * w * np.cos(w * t + ph)
    return t, eta, rate


def paper_through_the_general_path():
    model = assemble_model(preset())
    general = dataclasses.replace(model, symmetric=None, antisymmetric=None)
    assert model.route == "decoupled" and general.route == "split"
    return model, general


@pytest.fixture(scope="module")
def general():
    return assemble_model(general_vehicle(6, 200))


def test_state_space_is_the_frequency_response(general):
    system = general_system(general)
    a, b, b1, n = system.state, system.input_value, system.input_rate, system.coordinates
    assert n == 14 and a.shape == (34, 34)  # one internal state per series damper (6)
    omega = 2 * np.pi * np.array([0.0, 0.5, 3.0, 9.0, 17.0, 40.0])
    h = general.coupled.axle_partials(omega)
    for w, hw in zip(omega, h, strict=True):
        x = np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b + 1j * w * b1)
        # measured 1.3e-14
        assert_allclose(x[:n], hw, rtol=0, atol=1e-11 * np.abs(hw).max())
    # series dampers carry no rate input; the ideal primary dampers do on the paper vehicle
    assert not np.any(b1)
    paper = general_system(assemble_model(preset()))
    assert np.any(paper.input_rate) and paper.state.shape == (16, 16)


def test_general_path_reproduces_the_decoupled_path_on_the_paper_vehicle():
    model, general = paper_through_the_general_path()
    t, eta, rate = multisine(4000)
    ref = simulate_axle_inputs(model, 30.0, t, eta, rate, x_m=[2.0, 20.0])
    new = simulate_axle_inputs(general, 30.0, t, eta, rate, x_m=[2.0, 20.0])
    # measured 2e-13 (acceleration) and 6e-14 (displacement) of the peak
    for a, b in ((new.acceleration_m_s2, ref.acceleration_m_s2),
                 (new.displacement_m, ref.displacement_m)):
        assert_allclose(a, b, rtol=0, atol=1e-10 * np.abs(b).max())
    assert_allclose(slowest_decay_time(general), slowest_decay_time(model), rtol=1e-10)
    assert_allclose(default_run_in(general), default_run_in(model), rtol=1e-10)
    on_track = [simulate_on_track(m, "ore-b176-high", 40.0, duration_s=20.0, seed=3)
                for m in (model, general)]
    acc = on_track[1].acceleration_m_s2
    ref_acc = on_track[0].acceleration_m_s2
    # measured 4e-12 of the peak
    assert_allclose(acc, ref_acc, rtol=0, atol=1e-10 * np.abs(ref_acc).max())
    assert on_track[1].run_in_s == on_track[0].run_in_s


def test_general_acceleration_from_the_equations_of_motion(general):
    t, eta, rate = multisine(6000, seed=2, freqs=(0.9, 2.2, 6.3))
    res = simulate_axle_inputs(general, 30.0, t, eta, rate, x_m=[3.0, 23.0])
    # central second difference of the displacement: O(h²ω²/12) of the acceleration
    d = res.displacement_m
    second = (d[:, 2:] - 2 * d[:, 1:-1] + d[:, :-2]) * FS**2
    acc = res.acceleration_m_s2[:, 1:-1]
    assert_allclose(second, acc, rtol=0, atol=(2 * np.pi * 6.3 / FS) ** 2 / 12 * 3
                    * np.abs(acc).max())


def test_general_chunks_change_round_off_only(general, monkeypatch):
    t, eta, rate = multisine(1000, seed=4)
    whole = simulate_axle_inputs(general, 30.0, t, eta, rate)
    monkeypatch.setattr(sim, "CHUNK_SAMPLES", 97)
    cut = simulate_axle_inputs(general, 30.0, t, eta, rate)
    scale = np.abs(whole.acceleration_m_s2).max()
    assert_allclose(cut.acceleration_m_s2, whole.acceleration_m_s2, rtol=0, atol=1e-11 * scale)


def test_cli_simulate_general_vehicle_file(tmp_path):
    path = tmp_path / "general.toml"
    path.write_text(general_vehicle_toml(10, 200), encoding="utf-8")
    vehicle = load_vehicle(path)
    assert len(vehicle.carbody_modes) == 10 and len(vehicle.equipment) == 2
    out = tmp_path / "run.csv"
    code = main(["simulate", str(path), "--speed", "160", "--duration", "4", "--seed", "7",
                 "-o", str(out)])
    assert code == 0
    with out.open() as fh:
        rows = list(csv.reader(fh))
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (800, 8)
    res = simulate_on_track(vehicle, "ore-b176-high", 160 / 3.6, duration_s=4.0, seed=7)
    # 12 significant digits in the file
    assert_allclose(data[:, 5:], res.acceleration_m_s2[:3].T, rtol=1e-10, atol=1e-13)
    assert np.all(np.isfinite(data)) and np.abs(data[:, 5:]).max() > 0.01
