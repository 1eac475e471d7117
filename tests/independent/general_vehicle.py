"""A general vehicle for the time-domain tests: imported modes, equipment, series dampers.

The preset coach with its carbody given as N analytic free–free beam modes (eq 2) sampled
at stations and imported through the [[carbody.mode]] path, two elastically mounted
under-floor items placed asymmetrically (so the coupled route, no split), and vertical
dampers in series with a stiffness in both suspension stages.
"""

import dataclasses

import numpy as np

from railride.model import beam
from railride.model.carbody import beam_mode_indices
from railride.model.components import Equipment, TabulatedMode
from railride.model.vehicle import preset, preset_text

SECONDARY_SERIES = 1.2e6   # [N/m], each secondary vertical damper
PRIMARY_SERIES = 5.0e6     # [N/m], each primary vertical damper
EQUIPMENT = (Equipment("transformer", 2500.0, 10.0, 2.0e6, 15e3),
             Equipment("tank", 1200.0, 17.5, 1.2e6, 8e3))


def mode_tables(count, stations):
    """The beam modes n = 2 … count + 1 of the preset as tables at ``stations`` points."""
    body = preset().carbody
    x = np.linspace(0.0, body.length, stations)
    modes = []
    for n in beam_mode_indices(count):
        mm = beam.modal_mass(n, body.mass, body.length)
        km = beam.modal_stiffness(n, body.bending_stiffness, body.length)
        cm = beam.modal_damping(n, body.bending_stiffness, body.bending_damping, body.length)
        omega = np.sqrt(km / mm)
        modes.append(TabulatedMode(omega / (2 * np.pi), cm / (2 * mm * omega), mm, tuple(x),
                                   tuple(beam.mode_shape(n, x, body.length))))
    return tuple(modes)


def general_vehicle(count=6, stations=200):
    """The preset with ``count`` imported modes, two equipment items and series dampers."""
    vehicle = preset().replace(secondary__vertical_damper_series_stiffness=SECONDARY_SERIES,
                               primary__vertical_damper_series_stiffness=PRIMARY_SERIES)
    return dataclasses.replace(vehicle, carbody_modes=mode_tables(count, stations),
                               equipment=EQUIPMENT)


def general_vehicle_toml(count=10, stations=200):
    """The vehicle file of :func:`general_vehicle` (units in strings, as a user writes it)."""
    text = preset_text()
    for key in ("first_bending_frequency", "first_bending_damping_ratio"):
        text = "\n".join(line for line in text.splitlines()
                         if not line.startswith(key)) + "\n"
    text = text.replace("[primary]", f'vertical_damper_series_stiffness = "{SECONDARY_SERIES} '
                                      'N/m"\n\n[primary]')
    text += f'vertical_damper_series_stiffness = "{PRIMARY_SERIES / 1e6} MN/m"\n'
    for m in mode_tables(count, stations):
        text += (f"\n[[carbody.mode]]\nfrequency = \"{float(m.frequency)!r} Hz\"\n"
                 f"damping_ratio = {float(m.damping_ratio)!r}\n"
                 f"modal_mass = \"{float(m.modal_mass)!r} kg\"\n"
                 f"x = [{', '.join(repr(float(v)) for v in m.x)}]\n"
                 f"shape = [{', '.join(repr(float(v)) for v in m.shape)}]\n")
    for e in EQUIPMENT:
        text += (f'\n[[equipment]]\nname = "{e.name}"\nmass = "{e.mass / 1e3} t"\n'
                 f'position = "{e.position} m"\nstiffness = "{e.stiffness / 1e6} MN/m"\n'
                 f'damping = "{e.damping / 1e3} kN*s/m"\n')
    return text
