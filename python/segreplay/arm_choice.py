"""Which simulated arm replays a program when the caller says ``arm="auto"``."""

from __future__ import annotations

from typing import Literal

import numpy as np

from .program import TaskProgram

__all__ = ["PLANAR_TOLERANCE", "choose_arm"]

#: How far (m) from the X–Z plane a program's path may stray for the planar arm.
PLANAR_TOLERANCE: float = 2e-3


def choose_arm(program: TaskProgram) -> Literal["planar2", "spatial3"]:
    """``"planar2"`` when every path and the start pose stay in the X–Z plane
    (|y| < :data:`PLANAR_TOLERANCE`), else ``"spatial3"``.

    The planar arm moves only in that plane (DESIGN.md § Conventions), so a
    demonstration that leaves it needs the arm with a base yaw joint.
    """
    ys = np.concatenate([s.path.p[:, 1] for s in program.segments] + [program.start_pose[1:2]])
    return "planar2" if float(np.max(np.abs(ys))) < PLANAR_TOLERANCE else "spatial3"
