"""Plausibility checks on a recording: one-line warnings for common mistakes.

Two mistakes are frequent and silent, because the data stay numerically
fine:

- **A reversed force.** Many F/T sensors report the force *on the tool*;
  DESIGN.md's ``f`` is the force the tool exerts *on the environment*. With
  the right sign, the tool moves along the contact force while it approaches
  the surface (pressing down on a table, ``fz < 0``, comes after moving
  down). :func:`approach_checks` measures, before each force rise of the
  recording, how the approach displacement lines up with the force the
  rise builds up; :func:`warn_if_force_reversed` warns when the clear ones
  all point the other way.
- **Millimetres taken for metres.** A tool's workspace spans a metre or two;
  positions spanning tens or hundreds of "metres" were written in mm
  (:func:`warn_if_millimetres`).

Both warn with :class:`segreplay.SegreplayWarning` and never raise: data
that are hard to judge (no contact, no approach) pass silently.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from .errors import SegreplayWarning

__all__ = [
    "APPROACH_WINDOW",
    "CLEAR",
    "MIN_APPROACH",
    "MM_SPAN",
    "SMOOTHING",
    "ApproachCheck",
    "approach_checks",
    "force_looks_reversed",
    "warn_if_force_reversed",
    "warn_if_millimetres",
]

Array = NDArray[np.float64]

MM_SPAN = 10.0
"""Positions spanning more than this on an axis (m) are taken for millimetres."""

APPROACH_WINDOW = 0.3
"""How far back before the force onset the approach is measured, s."""

MIN_APPROACH = 2e-3
"""Shortest approach (m) that is judged; a tool resting on the surface is not."""

SMOOTHING = 0.02
"""Moving average applied to the force magnitude before contacts are found, s."""

CLEAR = 0.5
"""Alignment (cosine) beyond which a contact's approach is clear evidence of the force's sign."""


class _HasTPF(Protocol):
    @property
    def t(self) -> Array: ...
    @property
    def p(self) -> Array: ...
    @property
    def f(self) -> Array: ...


@dataclass(frozen=True)
class ApproachCheck:
    """How the approach before one force rise lines up with the force it builds up.

    Attributes
    ----------
    alignment : float
        Cosine between the approach displacement and the force built up in
        the rise: positive when the tool moves into the contact along the
        force it then exerts (the sign DESIGN.md wants), negative when reversed.
    approach : float
        Length of the approach displacement, m.
    onset, peak : float
        Times of the force onset and of the rise's largest force, s.
    rise : float
        Size of the force built up, N.
    """

    alignment: float
    approach: float
    onset: float
    peak: float
    rise: float


def approach_checks(demo: _HasTPF, window: float = APPROACH_WINDOW) -> list[ApproachCheck]:
    """One :class:`ApproachCheck` per contact of ``demo`` that can be judged.

    The force is taken relative to its median over the first 2 % of the
    recording (a demonstration starts in free space; a constant bias
    cancels) and smoothed over :data:`SMOOTHING`. A contact is a run above
    half the largest force, when that is more than 10 noise floors; its onset
    is the last sample before it below a fifth of the largest force. The
    approach is the displacement over the ``window`` seconds before the
    onset, cut short where the force was last above a fifth of the peak (so
    that it is free motion); the force built up is the mean force over the
    contact's part above 80 % of its own peak, minus the mean force over the
    approach. A contact whose onset is not in the recording, or whose
    approach is shorter than :data:`MIN_APPROACH`, is not judged.

    Why it works: to touch a surface the tool must move into it, along the
    surface normal; the force it then exerts on the environment points into
    the surface too, and its friction part points along the sliding. Both
    make the cosine positive for every correctly signed contact, whatever
    the approach angle, and negative when the sign is reversed.
    """
    with np.errstate(all="ignore"):  # huge or tiny values give inf/NaN cosines, which judge nothing
        return _approach_checks(demo, window)


def _approach_checks(demo: _HasTPF, window: float) -> list[ApproachCheck]:
    t, p, f = demo.t, demo.p, demo.f
    n = len(t)
    if n < 20:
        return []
    rel = f - np.median(f[: max(10, n // 50)], axis=0)
    mag = np.linalg.norm(rel, axis=1)
    dt = float(np.median(np.diff(t)))
    w = max(1, round(min(SMOOTHING / dt, n // 4))) if dt > 0 else 1
    smooth = np.convolve(mag, np.ones(w) / w, mode="same") if w > 1 else mag
    peak = float(np.max(smooth))
    noise = float(np.median(np.abs(np.diff(mag)))) / 0.6745
    if not peak > 10.0 * noise:
        return []
    high = np.concatenate([[False], smooth >= 0.5 * peak, [False]])
    edges = np.flatnonzero(np.diff(high.astype(np.int8)))
    checks: list[ApproachCheck] = []
    previous_end = 0
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        previous, previous_end = previous_end, int(stop)
        low = previous + np.flatnonzero(smooth[previous:start] < 0.2 * peak)
        if len(low) == 0:
            continue
        i_on = int(low[-1])
        # The approach: free space (below a fifth of the peak throughout) up to `window` s back.
        above = previous + np.flatnonzero(smooth[previous:i_on] >= 0.2 * peak)
        i_start = max(
            int(np.searchsorted(t, t[i_on] - window)), int(above[-1]) + 1 if len(above) else previous
        )
        d = p[i_on] - p[i_start]
        dist = float(np.linalg.norm(d))
        if dist < MIN_APPROACH:
            continue
        i_peak = int(start) + int(np.argmax(smooth[start:stop]))
        top = i_on + np.flatnonzero(smooth[i_on:stop] >= 0.8 * smooth[i_peak])
        built = np.mean(rel[top], axis=0) - np.mean(rel[i_start : i_on + 1], axis=0)
        size = float(np.linalg.norm(built))
        if size > 0.0:
            checks.append(
                ApproachCheck(
                    alignment=float(d @ built) / (dist * size),
                    approach=dist,
                    onset=float(t[i_on]),
                    peak=float(t[i_peak]),
                    rise=size,
                )
            )
    return checks


def force_looks_reversed(checks: list[ApproachCheck]) -> bool:
    """Whether the judged contacts say the force is reversed.

    A contact is *clear* when its alignment is beyond ±:data:`CLEAR`; the
    force looks reversed when at least one contact is clear and every clear
    one is negative (a clear positive contact outvotes any number of negative
    ones: a correctly signed recording never has a clear negative contact
    unless its approach window caught an unrelated motion).
    """
    clear = [c.alignment for c in checks if abs(c.alignment) >= CLEAR]
    return bool(clear) and all(a < 0 for a in clear)


def warn_if_force_reversed(demo: _HasTPF, force_on: str = "environment") -> bool:
    """Warn when the force looks reversed (the tool moves into contact against it).

    ``force_on`` is what the force was said to act on (as in
    :func:`segreplay.preprocess`); the warning suggests the other choice.
    Returns whether it warned.
    """
    checks = approach_checks(demo)
    if not force_looks_reversed(checks):
        return False
    worst = min(checks, key=lambda c: c.alignment)
    other = "tool" if force_on == "environment" else "environment"
    warnings.warn(
        f"f: the force pushes the tool away from where it moves into contact (the "
        f"{worst.approach * 1e3:.0f} mm approach before t = {worst.onset:.4g} s runs against it, cosine "
        f"{worst.alignment:+.2f}): if the sensor reports the force on the {other}, use --force-on {other} "
        f"(force_on={other!r})",
        SegreplayWarning,
        stacklevel=3,
    )
    return True


def warn_if_millimetres(demo: _HasTPF, source: str | os.PathLike[str] | None = None) -> float:
    """Warn when the positions span more than :data:`MM_SPAN` m on an axis; returns the span, m."""
    if len(demo.p) == 0:
        return 0.0
    with np.errstate(all="ignore"):  # an overflowing span is still wider than MM_SPAN
        span = np.ptp(demo.p, axis=0)
    axis = int(np.argmax(span))
    widest = float(span[axis])
    if widest > MM_SPAN:
        where = f"{os.fspath(source)}: " if source is not None else ""
        name = "xyz"[axis]
        warnings.warn(
            f"{where}p: positions span {widest:.4g} m along {name}: millimetres? segreplay wants metres; "
            f"name the unit in the header ({name}_mm) or with --columns {name}=NAME:mm "
            f"(columns={{{name!r}: 'NAME:mm'}}), or scale p by 1e-3",
            SegreplayWarning,
            stacklevel=3,
        )
    return widest
