"""The CLI's progress bar: drawn on a terminal, absent in a pipe (stderr then
carries only warnings and errors) and with -q. Runs ``python -m segreplay``
in a subprocess, with stderr a pipe or a pseudo-terminal."""

from __future__ import annotations

import fcntl
import os
import pty
import struct
import subprocess
import sys
import termios
from pathlib import Path

import pytest

import segreplay as sr


@pytest.fixture(scope="module")
def program(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("progress") / "program.json"
    sr.segment(sr.simulate_demonstration("wipe", seed=0)).save(path)
    return path


def replay_argv(program: Path, *flags: str) -> list[str]:
    trace = program.with_name(f"trace{len(flags)}.npz")
    return [sys.executable, "-m", "segreplay", *flags, "replay", str(program), "-o", str(trace)]


def stderr_on_a_terminal(argv: list[str]) -> str:
    """Run ``argv`` with stderr on a pseudo-terminal; what it wrote there
    (read while it runs: a closed terminal's unread output is lost)."""
    master, slave = pty.openpty()
    # 24 rows × 80 columns, as a terminal window has (a bare pty is 0 × 0,
    # where tqdm has no room to draw).
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    chunks = []
    try:
        while True:
            try:
                chunk = os.read(master, 65536)
            except OSError:  # EIO: the child closed its end
                break
            if not chunk:
                break
            chunks.append(chunk)
    finally:
        os.close(master)
        code = proc.wait(timeout=120)
    assert code == 0
    return b"".join(chunks).decode("utf-8", "replace")


def test_a_pipe_gets_no_progress(program: Path) -> None:
    r = subprocess.run(replay_argv(program), capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 0, r.stderr
    assert r.stderr == "" and "samples" in r.stdout


def test_a_terminal_gets_a_bar_naming_the_stage(program: Path) -> None:
    err = stderr_on_a_terminal(replay_argv(program))
    assert "replaying" in err and "/2" in err


def test_quiet_silences_the_bar_on_a_terminal(program: Path) -> None:
    assert stderr_on_a_terminal(replay_argv(program, "-q")) == ""
