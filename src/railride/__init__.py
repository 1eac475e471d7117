"""railride: vertical ride comfort of a two-bogie railway coach with a flexible carbody.

The model is that of [1]; SI units are used throughout the library. Theory, accuracy,
nomenclature and the paper's slips: docs/index.md.

References
----------
.. [1] M. Dumitriu, "Dynamic response of a two-bogie railway vehicle to the track
   vertical irregularities. Part I: theoretical elements," J. Eng. Sci. Technol. Rev.,
   vol. 8, no. 4, pp. 24-31, 2015.
"""

from railride.errors import AccuracyWarning, ParameterError, RailrideError, VehicleFileError

__version__ = "0.1.0"

__all__ = [
    "AccuracyWarning",
    "ParameterError",
    "RailrideError",
    "VehicleFileError",
    "__version__",
]
