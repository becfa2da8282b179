"""progress: stage and counter output on a log stream, silence when disabled."""

from __future__ import annotations

import io

import pytest

from segreplay.progress import Progress, stage


def test_stage_writes_start_and_done() -> None:
    out = io.StringIO()
    with stage("estimating", stream=out):
        pass
    lines = out.getvalue().splitlines()
    assert lines[0] == "estimating ..." and lines[1].startswith("estimating ... done (")


def test_stage_on_error_says_nothing_more() -> None:
    out = io.StringIO()
    with pytest.raises(RuntimeError), stage("replaying", stream=out):
        raise RuntimeError("x")
    assert out.getvalue() == "replaying ...\n"


def test_counter_logs_deciles_then_done() -> None:
    out = io.StringIO()
    with Progress("seeds", total=20, stream=out) as bar:
        for _ in range(20):
            bar.advance()
    lines = out.getvalue().splitlines()
    assert lines[0] == "seeds: 1/20 (5%)"
    assert len(lines) == 11 and lines[-1].startswith("seeds: 20/20 done in")


def test_disabled_is_silent() -> None:
    out = io.StringIO()
    with stage("a", enabled=False, stream=out), Progress("b", total=3, enabled=False, stream=out) as bar:
        bar.advance(3)
    assert out.getvalue() == ""
