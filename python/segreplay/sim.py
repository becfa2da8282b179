"""The simulated arm in closed loop: arm, environment and controller
configurations, and :func:`run`, which executes a whole horizon of
set-points in Rust (rapier links, flexible-joint motors, compliant contact,
Cartesian impedance with joint-torque feedback) with the GIL released.

Conventions are DESIGN.md's: SI units, base frame z up, ``force`` is the
force the tool exerts **on the environment** (pressing down on a table is
``fz < 0``), a surface normal points into free space.

Examples
--------
>>> import numpy as np
>>> from segreplay import sim
>>> arm = sim.Arm("planar2")
>>> tip = sim.tip_position(arm, [0.3, -1.6])
>>> hold = np.tile(tip, (200, 1))
>>> res = sim.run(arm, sim.Environment.free_space(), sim.Controller(), hold, q0=[0.3, -1.6])
>>> res.t.shape, res.q.shape, res.end
((200,), (200, 2), 'horizon reached')
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .demonstration import check_rows
from .errors import DataError
from .fileio import atomic_path
from .linalg import as_float64
from .validate import array, real

__all__ = [
    "DEFAULTS",
    "Arm",
    "Controller",
    "Cylinder",
    "Environment",
    "Motor",
    "Plane",
    "Sensors",
    "SimResult",
    "Sphere",
    "Surface",
    "run",
    "tip_position",
]

ArmName = Literal["planar2", "spatial3"]

#: The core's defaults (read-only): ``table`` (the default table's
#: ``stiffness`` N/m, ``damping`` N·s/m, ``friction`` μ), ``motor`` (the
#: default motor, :class:`Motor`'s fields) and ``arms`` (each preset's
#: ``joints`` and ``rest_pose``, rad). Each value is defined once, in the core.
DEFAULTS: dict[str, Any] = _core.defaults()
_TABLE: dict[str, float] = DEFAULTS["table"]
_MOTOR: dict[str, float] = DEFAULTS["motor"]
_JOINTS: dict[str, int] = {name: a["joints"] for name, a in DEFAULTS["arms"].items()}


@dataclass(frozen=True)
class Motor:
    """One joint's motor and transmission (link-side units).

    Parameters
    ----------
    rotor_inertia : float
        Reflected rotor inertia B, kg·m².
    stiffness, damping : float
        Joint spring K_j (N·m/rad) and damper D_j (N·m·s/rad).
    viscous : float
        Viscous motor friction, N·m·s/rad.
    coulomb, stiction : float
        Kinetic and breakaway (static) Coulomb friction, N·m (stiction >= coulomb).
    """

    rotor_inertia: float = _MOTOR["rotor_inertia"]
    stiffness: float = _MOTOR["stiffness"]
    damping: float = _MOTOR["damping"]
    viscous: float = _MOTOR["viscous"]
    coulomb: float = _MOTOR["coulomb"]
    stiction: float = _MOTOR["stiction"]

    def row(self) -> list[float]:
        return [self.rotor_inertia, self.stiffness, self.damping, self.viscous, self.coulomb, self.stiction]


@dataclass(frozen=True)
class Arm:
    """The simulated arm: a preset, rigid or flexible joints, the motors.

    Parameters
    ----------
    name : {"planar2", "spatial3"}
        The preset (links 0.40 m and 0.35 m, shoulder 0.30 m above the base).
    rigid : bool
        Motor and link as one body (no joint spring; ``rotor_inertia``
        becomes added joint inertia, torque feedback is unavailable).
    motors : Motor or tuple of Motor
        One motor for every joint, or one per joint.
    """

    name: ArmName = "planar2"
    rigid: bool = False
    motors: Motor | tuple[Motor, ...] = Motor()

    def __post_init__(self) -> None:
        if self.name not in _JOINTS:
            names = " or ".join(f'"{n}"' for n in _JOINTS)
            raise DataError(f"arm.name: expected {names}, got {self.name!r}", "arm.name")
        if isinstance(self.motors, tuple) and len(self.motors) != self.n:
            raise DataError(f"arm.motors: expected {self.n} motors, got {len(self.motors)}", "arm.motors")

    @property
    def n(self) -> int:
        """Number of joints."""
        return _JOINTS[self.name]

    def motor_table(self) -> NDArray[np.float64]:
        """``(n, 6)``: B, K_j, D_j, viscous, Coulomb, breakaway per joint."""
        motors = self.motors if isinstance(self.motors, tuple) else (self.motors,) * self.n
        return np.array([m.row() for m in motors], dtype=np.float64)


@dataclass(frozen=True)
class Plane:
    """A compliant plane: ``point`` on it (m), unit ``normal`` into free space,
    ``stiffness`` N/m, ``damping`` N·s/m, Coulomb ``friction`` μ (defaults:
    the table ``z = 0`` with :data:`DEFAULTS` ``["table"]``). Its fields are
    the keys of a surface in the environment JSON."""

    point: tuple[float, float, float] = (0.0, 0.0, 0.0)
    normal: tuple[float, float, float] = (0.0, 0.0, 1.0)
    stiffness: float = _TABLE["stiffness"]
    damping: float = _TABLE["damping"]
    friction: float = _TABLE["friction"]
    shape: Literal["plane"] = "plane"


@dataclass(frozen=True)
class Sphere:
    """A compliant sphere of ``radius`` (m) about ``center`` (m): ``side
    "outside"`` a ball, ``"inside"`` a bowl (the tool inside the radius);
    ``stiffness``, ``damping`` and ``friction`` as :class:`Plane`'s. Its
    fields are the keys of a ``"shape": "sphere"`` surface in the environment JSON."""

    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius: float = 0.1
    side: Literal["outside", "inside"] = "outside"
    stiffness: float = _TABLE["stiffness"]
    damping: float = _TABLE["damping"]
    friction: float = _TABLE["friction"]
    shape: Literal["sphere"] = "sphere"


@dataclass(frozen=True)
class Cylinder:
    """A compliant infinite cylinder of ``radius`` (m) about the line through
    ``center`` along the unit ``axis``: ``side "outside"`` a rod or a pipe's
    outer wall, ``"inside"`` the inside of a pipe; ``stiffness``, ``damping``
    and ``friction`` as :class:`Plane`'s. Its fields are the keys of a
    ``"shape": "cylinder"`` surface in the environment JSON."""

    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    radius: float = 0.1
    side: Literal["outside", "inside"] = "outside"
    stiffness: float = _TABLE["stiffness"]
    damping: float = _TABLE["damping"]
    friction: float = _TABLE["friction"]
    shape: Literal["cylinder"] = "cylinder"


#: Any surface of an :class:`Environment`.
Surface = Plane | Sphere | Cylinder


def _parse(doc: Any, what: str = "environment") -> _core.Environment:
    try:
        text = json.dumps(doc, allow_nan=False)
    except ValueError as e:
        raise DataError(f"{what}: non-finite number ({e})", what) from None
    except TypeError as e:
        raise DataError(f"{what}: not a JSON document ({e})", what) from None
    return _core.Environment.from_json(text)


def _view(s: dict[str, Any]) -> Surface:
    """The typed view of one surface of the core's JSON form."""
    args: dict[str, Any] = dict(s)
    args.update({k: tuple(s[k]) for k in ("point", "normal", "center", "axis") if k in s})
    kinds: dict[str, type[Plane] | type[Sphere] | type[Cylinder]] = {
        "plane": Plane,
        "sphere": Sphere,
        "cylinder": Cylinder,
    }
    view: Surface = kinds[s["shape"]](**args)
    return view


def _views(core: _core.Environment) -> tuple[Surface, ...]:
    doc = json.loads(core.to_json())
    return tuple(_view(s) for s in doc["surfaces"])


@dataclass(frozen=True)
class Environment:
    """The surfaces the tool can touch (default: the table ``z = 0`` with the
    default contact parameters, :class:`Plane`). JSON: DESIGN.md's
    environment format, defined, parsed and validated by the core (the JSON
    Schema: ``segreplay schema environment``); this class is a typed view of
    what the core parsed (normals are normalised; a bad surface raises
    :class:`~segreplay.errors.DataError` naming ``surfaces[i].field``)."""

    surfaces: tuple[Surface, ...] = (Plane(),)
    _env: _core.Environment = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.surfaces, tuple | list) or not all(
            isinstance(s, Plane | Sphere | Cylinder) for s in self.surfaces
        ):
            raise DataError("surfaces: expected a tuple of Plane, Sphere or Cylinder", "surfaces")
        core = _parse({"surfaces": [dataclasses.asdict(s) for s in self.surfaces]})
        object.__setattr__(self, "_env", core)
        object.__setattr__(self, "surfaces", _views(core))

    @staticmethod
    def free_space() -> Environment:
        return Environment(())

    def to_json(self) -> str:
        """The JSON text the core writes."""
        return self._env.to_json()

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (plain dicts and lists), as the core writes it."""
        out: dict[str, Any] = json.loads(self.to_json())
        return out

    @staticmethod
    def from_json(text: str) -> Environment:
        """Parse and validate environment JSON text (raises :class:`DataError` naming the field)."""
        return Environment(_views(_core.Environment.from_json(text)))

    @staticmethod
    def from_dict(doc: Any) -> Environment:
        """Parse and validate the environment's JSON form (a dict)."""
        return Environment(_views(_parse(doc)))

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the environment as JSON, atomically."""
        text = self.to_json()
        with atomic_path(path) as tmp:
            tmp.write_text(text, encoding="utf-8")

    @staticmethod
    def load(path: str | os.PathLike[str]) -> Environment:
        """Read and validate an environment JSON file (errors start with the file's path)."""
        try:
            return Environment.from_json(Path(path).read_text(encoding="utf-8"))
        except DataError as e:
            raise DataError(f"{os.fspath(path)}: {e}", e.field, e.index) from None


@dataclass(frozen=True)
class Controller:
    """Cartesian impedance with joint-torque feedback and safety limits.

    Parameters
    ----------
    stiffness : (3,) N/m
        Stiffness along each task-frame axis (low along a constrained
        direction = force control).
    damping : (3,) N·s/m or None
        Damping per axis; ``None``: critical for the arm's apparent mass at
        ``q0`` along each axis.
    frame : (3, 3)
        Rotation whose columns are the task-frame axes (base frame).
    b0_ratio : float
        B₀/B in (0, 1]: 1 switches torque feedback off, 0.2 is B₀ = B/5.
    joint_damping : float
        Diagonal joint damping, N·m·s/rad.
    torque_limit, force_limit, tip_speed_limit, joint_speed_limit : float
        Saturation (N·m) and stop limits (N, m/s, rad/s); ``inf`` disables.
    """

    stiffness: tuple[float, float, float] = (1000.0, 1000.0, 1000.0)
    damping: tuple[float, float, float] | None = None
    frame: tuple[tuple[float, ...], ...] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    b0_ratio: float = 1.0
    joint_damping: float = 0.0
    torque_limit: float = math.inf
    force_limit: float = math.inf
    tip_speed_limit: float = math.inf
    joint_speed_limit: float = math.inf


@dataclass(frozen=True)
class Sensors:
    """Sensor noise (standard deviations) and the force sensor's bias."""

    force_noise: float = 0.0
    force_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angle_noise: float = 0.0
    torque_noise: float = 0.0


@dataclass(frozen=True, eq=False)
class SimResult:
    """The trace of a run, one row per 1 kHz tick (row i: measurement at
    ``t[i]``, the command held over the next period, ground truth at ``t[i]``).

    ``q, qd, theta, tau_j, tau_motor`` are ``(N, n)``; ``tip, tip_velocity``
    (from the measured q), ``force`` (measured), ``force_true``,
    ``setpoint_position``, ``setpoint_force`` are ``(N, 3)``;
    ``penetration`` is ``(N,)``; ``mode`` ``(N,)`` uint32; ``end`` says why
    the run ended.
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    qd: NDArray[np.float64]
    theta: NDArray[np.float64]
    tau_j: NDArray[np.float64]
    tau_motor: NDArray[np.float64]
    tip: NDArray[np.float64]
    tip_velocity: NDArray[np.float64]
    force: NDArray[np.float64]
    force_true: NDArray[np.float64]
    penetration: NDArray[np.float64]
    setpoint_position: NDArray[np.float64]
    setpoint_force: NDArray[np.float64]
    mode: NDArray[np.uint32]
    end: str = field(default="")


def tip_position(arm: Arm, q: ArrayLike) -> NDArray[np.float64]:
    """The tool tip of ``arm`` at joint angles ``q`` (base frame, m)."""
    return np.array(_core.sim_tip_position(arm.name, array(q, "q", (arm.n,))))


def run(
    arm: Arm,
    env: Environment,
    controller: Controller,
    position: ArrayLike,
    velocity: ArrayLike | None = None,
    force: ArrayLike | None = None,
    *,
    q0: ArrayLike | None = None,
    qd0: ArrayLike | None = None,
    sensors: Sensors = Sensors(),
    seed: int = 0,
    dt: float = 1e-3,
    link_substeps: int = 1,
    motor_substeps: int = 10,
    solver_substeps: int = 4,
) -> SimResult:
    """Run the closed loop over per-tick set-points (one row per ``dt``).

    Parameters
    ----------
    position, velocity, force : (N, 3)
        Desired tip position (m), velocity (m/s; zero if None) and the
        feed-forward force on the environment (N; zero if None).
    q0, qd0 : (n,)
        Start state (default: the preset's rest pose, :data:`DEFAULTS`
        ``["arms"]``, shoulder and elbow ``(0.3, -1.6)``, tip 8 cm above the
        table; at rest). Flexible joints start pre-loaded by gravity.
    seed : int
        Seed of the sensor noise.
    dt : float
        Control period, s (the controller runs once per ``dt``).
    link_substeps, motor_substeps : int
        rapier steps per ``dt``, and motor (rotor) substeps per rapier step.
    solver_substeps : int
        rapier's substeps per rapier step, which integrate the links
        (1–16). Cost grows about linearly with them and the integration
        error falls as 1/substeps: at 1 ms, planar2 keeps the energy within
        2.7 % of the peak kinetic energy over 10 s with 4 (the default),
        3.5 % with 3, 5.3 % with 2; 3 runs ~17 % faster than 4.

    Raises
    ------
    DataError
        Naming the field, for any bad input (shapes, non-finite values,
        invalid parameters).
    """
    n = arm.n
    pos = check_rows(position, "position", None, 3)
    vel = None if velocity is None else check_rows(velocity, "velocity", len(pos), 3)
    frc = None if force is None else check_rows(force, "force", len(pos), 3)
    q0a = array(DEFAULTS["arms"][arm.name]["rest_pose"] if q0 is None else q0, "q0", (n,))
    qd0a = array(np.zeros(n) if qd0 is None else qd0, "qd0", (n,))
    c = controller
    stiffness = array(c.stiffness, "controller.stiffness", (3,))
    damping = None if c.damping is None else array(c.damping, "controller.damping", (3,))
    frame = as_float64(c.frame, "controller.frame")
    if frame.shape != (3, 3):
        raise DataError(f"controller.frame: expected (3,3) float64, got {frame.shape}", "controller.frame")
    limits = np.array(
        [c.torque_limit, c.force_limit, c.tip_speed_limit, c.joint_speed_limit], dtype=np.float64
    )
    s = sensors
    sensor_row = np.array(
        [s.force_noise, *array(s.force_bias, "sensors.force_bias", (3,)), s.angle_noise, s.torque_noise],
        dtype=np.float64,
    )
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise DataError(f"seed: expected a non-negative int, got {seed!r}", "seed")
    for name, v, hi in (
        ("link_substeps", link_substeps, None),
        ("motor_substeps", motor_substeps, None),
        ("solver_substeps", solver_substeps, 16),
    ):
        is_int = isinstance(v, (int, np.integer)) and not isinstance(v, bool)
        if not is_int or v < 1 or (hi is not None and v > hi):
            bound = ">= 1" if hi is None else f"in 1..{hi}"
            raise DataError(f"{name}: expected an int {bound}, got {v!r}", name)
    out = _core.sim_run(
        arm.name,
        arm.rigid,
        arm.motor_table(),
        env._env,
        stiffness,
        damping,
        np.ascontiguousarray(frame),
        real(c.b0_ratio, "controller.b0_ratio", positive=True),
        real(c.joint_damping, "controller.joint_damping", lo=0.0),
        limits,
        pos,
        vel,
        frc,
        q0a,
        qd0a,
        sensor_row,
        int(seed),
        real(dt, "dt", positive=True),
        int(link_substeps),
        int(motor_substeps),
        int(solver_substeps),
    )
    return SimResult(**out)
