"""Batched 3×3 linear algebra."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .errors import DataError

__all__ = ["as_float64", "svd3", "unit"]


def as_float64(x: ArrayLike, field: str) -> NDArray[np.float64]:
    """``x`` as a float64 array, or a :class:`DataError` naming ``field``.

    Integers and float32 are converted; complex, object and string arrays
    are refused rather than silently cast.
    """
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as e:  # ragged lists and the like
        raise DataError(f"{field}: not convertible to an array ({e})", field) from None
    if arr.dtype.kind not in "fiub":
        raise DataError(f"{field}: expected a real numeric array, got dtype {arr.dtype}", field)
    return arr.astype(np.float64, copy=False)


def svd3(a: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Singular value decomposition of a stack of 3×3 matrices.

    A drop-in for ``numpy.linalg.svd`` on ``(..., 3, 3)`` input, about 20×
    faster on 300 000 matrices (benches/RESULTS.md): one-sided Jacobi in SIMD
    lanes, after McAdams et al. 2011; the GIL is released while it runs.

    Parameters
    ----------
    a : array_like, shape (..., 3, 3)
        Real matrices; any strides.

    Returns
    -------
    U : ndarray, shape (..., 3, 3)
        Left singular vectors as columns.
    S : ndarray, shape (..., 3)
        Singular values, descending, non-negative.
    Vt : ndarray, shape (..., 3, 3)
        Right singular vectors as rows.

    Raises
    ------
    DataError
        Wrong shape, a non-real dtype, or a NaN/inf entry (``index`` is the
        flat index of the first bad matrix).

    Notes
    -----
    ``max|U diag(S) Vt - A| <= 1e-12 max|A|``; singular values agree with
    LAPACK's within ``1e-12 * S[..., 0]``. As with any SVD, singular vectors
    are defined up to sign (and within repeated singular values, up to a
    rotation).

    Examples
    --------
    >>> import numpy as np, segreplay as sr
    >>> U, S, Vt = sr.svd3(np.diag([1.0, 3.0, 2.0]))
    >>> S
    array([3., 2., 1.])
    >>> bool(np.allclose(U @ np.diag(S) @ Vt, np.diag([1.0, 3.0, 2.0])))
    True
    """
    return _core.svd3(as_float64(a, "a"))


def unit(v: ArrayLike) -> NDArray[np.float64]:
    """``v / ‖v‖`` as float64 (the caller makes sure that ``v`` is not zero)."""
    a = np.asarray(v, dtype=np.float64)
    return a / np.linalg.norm(a)
