"""Scoring a replay against the program it replayed (:func:`evaluate`): contact
losses, the force error against the demonstrated profile, the path error
along the surface and the impact peak, all from the simulation's true
contact force along the replay environment's surface normals."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from .linalg import unit
from .program import TaskProgram
from .replay_environment import resolve_environment
from .surface_geometry import distance_normal
from .trace import MODES, ReplayTrace
from .validate import real

__all__ = ["evaluate"]

Array = NDArray[np.float64]


def _runs_below(x: NDArray[np.bool_], min_len: int) -> int:
    """How many maximal runs of True in ``x`` last at least ``min_len`` samples."""
    if x.size == 0:
        return 0
    padded = np.concatenate([[False], x, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    lengths = edges[1::2] - edges[::2]
    return int(np.count_nonzero(lengths >= min_len))


def _demo_time(trace: ReplayTrace, seg: Any, a: int, b: int) -> Array:
    """Demonstration time of the trace's rows ``a..=b`` (aligned at the segment's detected onset)."""
    out: Array = seg.t_start + (trace.t[a : b + 1] - trace.t[a])
    return out


def _normal_force(
    trace: ReplayTrace, surfaces: list[dict[str, Any]], seg_normals: Array, a: int, b: int
) -> tuple[Array, Array]:
    """The surface a contact segment (rows ``a..=b``, program normals ``seg_normals``)
    pressed — the one whose normal at the tip is closest to the program's — its
    normal (a plane: ``(3,)``; a curved one: ``(N, 3)``, per sample at the tip)
    and the true normal force along it, ``(N,)`` N."""
    if not surfaces:
        n = unit(seg_normals.mean(axis=0))
        return n, -(trace.f_true @ n)
    best: tuple[float, Array] | None = None
    for s in surfaces:
        if s.get("shape", "plane") == "plane":
            m: Array = unit(s["normal"])
        else:
            m = distance_normal(s, trace.p)[1]
        m_ab = m if m.ndim == 1 else m[a : b + 1]
        score = float(np.mean(np.sum(m_ab * seg_normals, axis=-1)))
        if best is None or score > best[0]:
            best = (score, m)
    assert best is not None
    n = best[1]
    fn = -(trace.f_true @ n) if n.ndim == 1 else -np.sum(trace.f_true * n, axis=1)
    return n, fn


def evaluate(
    trace: ReplayTrace,
    program: TaskProgram,
    env: Any = None,
    *,
    loss_threshold: float = 0.5,
    loss_duration: float = 0.005,
    grace: float = 0.1,
    impact_window: float = 0.2,
) -> dict[str, Any]:
    """Score a replay against the program it replayed.

    Everything is computed from the TRUE contact force along the replay
    environment's surface normal (for each contact segment, the surface whose
    normal is closest to the segment's); on a curved surface (a sphere, a
    cylinder) along its normal at the contact point, sample by sample, and
    against the program's normal along the path (``normal_path``).

    Returns
    -------
    dict
        ``completed`` (bool) and ``reason`` (when not completed);
        ``contact_losses``: after ``grace`` (100 ms) from a contact segment's
        first touch, each time the normal force stays below
        ``loss_threshold`` (0.5 N) for ``loss_duration`` (5 ms) or more;
        ``force_rms_error_rel``: RMS of the normal force minus the
        demonstrated profile (aligned at the detected contact onset) over the
        contact segments (an edge: the force vector along the constrained
        directions against the demonstrated pushes), divided by the mean
        demonstrated force
        (``None`` when contact never happened); ``path_rms_error``: RMS of
        the tip's distance from the demonstrated tangential path, along the
        surface, m; ``impact_peak``: the largest normal force within
        ``impact_window`` of a first touch, N; ``contact_segments``: how many
        of the program's contact segments were reached.
    """
    loss_threshold = real(loss_threshold, "loss_threshold")
    loss_duration = real(loss_duration, "loss_duration", lo=0.0)
    grace = real(grace, "grace", lo=0.0)
    impact_window = real(impact_window, "impact_window", lo=0.0)
    env_d = resolve_environment(env).to_dict() if env is not None else trace.env
    surfaces = env_d["surfaces"]
    dt = float(np.median(np.diff(trace.t))) if trace.t.size > 1 else 1e-3
    min_len = max(1, round(min(loss_duration / dt, trace.t.size + 1.0)))
    losses, reached, peak = 0, 0, 0.0
    err2: list[Array] = []
    demanded: list[Array] = []
    path2: list[Array] = []
    previous_end = 0
    for k, seg in enumerate(program.segments):
        if seg.kind != "contact":
            continue
        rows = np.flatnonzero((trace.segment == k) & (trace.mode == MODES.index("contact")))
        if rows.size == 0:
            continue
        assert seg.normal is not None and seg.force_profile is not None and seg.tangential_path is not None
        reached += 1
        a, b = int(rows[0]), int(rows[-1])
        n, fn = _normal_force(trace, surfaces, seg.normal_at(_demo_time(trace, seg, a, b)), a, b)
        # The first touch of this segment: skip the tail of the previous
        # contact (the tool still touches while it lifts off after the switch
        # to free motion), which is not this segment's impact; without a lift
        # (contiguous contact segments) the touch is the segment's start.
        start = previous_end
        if start > 0 and trace.penetration[start - 1] > 0.0:
            lifted = np.flatnonzero(trace.penetration[start : b + 1] <= 0.0)
            start = start + int(lifted[0]) if lifted.size else b + 1
        touching = np.flatnonzero(trace.penetration[start : b + 1] > 0.0)
        touch = start + int(touching[0]) if touching.size else a
        previous_end = b + 1
        after = trace.t[touch : b + 1] - trace.t[touch]
        window = fn[touch : b + 1]
        losses += _runs_below(window[after >= grace] < loss_threshold, min_len)
        peak = max(peak, float(np.max(window[after <= impact_window], initial=0.0)))
        tau = seg.t_start + (trace.t[a : b + 1] - trace.t[a])
        profile = seg.force_profile
        assert seg.constrained_directions is not None
        dirs = np.asarray(seg.constrained_directions, dtype=np.float64)
        if len(dirs) == 1:
            f_demo = np.interp(tau, profile.t, profile.force)
            err2.append((fn[a : b + 1] - f_demo) ** 2)
            demanded.append(f_demo)
        else:
            # An edge (or corner): the constrained force as a vector in the
            # span of the constrained directions, against the demonstrated
            # pushes along them (rotation-invariant within that span).
            pushes = np.stack([np.interp(tau, profile.t, row) for row in profile.directions], axis=1)
            f_vec = -(trace.f_true[a : b + 1] @ dirs.T)
            err2.append(np.sum((f_vec - pushes) ** 2, axis=1))
            demanded.append(np.linalg.norm(pushes, axis=1))
        path = seg.tangential_path
        p_demo = np.column_stack([np.interp(tau, path.t, path.p[:, i]) for i in range(3)])
        d = trace.p[a : b + 1] - p_demo
        n_ab = n if n.ndim == 1 else n[a : b + 1]
        d_along = d - (d * n_ab).sum(axis=-1, keepdims=True) * n_ab
        path2.append(np.sum(d_along**2, axis=1))
    metrics: dict[str, Any] = {"completed": bool(trace.completed)}
    if not trace.completed:
        metrics["reason"] = trace.end
    metrics["contact_segments"] = reached
    metrics["contact_losses"] = losses
    if err2:
        e, f_d, p2 = np.concatenate(err2), np.concatenate(demanded), np.concatenate(path2)
        mean = float(np.mean(f_d))
        metrics["force_rms_error_rel"] = float(np.sqrt(np.mean(e)) / mean) if mean > 0 else None
        metrics["path_rms_error"] = float(np.sqrt(np.mean(p2)))
    else:
        metrics["force_rms_error_rel"] = None
        metrics["path_rms_error"] = None
    metrics["impact_peak"] = peak
    return metrics
