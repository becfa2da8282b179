"""Checks of arguments that must happen in Python, before the core sees them.

:func:`integer` is the one check of an integer argument (a window in
samples, a count, a seed): a float, a string, ``None`` or a ``bool`` is not
one, and a value outside the range is a :class:`DataError` naming the
argument, never an ``OverflowError`` or ``TypeError`` from a conversion.
"""

from __future__ import annotations

import math
import numbers
import operator
from typing import Any

from .errors import DataError

__all__ = ["SEED_MAX", "integer", "real"]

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
