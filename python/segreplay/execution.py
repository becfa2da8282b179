"""Replaying a task program on the simulated arm, and scoring the replay.

:func:`replay` runs the program's segmented replay (or the plain-playback
baseline) in Rust with the GIL released and returns a :class:`ReplayTrace`;
:func:`evaluate` scores a trace against the program it replayed, on the true
contact force along the replay environment's surface normal.
"""

from __future__ import annotations

import json
import os
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from . import _core
from .errors import DataError
from .fileio import atomic_path
from .program import TaskProgram
from .sim import DEFAULTS, Environment
from .validate import SEED_MAX, integer, real

__all__ = [
    "MODES",
    "ReplayTrace",
    "choose_arm",
    "default_environment",
    "demonstrated_environment",
    "evaluate",
    "replay",
]

Array = NDArray[np.float64]

#: Names of the executor's phases, indexed by the trace's ``mode`` codes.
MODES: tuple[str, ...] = ("free", "approach", "contact", "lift", "retract")

#: Trace keys saved in ``trace.npz``.
_ARRAYS = ("t", "p", "f", "q", "tau", "f_true", "penetration", "segment", "mode", "p_set", "f_set")


def default_environment() -> dict[str, Any]:
    """The default table in DESIGN.md's environment JSON form (the plane z = 0
    with the default contact parameters, :data:`segreplay.sim.DEFAULTS`)."""
    return Environment().to_dict()


#: Contact parameters a program does not estimate, for :func:`demonstrated_environment`
#: (the default table's, from the core).
DEFAULT_DAMPING: float = DEFAULTS["table"]["damping"]
DEFAULT_FRICTION: float = DEFAULTS["table"]["friction"]
DEFAULT_STIFFNESS: float = DEFAULTS["table"]["stiffness"]


def demonstrated_environment(program: TaskProgram) -> dict[str, Any]:
    """The environment the program was demonstrated in, as far as it knows it.

    One plane per constrained direction of each contact segment, through the
    tool's position at the segment's force onset, with the estimated stiffness
    along that direction (``DEFAULT_STIFFNESS`` when the constraint was not
    identified). Damping and friction are not estimated: ``DEFAULT_DAMPING``
    and ``DEFAULT_FRICTION``. Planes within 5° and 5 mm of one already found
    are the same surface.
    """
    planes: list[dict[str, Any]] = []
    for s in program.contact_segments:
        assert s.constrained_directions is not None and s.direction_stiffness is not None
        point = s.path.p[0]
        for d, k in zip(s.constrained_directions, s.direction_stiffness, strict=True):
            n = _unit(d)
            same = [
                q
                for q in planes
                if float(np.asarray(q["normal"]) @ n) > np.cos(np.radians(5.0))
                and abs(float((point - np.asarray(q["point"])) @ n)) < 5e-3
            ]
            if same:
                continue
            stiffness = float(k) if s.identified and k > 0 else DEFAULT_STIFFNESS
            planes.append(
                {
                    "shape": "plane",
                    "point": [float(x) for x in point],
                    "normal": [float(x) for x in n],
                    "stiffness": stiffness,
                    "damping": DEFAULT_DAMPING,
                    "friction": DEFAULT_FRICTION,
                }
            )
    return Environment.from_dict({"surfaces": planes}).to_dict() if planes else default_environment()


def choose_arm(program: TaskProgram) -> Literal["planar2", "spatial3"]:
    """``"planar2"`` when every path stays in the X–Z plane (|y| < 2 mm), else ``"spatial3"``."""
    ys = np.concatenate([s.path.p[:, 1] for s in program.segments] + [program.start_pose[1:2]])
    return "planar2" if float(np.max(np.abs(ys))) < 2e-3 else "spatial3"


def _environment(env: Any, program: TaskProgram | None = None) -> Environment:
    """``env`` parsed and validated by the core: ``None`` (the program's
    demonstrated environment), an ``Environment``, a dict in DESIGN.md's JSON
    form, or the path of such a JSON file."""
    if env is None:
        return Environment.from_dict(
            demonstrated_environment(program) if program is not None else default_environment()
        )
    if isinstance(env, Environment):
        return env
    if isinstance(env, (str, os.PathLike)):
        try:
            text = Path(env).read_text(encoding="utf-8")
        except OSError as e:
            raise DataError(f"env: cannot read {os.fspath(env)!r}: {e.strerror}", "env") from None
        return Environment.from_json(text)
    if isinstance(env, Mapping):
        return Environment.from_dict(dict(env))
    raise DataError(f"env: expected a dict, a JSON path or an Environment, got {type(env).__name__}", "env")


def _env_dict(env: Any, program: TaskProgram | None = None) -> dict[str, Any]:
    """``env`` (as :func:`_environment` takes it) as its JSON form."""
    return _environment(env, program).to_dict()


@dataclass(frozen=True, eq=False)
class ReplayTrace:
    """One replay on the simulated arm, at 1 kHz.

    Attributes
    ----------
    t : (N,) array
        Time, s, from the start of the replay.
    p, f : (N, 3) arrays
        Tool tip (from the measured joint angles), m, and the measured force on
        the environment, N.
    q, tau : (N, n) arrays
        Measured joint angles (rad) and joint torques (N·m).
    f_true : (N, 3) array
        The true contact force on the environment (simulation ground truth), N.
    penetration : (N,) array
        The true largest penetration into any surface, m (≤ 0: no contact).
    segment, mode : (N,) int arrays
        The program segment being executed and the executor's phase
        (an index into :data:`MODES`).
    p_set, f_set : (N, 3) arrays
        The set-point position and feed-forward force.
    end : str
        Why the run ended; ``completed`` says whether it was the program's end.
    """

    t: Array
    p: Array
    f: Array
    q: Array
    tau: Array
    f_true: Array
    penetration: Array
    segment: NDArray[np.int64]
    mode: NDArray[np.int64]
    p_set: Array
    f_set: Array
    end: str
    completed: bool
    arm: str = "planar2"
    env: dict[str, Any] = field(default_factory=default_environment)
    baseline: str | None = None

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the trace as ``.npz`` (atomically); metadata as JSON inside."""
        meta = {
            "end": self.end,
            "completed": self.completed,
            "arm": self.arm,
            "env": self.env,
            "baseline": self.baseline,
            "modes": list(MODES),
        }
        arrays = {k: getattr(self, k) for k in _ARRAYS}
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as fh:
                np.savez(fh, meta=np.array(json.dumps(meta)), **arrays)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> ReplayTrace:
        """Read a trace written by :meth:`save`."""
        try:
            with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as z:
                missing = [k for k in (*_ARRAYS, "meta") if k not in z.files]
                if missing:
                    raise DataError(
                        f"{os.fspath(path)}: not a segreplay trace (missing {missing[0]!r})", missing[0]
                    )
                data = {k: z[k] for k in _ARRAYS}
                meta = json.loads(str(z["meta"]))
        except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
            if isinstance(e, DataError):
                raise
            raise DataError(f"{os.fspath(path)}: cannot read trace ({e})", "trace") from None
        return cls(
            **data,
            end=str(meta["end"]),
            completed=bool(meta["completed"]),
            arm=str(meta["arm"]),
            env=dict(meta["env"]),
            baseline=meta.get("baseline"),
        )

    def as_dict(self) -> dict[str, Array]:
        """The arrays ``t, p, f`` (and the rest) as a mapping, for plotting."""
        return {k: getattr(self, k) for k in _ARRAYS}


def replay(
    program: TaskProgram,
    env: Any = None,
    arm: Literal["auto", "planar2", "spatial3"] = "auto",
    *,
    baseline: Literal["playback"] | None = None,
    playback_stiffness: float = 2000.0,
    rigid: bool = False,
    feedback_ratio: float = 5.0,
    force_noise: float = 0.05,
    angle_noise: float = 3e-6,
    torque_noise: float = 0.0,
    seed: int = 0,
    **config: float | None,
) -> ReplayTrace:
    """Run ``program`` on the simulated arm in ``env``.

    Parameters
    ----------
    program : TaskProgram
        The program (from :func:`segreplay.segment` or :meth:`TaskProgram.load`).
    env : Environment, dict, path or None
        The replay environment: a :class:`segreplay.sim.Environment`, or its
        JSON form (a dict, a JSON file); ``None`` replays in the demonstrated
        environment (:func:`demonstrated_environment`).
    arm : {"auto", "planar2", "spatial3"}
        The simulated arm; it starts with its tip at the program's start pose.
        ``"auto"`` (:func:`choose_arm`): planar2 for a demonstration in the
        X–Z plane, spatial3 otherwise.
    baseline : {"playback"} or None
        ``"playback"`` plays the recorded path back under stiff position control
        (``playback_stiffness``, N/m) instead of the segmented replay.
    rigid : bool
        Rigid joints instead of flexible-joint motors.
    feedback_ratio : float
        Negative joint-torque feedback ``B / B₀`` (1 switches it off).
    force_noise, angle_noise, torque_noise : float
        Sensor noise σ (N, rad, N·m); ``seed`` seeds it.
    **config
        Executor settings (``free_stiffness``, ``tangential_stiffness``,
        ``constrained_stiffness``, ``constrained_damping``,
        ``contact_damping_ratio``, ``force_integral_gain``,
        ``approach_speed_min``/``max``, ``search_distance``, ``lift_speed``,
        ``lift_timeout``, ``blend_time``, ``f_on``, ``f_off``, ``dwell``).

    Returns
    -------
    ReplayTrace
        ``completed`` is False with the reason in ``end`` when the run stopped
        early (no surface found within the search distance, a safety limit).

    Raises
    ------
    DataError
        A malformed program or environment, an unknown arm or setting, a start
        pose out of the arm's reach.
    """
    if not isinstance(program, TaskProgram):
        raise DataError(f"program: expected a TaskProgram, got {type(program).__name__}", "program")
    if baseline not in (None, "playback"):
        raise DataError(f"baseline: expected 'playback' or None, got {baseline!r}", "baseline")
    environment = _environment(env, program)
    env_d = environment.to_dict()
    if arm == "auto":
        arm = choose_arm(program)
    out = _core.replay_program(
        program._program,
        arm,
        environment._env,
        rigid,
        float(feedback_ratio),
        float(force_noise),
        float(angle_noise),
        float(torque_noise),
        integer(seed, "seed", lo=0, hi=SEED_MAX),
        float(playback_stiffness) if baseline == "playback" else None,
        dict(config),
    )
    mode = np.asarray(out["mode"], dtype=np.int64)
    return ReplayTrace(
        t=out["t"],
        p=out["tip"],
        f=out["force"],
        q=out["q"],
        tau=out["tau_j"],
        f_true=out["force_true"],
        penetration=out["penetration"],
        segment=mode >> 4,
        mode=mode & 15,
        p_set=out["setpoint_position"],
        f_set=out["setpoint_force"],
        end=str(out["end"]),
        completed=bool(out["completed"]),
        arm=arm,
        env=env_d,
        baseline=baseline,
    )


def _unit(v: Any) -> Array:
    a = np.asarray(v, dtype=np.float64)
    return a / np.linalg.norm(a)


def _runs_below(x: NDArray[np.bool_], min_len: int) -> int:
    """How many maximal runs of True in ``x`` last at least ``min_len`` samples."""
    if x.size == 0:
        return 0
    padded = np.concatenate([[False], x, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    lengths = edges[1::2] - edges[::2]
    return int(np.count_nonzero(lengths >= min_len))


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
    normal is closest to the segment's).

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
    env_d = _env_dict(env) if env is not None else trace.env
    normals = [_unit(s["normal"]) for s in env_d["surfaces"]]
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
        seg_normal = _unit(seg.normal)
        n = max(normals, key=lambda m: float(m @ seg_normal)) if normals else seg_normal
        fn = -(trace.f_true @ n)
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
        d_along = d - np.outer(d @ n, n)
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
