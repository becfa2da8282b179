"""The JSON schema of a task program: its keys and the checks that load it.

Every check raises :class:`~segreplay.errors.DataError` with a one-line
message naming the field (``segments[2].normal: must be a unit vector``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import DataError

Array = NDArray[np.float64]

FORMAT = "segreplay.program"
VERSION = 1
UNIT_TOL = 1e-6

ANALYSIS_KEYS = (
    "f_on",
    "f_off",
    "dwell",
    "window",
    "model",
    "constrained_ratio",
    "min_segment",
    "onset_sigmas",
    "force_bias",
    "force_noise",
    "sample_rate",
    "path_rate",
)
FREE_KEYS = ("kind", "t_start", "t_end", "path", "exit")
CONTACT_KEYS = (
    *FREE_KEYS,
    "normal",
    "constrained_directions",
    "stiffness_estimate",
    "direction_stiffness",
    "identified",
    "force_profile",
    "tangential_path",
)
EXIT_KEYS: dict[str, tuple[str, ...]] = {
    "force_above": ("type", "threshold", "direction"),
    "force_below": ("type", "threshold", "dwell"),
    "path_end": ("type",),
    "time": ("type", "duration"),
}
#: Every key of the JSON form, per object (all required; no others allowed).
SCHEMA_KEYS: dict[str, tuple[str, ...]] = {
    "program": ("format", "version", "start_pose", "source", "analysis", "segments"),
    "source": ("sha256", "path"),
    "analysis": ANALYSIS_KEYS,
    "segment (free)": FREE_KEYS,
    "segment (contact)": CONTACT_KEYS,
    "path": ("t", "p"),
    "force_profile": ("t", "force", "directions"),
    **{f"exit ({k})": v for k, v in EXIT_KEYS.items()},
}


def _fail(field: str, reason: str) -> DataError:
    return DataError(f"{field}: {reason}", field)


def _obj(x: Any, field: str, keys: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(x, dict):
        raise _fail(field, f"expected an object, got {type(x).__name__}")
    for k in keys:
        if k not in x:
            raise _fail(f"{field}.{k}" if field else k, "missing")
    extra = [k for k in x if k not in keys]
    if extra:
        raise _fail(f"{field}.{extra[0]}" if field else str(extra[0]), "unknown key")
    return x


def _num(x: Any, field: str, minimum: float | None = None, positive: bool = False) -> float:
    if isinstance(x, bool) or not isinstance(x, int | float):
        raise _fail(field, f"expected a number, got {type(x).__name__}")
    v = float(x)
    if not math.isfinite(v):
        raise _fail(field, f"non-finite value {v}")
    if minimum is not None and v < minimum:
        raise _fail(field, f"must be >= {minimum}, got {v!r}")
    if positive and v <= 0:
        raise _fail(field, f"must be > 0, got {v!r}")
    return v


def _vec3(x: Any, field: str, unit: bool = False) -> Array:
    if not isinstance(x, list | tuple | np.ndarray) or len(x) != 3:
        raise _fail(field, "expected 3 numbers")
    v = np.array([_num(c, f"{field}[{i}]") for i, c in enumerate(x)], dtype=np.float64)
    if unit:
        # A unit vector has no entry above 1: refuse huge ones before squaring
        # them (1e300² overflows).
        big = float(np.max(np.abs(v)))
        norm = float(np.linalg.norm(v)) if big <= 2.0 else big
        if abs(norm - 1.0) > UNIT_TOL:
            raise _fail(field, f"must be a unit vector, has norm {norm!r}")
    return v


def _triple(v: Array) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _times(x: Any, field: str, t_start: float, t_end: float) -> Array:
    if not isinstance(x, list | tuple | np.ndarray) or len(x) == 0:
        raise _fail(field, "expected a non-empty list of times")
    t = np.array([_num(c, f"{field}[{i}]") for i, c in enumerate(x)], dtype=np.float64)
    steps = np.diff(t)
    if (steps <= 0).any():
        i = int(np.argmax(steps <= 0)) + 1
        raise DataError(f"{field}[{i}]: times not strictly increasing", field, i)
    slack = 1e-9 * (1.0 + abs(t_end))
    out = (t < t_start - slack) | (t > t_end + slack)
    if out.any():
        i = int(np.argmax(out))
        raise DataError(f"{field}[{i}]: time {t[i]!r} outside the segment [{t_start!r}, {t_end!r}]", field, i)
    return t
