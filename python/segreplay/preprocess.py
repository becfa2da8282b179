"""Real recordings made usable: force sign, held force samples, uniform time grid, free-space bias.

:func:`preprocess` runs four steps, in this order, and returns what it did
as a :class:`Preprocessing` report (also stored as a JSON-able dict in the
result's ``meta["preprocessing"]``):

1. **Force sign.** DESIGN.md's ``f`` is the force the tool exerts on the
   environment. A sensor that reports the force on the tool
   (``force_on="tool"``) is negated.
2. **Held force samples.** A force sensor slower than the position stream
   repeats its last value (zero-order hold): regular runs of bit-identical
   rows. When the typical run is two samples or longer and the runs are
   regular (see :func:`detect_holds`), the force is replaced by linear
   interpolation between the true updates (the first sample of each run),
   which removes the staircase without shifting it in time by more than the
   sensor's own latency. Isolated repeats (quantised sensors) and constant
   stretches (a noiseless simulation in free space) are left alone.
3. **Uniform grid.** Jittered or non-uniform timestamps are resampled onto
   ``t[0] + k / rate`` with linear interpolation of ``p``, ``f``, ``q`` and
   ``tau`` (exact for piecewise-linear signals; for smooth ones the error is
   at most ``max|x''| Δt² / 8``, far below sensor noise at 50 Hz–1 kHz). The
   rate defaults to the inverse of the median step. Gaps longer than five
   median steps are bridged linearly and reported in ``notes``.
4. **Free-space bias.** The force offset of an unloaded sensor is estimated
   on the first *quiet* part of the recording — at least ``min_quiet``
   seconds where every force component's rolling standard deviation stays
   below four times its noise floor (its 10th percentile over the
   recording; windows of ``quiet_window``, at least 10 samples) and
   the tool moves slower than ``max_speed`` — and subtracted. A
   demonstration starts in free space (approach → contact → ...); give
   ``bias_interval`` when a recording does not. When the recording also ends
   at rest (its last quiet part's force differs from the first's by more
   than three noise floors but by less than a quarter of the contact forces),
   the difference is a drift of the sensor, removed linearly in time between
   the two parts.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from .demonstration import Demonstration
from .errors import DataError
from .plausibility import warn_if_force_reversed
from .validate import real

__all__ = ["Preprocessing", "detect_holds", "preprocess"]

Array = NDArray[np.float64]
ForceOn = Literal["environment", "tool"]


@dataclass(frozen=True)
class Preprocessing:
    """What :func:`preprocess` did to a recording.

    Attributes
    ----------
    force_on : {"environment", "tool"}
        What the input force was; ``force_negated`` whether it was negated.
    n_in, n_out : int
        Samples before and after.
    rate_in : float
        Median input rate, Hz. ``rate`` the output rate, Hz.
    jitter : float
        Largest ``|Δt − median Δt| / median Δt`` of the input.
    max_gap : float
        Longest input step, s.
    resampled : bool
        Whether the samples were moved onto a new uniform grid.
    force_hold : float
        Median run of identical force rows (1: every sample is new).
    force_update_rate : float
        Rate of true force updates, Hz.
    holds_interpolated : bool
        Whether held force samples were replaced by interpolation.
    bias : list of 3 floats or None
        The free-space force bias removed, N (``None``: none removed).
    bias_interval : [t0, t1] or None
        Where it was estimated, s.
    bias_drift : list of 3 floats or None
        How much the bias changed by the last quiet part (``bias_drift_interval``,
        s), removed as a linear drift between the two (``None``: no drift).
    force_noise : list of 3 floats or None
        Noise floor of each force component used for the quiet test, N.
    notes : list of str
        Anything else worth knowing (gaps, rate outside 50 Hz–1 kHz, no
        quiet part found).
    """

    force_on: str
    force_negated: bool
    n_in: int
    n_out: int
    rate_in: float
    rate: float
    jitter: float
    max_gap: float
    resampled: bool
    force_hold: float
    force_update_rate: float
    holds_interpolated: bool
    bias: list[float] | None = None
    bias_interval: list[float] | None = None
    bias_drift: list[float] | None = None
    bias_drift_interval: list[float] | None = None
    force_noise: list[float] | None = None
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able dict (for a demonstration's or a program's metadata)."""
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Preprocessing:
        """The inverse of :meth:`to_dict`."""
        try:
            return cls(**d)
        except TypeError as e:
            raise DataError(f"preprocessing: not a Preprocessing record ({e})", "preprocessing") from None


def detect_holds(f: Array) -> tuple[NDArray[np.bool_], float]:
    """Held samples of a zero-order-hold sensor in ``f``.

    Returns
    -------
    knots : (N,) bool array
        The samples to interpolate between: every true update (a row that
        differs from the previous one) and, inside a run more than twice the
        typical hold, its last sample too (a genuinely constant stretch stays
        constant instead of becoming a ramp).
    hold : float
        The typical run of identical rows (the median), or 1.0 when the runs
        are not the regular pattern of a slower sensor (fewer than 10 updates,
        or under 80 % of runs within one sample of the median).
    """
    n = len(f)
    updates = np.ones(n, dtype=bool)
    updates[1:] = (f[1:] != f[:-1]).any(axis=1)
    idx = np.flatnonzero(updates)
    runs = np.diff(np.append(idx, n))
    if len(runs) < 10:
        return updates, 1.0
    h = float(np.median(runs))
    regular = float(np.mean(np.abs(runs[:-1] - h) <= 1.0))
    if h < 2.0 or regular < 0.8:
        return updates, 1.0
    knots = updates.copy()
    long = runs > 2 * h
    knots[idx[long] + runs[long] - 1] = True
    return knots, h


def _rolling(x: Array, w: int) -> tuple[Array, Array]:
    """Rolling mean and standard deviation of the columns of ``x`` over windows of ``w`` samples.

    Row ``i`` describes ``x[i : i + w]``; sums are formed about the median
    so that a large offset does not cancel the variance.
    """
    x = x - np.median(x, axis=0)
    c1 = np.vstack([np.zeros((1, x.shape[1])), np.cumsum(x, axis=0)])
    c2 = np.vstack([np.zeros((1, x.shape[1])), np.cumsum(x * x, axis=0)])
    s1 = c1[w:] - c1[:-w]
    s2 = c2[w:] - c2[:-w]
    mean = s1 / w
    var = np.maximum(s2 / w - mean * mean, 0.0)
    return mean, np.sqrt(var)


def _quiet_runs(
    t: Array, p: Array, f: Array, window: int, min_quiet: float, max_speed: float | None
) -> tuple[list[slice], Array]:
    """The quiet runs of at least ``min_quiet`` s, in time order, and the per-axis force noise floor."""
    _, fstd = _rolling(f, window)
    floor = np.maximum(np.percentile(fstd, 10, axis=0), 1e-3)
    quiet = (fstd <= 4.0 * floor).all(axis=1)
    if max_speed is not None:
        dt = t[window - 1 :] - t[: len(t) - window + 1]
        speed = np.linalg.norm(p[window - 1 :] - p[: len(p) - window + 1], axis=1) / dt
        quiet &= speed <= max_speed
    # Windows i .. j quiet ⇒ samples i .. j + window − 1 quiet.
    edges = np.flatnonzero(np.diff(np.concatenate([[0], quiet.astype(np.int8), [0]])))
    runs = []
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        last = stop - 1 + window - 1
        if t[last] - t[start] >= min_quiet:
            runs.append(slice(int(start), int(last) + 1))
    return runs, floor


def _drift(
    t: Array, p: Array, f: Array, runs: list[slice], bias: Array, floor: Array
) -> tuple[Array, slice] | None:
    """The change of the free-space bias from the first quiet run to the last, when it is a drift.

    The last quiet run counts as free space again (the recording ends at
    rest, as it starts) only if it reaches the last 5 % of the recording,
    the tool rests at least 2 mm from wherever it pushed (the samples above
    half the 95th-percentile force: a recording that ends pressing lightly
    is not taken for a drift), its force is far closer to
    the first run's than the contact forces are (under a quarter of that
    percentile), and the change is more than three noise floors.
    """
    if len(runs) < 2:
        return None
    last = runs[-1]
    # The rest at the end: the run reaches (nearly) the end of the recording.
    if t[-1] - t[last.stop - 1] > 0.05 * (t[-1] - t[0]):
        return None
    change = np.mean(f[last], axis=0) - bias
    scale = float(np.percentile(np.linalg.norm(f - bias, axis=1), 95))
    size = float(np.linalg.norm(change))
    if size <= 3.0 * float(np.linalg.norm(floor)) or size >= 0.25 * scale:
        return None
    pushing = np.linalg.norm(f - bias, axis=1) >= 0.5 * scale
    if not pushing.any():
        return None
    off = float(np.min(np.linalg.norm(p[pushing] - np.mean(p[last], axis=0), axis=1)))
    if off < 2e-3:
        return None
    return change, last


def preprocess(
    demo: Demonstration,
    *,
    force_on: ForceOn = "environment",
    rate: float | None = None,
    remove_bias: bool = True,
    drift: bool = True,
    interpolate_holds: bool = True,
    bias_interval: tuple[float, float] | None = None,
    min_quiet: float = 0.1,
    quiet_window: float = 0.05,
    max_speed: float | None = 0.25,
) -> tuple[Demonstration, Preprocessing]:
    """Make a real recording ready for analysis (see the module notes for each step).

    Parameters
    ----------
    demo : Demonstration
        The recording as loaded.
    force_on : {"environment", "tool"}
        What the recorded force acts on. ``"tool"`` (many F/T sensors) is
        negated into DESIGN.md's convention.
    rate : float, optional
        Output rate, Hz. Default: the inverse median step (no resampling
        when the input is already uniform).
    remove_bias : bool
        Estimate the free-space force bias and subtract it.
    drift : bool
        Also remove a linear drift of the bias between the first and the last
        quiet part (a strain-gauge sensor warming up), when the last one is
        free space too (module notes, step 4).
    interpolate_holds : bool
        Replace held force samples by interpolation between true updates.
    bias_interval : (t0, t1), optional
        Estimate the bias here instead of on the first quiet part.
    min_quiet : float
        Shortest quiet part used for the bias, s.
    quiet_window : float
        Window of the rolling force variance, s (at least 10 samples).
    max_speed : float or None
        Fastest tool speed (m/s) a quiet part may have; ``None``: any.

    Returns
    -------
    (Demonstration, Preprocessing)
        The cleaned demonstration (truth kept; ``meta["preprocessing"]`` set)
        and the report.

    Warns
    -----
    SegreplayWarning
        The cleaned force looks reversed: the tool moves into its contacts
        against it (:func:`segreplay.plausibility.warn_if_force_reversed`;
        the other ``force_on`` is probably right).

    Raises
    ------
    DataError
        An unknown ``force_on``, a rate that is not positive and finite (or
        that would make more than 100 times the samples), a ``bias_interval``
        that is not a pair of times inside the recording, a ``min_quiet``,
        ``quiet_window`` or ``max_speed`` out of range, or fewer than two
        samples.

    Examples
    --------
    >>> import numpy as np, segreplay as sr
    >>> t = (np.arange(500) + np.random.default_rng(0).uniform(-0.2, 0.2, 500)) * 2e-3  # jittered 500 Hz
    >>> demo = sr.Demonstration(t, np.zeros((500, 3)), np.tile([0.2, 0.0, -0.1], (500, 1)))
    >>> clean, report = sr.preprocess(demo)
    >>> report.resampled, bool(abs(report.rate - 500) < 10), np.round(report.bias, 3).tolist()
    (True, True, [0.2, 0.0, -0.1])
    """
    if force_on not in ("environment", "tool"):
        raise DataError(f"force_on: expected 'environment' or 'tool', got {force_on!r}", "force_on")
    if len(demo) < 2:
        raise DataError(f"demo: need at least 2 samples, got {len(demo)}", "t")
    min_quiet = real(min_quiet, "min_quiet", lo=0.0)
    quiet_window = real(quiet_window, "quiet_window", positive=True)
    max_speed = None if max_speed is None else real(max_speed, "max_speed", positive=True, finite=False)
    notes: list[str] = []
    t, p = demo.t, demo.p
    f = -demo.f if force_on == "tool" else demo.f.copy()

    # 2. held force samples
    knots, hold = detect_holds(f)
    n_updates = 1 + int((f[1:] != f[:-1]).any(axis=1).sum())
    interpolated = bool(interpolate_holds and hold >= 2.0)
    if interpolated:
        tk = t[knots]
        f = np.column_stack([np.interp(t, tk, f[knots, k]) for k in range(3)])
    duration = float(t[-1] - t[0])
    update_rate = (n_updates - 1) / duration if n_updates > 1 else 0.0

    # 3. uniform grid
    dt = np.diff(t)
    med = float(np.median(dt))
    rate_in = 1.0 / med
    jitter = float(np.max(np.abs(dt - med)) / med)
    max_gap = float(dt.max())
    if max_gap > 5 * med:
        i = int(np.argmax(dt))
        notes.append(f"gap of {max_gap:.4g} s after t = {t[i]:.4g} s bridged by linear interpolation")
    if rate is None:
        out_rate = rate_in
    else:
        out_rate = real(rate, "rate", positive=True)
    resample = jitter > 1e-6 or abs(out_rate - rate_in) > 1e-9 * rate_in
    q, tau = demo.q, demo.tau
    if resample:
        count = float(np.floor(duration * out_rate + 1e-9)) + 1.0
        if count > max(100 * len(demo), 10**6):
            raise DataError(
                f"rate: {out_rate:g} Hz makes {count:.4g} samples of {len(demo)} over {duration:g} s "
                "(more than 100 times as many)",
                "rate",
            )
        n_out = int(count)
        if n_out < 2:
            raise DataError(f"rate: {out_rate:g} Hz leaves fewer than 2 samples over {duration:g} s", "rate")
        grid = t[0] + np.arange(n_out) / out_rate

        def interp(x: Array) -> Array:
            return np.column_stack([np.interp(grid, t, x[:, k]) for k in range(x.shape[1])])

        p, f = interp(p), interp(f)
        q = None if q is None else interp(q)
        tau = None if tau is None else interp(tau)
        t = grid
    if not 50.0 <= out_rate <= 1000.0 * (1 + 1e-9):
        notes.append(f"rate {out_rate:.4g} Hz is outside the tested 50 Hz–1 kHz")

    # 4. free-space bias
    bias: Array | None = None
    where: list[float] | None = None
    noise: list[float] | None = None
    drift_change: Array | None = None
    drift_where: list[float] | None = None
    if remove_bias:
        if bias_interval is not None:
            pair = list(bias_interval) if isinstance(bias_interval, tuple | list) else []
            if len(pair) != 2:
                raise DataError(f"bias_interval: expected (t0, t1), got {bias_interval!r}", "bias_interval")
            t0, t1 = (real(x, "bias_interval") for x in pair)
            sel = (t >= t0) & (t <= t1)
            if t1 < t0 or sel.sum() < 1:
                raise DataError(
                    f"bias_interval: [{t0:g}, {t1:g}] s holds no samples (t spans {t[0]:g}–{t[-1]:g} s)",
                    "bias_interval",
                )
            bias = np.median(f[sel], axis=0)
            where = [float(t[sel][0]), float(t[sel][-1])]
        else:
            window = max(10, round(quiet_window * out_rate))
            if window >= len(t):
                notes.append("recording too short to find a quiet part: no bias removed")
            else:
                runs, floor = _quiet_runs(t, p, f, window, min_quiet, max_speed)
                noise = floor.tolist()
                if not runs:
                    notes.append(f"no quiet free-space part of {min_quiet:g} s found: no bias removed")
                else:
                    found = runs[0]
                    bias = np.mean(f[found], axis=0)
                    where = [float(t[found.start]), float(t[found.stop - 1])]
                    if drift:
                        d = _drift(t, p, f, runs, bias, floor)
                        if d is not None:
                            drift_change, last = d
                            drift_where = [float(t[last.start]), float(t[last.stop - 1])]
        if bias is not None:
            f = f - bias
        if drift_change is not None and where is not None and drift_where is not None:
            # Linear in time between the middles of the two quiet runs.
            t0, t1 = 0.5 * (where[0] + where[1]), 0.5 * (drift_where[0] + drift_where[1])
            ramp = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
            f = f - ramp[:, None] * drift_change
            notes.append(
                f"force bias drifted by {np.round(drift_change, 3).tolist()} N between the first and "
                "the last quiet part: removed as a linear drift"
            )

    report = Preprocessing(
        force_on=force_on,
        force_negated=force_on == "tool",
        n_in=len(demo),
        n_out=len(t),
        rate_in=rate_in,
        rate=out_rate,
        jitter=jitter,
        max_gap=max_gap,
        resampled=bool(resample),
        force_hold=hold,
        force_update_rate=float(update_rate),
        holds_interpolated=interpolated,
        bias=None if bias is None else [float(x) for x in bias],
        bias_interval=where,
        bias_drift=None if drift_change is None else [float(x) for x in drift_change],
        bias_drift_interval=drift_where,
        force_noise=noise,
        notes=notes,
    )
    meta = dict(demo.meta)
    meta["preprocessing"] = report.to_dict()
    clean = Demonstration(t=t, p=p, f=f, q=q, tau=tau, truth=demo.truth, meta=meta)
    warn_if_force_reversed(clean, force_on)
    return clean, report
