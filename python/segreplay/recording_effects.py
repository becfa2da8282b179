"""What real recordings do to a demonstration, reproduced on synthetic ones with known truth.

Real recordings differ from the simulated teacher in ways the analysis must
survive (see ``benches/ACCURACY.md``). Each effect here is one function that
takes a :class:`~segreplay.Demonstration` with ``truth`` and returns a new one
with the effect applied and the truth kept (or updated, for a cut), so that a
user can test their own settings against the same failure modes the project's
tests use:

- :func:`hold_force`: a force sensor slower than the pose stream (zero-order
  hold at 89 Hz, 20 Hz, ...);
- :func:`add_free_space_force`: a free-space force that is not the rest bias
  (a drift, a cable's or pen's weight that depends on the pose, the tool's
  inertia on a wrist sensor);
- :func:`compliant_tool`: a compliant tool (a pen, a sponge) in series with
  the surface: the recorded pose moves by the tool's deflection;
- :func:`guide_free_motion`: a hand that still presses lightly while it moves
  the tool between wipes (the force never returns to zero);
- :func:`cut_to_contact`: a recording cut to the contact (no free space);
- :func:`model_based_estimate`: a robot's model-based external-force estimate
  (a slow error of about a newton, little sample-to-sample noise, 20 Hz);
- :func:`delay_force`: force and pose streams that are not aligned;
- :func:`scale_force`: the same task with a heavier or lighter hand.

:func:`synthetic_writing` makes the demonstration real writing gives:
strokes in every direction of a board, friction reversing with them, a
sideways force off the sliding velocity, several touches.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .demonstration import Demonstration
from .errors import DataError
from .validate import SEED_MAX, array, integer, real

__all__ = [
    "add_free_space_force",
    "compliant_tool",
    "cut_to_contact",
    "delay_force",
    "guide_free_motion",
    "hold_force",
    "model_based_estimate",
    "scale_force",
    "synthetic_writing",
]

Array = NDArray[np.float64]


def _with(demo: Demonstration, **changes: Any) -> Demonstration:
    fields: dict[str, Any] = {
        "t": demo.t,
        "p": demo.p,
        "f": demo.f,
        "q": demo.q,
        "tau": demo.tau,
        "truth": copy.deepcopy(demo.truth),
        "meta": dict(demo.meta),
    }
    fields.update(changes)
    return Demonstration(**fields)


def _contact_mask(demo: Demonstration) -> NDArray[np.bool_]:
    inside = np.zeros(len(demo.t), dtype=bool)
    for a, b in demo.truth.get("contact_intervals", []):
        inside |= (demo.t >= a) & (demo.t <= b)
    return inside


def hold_force(demo: Demonstration, rate: float) -> Demonstration:
    """The force as a sensor updating at ``rate`` Hz records it: each value held until the next update."""
    rate = real(rate, "rate", positive=True)
    t = demo.t
    k = np.floor((t - t[0]) * rate + 1e-9).astype(np.int64)
    first = np.flatnonzero(np.r_[True, k[1:] != k[:-1]])
    idx = first[np.cumsum(np.r_[True, k[1:] != k[:-1]]) - 1]
    return _with(demo, f=demo.f[idx])


def add_free_space_force(
    demo: Demonstration,
    *,
    drift: tuple[float, float, float] = (0.0, 0.0, 0.0),
    pose_gain: Any = None,
    tool_mass: float = 0.0,
    bias: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> Demonstration:
    """A free-space force that is not the force at rest, added everywhere (contact too).

    Parameters
    ----------
    drift : 3 floats
        Linear drift over the whole recording, N (a strain gauge warming up).
    pose_gain : (3, 3) array, optional
        ``G (p − p₀)`` N: a pen's or cable's weight that depends on the pose
        (N/m; ``p₀`` the first sample).
    tool_mass : float
        ``m a`` N: the inertia of a tool on a wrist sensor (kg), with ``a``
        the second derivative of the recorded pose.
    bias : 3 floats
        A constant sensor bias, N.
    """
    t, p = demo.t, demo.p
    span = max(float(t[-1] - t[0]), 1e-12)
    ramp = np.outer((t - t[0]) / span, array(drift, "drift", (3,)))
    extra = array(bias, "bias", (3,)) + ramp
    if pose_gain is not None:
        g = array(pose_gain, "pose_gain", (3, 3))
        extra = extra + (p - p[0]) @ g.T
    tool_mass = real(tool_mass, "tool_mass", lo=0.0)
    if tool_mass:
        # The tool's true acceleration: the pose's noise is not the sensor's (smoothed over 20 ms).
        w = max(1, round(0.02 / max(float(np.median(np.diff(t))), 1e-12)))
        kernel = np.ones(w) / w
        pad = np.pad(p, ((w, w), (0, 0)), mode="edge")
        smooth = np.column_stack([np.convolve(pad[:, k], kernel, mode="same")[w:-w] for k in range(3)])
        a = np.gradient(np.gradient(smooth, t, axis=0), t, axis=0)
        extra = extra + tool_mass * a
    return _with(demo, f=demo.f + extra)


def compliant_tool(demo: Demonstration, stiffness: float) -> Demonstration:
    """A tool of ``stiffness`` N/m between the recorded pose and the tip: the pose moves by ``f / k``.

    ``f`` is the force on the environment, so the recorded pose comes closer
    to the surface the harder the tool pushes (the tip stays on it).
    """
    k = real(stiffness, "stiffness", positive=True)
    return _with(demo, p=demo.p + demo.f / k)


def guide_free_motion(
    demo: Demonstration, fraction: float = 0.2, *, speed: float | None = None
) -> Demonstration:
    """A hand that keeps pressing lightly while it moves the tool in free space.

    Outside the true contacts a force along minus the velocity is added (the
    tool drags on the guiding hand), of ``fraction`` × the median contact
    force at ``speed`` m/s (default: the free motion's 90th-percentile speed)
    and proportionally to the speed, capped there.
    """
    f = demo.f.copy()
    inside = _contact_mask(demo)
    if not inside.any():
        raise DataError("demo: guide_free_motion needs truth contact_intervals", "truth")
    level = real(fraction, "fraction", lo=0.0) * float(np.median(np.linalg.norm(f[inside], axis=1)))
    v = np.gradient(demo.p, demo.t, axis=0)
    sp = np.linalg.norm(v, axis=1)
    ref = float(np.percentile(sp[~inside], 90)) if speed is None else real(speed, "speed", positive=True)
    gain = np.minimum(sp / max(ref, 1e-12), 1.0)
    unit = v / np.maximum(sp, 1e-12)[:, None]
    f[~inside] -= (level * gain)[~inside, None] * unit[~inside]
    return _with(demo, f=f)


def cut_to_contact(demo: Demonstration, margin: float = 0.0) -> Demonstration:
    """The recording from ``margin`` s after the first true onset to ``margin`` s before the last release."""
    iv = demo.truth.get("contact_intervals") or []
    if not iv:
        raise DataError("demo: cut_to_contact needs truth contact_intervals", "truth")
    margin = real(margin, "margin", lo=0.0)
    a, b = float(iv[0][0]) + margin, float(iv[-1][1]) - margin
    sel = (demo.t >= a) & (demo.t <= b)
    if sel.sum() < 10:
        raise DataError(f"margin: {margin} s leaves fewer than 10 samples", "margin")
    truth = copy.deepcopy(demo.truth)
    truth["contact_intervals"] = [[max(x, a), min(y, b)] for x, y in iv if y >= a and x <= b]
    truth["cut_to_contact"] = [a, b]
    return Demonstration(
        t=demo.t[sel],
        p=demo.p[sel],
        f=demo.f[sel],
        q=None if demo.q is None else demo.q[sel],
        tau=None if demo.tau is None else demo.tau[sel],
        truth=truth,
        meta=dict(demo.meta),
    )


def model_based_estimate(
    demo: Demonstration,
    *,
    rate: float = 20.0,
    error: float = 1.0,
    error_time: float = 3.0,
    noise: float = 0.02,
    seed: int = 0,
) -> Demonstration:
    """A robot's model-based external-force estimate at ``rate`` Hz.

    Pose and force are resampled to ``rate``; the force gets a slowly varying
    error (an Ornstein–Uhlenbeck process of ``error`` N standard deviation
    per axis and ``error_time`` s correlation time: a dynamic model's error
    changes with the pose) and white noise of ``noise`` N.
    """
    rate = real(rate, "rate", positive=True)
    tau = real(error_time, "error_time", positive=True)
    t = np.arange(demo.t[0], demo.t[-1], 1.0 / rate)
    p = np.column_stack([np.interp(t, demo.t, demo.p[:, k]) for k in range(3)])
    f = np.column_stack([np.interp(t, demo.t, demo.f[:, k]) for k in range(3)])
    error = real(error, "error", lo=0.0)
    noise = real(noise, "noise", lo=0.0)
    rng = np.random.default_rng(integer(seed, "seed", lo=0, hi=SEED_MAX))
    phi = np.exp(-1.0 / (rate * tau))
    e = np.zeros((len(t), 3))
    e[0] = rng.normal(0.0, error, 3)
    for i in range(1, len(t)):
        e[i] = phi * e[i - 1] + np.sqrt(1 - phi * phi) * rng.normal(0.0, error, 3)
    f = f + e + rng.normal(0.0, noise, f.shape)
    return Demonstration(t=t, p=p, f=f, truth=copy.deepcopy(demo.truth), meta=dict(demo.meta))


def delay_force(demo: Demonstration, delay: float) -> Demonstration:
    """The force stream late by ``delay`` s against the pose (interpolated; held at the start)."""
    delay = real(delay, "delay")
    f = np.column_stack([np.interp(demo.t - delay, demo.t, demo.f[:, k]) for k in range(3)])
    return _with(demo, f=f)


def scale_force(demo: Demonstration, factor: float) -> Demonstration:
    """The force times ``factor`` (a heavier or a lighter hand, a sensor in other units)."""
    return _with(demo, f=demo.f * real(factor, "factor", positive=True))


def _smooth_noise(rng: np.random.Generator, n: int, dt: float, corr: float, dims: int) -> Array:
    """Unit-variance Gaussian noise smoothed over ``corr`` s (a moving average of white noise)."""
    w = max(1, int(corr / dt))
    x = rng.normal(0.0, 1.0, (n + w, dims))
    c = np.cumsum(x, axis=0)
    y: Array = np.asarray((c[w:] - c[:-w]) / np.sqrt(w), dtype=np.float64)
    return y[:n]


def synthetic_writing(
    seed: int = 0,
    *,
    words: int = 1,
    normal: tuple[float, float, float] = (-1.0, 0.0, 0.0),
    point: tuple[float, float, float] = (0.6, 0.0, 0.45),
    word_time: float = 3.5,
    word_size: float = 0.04,
    single_stroke: bool = False,
    force: tuple[float, float] = (2.0, 8.0),
    friction: float = 0.25,
    sideways: float = 0.3,
    pen_stiffness: float = 1500.0,
    rate: float = 1000.0,
    force_noise: float = 0.01,
    position_noise: float = 2e-6,
) -> Demonstration:
    """A pen writing ``words`` words on a board: what a real writing demonstration looks like.

    The tip slides along a smooth random path in the board's plane (strokes
    in every direction; ``single_stroke`` makes a word one straight stroke),
    pushing with a normal force varying within ``force`` N; the force on the
    board is the push along minus ``normal``, Coulomb friction ``friction``
    along the sliding velocity, and a sideways force ``sideways`` × the push
    across the velocity in the plane (real pens show it; it is not friction
    along the velocity). The recorded pose is the pen's holder: the pen
    deflects by ``f / pen_stiffness``. Between words and before/after, the
    pen is lifted 2 cm off the board and moved in free space.

    Returns
    -------
    Demonstration
        ``truth``: ``contact_intervals``, ``surface_normal`` (unit, out of the
        board), ``surface_point``, ``scenario = "writing"``.
    """
    rng = np.random.default_rng(integer(seed, "seed", lo=0, hi=SEED_MAX))
    words = integer(words, "words", lo=1, hi=1000)
    dt = 1.0 / real(rate, "rate", positive=True)
    n_hat = np.asarray(normal, dtype=np.float64)
    n_hat = n_hat / np.linalg.norm(n_hat)
    helper = np.array([0.0, 0.0, 1.0]) if abs(n_hat[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    e1 = np.cross(n_hat, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n_hat, e1)
    lift = 0.02
    pieces_t: list[NDArray[np.floating[Any]]] = []
    pieces_p: list[NDArray[np.floating[Any]]] = []
    pieces_f: list[NDArray[np.floating[Any]]] = []
    intervals: list[list[float]] = []
    t0 = 0.0
    centre = np.asarray(point, dtype=np.float64)

    def free(a: Array, b: Array, duration: float) -> None:
        nonlocal t0
        k = max(2, round(duration / dt))
        s = np.arange(k) / k
        m = 10 * s**3 - 15 * s**4 + 6 * s**5
        pieces_t.append(t0 + np.arange(k) * dt)
        pieces_p.append(a + np.outer(m, b - a))
        pieces_f.append(np.zeros((k, 3)))
        t0 += k * dt

    start = centre + lift * n_hat * 2 - 0.5 * word_size * e1
    pos = start
    for w in range(words):
        origin = centre + (w - (words - 1) / 2) * 1.5 * word_size * e1
        k = int(word_time / dt)
        if single_stroke:
            u = np.linspace(-0.5, 0.5, k) * word_size
            path = np.column_stack([u, 0.05 * word_size * np.sin(np.linspace(0, 3, k))])
        else:
            path = np.cumsum(_smooth_noise(rng, k, dt, 0.15, 2), axis=0)
            path = path - path.mean(axis=0)
            path *= word_size / (2.0 * np.abs(path).max())
        tip = origin + path[:, :1] * e1 + path[:, 1:] * e2
        free(pos, tip[0] + lift * n_hat, 0.6 if w else 1.0)
        free(tip[0] + lift * n_hat, tip[0], 0.3)
        v = np.gradient(tip, dt, axis=0)
        sp = np.linalg.norm(v, axis=1)
        vh = v / np.maximum(sp, 1e-9)[:, None]
        across = np.cross(n_hat, vh)
        ramp = np.clip(np.minimum(np.arange(k), np.arange(k)[::-1]) * dt / 0.15, 0.0, 1.0)
        level = 0.5 + 0.5 * np.tanh(_smooth_noise(rng, k, dt, 0.4, 1)[:, 0])
        push = ramp * (force[0] + (force[1] - force[0]) * level)
        slide = np.tanh(sp / 0.005)
        fw = (
            -push[:, None] * n_hat
            + (friction * push * slide)[:, None] * vh
            + (sideways * push * slide)[:, None] * across
        )
        pieces_t.append(t0 + np.arange(k) * dt)
        pieces_p.append(tip + fw / pen_stiffness)
        pieces_f.append(fw)
        on = pieces_t[-1][push > 2e-3]
        intervals.append([float(on[0]), float(on[-1])])
        t0 += k * dt
        free(tip[-1], tip[-1] + lift * n_hat, 0.3)
        pos = tip[-1] + lift * n_hat
    free(pos, start, 1.0)
    count = sum(len(x) for x in pieces_t)
    p = np.asarray(np.vstack(pieces_p), dtype=np.float64) + rng.normal(0.0, position_noise, (count, 3))
    f = np.asarray(np.vstack(pieces_f), dtype=np.float64) + rng.normal(0.0, force_noise, (count, 3))
    t: Array = np.asarray(np.arange(count) * dt, dtype=np.float64)
    truth = {
        "scenario": "writing",
        "contact_intervals": intervals,
        "surface_normal": n_hat.tolist(),
        "surface_point": centre.tolist(),
        "stiffness": float(pen_stiffness),
    }
    return Demonstration(t=t, p=p, f=f, truth=truth)
