"""Scoring a segmentation against a demonstration's ground truth.

The truth is what a simulated (or otherwise annotated) demonstration knows:
``contact_intervals`` (s, one ``[t_first, t_last]`` per contact),
``surface_normal`` (or one normal per surface under ``surfaces``) and the
surface stiffness. The program's consecutive contact segments (one contact
can be cut into several when its set of constrained directions changes) are
merged into one contact span before matching.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import DataError
from .program import TaskProgram

__all__ = ["contact_spans", "segmentation_scores", "truth_normals", "truth_stiffness"]


def contact_spans(program: TaskProgram) -> list[tuple[float, float, list[int]]]:
    """Maximal runs of consecutive contact segments: ``(t_start, t_end, segment indices)``."""
    spans: list[tuple[float, float, list[int]]] = []
    for i, s in enumerate(program.segments):
        if s.kind != "contact":
            continue
        if spans and spans[-1][2][-1] == i - 1:
            a, _, idx = spans[-1]
            spans[-1] = (a, s.t_end, [*idx, i])
        else:
            spans.append((s.t_start, s.t_end, [i]))
    return spans


def _unit(v: Any, field: str) -> NDArray[np.float64]:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    n = float(np.linalg.norm(a)) if a.shape == (3,) else 0.0
    if not np.isfinite(n) or n == 0.0:
        raise DataError(f"truth.{field}: expected a non-zero 3-vector", f"truth.{field}")
    return a / n


def truth_normals(truth: Mapping[str, Any]) -> list[NDArray[np.float64]]:
    """The true surface normals: every ``surfaces[i].normal`` if given, else ``surface_normal``
    (a curved surface, which has no one normal: ``surface_normal``, its mean over the contact)."""
    surfaces = truth.get("surfaces")
    if isinstance(surfaces, list) and surfaces:
        return [
            _unit(s["normal"], f"surfaces[{i}].normal")
            if "normal" in s
            else _unit(truth.get("surface_normal"), "surface_normal")
            for i, s in enumerate(surfaces)
        ]
    if "surface_normal" not in truth:
        raise DataError("truth: no surface_normal", "truth.surface_normal")
    return [_unit(truth["surface_normal"], "surface_normal")]


def truth_stiffness(truth: Mapping[str, Any]) -> float | None:
    """The (first) surface's true stiffness, N/m, if the truth has it."""
    for key in ("stiffness", "surface_stiffness"):
        if isinstance(truth.get(key), (int, float)):
            return float(truth[key])
    for holder in (truth.get("surfaces"), (truth.get("environment") or {}).get("surfaces")):
        if isinstance(holder, list) and holder and isinstance(holder[0].get("stiffness"), (int, float)):
            return float(holder[0]["stiffness"])
    return None


def _angle_deg(a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    return float(np.degrees(np.arccos(np.clip(abs(float(a @ b)), 0.0, 1.0))))


def _subspace_angle_deg(
    dirs: NDArray[np.float64], normals: list[NDArray[np.float64]], n: NDArray[np.float64]
) -> float:
    """Largest principal angle between span(dirs) and the span of the ``len(dirs)``
    true normals nearest to ``n`` (all of them if fewer)."""
    c = min(len(dirs), len(normals))
    truth = sorted(normals, key=lambda m: -abs(float(m @ n)))[:c]
    qa, _ = np.linalg.qr(np.asarray(dirs, dtype=np.float64).T)
    qb, _ = np.linalg.qr(np.asarray(truth, dtype=np.float64).T)
    sv = np.linalg.svd(qa.T @ qb, compute_uv=False)
    if len(dirs) > c:  # more directions than surfaces: the extra ones are wrong by definition
        return 90.0
    return float(np.degrees(np.arccos(np.clip(np.min(sv), 0.0, 1.0))))


def segmentation_scores(program: TaskProgram, truth: Mapping[str, Any]) -> dict[str, Any]:
    """How well ``program`` recovers the truth.

    Returns
    -------
    dict
        ``contacts_true`` and ``contacts_found`` (merged contact spans);
        ``boundary_error_max_s``: the largest distance of a span's start or end
        from its true contact's first / last sample (each true contact matched
        to the span overlapping it most; ``None`` if a contact was missed);
        ``normal_error_deg``: the largest angle between a contact segment's
        normal and the nearest true surface normal (the sign is checked too:
        a normal pointing into the surface counts as 180° off);
        ``directions_error_deg``: the same over every constrained direction;
        ``subspace_error_deg``: the largest principal angle between the span
        of a segment's constrained directions and the span of the true
        normals of as many surfaces (the identifiable quantity at an edge of
        two equally stiff surfaces, where K is isotropic in that plane and any
        orthonormal pair in it fits);
        ``stiffness_error_rel``: the largest relative error of a segment's
        ``stiffness_estimate`` against the true stiffness (``None`` if unknown).
    """
    if "contact_intervals" not in truth:
        raise DataError("truth: no contact_intervals", "truth.contact_intervals")
    intervals = np.asarray(truth["contact_intervals"], dtype=np.float64).reshape(-1, 2)
    normals = truth_normals(truth)
    spans = contact_spans(program)
    errors: list[float] = []
    missed = False
    for t0, t1 in intervals:
        overlaps = [min(b, t1) - max(a, t0) for a, b, _ in spans]
        if not overlaps or max(overlaps) <= 0.0:
            missed = True
            continue
        a, b, _ = spans[int(np.argmax(overlaps))]
        errors.append(float(max(abs(a - t0), abs(b - t1))))
    normal_err, dir_err, stiff_err, sub_err = 0.0, 0.0, 0.0, 0.0
    k_true = truth_stiffness(truth)
    for s in program.contact_segments:
        assert s.normal is not None and s.constrained_directions is not None
        n = _unit(s.normal, "normal")
        best = max(normals, key=lambda m: abs(float(m @ n)))
        wrong_side = float(best @ n) < 0.0
        normal_err = max(normal_err, 180.0 - _angle_deg(best, n) if wrong_side else _angle_deg(best, n))
        for d in s.constrained_directions:
            dir_err = max(dir_err, min(_angle_deg(m, _unit(d, "direction")) for m in normals))
        sub_err = max(sub_err, _subspace_angle_deg(np.asarray(s.constrained_directions), normals, n))
        if k_true is not None and s.stiffness_estimate is not None:
            stiff_err = max(stiff_err, abs(s.stiffness_estimate - k_true) / k_true)
    return {
        "contacts_true": len(intervals),
        "contacts_found": len(spans),
        "boundary_error_max_s": None if missed or not errors else max(errors),
        "normal_error_deg": normal_err if spans else None,
        "directions_error_deg": dir_err if spans else None,
        "subspace_error_deg": sub_err if spans else None,
        "stiffness_error_rel": stiff_err if spans and k_true is not None else None,
    }
