"""The command line: --help everywhere, `inspect` on every file kind, and the
error contract (exit 1, one `error: …` line on stderr, no traceback, no
partial output) both in-process and in a subprocess."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import segreplay as sr
from segreplay import cli

PYTHONPATH = str(Path(sr.__file__).resolve().parent.parent)


def demo(n: int = 1000) -> sr.Demonstration:
    t = np.arange(n) * 2e-3
    p = np.column_stack([0.4 + 0.05 * t, np.zeros(n), 0.3 - 0.01 * t])
    f = np.column_stack([np.zeros(n), np.zeros(n), -5.0 * (t > 1.0)])
    truth = {"contact_intervals": [[1.0, 2.0]], "surface_normal": [0.0, 0.0, 1.0]}
    return sr.Demonstration(t, p, f, q=np.zeros((n, 2)), tau=np.zeros((n, 2)), truth=truth)


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = cli.main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_error_line(err: str, *fragments: str) -> None:
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ") and "Traceback" not in err
    for frag in fragments:
        assert frag in lines[0]


def test_help_everywhere(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "inspect" in out and "usage: segreplay" in out
    code, out, _ = run(capsys, "inspect", "--help")
    assert code == 0 and "--wrench-topic" in out and "FILE" in out
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.startswith("segreplay ")
    code, _, err = run(capsys, "frobnicate")
    assert code == 2 and "invalid choice" in err
    code, _, err = run(capsys)
    assert code == 2 and "required" in err


def test_inspect_csv(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    demo().save(tmp_path / "d.csv")
    code, out, err = run(capsys, "inspect", str(tmp_path / "d.csv"))
    assert code == 0 and err == ""
    assert "samples" in out and "1000" in out
    assert "rate hz" in out and "500" in out
    assert "t, x, y, z, fx, fy, fz, q1, q2, tau1, tau2" in out
    assert "contact_intervals, surface_normal" in out
    code, out, _ = run(capsys, "inspect", "--json", str(tmp_path / "d.csv"))
    d = json.loads(out)
    assert d["samples"] == 1000 and d["duration"] == pytest.approx(1.998)
    assert d["rate_hz"] == pytest.approx(500.0) and d["uniform"] is True
    assert d["force_range_n"]["fz"] == [-5.0, 0.0] and d["joints"] == 2
    assert d["truth_contact_intervals"] == 1


def test_inspect_npz_lists_arrays(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    demo().save(tmp_path / "d.npz")
    code, out, _ = run(capsys, "inspect", "--json", str(tmp_path / "d.npz"))
    d = json.loads(out)
    assert code == 0 and d["format"] == "npz"
    assert d["arrays"]["p"] == [1000, 3] and "truth" in d["arrays"]


def test_inspect_program_and_environment(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    program = sr.segment(sr.datasets.synthetic_contact_task(seed=0, strokes=2, rate=200.0))
    program.save(tmp_path / "program.json")
    code, out, _ = run(capsys, "inspect", str(tmp_path / "program.json"))
    assert code == 0
    assert "segment kinds" in out and "free 2, contact 1" in out
    assert "contact" in out and f"{program.segments[1].stiffness_estimate:.4g}" in out
    code, out, _ = run(capsys, "inspect", "--json", str(tmp_path / "program.json"))
    d = json.loads(out)
    assert d["segments"] == 3 and d["t_end"] == program.segments[-1].t_end
    assert d["segment_table"][1]["stiffness_estimate"] == program.segments[1].stiffness_estimate
    env = {"surfaces": [{"shape": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "stiffness": 2e4}]}
    (tmp_path / "env.json").write_text(json.dumps(env))
    code, out, _ = run(capsys, "inspect", "--json", str(tmp_path / "env.json"))
    assert code == 0 and json.loads(out)["surfaces"] == 1
    # What the replay would refuse, inspect refuses too, naming the field.
    (tmp_path / "bad.json").write_text(
        json.dumps({"format": "segreplay.program", "version": 1, "segments": []})
    )
    code, out, err = run(capsys, "inspect", str(tmp_path / "bad.json"))
    assert code == 1 and out == ""
    assert_one_error_line(err, "bad.json: start_pose: missing field")


def test_inspect_bag(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("rosbags")
    from test_rosbag import standard_topics, write_bag

    bag = write_bag(tmp_path / "bag", "mcap", standard_topics())
    code, out, _ = run(capsys, "inspect", str(bag))
    assert code == 0 and "/ft_sensor/wrench" in out and "/tool_pose" in out and "samples" in out
    topics = standard_topics()
    topics["/w2"] = topics["/ft_sensor/wrench"]
    bag2 = write_bag(tmp_path / "bag2", "db3", topics)
    code, _, err = run(capsys, "inspect", str(bag2))
    assert code == 1
    assert_one_error_line(err, "several wrench topics", "wrench_topic")
    code, out, _ = run(capsys, "inspect", "--wrench-topic", "/w2", "--json", str(bag2))
    assert code == 0 and json.loads(out)["source"]["wrench_topic"] == "/w2"


@pytest.mark.parametrize(
    ("name", "content", "fragment"),
    [
        ("missing.csv", None, "No such file"),
        ("cut.csv", "t,x,y,z,fx,fy,fz\n0,1,2,3,4,5,6\n1,1,2", "row 1"),
        ("bad.json", "{not json", "not valid JSON"),
        ("other.json", '{"a": 1}', "neither a segreplay program"),
        ("d.txt", "hello", "unknown demonstration format"),
    ],
)
def test_inspect_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str, content: str | None, fragment: str
) -> None:
    if content is not None:
        (tmp_path / name).write_text(content)
    code, out, err = run(capsys, "inspect", str(tmp_path / name))
    assert code == 1 and out == ""
    assert_one_error_line(err, fragment)


def test_error_path_in_a_subprocess(tmp_path: Path) -> None:
    (tmp_path / "cut.csv").write_text("t,x,y,z,fx,fy,fz\n0,1,2,3,4,5,6\n1,1,2,3,4,5")
    env = {**os.environ, "PYTHONPATH": PYTHONPATH}
    r = subprocess.run(
        [sys.executable, "-m", "segreplay", "inspect", str(tmp_path / "cut.csv")],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        check=False,
    )
    assert r.returncode == 1 and r.stdout == ""
    assert_one_error_line(r.stderr, "truncated")
    ok = subprocess.run(
        [sys.executable, "-m", "segreplay", "--help"], capture_output=True, text=True, env=env, timeout=120
    )
    assert ok.returncode == 0 and "inspect" in ok.stdout


def test_output_path_leaves_nothing_on_error(tmp_path: Path) -> None:
    target = tmp_path / "out" / "program.json"
    with pytest.raises(ValueError, match="boom"), cli.output_path(target) as tmp:
        tmp.write_text("partial")
        raise ValueError("boom")
    assert list((tmp_path / "out").iterdir()) == []
    with cli.output_path(target) as tmp:
        tmp.write_text("{}")
    assert target.read_text() == "{}"


def test_load_input_applies_preprocessing(tmp_path: Path) -> None:
    d = demo()
    sr.Demonstration(d.t, d.p, -d.f + 0.5).save(tmp_path / "tool.csv")
    parser = cli.argparse.ArgumentParser()
    cli.add_input_arguments(parser)
    args = parser.parse_args([str(tmp_path / "tool.csv"), "--force-on", "tool"])
    clean, rep = cli.load_input(args)
    # The sign is fixed on load; the offset is left for the analysis to measure in free space.
    assert rep.force_negated and rep.bias is None
    np.testing.assert_allclose(clean.f, d.f - 0.5, atol=1e-12)
    from segreplay.cli_options import free_space_setting

    assert free_space_setting(args) == "drift"
    assert free_space_setting(parser.parse_args(["x.csv", "--no-drift"])) == "constant"
    assert free_space_setting(parser.parse_args(["x.csv", "--keep-bias"])) == "none"
    assert cli.bag_options(parser.parse_args(["x.mcap", "--wrench-frame", "tool"])) == {
        "wrench_frame": "tool"
    }


def test_error_line_is_one_line() -> None:
    assert cli.error_line(ValueError("a\n  b")) == "a b"
    assert cli.error_line(FileNotFoundError(2, "No such file or directory", "x.csv")) == (
        "x.csv: No such file or directory"
    )


def test_analyze_tf_bag(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`segreplay analyze BAG` on a bag whose pose is only on /tf (+ /tf_static), the wrench in an F/T
    sensor frame: the chain is composed, the contact found where the tool meets a table; a bag
    directory is hashed into program.source (it used to fail with 'Is a directory')."""
    pytest.importorskip("rosbags")
    from test_rosbag import tf_topics, truth_pose, write_bag

    k, z0 = 3000.0, 0.93

    def table(p: np.ndarray) -> np.ndarray:
        return np.column_stack([0 * p[:, 0], 0 * p[:, 0], -k * np.clip(z0 - p[:, 2], 0.0, None)])

    bag = write_bag(tmp_path / "bag", "mcap", tf_topics(duration=3.0, force=table))
    t = np.arange(3000) * 1e-3
    onset = t[np.argmax(truth_pose("tool0", t)[:, 2, 3] < z0)]
    code, out, _ = run(capsys, "-q", "inspect", "--json", str(bag))
    src = json.loads(out)["source"]
    assert code == 0 and (src["base_frame"], src["tool_frame"]) == ("base_link", "tool0")
    program = tmp_path / "program.json"
    code, out, err = run(capsys, "-q", "analyze", str(bag), "-o", str(program))
    assert code == 0, err
    p = sr.TaskProgram.load(program)
    assert [s.kind for s in p.segments] == ["free", "contact"]
    assert p.segments[1].t_start == pytest.approx(onset, abs=0.01)
    assert p.source.path == str(bag) and len(p.source.sha256 or "") == 64
    # frames by name on the command line, and their errors
    code, out, _ = run(
        capsys, "inspect", "--json", "--base-frame", "link1", "--tool-frame", "flange", str(bag)
    )
    assert code == 0 and json.loads(out)["source"]["chain"] == ["link1", "link2", "flange"]
    code, _, err = run(
        capsys, "-q", "analyze", str(bag), "--tool-frame", "gripper", "-o", str(tmp_path / "x.json")
    )
    assert code == 1 and not (tmp_path / "x.json").exists()
    assert_one_error_line(err, "tool_frame 'gripper' is not in the tf tree", "ft_sensor_link→tool0")
    code, out, _ = run(capsys, "analyze", "--help")
    assert code == 0 and "--base-frame" in out and "/tf" in out
