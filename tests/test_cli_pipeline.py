"""The pipeline commands end to end: ``segreplay demo`` (teacher → analysis →
replay), ``analyze`` and ``replay`` on its outputs, and their error paths."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import segreplay as sr
from segreplay.cli import main


@pytest.fixture(scope="module")
def demo_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("demo")
    assert main(["-q", "demo", "-o", str(out)]) == 0
    return out


def test_demo_writes_everything_and_meets_the_targets(demo_dir: Path) -> None:
    for name in (
        "demonstration.csv",
        "demonstration.truth.json",
        "program.json",
        "trace.npz",
        "metrics.json",
        "env.json",
        "demonstration.png",
        "stiffness.png",
        "replay.png",
        "timeline.png",
    ):
        assert (demo_dir / name).stat().st_size > 0, name
    metrics = json.loads((demo_dir / "metrics.json").read_text())
    seg, rep = metrics["segmentation"], metrics["replay"]
    # Against the teacher's ground truth (written beside the demonstration).
    assert seg["contacts_found"] == seg["contacts_true"] == 1
    assert seg["boundary_error_max_s"] <= 0.020
    assert seg["normal_error_deg"] <= 2.0
    assert seg["stiffness_error_rel"] <= 0.25
    assert rep["completed"] and rep["contact_losses"] == 0
    assert rep["force_rms_error_rel"] <= 0.10
    # The files are what the library reads back.
    demo = sr.Demonstration.load(demo_dir / "demonstration.csv")
    assert demo.truth["contact_intervals"]
    program = sr.TaskProgram.load(demo_dir / "program.json")
    trace = sr.ReplayTrace.load(demo_dir / "trace.npz")
    assert sr.evaluate(trace, program) == rep


def test_analyze_and_replay_reproduce_the_demo(
    demo_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = tmp_path / "program.json"
    rc = main(
        [
            "-q",
            "analyze",
            str(demo_dir / "demonstration.csv"),
            "-o",
            str(program),
            "--plot",
            str(tmp_path),
        ]
    )
    assert rc == 0
    assert sr.TaskProgram.load(program) == sr.TaskProgram.load(demo_dir / "program.json")
    scores = json.loads((tmp_path / "metrics.json").read_text())["segmentation"]
    assert scores == json.loads((demo_dir / "metrics.json").read_text())["segmentation"]
    assert (tmp_path / "stiffness.png").exists()
    trace, metrics = tmp_path / "trace.npz", tmp_path / "replay.json"
    rc = main(
        [
            "-q",
            "replay",
            str(program),
            "--env",
            str(demo_dir / "env.json"),
            "-o",
            str(trace),
            "--metrics",
            str(metrics),
        ]
    )
    assert rc == 0
    a = sr.ReplayTrace.load(trace)
    b = sr.ReplayTrace.load(demo_dir / "trace.npz")
    np.testing.assert_array_equal(a.f_true, b.f_true)
    out = capsys.readouterr().out
    assert "replay.force_rms_error_rel" in out


def test_playback_baseline_from_the_cli(demo_dir: Path, tmp_path: Path) -> None:
    env = json.loads((demo_dir / "env.json").read_text())
    env["surfaces"][0]["point"] = [0.0, 0.0, -0.02]
    (tmp_path / "lower.json").write_text(json.dumps(env))
    m_path = tmp_path / "m.json"
    args = ["-q", "replay", str(demo_dir / "program.json"), "--env", str(tmp_path / "lower.json")]
    assert main([*args, "-o", str(tmp_path / "p.npz"), "--metrics", str(m_path)]) == 0
    program_metrics = json.loads(m_path.read_text())["replay"]
    assert (
        main([*args, "--baseline", "playback", "-o", str(tmp_path / "b.npz"), "--metrics", str(m_path)]) == 0
    )
    playback = json.loads(m_path.read_text())["replay"]
    assert program_metrics["completed"] and program_metrics["contact_losses"] == 0
    assert playback["contact_losses"] > 0 or playback["impact_peak"] < 0.5


@pytest.mark.parametrize(
    "argv",
    [
        ["replay", "missing.json", "-o", "t.npz"],
        ["analyze", "missing.csv", "-o", "p.json"],
        ["replay", "{prog}", "--env", "{bad_env}", "-o", "t.npz"],
    ],
)
def test_errors_are_one_line_and_leave_no_output(
    argv: list[str],
    demo_dir: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad_env.json").write_text('{"surfaces": [{"shape": "sphere"}]}')
    argv = [a.format(prog=demo_dir / "program.json", bad_env=tmp_path / "bad_env.json") for a in argv]
    assert main(["-q", *argv]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ")
    assert not (tmp_path / "t.npz").exists() and not (tmp_path / "p.json").exists()
