# Type stubs of the compiled module segreplay._core (checked by mypy.stubtest).
import numpy as np
from numpy.typing import NDArray

__version__: str

def svd3(a: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
