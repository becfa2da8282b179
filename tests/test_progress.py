"""progress: a bar over a command's stages on a terminal, nothing in a pipe or with -q."""

from __future__ import annotations

import io

import pytest

from segreplay.progress import Stages


class Terminal(io.StringIO):
    """A text stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def run_stages(stream: io.StringIO, enabled: bool = True) -> Stages:
    with Stages(["loading", "replaying"], enabled=enabled, stream=stream, redraw=0.01) as bar:
        with bar.stage("loading"):
            pass
        with bar.stage("replaying"):
            pass
    return bar


def test_a_terminal_gets_a_bar_naming_each_stage() -> None:
    out = Terminal()
    bar = run_stages(out)
    text = out.getvalue()
    assert bar.shown and bar.done == 2
    assert "loading" in text and "replaying" in text and "1/2" in text


def test_a_pipe_gets_nothing() -> None:
    out = io.StringIO()
    bar = run_stages(out)
    assert not bar.shown and bar.done == 2 and out.getvalue() == ""


def test_quiet_is_silent_on_a_terminal() -> None:
    out = Terminal()
    bar = run_stages(out, enabled=False)
    assert not bar.shown and out.getvalue() == ""


def test_an_error_stops_the_stage_and_removes_the_bar() -> None:
    out = Terminal()
    with pytest.raises(RuntimeError), Stages(["a", "b"], stream=out, redraw=0.01) as bar:
        with bar.stage("a"):
            raise RuntimeError("x")
    assert bar.done == 0
    # The bar was cleared (tqdm's leave=False ends with a carriage return and
    # no line of its own left behind): the error message can follow cleanly.
    assert "\n" not in out.getvalue().rstrip("\r ")


def test_an_unknown_stage_is_refused() -> None:
    with Stages(["a"], stream=io.StringIO()) as bar, pytest.raises(ValueError, match="not one of"):
        with bar.stage("b"):
            pass
