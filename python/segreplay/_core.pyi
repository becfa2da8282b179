# Type stubs of the compiled module segreplay._core (checked by mypy.stubtest).
from typing import Any

import numpy as np
from numpy.typing import NDArray

__version__: str

def svd3(a: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
def rolling_wls(
    phi: NDArray[np.float64],
    y: NDArray[np.float64],
    window: int,
    weights: NDArray[np.float64] | None,
    ridge: NDArray[np.float64],
) -> tuple[NDArray[np.float64], dict[str, NDArray[Any]]]: ...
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
def sim_run(
    arm: str,
    rigid: bool,
    motors: NDArray[np.float64],
    surfaces: NDArray[np.float64],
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
) -> dict[str, Any]: ...
def sim_tip_position(arm: str, q: NDArray[np.float64]) -> list[float]: ...
