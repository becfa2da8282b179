"""Segmentation: a demonstration → a :class:`~segreplay.program.TaskProgram`.

:func:`segment` runs the Rust segmentation (``segreplay::program``) with the
GIL released; ``return_analysis=True`` also returns the per-sample
:class:`SegmentationAnalysis` a figure needs (contact mask, constrained
directions and singular values over time, the stiffness estimate).
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import NDArray

from . import _core
from .demonstration import check_rows, check_time
from .errors import DataError, SegreplayWarning
from .linalg import as_float64
from .program import Array, TaskProgram
from .validate import SEED_MAX, integer

__all__ = ["SegmentationAnalysis", "default_settings", "load_settings", "segment"]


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
    constraints : list of dict
        Per contact segment (program order): ``identified``,
        ``unidentified_reason``, ``normal_std_err_deg``, ``stiffness_interval``.
    bias_source : {"free_space", "given", "none"}
        Where the removed free-space force came from.
    free_space_force : (N, 3) array
        The free-space force removed, N.
    bias_drift : 3 floats
        Its change from the first free part to the last, N.
    contact_surfaces : list of dict
        The surface under each hysteresis contact (``normal``, ``level`` m,
        ``band`` m, ``penetration`` m, ``tolerance`` m: the height above it
        that still touches it), for the off-surface test.
    """

    t: Array
    contact: NDArray[np.bool_]
    raw_contact: NDArray[np.bool_]
    force_magnitude: Array
    singular_values: Array
    n_constrained: NDArray[np.uint8]
    K: Array
    identifiable: NDArray[np.bool_]
    constraints: list[dict[str, Any]]
    bias_source: str
    free_space_force: Array
    bias_drift: list[float]
    contact_surfaces: list[dict[str, Any]]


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


_LEGACY = (
    "f_on",
    "f_off",
    "dwell",
    "constrained_ratio",
    "min_segment",
    "onset_sigmas",
    "path_rate",
)
_IMPEDANCE = ("window", "model", "derivative_window", "derivative_order", "position_noise")


def default_settings() -> dict[str, Any]:
    """The analysis settings' documented defaults (``segreplay::segmentation::AnalysisSettings``), as a dict.

    Every field has its unit, meaning and reason in the Rust doc comment and in
    ``segreplay schema settings``; ``segreplay analyze --config FILE`` and
    ``sr.segment(settings=...)`` take any subset of them.
    """
    defaults: dict[str, Any] = json.loads(_core.analysis_settings_defaults())
    return defaults


def load_settings(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Analysis settings from a TOML or JSON file (any subset of the fields)."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except OSError as e:
        raise DataError(f"config: cannot read {os.fspath(path)!r}: {e.strerror}", "config") from None
    try:
        if p.suffix.lower() == ".toml":
            if sys.version_info >= (3, 11):
                import tomllib
            else:  # pragma: no cover - Python 3.10
                import tomli as tomllib

            data: Any = tomllib.loads(raw.decode("utf-8"))
        else:
            data = json.loads(raw.decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as e:
        raise DataError(f"config: {os.fspath(path)!r} is not valid TOML/JSON ({e})", "config") from None
    if not isinstance(data, dict):
        raise DataError(f"config: {os.fspath(path)!r} must hold a table of settings", "config")
    return data


def _merge(base: dict[str, Any], extra: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in extra.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = v
    return out


@overload
def segment(
    demo: Any,
    *,
    settings: Mapping[str, Any] | None = None,
    window: float | None = None,
    model: Literal["K", "KB", "KBM"] | None = None,
    f_on: float | None = None,
    f_off: float | None = None,
    dwell: float | None = None,
    constrained_ratio: float | None = None,
    min_segment: float | None = None,
    onset_sigmas: float | None = None,
    force_bias: tuple[float, float, float] | None = None,
    path_rate: float | None = None,
    derivative_window: float | None = None,
    derivative_order: int | None = None,
    position_noise: float | None = None,
    source: str | os.PathLike[str] | None = None,
    return_analysis: Literal[False] = False,
) -> TaskProgram: ...


@overload
def segment(
    demo: Any,
    *,
    settings: Mapping[str, Any] | None = None,
    window: float | None = None,
    model: Literal["K", "KB", "KBM"] | None = None,
    f_on: float | None = None,
    f_off: float | None = None,
    dwell: float | None = None,
    constrained_ratio: float | None = None,
    min_segment: float | None = None,
    onset_sigmas: float | None = None,
    force_bias: tuple[float, float, float] | None = None,
    path_rate: float | None = None,
    derivative_window: float | None = None,
    derivative_order: int | None = None,
    position_noise: float | None = None,
    source: str | os.PathLike[str] | None = None,
    return_analysis: Literal[True],
) -> tuple[TaskProgram, SegmentationAnalysis]: ...


def segment(
    demo: Any,
    *,
    settings: Mapping[str, Any] | None = None,
    window: float | None = None,
    model: Literal["K", "KB", "KBM"] | None = None,
    f_on: float | None = None,
    f_off: float | None = None,
    dwell: float | None = None,
    constrained_ratio: float | None = None,
    min_segment: float | None = None,
    onset_sigmas: float | None = None,
    force_bias: tuple[float, float, float] | None = None,
    path_rate: float | None = None,
    derivative_window: float | None = None,
    derivative_order: int | None = None,
    position_noise: float | None = None,
    source: str | os.PathLike[str] | None = None,
    return_analysis: bool = False,
) -> TaskProgram | tuple[TaskProgram, SegmentationAnalysis]:
    """Cut a demonstration into free and contact segments: a :class:`TaskProgram`.

    The free-space force (bias, drift) is measured on the recording's free
    parts; contact is force hysteresis above it (``f_on > f_off``, minimum
    ``dwell``) on a surface; each boundary goes to the local force onset /
    release; inside a contact, the constrained directions come from the
    sliding path, the friction-free push and the stiffness ``K``, stated with
    their standard error and whether the data identify them.

    Parameters
    ----------
    demo : Demonstration or any object with ``t``, ``p``, ``f``
        Uniformly sampled (resample first).
    settings : mapping, optional
        Analysis settings (any subset of :func:`default_settings`; nested
        ``impedance`` too). Unknown names are refused.
    window, model, derivative_window, derivative_order, position_noise
        Impedance estimation (see :func:`segreplay.estimate_impedance`); they
        override ``settings["impedance"]``.
    f_on, f_off, dwell, constrained_ratio, min_segment, onset_sigmas, path_rate
        Override the same settings (see :func:`default_settings`).
    force_bias : 3 floats, optional
        Known sensor bias, N; default: measured on the free parts.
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
        Bad or non-uniform data, bad settings.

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
    if model is not None and model not in ("K", "KB", "KBM"):
        raise DataError(f'model: expected "K", "KB" or "KBM", got {model!r}', "model")
    given = dict(settings or {})
    args = locals()
    for name in _LEGACY:
        if args[name] is not None:
            given[name] = float(args[name])
    imp = {n: args[n] for n in _IMPEDANCE if args[n] is not None}
    if derivative_order is not None:
        imp["derivative_order"] = integer(derivative_order, "derivative_order", lo=0, hi=SEED_MAX)
    if imp:
        given["impedance"] = _merge(dict(given.get("impedance") or {}), imp)
    if force_bias is not None:
        b = check_rows(np.atleast_2d(as_float64(force_bias, "force_bias")), "force_bias", 1, 3)[0]
        given["force_bias"] = [float(b[0]), float(b[1]), float(b[2])]
    try:
        text = json.dumps(given, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise DataError(f"settings: not JSON-able ({e})", "settings") from None
    core, a = _core.segment(t, p, f, text)
    program = TaskProgram._of(core)
    if program.analysis.bias_source == "none" and given.get("free_space") != "none":
        warnings.warn(
            "no free space to measure the force's bias in (the recording starts in contact or never "
            "leaves it): none removed",
            SegreplayWarning,
            stacklevel=2,
        )
    if source is not None:
        program = program.with_source(_sha256(source), os.fspath(source))
    if not return_analysis:
        return program
    keys = ("constraints", "bias_source", "free_space_force", "bias_drift", "contact_surfaces")
    extras = {k: a.pop(k) for k in keys}
    analysis = SegmentationAnalysis(t=t, **a, **extras)
    return program, analysis
