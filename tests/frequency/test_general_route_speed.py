"""The general route's fast assembly (issue 9, performance) against a direct element-by-element
solve: Z(ω) = −ω²M + Σₑ sₑ(ω) bₑbₑᵀ, G(ω) = Σₑ sₑ(ω) bₑaₑᵀ, H = Z⁻¹G, then H S±ᵀ (eqs 17–18).

The reference below loops over the elements and multiplies in complex arithmetic, as the
route did before it was vectorised; the two differ only by rounding (tolerance 1e-12, far
above the 1e-15 observed, far below any physical effect)."""

from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from railride.frequency.response import partial_response
from railride.model.assembly import assemble_model
from railride.model.coupled import ANTISYMMETRIC_MODE_SIGNS, SYMMETRIC_MODE_SIGNS
from railride.model.vehicle import load_vehicle, preset

GENERAL = Path(__file__).parents[1] / "report" / "data" / "general.toml"
F = np.linspace(0.0, 20.0, 2001)


def direct(model, omega):
    coupled = model.coupled
    n = len(coupled.coordinates)
    z = np.zeros((omega.size, n, n), dtype=complex) - omega[:, None, None] ** 2 * coupled.mass
    g = np.zeros((omega.size, n, 4), dtype=complex)
    for e in coupled.elements:
        s = e.law.at(omega)[:, None, None]
        z += s * np.outer(e.connection, e.connection)
        if e.axle is not None:
            a = np.zeros((n, 4))
            a[:, e.axle] = e.connection
            g += s * a
    h = np.linalg.solve(z, g)
    return (h @ SYMMETRIC_MODE_SIGNS.T.astype(complex),
            h @ ANTISYMMETRIC_MODE_SIGNS.T.astype(complex))


@pytest.mark.parametrize("vehicle", [
    load_vehicle(GENERAL),
    preset().replace(carbody__bending_modes=6, secondary__vertical_damper_series_stiffness=1e6,
                     primary__vertical_damper_series_stiffness=4e6),
])
def test_fast_assembly_equals_the_direct_solve(vehicle):
    model = assemble_model(vehicle)
    sym, anti = direct(model, 2 * np.pi * F)
    routes = ["coupled"] + (["split"] if model.coupled.mirror is not None else [])
    for route in routes:
        p = partial_response(model, F, route=route)
        scale = np.max(np.abs(sym))
        assert_allclose(p.sym, sym, rtol=0, atol=1e-12 * scale)
        assert_allclose(p.anti, anti, rtol=0, atol=1e-12 * np.max(np.abs(anti)))
