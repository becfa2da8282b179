"""The exact geometry of an environment's surfaces in their JSON form (the
core's contact law uses the same definitions, ``rust/core/src/sim/surface_geometry.rs``):
the signed distance of points from a surface (> 0 in free space) and the
unit normal, into free space, at the closest point. A plane's distance is
``n·(x − p)``; a sphere's ``±(|x − c| − R)``; a cylinder's the same with the
distance from its axis, ``+`` outside, ``−`` inside (a bowl, a pipe)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["distance_normal"]

Array = NDArray[np.float64]


def distance_normal(surface: Mapping[str, Any], x: Any) -> tuple[Array, Array]:
    """Signed distances ``(N,)`` (m) of the points ``x`` ``(N, 3)`` from
    ``surface`` (an environment-JSON surface dict) and the unit normals
    ``(N, 3)`` into free space at the closest points."""
    pts = np.asarray(x, dtype=np.float64).reshape(-1, 3)
    shape = surface.get("shape", "plane")
    if shape == "plane":
        n = np.asarray(surface["normal"], dtype=np.float64)
        d = (pts - np.asarray(surface["point"], dtype=np.float64)) @ n
        return d, np.broadcast_to(n, pts.shape).copy()
    r = pts - np.asarray(surface["center"], dtype=np.float64)
    if shape == "cylinder":
        a = np.asarray(surface["axis"], dtype=np.float64)
        r = r - np.outer(r @ a, a)
    length = np.linalg.norm(r, axis=1)
    u = np.where(length[:, None] > 0.0, r / np.where(length > 0.0, length, 1.0)[:, None], [0.0, 0.0, 1.0])
    radius = float(surface["radius"])
    if surface.get("side", "outside") == "inside":
        return radius - length, -u
    return length - radius, u
