"""Progress on long runs, for the CLI and scripts: named stages and counted steps, on stderr.

Whole loops run in Rust without callbacks, so progress is reported between
calls: per stage (``with stage("replaying"):``) or per item of a Python-level
loop (``Progress("seeds", total=10)``). On a terminal a counter is redrawn in
place; elsewhere (logs, CI) one line is written per stage and at most every
``10 %`` of a counter. Nothing is written when disabled (``--quiet``).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

__all__ = ["Progress", "stage"]


def _is_tty(stream: TextIO) -> bool:
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty())


@contextmanager
def stage(label: str, *, enabled: bool = True, stream: TextIO | None = None) -> Iterator[None]:
    """Announce ``label``, run the block, then say how long it took.

    Writes ``label ...`` before and `` done (1.23 s)`` after (on the same line
    on a terminal). On an exception nothing more is written: the error
    message follows.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> with stage("estimating", stream=out):
    ...     pass
    >>> out.getvalue().startswith("estimating ... done (")
    True
    """
    out = sys.stderr if stream is None else stream
    if not enabled:
        yield
        return
    tty = _is_tty(out)
    out.write(f"{label} ..." + ("" if tty else "\n"))
    out.flush()
    start = time.perf_counter()
    try:
        yield
    except BaseException:
        if tty:
            out.write("\n")
            out.flush()
        raise
    took = time.perf_counter() - start
    out.write((" " if tty else f"{label} ... ") + f"done ({took:.2f} s)\n")
    out.flush()


class Progress:
    """A counter for a loop of known (or unknown) length.

    Parameters
    ----------
    label : str
        What is counted.
    total : int, optional
        Number of steps, when known.
    enabled : bool
        ``False`` writes nothing.
    stream : text stream, optional
        Default ``sys.stderr``.
    min_interval : float
        Least time between redraws on a terminal, s.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> with Progress("seeds", total=4, stream=out) as bar:
    ...     for _ in range(4):
    ...         bar.advance()
    >>> out.getvalue().splitlines()[-1].startswith("seeds: 4/4 done in")
    True
    """

    def __init__(
        self,
        label: str,
        total: int | None = None,
        *,
        enabled: bool = True,
        stream: TextIO | None = None,
        min_interval: float = 0.2,
    ) -> None:
        self.label = label
        self.total = total
        self.enabled = enabled
        self.stream = sys.stderr if stream is None else stream
        self.min_interval = min_interval
        self.done = 0
        self._tty = _is_tty(self.stream)
        self._start = time.perf_counter()
        self._last_draw = -float("inf")
        self._last_decile = -1

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        self.close(ok=exc_type is None)

    def _text(self) -> str:
        if self.total:
            return f"{self.label}: {self.done}/{self.total} ({100 * self.done // self.total}%)"
        return f"{self.label}: {self.done}"

    def advance(self, n: int = 1) -> None:
        """Count ``n`` more steps done."""
        self.update(self.done + n)

    def update(self, done: int) -> None:
        """Set the number of steps done."""
        self.done = done
        if not self.enabled:
            return
        now = time.perf_counter()
        if self._tty:
            if now - self._last_draw >= self.min_interval:
                self.stream.write("\r" + self._text())
                self.stream.flush()
                self._last_draw = now
        elif self.total:
            decile = 10 * self.done // self.total
            if decile > self._last_decile and self.done < self.total:
                self.stream.write(self._text() + "\n")
                self.stream.flush()
                self._last_decile = decile

    def close(self, ok: bool = True) -> None:
        """Finish the line: ``label: n/total done in 1.23 s`` (or just end it after an error)."""
        if not self.enabled:
            return
        if ok:
            took = time.perf_counter() - self._start
            count = f"{self.done}/{self.total}" if self.total else f"{self.done}"
            self.stream.write(("\r" if self._tty else "") + f"{self.label}: {count} done in {took:.2f} s\n")
        elif self._tty:
            self.stream.write("\n")
        self.stream.flush()
        self.enabled = False
