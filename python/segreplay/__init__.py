"""segreplay: program robot contact tasks by demonstration.

A person shows a robot a contact task once; segreplay estimates the
environment's impedance from the recorded positions and forces, finds the
directions the environment constrains, cuts the demonstration into free and
contact segments and turns them into a task program for an impedance
controller.
"""

from __future__ import annotations

from . import _core
from .errors import DataError, SegreplayError
from .linalg import svd3

__version__: str = _core.__version__

__all__ = [
    "DataError",
    "SegreplayError",
    "__version__",
    "svd3",
]
