"""Progress bars of the long CLI commands (``demo``, ``analyze``, ``replay``),
on a terminal only.

A command shows one `tqdm <https://tqdm.github.io>`_ bar over its named
stages on stderr (``replaying  2/4 [00:03]``). Whole loops run in Rust
without callbacks into Python, so the bar advances between stages; while a
stage runs, a timer thread redraws it (the GIL is released during the
numerics), so its elapsed time keeps moving. The bar disappears when the
command ends, leaving the command's summary on stdout.

Nothing is written when stderr is not a terminal (a pipe, a log file, CI:
there stderr carries only warnings and errors) or when the command is run
with ``-q``.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import TextIO

from tqdm import tqdm

__all__ = ["Stages"]


def _is_tty(stream: TextIO) -> bool:
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty())


class Stages:
    """A progress bar over a command's stages.

    Parameters
    ----------
    names : sequence of str
        The stages, in the order they run (the bar's total).
    enabled : bool
        ``False`` (``-q``) writes nothing.
    stream : text stream, optional
        Default ``sys.stderr``. Only a terminal gets a bar; on anything else
        nothing is written.
    redraw : float
        Seconds between redraws while a stage runs.

    Examples
    --------
    >>> import io
    >>> with Stages(["simulating", "replaying"], stream=io.StringIO()) as bar:
    ...     with bar.stage("simulating"):
    ...         pass
    ...     with bar.stage("replaying"):
    ...         pass
    >>> bar.done
    2
    """

    def __init__(
        self,
        names: Sequence[str],
        *,
        enabled: bool = True,
        stream: TextIO | None = None,
        redraw: float = 0.5,
    ) -> None:
        out = sys.stderr if stream is None else stream
        self.names = tuple(names)
        self.done = 0
        self._redraw = redraw
        #: Whether the bar is drawn (a terminal, and not disabled).
        self.shown = enabled and _is_tty(out)
        self._bar = tqdm(
            total=len(self.names),
            file=out,
            disable=not self.shown,
            leave=False,
            unit="stage",
            bar_format="{desc:<12} {bar} {n_fmt}/{total_fmt} [{elapsed}]",
            dynamic_ncols=True,
        )

    def __enter__(self) -> Stages:
        return self

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        self.close()

    def close(self) -> None:
        """Remove the bar (it is not left on the terminal)."""
        self._bar.close()

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        """Run the block as stage ``name``: the bar shows it, redrawn every
        ``redraw`` seconds, and advances by one when the block ends."""
        if name not in self.names:
            raise ValueError(f"stage {name!r} is not one of {self.names}")
        self._bar.set_description_str(name)
        stop = threading.Event()
        ticker = None
        if self.shown:
            ticker = threading.Thread(target=self._tick, args=(stop,), daemon=True)
            ticker.start()
        try:
            yield
        finally:
            stop.set()
            if ticker is not None:
                ticker.join()
        self.done += 1
        self._bar.update(1)

    def _tick(self, stop: threading.Event) -> None:
        while not stop.wait(self._redraw):
            self._bar.refresh()
