"""segreplay: program robot contact tasks by demonstration.

A person shows a robot a contact task once; segreplay estimates the
environment's impedance from the recorded positions and forces, finds the
directions the environment constrains, cuts the demonstration into free and
contact segments and turns them into a task program for an impedance
controller.

The numerics run in a Rust core (``segreplay._core``) with the GIL released.
"""

from __future__ import annotations

from . import _core, datasets, sim
from .demonstration import Demonstration
from .errors import DataError, SegreplayError, SegreplayWarning
from .estimation import (
    ImpedanceEstimate,
    WlsDiagnostics,
    estimate_impedance,
    rolling_wls,
    rolling_wls_diagnostics,
)
from .execution import replay
from .linalg import svd3
from .metrics import evaluate
from .preprocess import Preprocessing, preprocess
from .program import TaskProgram
from .segmentation import SegmentationAnalysis, segment
from .teacher import TeacherRun, simulate_demonstration, simulate_teacher
from .trace import ReplayTrace

__version__: str = _core.__version__

__all__ = [
    "DataError",
    "Demonstration",
    "ImpedanceEstimate",
    "Preprocessing",
    "ReplayTrace",
    "SegmentationAnalysis",
    "SegreplayError",
    "SegreplayWarning",
    "TaskProgram",
    "TeacherRun",
    "WlsDiagnostics",
    "__version__",
    "datasets",
    "estimate_impedance",
    "evaluate",
    "preprocess",
    "replay",
    "rolling_wls",
    "rolling_wls_diagnostics",
    "segment",
    "sim",
    "simulate_demonstration",
    "simulate_teacher",
    "svd3",
]
