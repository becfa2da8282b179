"""Checks of arguments that must happen in Python, before the core sees them.

The one module of such checks (every Python module calls these, none
writes its own): :func:`integer` for an integer argument (a window in
samples, a count, a seed): a float, a string, ``None`` or a ``bool`` is not
one, and a value outside the range is a :class:`DataError` naming the
argument, never an ``OverflowError`` or ``TypeError`` from a conversion;
:func:`real` for one number, :func:`vector` for a few given one by one (a
point, a normal), :func:`array` for a finite float64 array of a fixed shape.
"""

from __future__ import annotations

import math
import numbers
import operator
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import DataError

__all__ = ["SEED_MAX", "array", "integer", "real", "vector"]

SEED_MAX = 2**64 - 1
"""Largest seed: the core's generators take 64-bit seeds."""


def integer(value: Any, name: str, lo: int | None = None, hi: int | None = None) -> int:
    """``value`` as an ``int`` in ``[lo, hi]`` (``None``: unbounded), or a :class:`DataError` naming ``name``.

    Anything with ``__index__`` (``int``, NumPy integers) is an integer;
    ``bool`` is refused (``True`` for a window is a mistake, not a 1).

    Examples
    --------
    >>> integer(5, "window", lo=1)
    5
    >>> integer(-3, "window", lo=1)
    Traceback (most recent call last):
    ...
    segreplay.errors.DataError: window: expected an integer >= 1, got -3
    """
    want = (
        "an integer"
        + (f" in [{lo}, {hi}]" if lo is not None and hi is not None else "")
        + (f" >= {lo}" if lo is not None and hi is None else "")
        + (f" <= {hi}" if hi is not None and lo is None else "")
    )
    if isinstance(value, bool):
        raise DataError(f"{name}: expected {want}, got {value!r}", name)
    try:
        number = operator.index(value)
    except TypeError:
        shown = repr(value)[:40]
        raise DataError(f"{name}: expected {want}, got {type(value).__name__} {shown}", name) from None
    if (lo is not None and number < lo) or (hi is not None and number > hi):
        raise DataError(f"{name}: expected {want}, got {number}", name)
    return number


def real(
    value: Any, name: str, *, lo: float | None = None, positive: bool = False, finite: bool = True
) -> float:
    """``value`` as a ``float``: a real number (not NaN; not infinite unless
    ``finite=False``), ``>= lo`` when given, ``> 0`` when ``positive``; or a
    :class:`DataError` naming ``name``.

    Examples
    --------
    >>> real(0.05, "quiet_window", positive=True)
    0.05
    >>> real(float("nan"), "grace", lo=0.0)
    Traceback (most recent call last):
    ...
    segreplay.errors.DataError: grace: expected a real number >= 0.0, got nan
    """
    want = "a positive real number" if positive else "a real number" + (f" >= {lo}" if lo is not None else "")
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise DataError(f"{name}: expected {want}, got {type(value).__name__} {repr(value)[:40]}", name)
    x = float(value)
    out_of_range = (positive and not x > 0) or (lo is not None and x < lo)
    if math.isnan(x) or (finite and math.isinf(x)) or out_of_range:
        raise DataError(f"{name}: expected {want}, got {x!r}", name)
    return x


def vector(value: Any, name: str, n: int = 3) -> list[float]:
    """``value`` as ``n`` real numbers (each checked by :func:`real`, named ``name[i]``)."""
    if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, np.ndarray)) or len(value) != n:
        raise DataError(f"{name}: expected {n} numbers, got {repr(value)[:40]}", name)
    return [real(v, f"{name}[{i}]") for i, v in enumerate(value)]


def array(value: Any, name: str, shape: tuple[int, ...]) -> NDArray[np.float64]:
    """``value`` as a new finite float64 array of ``shape``, or a :class:`DataError` naming
    ``name`` (and the first non-finite entry's flat index)."""
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise DataError(f"{name}: expected numbers of shape {shape}, got {repr(value)[:40]}", name) from None
    if a.shape != shape:
        raise DataError(f"{name}: expected shape {shape}, got {a.shape}", name)
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise DataError(f"{name}: non-finite value at index {int(bad[0])}", name, int(bad[0]))
    return a
