"""The sphere or cylinder a curved contact was demonstrated on, from the
program alone: the segment's path and its ``normal_path``.

On a sphere or a cylinder the outward normal is linear in the place,
``n = ±S (x − c)/r`` (``S = I`` or ``I − a aᵀ``), so the tangent tilt of the
normal out of the segment's mean normal is a linear field of the place's
tangent coordinates whose slopes are the principal curvatures ``±1/r``. The
field's principal curvatures tell the shape (two alike: a sphere; one of
them near zero, or a path that spreads along one direction only: a cylinder
whose axis is the direction across it), their sign the side (the normal
turning away from the centre along the path: outside; towards it: inside).
The centre and the radius are then the least squares of ``x_k = c + ρ n_k``
over the path (``ρ = ±r``; for a cylinder across the axis only).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .linalg import unit
from .program import Segment

__all__ = ["CYLINDER_RATIO", "MAX_RADIUS", "fit_curved_surface"]

#: A path that spreads in two directions is a cylinder when its smaller
#: principal curvature is below this share of the larger, else a sphere.
CYLINDER_RATIO: float = 1.0 / 3.0

#: A fitted radius above this (m) is no curved part: the segment is a plane.
MAX_RADIUS: float = 10.0

_Array = NDArray[np.float64]


def _tangent_basis(n: _Array) -> tuple[_Array, _Array]:
    helper = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = unit(helper - (helper @ n) * n)
    return e1, np.cross(n, e1)


def _centre_radius(x: _Array, n: _Array, axis: _Array | None) -> tuple[_Array, float]:
    """Least squares of ``x_k = c + ρ n_k`` (across ``axis`` for a cylinder)."""
    proj = np.eye(3) if axis is None else np.eye(3) - np.outer(axis, axis)
    # Per sample the three rows [proj | proj n_k] = proj x_k, stacked.
    a = np.hstack([np.tile(proj, (len(x), 1)), (n @ proj.T).reshape(-1, 1)])
    b = (x @ proj.T).reshape(-1)
    sol, *_ = np.linalg.lstsq(a, b, rcond=None)
    c, rho = np.asarray(sol[:3], dtype=np.float64), float(sol[3])
    if axis is not None:
        # The point of the axis nearest the path's centre.
        m = x.mean(axis=0)
        c = c + ((m - c) @ axis) * axis
    return c, rho


def fit_curved_surface(segment: Segment, min_place_spread: float) -> dict[str, Any] | None:
    """The sphere or cylinder (DESIGN.md's environment form, without the
    contact parameters) a contact segment with a ``normal_path`` slid on, or
    ``None`` (no ``normal_path``, a path too short to tell a curvature, or a
    radius above :data:`MAX_RADIUS`). ``min_place_spread`` (m) is the
    analysis setting ``normal_path.min_place_spread``: the smallest spread of
    the path (standard deviation along a tangent direction) that tells a
    curvature along it."""
    np_path = segment.normal_path
    if np_path is None or segment.normal is None or len(np_path.t) < 4:
        return None
    t = np_path.t
    n = np_path.n / np.linalg.norm(np_path.n, axis=1, keepdims=True)
    x = np.stack([np.interp(t, segment.path.t, segment.path.p[:, i]) for i in range(3)], axis=1)
    mean_n = unit(np.asarray(segment.normal, dtype=np.float64))
    e1, e2 = _tangent_basis(mean_n)
    basis = np.stack([e1, e2], axis=1)  # 3×2
    u = (x - x.mean(axis=0)) @ basis
    g = (n - n.mean(axis=0)) @ basis
    evals, evecs = np.linalg.eigh(u.T @ u / len(u))
    kept = [k for k in range(2) if evals[k] >= min_place_spread**2]
    if not kept:
        return None
    # The tilt's slopes along the kept principal directions of the place:
    # the shape operator restricted to them, in those coordinates.
    z = u @ evecs[:, kept]
    slopes = np.linalg.lstsq(z, g @ evecs[:, kept], rcond=None)[0]
    sym = 0.5 * (slopes + slopes.T)
    k_vals, k_vecs = np.linalg.eigh(sym)
    order = np.argsort(-np.abs(k_vals))
    k_vals, k_vecs = k_vals[order], k_vecs[:, order]
    directions = basis @ evecs[:, kept] @ k_vecs  # 3×len(kept), tangent principal directions
    if not np.isfinite(k_vals[0]) or abs(k_vals[0]) < 1.0 / MAX_RADIUS:
        return None
    if len(kept) == 1 or abs(k_vals[1]) < CYLINDER_RATIO * abs(k_vals[0]):
        # Curved along directions[:, 0] only: the axis lies across it.
        axis: _Array | None = unit(np.cross(mean_n, directions[:, 0]))
    else:
        axis = None
    c, rho = _centre_radius(x, n, axis)
    r = abs(rho)
    if not (np.isfinite(r) and 0.0 < r <= MAX_RADIUS):
        return None
    side = "outside" if rho > 0 else "inside"
    centre = [float(v) for v in c]
    if axis is None:
        return {"shape": "sphere", "center": centre, "radius": r, "side": side}
    axis_list = [float(v) for v in axis]
    return {"shape": "cylinder", "center": centre, "axis": axis_list, "radius": r, "side": side}
