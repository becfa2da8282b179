"""The simulated teacher: the embedded default demonstration.

A simulated person guides the back-drivable, gravity-compensated arm by a hand
force through a virtual spring-damper along a human-like path — rest →
approach → contact → wipe back and forth while pushing 5–15 N into the surface
→ lift → return to rest — and the sensors record it at 1 kHz. The whole run is
Rust (``segreplay._core``) with the GIL released.

Scenarios (the person presses into the first one or two surfaces):

========  ========  ===========================================================
wipe      planar2   the table ``z = 0`` (default)
tilted    planar2   the table tilted 10° about y through ``(0.45, 0, 0)``
wall      spatial3  a wall ``x = 0.55`` (normal −x), wiping along y; the table
                    is in the scene but not touched
edge      spatial3  the table and a wall ``x = 0.50``: pressing into both while
                    wiping along the edge
curved    planar2   the outside of a cylinder along y (radius 0.15 m, its top
                    at ``(0.40, 0, 0)``): wiping across its side, the normal
                    turning with the wipe (``truth["surface_normals"]``)
========  ========  ===========================================================
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from . import _core
from .demonstration import Demonstration
from .errors import DataError
from .validate import real, vector

__all__ = ["SCENARIOS", "TeacherRun", "simulate_demonstration", "simulate_teacher"]

Scenario = Literal["wipe", "tilted", "wall", "edge", "curved"]
#: The scenario names.
SCENARIOS: tuple[str, ...] = ("wipe", "tilted", "wall", "edge", "curved")
#: Default sensor noise: force σ (N), position σ (m), force bias (N), encoder σ
#: (rad), joint-torque σ (N·m).
DEFAULT_NOISE: dict[str, Any] = {
    "force_std": 0.05,
    "position_std": 2e-6,
    "force_bias": [0.0, 0.0, 0.0],
    "angle_std": 0.0,
    "torque_std": 0.0,
}
#: Default B₀/B of the arm's joint-torque feedback while it is guided.
DEFAULT_INERTIA_RATIO: float = 1.0 / 3.0

_SURFACE_KEYS = ("shape", "point", "normal", "stiffness", "damping", "friction")


@dataclass(frozen=True, eq=False)
class TeacherRun:
    """A simulated demonstration and the true signals behind it.

    Attributes
    ----------
    demo : Demonstration
        What the sensors recorded (``t, p, f, q, tau``) with its ``truth``.
    force_true : (N, 3) array
        The true force the tool exerts on the environment, N.
    hand_force : (N, 3) array
        The person's force on the tool, N.
    normal_force, penetration : (N, S) arrays
        True normal force (N) and penetration (m) per surface of the scene.
    """

    demo: Demonstration
    force_true: NDArray[np.float64]
    hand_force: NDArray[np.float64]
    normal_force: NDArray[np.float64]
    penetration: NDArray[np.float64]


def _surfaces(scenario: str, env: Any) -> list[tuple[list[float], list[float], float, float, float]]:
    """``env`` (DESIGN.md's environment JSON form) as plane tuples; a key left
    out of a surface takes the scenario's value for the surface at that index
    (or the default table's)."""
    if not isinstance(env, Mapping):
        raise DataError(f'env: expected a dict {{"surfaces": [...]}}, got {type(env).__name__}', "env")
    unknown = sorted(set(env) - {"surfaces"})
    if unknown:
        raise DataError(f"env: unknown key {unknown[0]!r} (expected 'surfaces')", f"env.{unknown[0]}")
    given = env.get("surfaces")
    if not isinstance(given, Sequence) or isinstance(given, (str, bytes)) or len(given) == 0:
        raise DataError("env.surfaces: expected a non-empty list of surfaces", "env.surfaces")
    defaults = _core.teacher_surfaces(scenario)
    out = []
    for i, s in enumerate(given):
        field = f"env.surfaces[{i}]"
        if not isinstance(s, Mapping):
            raise DataError(f"{field}: expected a dict, got {type(s).__name__}", field)
        bad = sorted(set(s) - set(_SURFACE_KEYS))
        if bad:
            raise DataError(f"{field}: unknown key {bad[0]!r}", f"{field}.{bad[0]}")
        if s.get("shape", "plane") != "plane":
            raise DataError(f"{field}.shape: only 'plane' is supported, got {s['shape']!r}", f"{field}.shape")
        base = defaults[i] if i < len(defaults) else _core.teacher_surfaces("wipe")[0]
        if base.get("shape") != "plane":
            raise DataError(
                f"{field}: the {scenario} scenario's {base.get('shape')} cannot be replaced (only planes)",
                field,
            )
        if i >= len(defaults) and not {"point", "normal"} <= set(s):
            raise DataError(f"{field}: an extra surface needs 'point' and 'normal'", field)
        merged = {**base, **s}
        point = vector(merged["point"], f"{field}.point")
        normal = vector(merged["normal"], f"{field}.normal")
        norm = math.sqrt(sum(c * c for c in normal))
        if norm < 1e-9:
            raise DataError(f"{field}.normal: must be non-zero", f"{field}.normal")
        out.append(
            (
                point,
                [c / norm for c in normal],
                real(merged["stiffness"], f"{field}.stiffness", positive=True),
                real(merged["damping"], f"{field}.damping", lo=0.0),
                real(merged["friction"], f"{field}.friction", lo=0.0),
            )
        )
    return out


def _noise(noise: Any) -> dict[str, Any]:
    if noise is None:
        return dict(DEFAULT_NOISE)
    if not isinstance(noise, Mapping):
        raise DataError(f"noise: expected a dict, got {type(noise).__name__}", "noise")
    unknown = sorted(set(noise) - set(DEFAULT_NOISE))
    if unknown:
        raise DataError(
            f"noise: unknown key {unknown[0]!r} (expected {', '.join(DEFAULT_NOISE)})", f"noise.{unknown[0]}"
        )
    out = {**DEFAULT_NOISE, **noise}
    for key in ("force_std", "position_std", "angle_std", "torque_std"):
        out[key] = real(out[key], f"noise.{key}", lo=0.0)
    out["force_bias"] = vector(out["force_bias"], "noise.force_bias")
    return out


def simulate_teacher(
    scenario: Scenario | str = "wipe",
    seed: int = 0,
    env: Mapping[str, Any] | None = None,
    noise: Mapping[str, Any] | None = None,
    inertia_ratio: float = DEFAULT_INERTIA_RATIO,
) -> TeacherRun:
    """Simulate a person demonstrating a wiping task; also return the true signals.

    Parameters and errors as :func:`simulate_demonstration`.
    """
    if scenario not in SCENARIOS:
        raise DataError(f"scenario: unknown scenario {scenario!r} (expected one of {SCENARIOS})", "scenario")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or not 0 <= int(seed) < 2**64:
        raise DataError(f"seed: expected an integer in [0, 2**64), got {seed!r}", "seed")
    surfaces = None if env is None else _surfaces(scenario, env)
    n = _noise(noise)
    ratio = real(inertia_ratio, "inertia_ratio", positive=True)
    if ratio > 1.0:
        raise DataError(f"inertia_ratio: must lie in (0, 1], got {ratio}", "inertia_ratio")
    try:
        raw = _core.simulate_teacher(
            scenario,
            int(seed),
            surfaces,
            n["force_std"],
            n["position_std"],
            n["force_bias"],
            n["angle_std"],
            n["torque_std"],
            ratio,
        )
    except DataError as e:
        # The core names surfaces as the scene knows them; the caller passed `env`.
        if e.field.startswith("surfaces") and env is not None:
            raise DataError(f"env.{e}", f"env.{e.field}", e.index) from None
        raise
    demo = Demonstration(t=raw["t"], p=raw["p"], f=raw["f"], q=raw["q"], tau=raw["tau"], truth=raw["truth"])
    return TeacherRun(
        demo=demo,
        force_true=raw["force_true"],
        hand_force=raw["hand_force"],
        normal_force=raw["normal_force"],
        penetration=raw["penetration"],
    )


def simulate_demonstration(
    scenario: Scenario | str = "wipe",
    seed: int = 0,
    env: Mapping[str, Any] | None = None,
    noise: Mapping[str, Any] | None = None,
    inertia_ratio: float = DEFAULT_INERTIA_RATIO,
) -> Demonstration:
    """Simulate a person demonstrating a wiping task on the back-drivable arm.

    Parameters
    ----------
    scenario : {"wipe", "tilted", "wall", "edge", "curved"}
        The scene (module docs); ``"wipe"`` is the embedded default.
    seed : int
        Varies the person's pace, strokes, wobble and push profile; the result
        is the same bit for bit for a seed.
    env : dict, optional
        The surfaces, in the environment JSON form ``{"surfaces": [{"shape":
        "plane", "point", "normal", "stiffness", "damping", "friction"}]}``. A
        key left out takes the scenario's value for that surface; the person
        presses into the first surface (the first two for ``"edge"``) wherever
        it is placed.
    noise : dict, optional
        ``force_std`` (N, default 0.05), ``position_std`` (m, 2e-6),
        ``force_bias`` (3 values, N, 0), ``angle_std`` (rad, 0),
        ``torque_std`` (N·m, 0).
    inertia_ratio : float
        B₀/B of the arm's joint-torque feedback, in (0, 1] (1 = off).

    Returns
    -------
    Demonstration
        ``t, p, f, q, tau`` at 1 kHz and ``truth``: ``contact_intervals``
        (``[[t_first, t_last], ...]`` s, the first and last samples with
        penetration > 0, one per contact), ``surface_normal``,
        ``surface_point``, ``stiffness``, ``damping``, ``friction`` (of the
        first pressed surface; a curved one's ``surface_normal`` is its mean
        normal over the contact and ``surface_point`` its centre, and
        ``surface_normals`` ``[[nx, ny, nz], ...]`` its unit normal at the point
        closest to the true tip, per sample), ``constrained_directions`` (the
        pressed normals), ``surfaces`` (every surface with its own
        ``contact_intervals`` and ``pressed``), ``phases``, ``noise``,
        ``scenario``, ``seed``, ``arm``, ``rate``.

    Raises
    ------
    DataError
        An unknown scenario, a bad seed, ``env`` or ``noise`` (naming the
        field, e.g. ``env.surfaces[0].stiffness``), or a surface out of reach.

    Examples
    --------
    >>> import segreplay as sr
    >>> demo = sr.simulate_demonstration("wipe", seed=0)
    >>> len(demo.truth["contact_intervals"])
    1
    """
    return simulate_teacher(scenario, seed, env, noise, inertia_ratio).demo
