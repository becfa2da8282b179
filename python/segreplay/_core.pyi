# Type stubs of the compiled module segreplay._core, complete: checked by
# mypy.stubtest without --ignore-missing-stub (.ci/run), so every name the
# module has (its __all__ included) must be here.
from typing import Any, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "PROGRAM_FORMAT",
    "PROGRAM_VERSION",
    "Environment",
    "Program",
    "__version__",
    "analysis_settings_defaults",
    "csv_dialect",
    "defaults",
    "environment_schema",
    "estimate_impedance",
    "program_schema",
    "read_csv_table",
    "replay_program",
    "rolling_wls",
    "segment",
    "settings_schema",
    "sim_run",
    "sim_tip_position",
    "simulate_teacher",
    "svd3",
    "synthetic_contact_task",
    "teacher_surfaces",
]

__version__: str
PROGRAM_FORMAT: str
PROGRAM_VERSION: int

@final
class Program:
    @staticmethod
    def from_json(text: str) -> Program: ...
    def to_json(self) -> str: ...
    def with_source(self, sha256: str | None, path: str | None) -> Program: ...

@final
class Environment:
    @staticmethod
    def from_json(text: str) -> Environment: ...
    def to_json(self) -> str: ...

def program_schema() -> str: ...
def environment_schema() -> str: ...
def settings_schema() -> str: ...
def defaults() -> dict[str, Any]: ...
def svd3(a: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
def rolling_wls(
    phi: NDArray[np.float64],
    y: NDArray[np.float64],
    window: int,
    weights: NDArray[np.float64] | None,
    ridge: NDArray[np.float64],
    diagnostics: bool = True,
) -> tuple[NDArray[np.float64], dict[str, NDArray[Any]] | None]: ...
def read_csv_table(
    data: bytes, delimiter: str | None = None
) -> tuple[list[str], NDArray[np.float64], str, bool]: ...
def csv_dialect(data: bytes, delimiter: str | None = None) -> tuple[str, bool]: ...
def estimate_impedance(
    t: NDArray[np.float64],
    p: NDArray[np.float64],
    f: NDArray[np.float64],
    weights: NDArray[np.float64] | None,
    window: float,
    model: str,
    ridge: float,
    derivative_window: float,
    derivative_order: int,
    position_noise: float | None,
) -> dict[str, Any]: ...
def segment(
    t: NDArray[np.float64],
    p: NDArray[np.float64],
    f: NDArray[np.float64],
    settings: str,
) -> tuple[Program, dict[str, Any]]: ...
def analysis_settings_defaults() -> str: ...
def synthetic_contact_task(
    points: NDArray[np.float64],
    normals: NDArray[np.float64],
    stiffness: list[float],
    damping: list[float],
    friction: list[float],
    rate: float,
    seed: int,
    force_noise: float,
    position_noise: float,
    force_bias: tuple[float, float, float],
    force_range: tuple[float, float],
    strokes: int,
    stroke_length: float,
    stroke_time: float,
    lateral_amplitude: float | None,
    stick_velocity: float,
    approach_height: float,
    contacts: int,
    slide_into_second: bool,
) -> dict[str, Any]: ...
def replay_program(
    program: Program,
    arm: str,
    env: Environment,
    rigid: bool,
    feedback_ratio: float,
    force_noise: float,
    angle_noise: float,
    torque_noise: float,
    seed: int,
    playback_stiffness: float | None,
    config: dict[str, float | None],
    place: tuple[float, float, float, float] | None = None,
) -> dict[str, Any]: ...
def teacher_surfaces(scenario: str) -> list[dict[str, Any]]: ...
def simulate_teacher(
    scenario: str,
    seed: int,
    surfaces: list[tuple[list[float], list[float], float, float, float]] | None,
    force_std: float,
    position_std: float,
    force_bias: list[float],
    angle_std: float,
    torque_std: float,
    inertia_ratio: float,
) -> dict[str, Any]: ...
def sim_run(
    arm: str,
    rigid: bool,
    motors: NDArray[np.float64],
    env: Environment,
    stiffness: NDArray[np.float64],
    damping: NDArray[np.float64] | None,
    frame: NDArray[np.float64],
    b0_ratio: float,
    joint_damping: float,
    limits: NDArray[np.float64],
    position: NDArray[np.float64],
    velocity: NDArray[np.float64] | None,
    force: NDArray[np.float64] | None,
    q0: NDArray[np.float64],
    qd0: NDArray[np.float64],
    sensors: NDArray[np.float64],
    seed: int,
    dt: float,
    link_substeps: int,
    motor_substeps: int,
    solver_substeps: int,
) -> dict[str, Any]: ...
def sim_tip_position(arm: str, q: NDArray[np.float64]) -> list[float]: ...
