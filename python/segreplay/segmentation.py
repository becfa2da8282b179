"""Segmentation: a demonstration → a :class:`~segreplay.program.TaskProgram`.

:func:`segment` runs the Rust segmentation (``segreplay::program``) with the
GIL released; ``return_analysis=True`` also returns the per-sample
:class:`SegmentationAnalysis` a figure needs (contact mask, constrained
directions and singular values over time, the stiffness estimate).
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import NDArray

from . import _core
from .demonstration import check_rows, check_time
from .errors import DataError
from .linalg import as_float64
from .program import Array, TaskProgram
from .validate import integer

__all__ = ["SegmentationAnalysis", "segment"]


@dataclass(frozen=True, eq=False)
class SegmentationAnalysis:
    """Per-sample diagnostics of :func:`segment` (for figures such as the poster's Fig. 6).

    Attributes
    ----------
    t : (N,) array
        Sample times, s.
    contact : (N,) bool array
        Inside a contact segment (after the onset/release refinement).
    raw_contact : (N,) bool array
        Contact by the force hysteresis alone.
    force_magnitude : (N,) array
        ``|f − bias|``, N.
    singular_values : (N, 3) array
        Singular values of each window's stiffness, N/m, descending (NaN
        where the window is not identifiable).
    n_constrained : (N,) int array
        Constrained directions per window (0 in free space or when not identifiable).
    K : (N, 3, 3) array
        The stiffness estimate, N/m.
    identifiable : (N,) bool array
    """

    t: Array
    contact: NDArray[np.bool_]
    raw_contact: NDArray[np.bool_]
    force_magnitude: Array
    singular_values: Array
    n_constrained: NDArray[np.uint8]
    K: Array
    identifiable: NDArray[np.bool_]


def _sha256(path: str | os.PathLike[str]) -> str:
    """The SHA-256 of a file, or of a directory's files (a ROS 2 bag): names and contents in name order."""
    root = Path(path)
    files = sorted(f for f in root.rglob("*") if f.is_file()) if root.is_dir() else [root]
    h = hashlib.sha256()
    for f in files:
        if f != root:
            h.update(f.relative_to(root).as_posix().encode() + b"\0")
        with open(f, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
    return h.hexdigest()


@overload
def segment(
    demo: Any,
    *,
    window: float = 0.3,
    model: Literal["K", "KB", "KBM"] = "K",
    f_on: float | None = None,
    f_off: float | None = None,
    dwell: float = 0.03,
    constrained_ratio: float = 0.2,
    min_segment: float = 0.3,
    onset_sigmas: float = 4.0,
    force_bias: tuple[float, float, float] | None = None,
    path_rate: float = 100.0,
    derivative_window: float = 0.031,
    derivative_order: int = 5,
    position_noise: float | None = None,
    source: str | os.PathLike[str] | None = None,
    return_analysis: Literal[False] = False,
) -> TaskProgram: ...


@overload
def segment(
    demo: Any,
    *,
    window: float = 0.3,
    model: Literal["K", "KB", "KBM"] = "K",
    f_on: float | None = None,
    f_off: float | None = None,
    dwell: float = 0.03,
    constrained_ratio: float = 0.2,
    min_segment: float = 0.3,
    onset_sigmas: float = 4.0,
    force_bias: tuple[float, float, float] | None = None,
    path_rate: float = 100.0,
    derivative_window: float = 0.031,
    derivative_order: int = 5,
    position_noise: float | None = None,
    source: str | os.PathLike[str] | None = None,
    return_analysis: Literal[True],
) -> tuple[TaskProgram, SegmentationAnalysis]: ...


def segment(
    demo: Any,
    *,
    window: float = 0.3,
    model: Literal["K", "KB", "KBM"] = "K",
    f_on: float | None = None,
    f_off: float | None = None,
    dwell: float = 0.03,
    constrained_ratio: float = 0.2,
    min_segment: float = 0.3,
    onset_sigmas: float = 4.0,
    force_bias: tuple[float, float, float] | None = None,
    path_rate: float = 100.0,
    derivative_window: float = 0.031,
    derivative_order: int = 5,
    position_noise: float | None = None,
    source: str | os.PathLike[str] | None = None,
    return_analysis: bool = False,
) -> TaskProgram | tuple[TaskProgram, SegmentationAnalysis]:
    """Cut a demonstration into free and contact segments: a :class:`TaskProgram`.

    The impedance ``f = c + K p`` is estimated over sliding windows; contact
    is found by force hysteresis (``f_on > f_off``, minimum ``dwell``) and
    each boundary is moved to the force onset / release; inside a contact,
    the constrained directions are the right singular vectors of ``K`` with
    a singular value ≥ ``constrained_ratio`` × the largest, aggregated over
    the windows wholly inside the segment (friction-leaking stroke reversals
    left out), their sign set against the mean contact force.

    Parameters
    ----------
    demo : Demonstration or any object with ``t``, ``p``, ``f``
        Uniformly sampled (resample first).
    window, model, derivative_window, derivative_order, position_noise
        Impedance estimation (see :func:`segreplay.estimate_impedance`).
    f_on, f_off : float, optional
        Contact thresholds on ``|f − bias|``, N. Default ``f_on = max(10 σ_f,
        0.1 F₉₅)`` (σ_f: free-space force noise, F₉₅: 95th percentile of the
        force magnitude), ``f_off = f_on / 2``.
    dwell : float
        Minimum time in each contact state, s.
    constrained_ratio : float
        In (0, 1): singular-value fraction that counts as constrained.
    min_segment : float
        Shortest stretch of one set of constrained directions inside a contact, s.
    onset_sigmas : float
        Boundary refinement level in free-space force-noise σ (for a noisy
        sensor, on a moving average of up to 20 ms; dips shorter than 5 ms
        do not end a contact).
    force_bias : 3 floats, optional
        Known sensor bias, N; default: estimated from the free samples.
    path_rate : float
        Rate of the stored paths and force profiles, Hz.
    source : path, optional
        The demonstration file (or bag directory: its files' names and contents
        in name order): its SHA-256 and path go into ``program.source``.
    return_analysis : bool
        Also return the per-sample :class:`SegmentationAnalysis`.

    Returns
    -------
    TaskProgram, or (TaskProgram, SegmentationAnalysis) with ``return_analysis``.

    Raises
    ------
    DataError
        Bad or non-uniform data, bad parameters.

    Examples
    --------
    >>> import segreplay as sr
    >>> demo = sr.datasets.synthetic_contact_task(seed=0)
    >>> prog = sr.segment(demo)
    >>> [s.kind for s in prog.segments]
    ['free', 'contact', 'free']
    >>> round(prog.contact_segments[0].normal[2], 3)
    1.0
    """
    t = check_time(demo.t)
    p = check_rows(demo.p, "p", len(t), 3)
    f = check_rows(demo.f, "f", len(t), 3)
    if model not in ("K", "KB", "KBM"):
        raise DataError(f'model: expected "K", "KB" or "KBM", got {model!r}', "model")
    if force_bias is None:
        bias = None
    else:
        b = check_rows(np.atleast_2d(as_float64(force_bias, "force_bias")), "force_bias", 1, 3)[0]
        bias = (float(b[0]), float(b[1]), float(b[2]))
    core, a = _core.segment(
        t,
        p,
        f,
        float(window),
        model,
        float(derivative_window),
        integer(derivative_order, "derivative_order", lo=0),
        None if position_noise is None else float(position_noise),
        None if f_on is None else float(f_on),
        None if f_off is None else float(f_off),
        float(dwell),
        float(constrained_ratio),
        float(min_segment),
        float(onset_sigmas),
        bias,
        float(path_rate),
    )
    program = TaskProgram._of(core)
    if source is not None:
        program = program.with_source(_sha256(source), os.fspath(source))
    if not return_analysis:
        return program
    analysis = SegmentationAnalysis(t=t, **a)
    return program, analysis
