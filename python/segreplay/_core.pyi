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
