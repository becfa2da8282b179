"""segreplay: program robot contact tasks by demonstration.

A person shows a robot a contact task once; segreplay estimates the
environment's impedance from the recorded positions and forces, finds the
directions the environment constrains, cuts the demonstration into free and
contact segments and turns them into a task program for an impedance
controller.

The numerics run in a Rust core (``segreplay._core``) with the GIL released.
"""

from __future__ import annotations

from . import _core, sim
from .demonstration import Demonstration
from .errors import DataError, SegreplayError
from .estimation import (
    ImpedanceEstimate,
    WlsDiagnostics,
    estimate_impedance,
    rolling_wls,
    rolling_wls_diagnostics,
)
from .linalg import svd3

__version__: str = _core.__version__

__all__ = [
    "DataError",
    "Demonstration",
    "ImpedanceEstimate",
    "SegreplayError",
    "WlsDiagnostics",
    "__version__",
    "estimate_impedance",
    "rolling_wls",
    "rolling_wls_diagnostics",
    "sim",
    "svd3",
]
