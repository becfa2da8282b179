"""The segreplay exception tree.

Every error segreplay raises on purpose derives from :class:`SegreplayError`,
so ``except sr.SegreplayError`` catches them all. Bad input data raise
:class:`DataError`, which is also a :class:`ValueError` and names the field
(argument or column) and, where there is one, the first bad index (row).
Data that are usable but look like a common mistake (a force of the wrong
sign, millimetres taken for metres) give a :class:`SegreplayWarning`.
"""

from __future__ import annotations

__all__ = ["DataError", "SegreplayError", "SegreplayWarning"]


class SegreplayError(Exception):
    """Base class of every error segreplay raises on purpose."""


class DataError(SegreplayError, ValueError):
    """Input data are unusable: wrong shape or dtype, NaN, non-increasing time, ...

    Attributes
    ----------
    field : str
        The argument, column or parameter that is wrong (``"t"``, ``"phi"``).
    index : int or None
        The first offending sample (row), when there is one.
    """

    def __init__(self, message: str, field: str = "", index: int | None = None) -> None:
        super().__init__(message)
        self.field = field
        self.index = index


class SegreplayWarning(UserWarning):
    """Data that look like a common mistake (a reversed force, millimetres for
    metres): usable, but probably not what was meant. The CLI prints each as
    one ``warning: …`` line on stderr."""
