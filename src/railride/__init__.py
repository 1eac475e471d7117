"""railride: vertical ride comfort of a two-bogie railway coach with a flexible carbody.

The model is that of [1]; SI units are used throughout the library. Theory, accuracy,
nomenclature and the paper's slips: docs/index.md.

The main entry points, one per stage of the pipeline, are available from the package::

    import railride as rr

    coach = rr.preset()                               # or rr.load_vehicle("car.toml")
    result = rr.ride_comfort(coach, [120 / 3.6, 160 / 3.6], track="ore-b176-high")
    print(result.n_mv_en12299)                        # (speeds, points)

They are imported on first use (PEP 562), so that ``import railride`` and
``railride --version`` stay fast; ``from railride.<stage>.<module> import …`` works as well.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from railride.errors import (
    AccuracyWarning,
    DataFileError,
    ParameterError,
    RailrideError,
    VehicleFileError,
)

__version__ = "0.1.0"
"""The package version: the one source (pyproject.toml reads it from here)."""

_command_line_process = False
"""True once :func:`railride.cli.main` runs as the process's entry point (numpy not loaded
before it): the process is then railride's own, and :func:`railride.units.unit_registry`
may load pint without its dask support (0.1 s of import that railride never uses)."""

# public name -> module that defines it, imported when the name is first used
_LAZY: dict[str, str] = {
    # the vehicle
    "Vehicle": "railride.model.vehicle",
    "load_vehicle": "railride.model.vehicle",
    "preset": "railride.model.vehicle",
    "preset_text": "railride.model.vehicle",
    "assemble_model": "railride.model.assembly",
    "derived_parameters": "railride.model.assembly",
    "modal_analysis": "railride.model.modal",
    # track spectra and profiles
    "TRACK_NAMES": "railride.track.registry",
    "track_spectrum": "railride.track.registry",
    "TrackSpectrum": "railride.track.spectra",
    "synthesize_profile": "railride.track.profile",
    "read_profile_csv": "railride.track.measured",
    "estimate_track_psd": "railride.track.estimate",
    "TrackPsdResult": "railride.track.estimate",
    # frequency domain
    "geometric_filter": "railride.frequency.geometric_filter",
    "partial_response": "railride.frequency.response",
    "carbody_response": "railride.frequency.response",
    "acceleration_psd": "railride.frequency.psd",
    # ride comfort and sweeps
    "ride_comfort": "railride.pipeline.ride",
    "RideComfort": "railride.pipeline.ride",
    "parameter_sweep": "railride.pipeline.sweep",
    "ParameterSweep": "railride.pipeline.sweep",
    "write_sweep_csv": "railride.pipeline.sweep",
    # time domain and records
    "simulate": "railride.timedomain.simulate",
    "simulate_on_profile": "railride.timedomain.measured_track",
    "SimulationResult": "railride.timedomain.simulate",
    "evaluate_acceleration": "railride.timedomain.evaluate",
    "EvaluationResult": "railride.timedomain.evaluate",
    "read_acceleration_csv": "railride.io.records",
    "evaluate_file": "railride.io.records",
    # report
    "write_report": "railride.report.build",
    # design studies on Dask
    "load_study": "railride.study.spec",
    "run_study": "railride.study.run",
    "sobol_indices": "railride.study.sensitivity",
    # optimisation (design studies)
    "optimize_vehicle": "railride.study.optimize",
    "OptimisationResult": "railride.study.optimize",
    # units at the boundary
    "kmh_to_m_s": "railride.units",
    "m_s_to_kmh": "railride.units",
}

__all__ = [
    "AccuracyWarning",
    "DataFileError",
    "ParameterError",
    "RailrideError",
    "VehicleFileError",
    "__version__",
    "Vehicle",
    "load_vehicle",
    "preset",
    "preset_text",
    "assemble_model",
    "derived_parameters",
    "modal_analysis",
    "TRACK_NAMES",
    "track_spectrum",
    "TrackSpectrum",
    "synthesize_profile",
    "read_profile_csv",
    "estimate_track_psd",
    "TrackPsdResult",
    "geometric_filter",
    "partial_response",
    "carbody_response",
    "acceleration_psd",
    "ride_comfort",
    "RideComfort",
    "parameter_sweep",
    "ParameterSweep",
    "write_sweep_csv",
    "simulate",
    "simulate_on_profile",
    "SimulationResult",
    "evaluate_acceleration",
    "EvaluationResult",
    "read_acceleration_csv",
    "evaluate_file",
    "write_report",
    "load_study",
    "run_study",
    "sobol_indices",
    "optimize_vehicle",
    "OptimisationResult",
    "kmh_to_m_s",
    "m_s_to_kmh",
]

if TYPE_CHECKING:  # what the lazy names are, for type checkers and editors
    from railride.frequency.geometric_filter import geometric_filter
    from railride.frequency.psd import acceleration_psd
    from railride.frequency.response import carbody_response, partial_response
    from railride.io.records import evaluate_file, read_acceleration_csv
    from railride.model.assembly import assemble_model, derived_parameters
    from railride.model.modal import modal_analysis
    from railride.model.vehicle import Vehicle, load_vehicle, preset, preset_text
    from railride.pipeline.ride import RideComfort, ride_comfort
    from railride.pipeline.sweep import ParameterSweep, parameter_sweep, write_sweep_csv
    from railride.report.build import write_report
    from railride.study.optimize import OptimisationResult, optimize_vehicle
    from railride.study.run import run_study
    from railride.study.sensitivity import sobol_indices
    from railride.study.spec import load_study
    from railride.timedomain.evaluate import EvaluationResult, evaluate_acceleration
    from railride.timedomain.simulate import SimulationResult, simulate
    from railride.track.profile import synthesize_profile
    from railride.track.registry import TRACK_NAMES, track_spectrum
    from railride.track.spectra import TrackSpectrum
    from railride.units import kmh_to_m_s, m_s_to_kmh


def __getattr__(name: str) -> Any:
    """Import a public name's module on first use (PEP 562)."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'railride' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later look-ups are plain attribute reads
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
