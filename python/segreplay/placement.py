"""Where a replay puts the program on the arm: the ``place`` argument of
:func:`segreplay.replay` and ``segreplay replay --place``.

A placement is the rigid transform that puts the program's frame, and the
environment given in it, into the arm's base frame: ``(x, y, z)`` (m) is
where the program's origin lies in the arm's base frame and the optional
yaw (degrees, about z; ``spatial3`` only) turns the program's frame.
``"auto"`` (the default) lets the core choose: the identity when the whole
path, with each approach's search, is inside the arm's well-conditioned
workspace (smallest singular value of the position Jacobian ≥ 0.10 m/rad,
every joint ≥ 5° from its limit), else the translation that maximises the
path's worst margin (see ``rust/core/src/replay/placement.rs``). Traces and
metrics stay in the program's frame; the placement used is in
:attr:`segreplay.ReplayTrace.place`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from .errors import DataError
from .validate import real

__all__ = ["IDENTITY", "Place", "from_core", "parse_place", "to_core"]

#: A placement ``(x, y, z, yaw_deg)``: m, m, m, degrees.
Place = tuple[float, float, float, float]

#: The identity placement (the program's frame is the arm's base frame).
IDENTITY: Place = (0.0, 0.0, 0.0, 0.0)


def parse_place(value: Any) -> Place | None:
    """``value`` as a placement, ``None`` for ``"auto"``.

    Accepts ``"auto"``, ``"X,Y,Z[,YAW_DEG]"`` (the CLI's spelling) or a
    sequence of 3 or 4 real numbers.

    Examples
    --------
    >>> parse_place("0,0,0.3")
    (0.0, 0.0, 0.3, 0.0)
    >>> parse_place("auto") is None
    True
    """
    if isinstance(value, str):
        text = value.strip()
        if text == "auto":
            return None
        parts = [p.strip() for p in text.split(",")]
        try:
            numbers = [float(p) for p in parts]
        except ValueError:
            numbers = []
        if len(numbers) not in (3, 4):
            raise DataError(
                f"place: expected 'auto' or X,Y,Z[,YAW_DEG] in m and degrees, got {value!r}", "place"
            ) from None
        value = numbers
    if isinstance(value, (bytes, bytearray)) or not isinstance(value, Sequence) or len(value) not in (3, 4):
        raise DataError(
            f"place: expected 'auto' or 3 or 4 numbers (x, y, z[, yaw_deg]), got {repr(value)[:40]}", "place"
        )
    xyz = [real(v, f"place[{i}]") for i, v in enumerate(value)]
    yaw = xyz[3] if len(xyz) == 4 else 0.0
    return (xyz[0], xyz[1], xyz[2], yaw)


def to_core(place: Place | None) -> tuple[float, float, float, float] | None:
    """``place`` as the core takes it (the yaw in radians)."""
    if place is None:
        return None
    return (place[0], place[1], place[2], math.radians(place[3]))


def from_core(place: Sequence[float]) -> Place:
    """The core's placement ``(x, y, z, yaw_rad)`` as ``(x, y, z, yaw_deg)``."""
    x, y, z, yaw = (float(v) for v in place)
    return (x, y, z, math.degrees(yaw))
