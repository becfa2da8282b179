"""Replaying a task program on the simulated arm (:func:`replay`): the
segmented replay (guarded approach, force control along the constrained
directions, hysteresis lift-off) or the plain-playback baseline, run in Rust
with the GIL released. The trace is :mod:`segreplay.trace`, its scoring
:mod:`segreplay.metrics`, the environment and arm it runs with when the
caller does not say :mod:`segreplay.replay_environment` and
:mod:`segreplay.arm_choice`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal

import numpy as np

from . import _core
from .arm_choice import choose_arm
from .errors import DataError
from .placement import from_core, parse_place, to_core
from .program import TaskProgram
from .replay_environment import resolve_environment
from .trace import ReplayTrace
from .validate import SEED_MAX, integer

__all__ = ["replay"]


def replay(
    program: TaskProgram,
    env: Any = None,
    arm: Literal["auto", "planar2", "spatial3"] = "auto",
    *,
    place: str | Sequence[float] = "auto",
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
        environment (:func:`segreplay.replay_environment.demonstrated_environment`).
    arm : {"auto", "planar2", "spatial3"}
        The simulated arm; it starts with its tip at the program's start pose.
        ``"auto"`` (:func:`segreplay.arm_choice.choose_arm`): planar2 for a demonstration in an
        X–Z plane, spatial3 otherwise.
    place : "auto" or (x, y, z[, yaw_deg])
        Where the program (and ``env``, given in the program's frame) sits on the arm
        (:mod:`segreplay.placement`): the program's origin in the arm's base frame, m, and a
        yaw about z, degrees (spatial3 only); also the CLI's string ``"X,Y,Z[,YAW_DEG]"``.
        ``"auto"`` (default): the identity when the whole path is inside the arm's
        well-conditioned workspace, else the translation that keeps it deepest inside. The
        trace stays in the program's frame and records the placement used (``trace.place``).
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
        ``lift_timeout``, ``blend_time``, ``f_on``, ``f_off``, ``dwell``;
        following the surface met: ``follow_max_angle`` (deg, 20),
        ``follow_time_constant`` (s, 0.03), ``follow_min_speed`` (m/s, 0.05),
        ``follow_min_force`` (N, 2); the approach slowing near the expected
        surface: ``approach_slow_distance`` (m, 0.03), ``approach_slow_speed``
        (m/s, 0.02)).

    Returns
    -------
    ReplayTrace
        ``completed`` is False with the reason in ``end`` when the run stopped
        early (no surface found within the search distance, a safety limit).

    Raises
    ------
    DataError
        A malformed program or environment, an unknown arm or setting, a
        malformed placement or a yaw for planar2, and a path the arm cannot
        follow at the placement (checked along the whole path before anything
        runs): ``unreachable at t=… s, (x, y, z) m: planar2 reaches … m``.
    """
    if not isinstance(program, TaskProgram):
        raise DataError(f"program: expected a TaskProgram, got {type(program).__name__}", "program")
    if baseline not in (None, "playback"):
        raise DataError(f"baseline: expected 'playback' or None, got {baseline!r}", "baseline")
    environment = resolve_environment(env, program)
    env_d = environment.to_dict()
    placement = parse_place(place)
    if arm == "auto":
        arm = choose_arm(program, placement)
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
        to_core(placement),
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
        place=from_core(out["place"]),
    )
