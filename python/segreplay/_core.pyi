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
def segment(
    t: NDArray[np.float64],
    p: NDArray[np.float64],
    f: NDArray[np.float64],
    window: float,
    model: str,
    derivative_window: float,
    derivative_order: int,
    position_noise: float | None,
    f_on: float | None,
    f_off: float | None,
    dwell: float,
    constrained_ratio: float,
    min_segment: float,
    onset_sigmas: float,
    force_bias: tuple[float, float, float] | None,
    path_rate: float,
) -> tuple[dict[str, Any], dict[str, NDArray[Any]]]: ...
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
