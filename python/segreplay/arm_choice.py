"""Which simulated arm replays a program when the caller says ``arm="auto"``."""

from __future__ import annotations

from typing import Literal

import numpy as np

from .placement import Place
from .program import TaskProgram

__all__ = ["PLANAR_TOLERANCE", "choose_arm"]

#: How far (m) from the X–Z plane a program's path may stray for the planar arm.
PLANAR_TOLERANCE: float = 2e-3


def choose_arm(program: TaskProgram, place: Place | None = None) -> Literal["planar2", "spatial3"]:
    """``"planar2"`` when every path and the start pose stay in one X–Z plane
    at the placement, else ``"spatial3"``.

    The planar arm moves only in its plane y = 0 (DESIGN.md § Conventions),
    so a demonstration that leaves it needs the arm with a base yaw joint.
    With ``place=None`` (the automatic placement, which moves a program to
    the planar arm's plane) the path's y may be any constant (a spread below
    2 × :data:`PLANAR_TOLERANCE`); with a placement ``(x, y, z, yaw_deg)``
    the placed path must have |y| < :data:`PLANAR_TOLERANCE` and no yaw.
    """
    ys = np.concatenate([s.path.p[:, 1] for s in program.segments] + [program.start_pose[1:2]])
    if place is None:
        planar = float(np.ptp(ys)) < 2.0 * PLANAR_TOLERANCE
    else:
        planar = place[3] == 0.0 and float(np.max(np.abs(ys + place[1]))) < PLANAR_TOLERANCE
    return "planar2" if planar else "spatial3"
