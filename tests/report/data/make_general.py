"""Regenerate ``general.toml``: a general vehicle for the report and CLI tests (issue 9).

Our own test input, not a reference: the preset coach with ten imported carbody modes
(the free–free beam modes n = 2 … 11 of the preset, sampled at 67 stations, with the
shapes of the antisymmetric ones tilted by a small symmetric part so the body is not
symmetric), two under-floor equipment items placed asymmetrically, and series stiffness
on the secondary and primary vertical dampers. Run ``python make_general.py`` here.
"""

from pathlib import Path

import numpy as np

from railride.model import beam
from railride.model.carbody import beam_mode_indices
from railride.model.vehicle import preset, preset_text

HERE = Path(__file__).parent


def general_text() -> str:
    """The TOML text of the general vehicle."""
    body = preset().carbody
    x = np.linspace(0.0, body.length, 67)
    lines = []
    for n in beam_mode_indices(10):
        mm = beam.modal_mass(n, body.mass, body.length)
        km = beam.modal_stiffness(n, body.bending_stiffness, body.length)
        omega = np.sqrt(km / mm)
        shape = beam.mode_shape(n, x, body.length)
        if n % 2:  # an asymmetric carbody: mix a little of mode 2 into the odd modes
            shape = shape + 0.05 * beam.mode_shape(2, x, body.length)
        lines += ["", "[[carbody.mode]]", f'frequency = "{omega / (2 * np.pi):.6f} Hz"',
                  "damping_ratio = 0.02", f'modal_mass = "{mm:.6f} kg"',
                  "x = [" + ", ".join(f"{v:.6f}" for v in x) + "]",
                  "shape = [" + ", ".join(f"{v:.9f}" for v in shape) + "]"]
    text = preset_text().replace('name = "coach"', 'name = "general"')
    text = text.replace("first_bending_frequency = 10.0      # [Hz]   — or: bending_stiffness "
                        "= EI [N m²]\n", "")
    text = text.replace("first_bending_damping_ratio = 0.02  # [-]    — or: bending_damping = "
                        "µI [N m² s]\n", "")
    text = text.replace("vertical_damping = 15e3             # czc, one damper [N s/m]",
                        "vertical_damping = 15e3\nvertical_damper_series_stiffness = "
                        '"1.2 MN/m"')
    text = text.replace("vertical_damping = 10e3             # czb, one damper [N s/m]",
                        'vertical_damping = 10e3\nvertical_damper_series_stiffness = "5 MN/m"')
    modes = "\n".join(lines)
    text = text.replace("\n[bogie]", modes + "\n\n[bogie]", 1)
    text += """
[[equipment]]
name = "transformer"
mass = "2.5 t"
position = "10.0 m"
stiffness = "2.0 MN/m"
damping = "15 kN*s/m"

[[equipment]]
name = "tank"
mass = "0.8 t"
position = "17.5 m"
stiffness = "1.0 MN/m"
damping = "5 kN*s/m"
"""
    return text


if __name__ == "__main__":
    (HERE / "general.toml").write_text(general_text(), encoding="utf-8")
