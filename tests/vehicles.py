"""Vehicle variants shared by the tests."""

import dataclasses

from railride.model.vehicle import preset


def variants():
    """Vehicles that differ from the preset in every group of parameters."""
    base = preset()
    return {
        "coach": base,
        "stiff-long-links-negative-hb": base.replace(
            secondary__longitudinal_stiffness=2e7, secondary__link_height_bogie=-0.35,
            secondary__vertical_damping=30e3, carbody__first_bending_frequency=8.0,
            carbody__first_bending_damping_ratio=0.05),
        "short-car": dataclasses.replace(
            base,
            name="short",
            carbody=dataclasses.replace(base.carbody, length=19.0, bogie_semi_spacing=6.5,
                                        mass=25000.0, pitch_inertia=8.0e5),
            bogie=dataclasses.replace(base.bogie, semi_wheelbase=1.1, mass=2500.0),
        ),
    }
