"""Modal analysis against the eigenvalues of the full 8-DOF model (second formulation)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from independent.test_full_model import full_model_matrices
from railride.model.modal import modal_analysis
from vehicles import variants


@pytest.mark.parametrize("name", list(variants()))
def test_modes_are_the_eigenvalues_of_the_full_model(name):
    vehicle = variants()[name]
    M, C, K, _, _, _ = full_model_matrices(vehicle)
    n = 8
    A = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 0]
    ref_f = np.sort(np.abs(lam) / (2 * np.pi))
    ref_zeta = (-lam.real / np.abs(lam))[np.argsort(np.abs(lam))]
    modes = sorted(modal_analysis(vehicle), key=lambda m: m.frequency_hz)
    assert len(modes) == 8 and not any(m.overdamped for m in modes)
    assert_allclose([m.frequency_hz for m in modes], ref_f, rtol=1e-9)
    assert_allclose([m.damping_ratio for m in modes], ref_zeta, rtol=1e-8)


def test_dominant_coordinates_of_the_preset(coach):
    modes = modal_analysis(coach)
    by_name = {m.dominant_coordinate.split(" [")[0]: m for m in modes}
    assert 0.5 < by_name["carbody bounce zc"].frequency_hz < 1.5
    assert by_name["carbody pitch θc"].symmetry == "antisymmetric"
    # The bending mode sits just above the beam's 10 Hz: the suspension adds stiffness.
    assert 10.0 < by_name["symmetric bending T2"].frequency_hz < 10.5
    for m in modes:
        assert_allclose(sum(m.energy_share), 1.0, rtol=1e-12)


def test_overdamped_mode_is_reported(coach):
    heavy = coach.replace(primary__vertical_damping=4e5)
    modes = modal_analysis(heavy)
    assert len(modes) == 8
    assert any(m.overdamped and m.damping_ratio > 1 for m in modes)
