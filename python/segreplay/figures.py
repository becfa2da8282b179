"""Figures (PNG): demonstration traces, stiffness over time, replay against demonstration, segment timeline.

Each ``figure_*`` function builds a :class:`matplotlib.figure.Figure` (no
pyplot, no global state, no display: rendering uses the Agg canvas) and each
``plot_*`` function writes that figure atomically to a ``.png`` file and
returns its path. Segment spans are ``(t_start, t_end, kind)`` triples, kind
``"free"`` or ``"contact"`` (others are drawn in further colours).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from numpy.typing import ArrayLike, NDArray

from .demonstration import Demonstration, check_rows, check_time
from .errors import DataError
from .estimation import ImpedanceEstimate
from .fileio import atomic_path

__all__ = [
    "Span",
    "check_spans",
    "figure_demonstration",
    "figure_replay",
    "figure_stiffness",
    "figure_timeline",
    "plot_demonstration",
    "plot_replay",
    "plot_stiffness",
    "plot_timeline",
    "save_png",
    "spans_of",
]

Span = tuple[float, float, str]
AXES = ("x", "y", "z")
AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")
KIND_COLOURS = {"contact": "tab:orange", "free": "tab:gray"}
OTHER_COLOURS = ("tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")
DPI = 120


def check_spans(spans: Iterable[Sequence[object]], name: str = "spans") -> list[Span]:
    """``spans`` as a list of ``(t_start, t_end, kind)`` with finite ``t_start < t_end``.

    Raises
    ------
    DataError
        Naming ``name`` and the first bad span.
    """
    out: list[Span] = []
    for i, s in enumerate(spans):
        if len(s) != 3 or not isinstance(s[2], str):
            raise DataError(f"{name}[{i}]: expected (t_start, t_end, kind), got {s!r}", name, i)
        try:
            a, b = float(s[0]), float(s[1])  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise DataError(f"{name}[{i}]: times must be numbers, got {s[0]!r}, {s[1]!r}", name, i) from None
        if not (np.isfinite(a) and np.isfinite(b) and a < b):
            raise DataError(f"{name}[{i}]: need finite t_start < t_end, got {a!r}, {b!r}", name, i)
        out.append((a, b, s[2]))
    return out


def spans_of(program: object) -> list[Span]:
    """The ``(t_start, t_end, kind)`` spans of a program: a program JSON dict
    (``{"segments": [{"kind", "t_start", "t_end", ...}]}``) or any object whose
    ``segments`` have ``kind``, ``t_start`` and ``t_end`` attributes."""
    segments = program.get("segments") if isinstance(program, Mapping) else getattr(program, "segments", None)
    if not isinstance(segments, Sequence):
        raise DataError("program: no 'segments' list", "segments")
    raw: list[tuple[object, object, object]] = []
    for s in segments:
        if isinstance(s, Mapping):
            raw.append((s.get("t_start"), s.get("t_end"), s.get("kind")))
        else:
            raw.append((getattr(s, "t_start", None), getattr(s, "t_end", None), getattr(s, "kind", None)))
    return check_spans(raw, "segments")


def _kind_colours(spans: Sequence[Span]) -> dict[str, str]:
    colours = dict(KIND_COLOURS)
    extra = iter(OTHER_COLOURS * (1 + len(spans)))
    for _, _, kind in spans:
        if kind not in colours:
            colours[kind] = next(extra)
    return colours


def _shade(ax: Axes, spans: Sequence[Span], colours: Mapping[str, str], skip: Iterable[str] = ()) -> None:
    skipped = set(skip)
    for a, b, kind in spans:
        if kind not in skipped:
            ax.axvspan(a, b, color=colours[kind], alpha=0.18, lw=0)


def _legend_kinds(
    ax: Axes, spans: Sequence[Span], colours: Mapping[str, str], skip: Iterable[str] = ()
) -> None:
    kinds = [k for k in dict.fromkeys(s[2] for s in spans) if k not in set(skip)]
    if kinds:
        handles = [Patch(color=colours[k], alpha=0.3, label=k) for k in kinds]
        ax.legend(handles=handles, loc="upper right", fontsize="small", title="segments")


def save_png(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write ``fig`` to ``path`` (must end in ``.png``) atomically; returns the path."""
    target = Path(path)
    if target.suffix.lower() != ".png":
        raise DataError(
            f"{target}: figures are written as .png, got {target.suffix or 'no suffix'!r}", "path"
        )
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format="png", dpi=DPI)
    return target


def _intervals(demo: Demonstration, contact_intervals: Iterable[Sequence[float]] | None) -> list[Span]:
    raw = contact_intervals if contact_intervals is not None else demo.truth.get("contact_intervals", [])
    return check_spans(([a, b, "contact"] for a, b in raw), "contact_intervals")


def figure_demonstration(
    demo: Demonstration,
    *,
    contact_intervals: Iterable[Sequence[float]] | None = None,
    title: str | None = None,
) -> Figure:
    """Position and force over time with the contact intervals shaded (the poster's Fig. 5).

    Parameters
    ----------
    demo : Demonstration
    contact_intervals : sequence of (t0, t1), optional
        Default: ``demo.truth["contact_intervals"]`` when the demo has it.
    title : str, optional
    """
    spans = _intervals(demo, contact_intervals)
    colours = _kind_colours(spans)
    fig = Figure(figsize=(9, 5.5), layout="constrained")
    ax_p, ax_f = fig.subplots(2, 1, sharex=True)
    for k in range(3):
        ax_p.plot(demo.t, demo.p[:, k], color=AXIS_COLOURS[k], lw=1.0, label=AXES[k])
        ax_f.plot(demo.t, demo.f[:, k], color=AXIS_COLOURS[k], lw=1.0, label=f"f{AXES[k]}")
    for ax in (ax_p, ax_f):
        _shade(ax, spans, colours)
        ax.grid(True, alpha=0.3)
    ax_p.set_ylabel("tool-tip position (m)")
    ax_f.set_ylabel("force on environment (N)")
    ax_f.set_xlabel("time (s)")
    ax_p.legend(loc="upper left", fontsize="small", ncols=3)
    ax_f.legend(loc="upper left", fontsize="small", ncols=3)
    _legend_kinds(ax_p, spans, colours)
    fig.suptitle(title or "Demonstration")
    return fig


def figure_stiffness(
    est: ImpedanceEstimate,
    spans: Iterable[Sequence[object]] = (),
    *,
    title: str | None = None,
) -> Figure:
    """Stiffness over time with the segments shaded (the poster's Fig. 6).

    Top: the diagonal ``K_xx, K_yy, K_zz``; bottom: the singular values of
    ``K`` (log scale; a constrained direction stands out by orders of
    magnitude). Windows that were not identifiable are left blank.

    Parameters
    ----------
    est : ImpedanceEstimate
    spans : sequence of (t_start, t_end, kind)
        The program's segments; ``"contact"`` segments are shaded.
    title : str, optional
    """
    spans_ = check_spans(spans)
    t = check_time(est.t)
    k = np.asarray(est.K, dtype=np.float64)
    if k.shape != (len(t), 3, 3):
        raise DataError(f"K: expected ({len(t)},3,3), got {k.shape}", "K")
    ok = np.asarray(est.identifiable, dtype=bool) & np.isfinite(k).all(axis=(1, 2))
    k = np.where(ok[:, None, None], k, np.nan)
    sv = np.full((len(t), 3), np.nan)
    if ok.any():
        sv[ok] = np.linalg.svd(k[ok], compute_uv=False)
    colours = _kind_colours(spans_)
    fig = Figure(figsize=(9, 5.5), layout="constrained")
    ax_k, ax_s = fig.subplots(2, 1, sharex=True)
    for i in range(3):
        ax_k.plot(t, k[:, i, i], color=AXIS_COLOURS[i], lw=1.0, label=f"K{AXES[i]}{AXES[i]}")
        ax_s.plot(t, sv[:, i], lw=1.0, label=f"σ{i + 1}")
    for ax in (ax_k, ax_s):
        _shade(ax, spans_, colours, skip=("free",))
        ax.grid(True, alpha=0.3)
    if np.isfinite(sv).any() and np.nanmax(sv) > 0:
        ax_s.set_yscale("log")
    ax_k.set_ylabel("stiffness (N/m)")
    ax_s.set_ylabel("singular values of K (N/m)")
    ax_s.set_xlabel("time (s)")
    ax_k.legend(loc="upper left", fontsize="small", ncols=3)
    ax_s.legend(loc="upper left", fontsize="small", ncols=3)
    _legend_kinds(ax_k, spans_, colours, skip=("free",))
    fig.suptitle(title or f"Estimated stiffness (model {est.model}, window {est.window:g} s)")
    return fig


def _trace(
    trace: Mapping[str, ArrayLike],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    missing = [k for k in ("t", "p", "f") if k not in trace]
    if missing:
        raise DataError(f"trace: missing {missing[0]!r} (need t, p, f)", f"trace.{missing[0]}")
    try:
        t = check_time(trace["t"])
    except DataError as e:
        raise DataError(f"trace.{e}", "trace.t", e.index) from None
    out = []
    for name in ("p", "f"):
        try:
            out.append(check_rows(trace[name], name, len(t), 3))
        except DataError as e:
            raise DataError(f"trace.{e}", f"trace.{name}", e.index) from None
    return t, out[0], out[1]


def figure_replay(
    demo: Demonstration,
    trace: Mapping[str, ArrayLike],
    *,
    spans: Iterable[Sequence[object]] = (),
    title: str | None = None,
) -> Figure:
    """Replay against demonstration: position and force per axis (the poster's Fig. 7).

    Parameters
    ----------
    demo : Demonstration
    trace : mapping with ``"t"`` (N,), ``"p"`` (N, 3), ``"f"`` (N, 3)
        The replay (e.g. the arrays of ``trace.npz``); its time axis may
        differ from the demonstration's.
    spans : sequence of (t_start, t_end, kind), optional
        Segments to shade (``"contact"``).
    title : str, optional
    """
    t, p, f = _trace(trace)
    spans_ = check_spans(spans)
    colours = _kind_colours(spans_)
    fig = Figure(figsize=(11, 6), layout="constrained")
    axes = fig.subplots(2, 3, sharex=True)
    for k in range(3):
        for row, (ys_demo, ys_replay, unit) in enumerate(((demo.p, p, "m"), (demo.f, f, "N"))):
            ax = axes[row, k]
            ax.plot(demo.t, ys_demo[:, k], color="0.55", lw=1.4, label="demonstration")
            ax.plot(t, ys_replay[:, k], color=AXIS_COLOURS[k], lw=1.0, label="replay")
            _shade(ax, spans_, colours, skip=("free",))
            ax.grid(True, alpha=0.3)
            ax.set_title(f"{'p' if row == 0 else 'f'}{AXES[k]} ({unit})", fontsize="medium")
            if row == 1:
                ax.set_xlabel("time (s)")
    axes[0, 0].legend(loc="best", fontsize="small")
    fig.suptitle(title or "Replay against demonstration")
    return fig


def figure_timeline(
    spans: Iterable[Sequence[object]],
    *,
    t_range: tuple[float, float] | None = None,
    title: str | None = None,
) -> Figure:
    """The program's segments as bars on a time line, one row per kind.

    Parameters
    ----------
    spans : sequence of (t_start, t_end, kind)
        At least one.
    t_range : (t0, t1), optional
        The time axis limits (default: the spans' extent).
    title : str, optional
    """
    spans_ = check_spans(spans)
    if not spans_:
        raise DataError("spans: no segments to draw", "spans")
    colours = _kind_colours(spans_)
    kinds = list(dict.fromkeys(s[2] for s in spans_))
    fig = Figure(figsize=(9, 1.2 + 0.5 * len(kinds)), layout="constrained")
    ax = fig.subplots()
    for i, (a, b, kind) in enumerate(spans_):
        row = kinds.index(kind)
        ax.broken_barh([(a, b - a)], (row - 0.35, 0.7), color=colours[kind], alpha=0.8)
        ax.text((a + b) / 2, row, str(i), ha="center", va="center", fontsize="small")
    ax.set_yticks(range(len(kinds)), kinds)
    ax.set_ylim(-0.6, len(kinds) - 0.4)
    if t_range is None:
        t_range = (min(s[0] for s in spans_), max(s[1] for s in spans_))
    ax.set_xlim(*t_range)
    ax.set_xlabel("time (s)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.set_title(title or f"Task program: {len(spans_)} segments", fontsize="medium")
    return fig


def plot_demonstration(
    demo: Demonstration,
    path: str | os.PathLike[str],
    *,
    contact_intervals: Iterable[Sequence[float]] | None = None,
    title: str | None = None,
) -> Path:
    """Write :func:`figure_demonstration` to ``path`` (PNG); returns the path."""
    return save_png(figure_demonstration(demo, contact_intervals=contact_intervals, title=title), path)


def plot_stiffness(
    est: ImpedanceEstimate,
    spans: Iterable[Sequence[object]],
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
) -> Path:
    """Write :func:`figure_stiffness` to ``path`` (PNG); returns the path."""
    return save_png(figure_stiffness(est, spans, title=title), path)


def plot_replay(
    demo: Demonstration,
    trace: Mapping[str, ArrayLike],
    path: str | os.PathLike[str],
    *,
    spans: Iterable[Sequence[object]] = (),
    title: str | None = None,
) -> Path:
    """Write :func:`figure_replay` to ``path`` (PNG); returns the path."""
    return save_png(figure_replay(demo, trace, spans=spans, title=title), path)


def plot_timeline(
    spans: Iterable[Sequence[object]],
    path: str | os.PathLike[str],
    *,
    t_range: tuple[float, float] | None = None,
    title: str | None = None,
) -> Path:
    """Write :func:`figure_timeline` to ``path`` (PNG); returns the path."""
    return save_png(figure_timeline(spans, t_range=t_range, title=title), path)
