"""Placement and reachability (issue 11): a program recorded in another arm's
frame replays with ``place="auto"``; programs displaced at random (and
turned, on spatial3) are placed and replayed; a program whose stroke leaves
the reach is refused before it runs, in one line, with nothing written; the
placement is printed, stored in the trace and its file."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay import cli
from segreplay.arm_choice import choose_arm
from segreplay.placement import parse_place

ENV_KEYS = ("shape", "point", "normal", "stiffness", "damping", "friction")


def rot_z(deg: float) -> np.ndarray:
    a = np.radians(deg)
    return np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0.0, 0.0, 1.0]])


def moved(
    demo: sr.Demonstration, shift: Any, yaw_deg: float = 0.0
) -> tuple[sr.Demonstration, dict[str, Any]]:
    """``demo`` and its environment as recorded in another frame: turned by
    ``yaw_deg`` about z, then shifted by ``shift`` (joint data dropped: they
    belong to the arm that recorded it)."""
    r, s = rot_z(yaw_deg), np.asarray(shift, dtype=float)
    surfaces = []
    for surf in demo.truth["surfaces"]:
        d = {k: surf[k] for k in ENV_KEYS}
        d["point"] = [float(v) for v in r @ np.asarray(d["point"]) + s]
        d["normal"] = [float(v) for v in r @ np.asarray(d["normal"])]
        surfaces.append(d)
    out = sr.Demonstration(demo.t, demo.p @ r.T + s, demo.f @ r.T)
    return out, {"surfaces": surfaces}


@pytest.fixture(scope="module")
def wipe() -> sr.Demonstration:
    return sr.simulate_demonstration("wipe", seed=0)


@pytest.fixture(scope="module")
def wall() -> sr.Demonstration:
    return sr.simulate_demonstration("wall", seed=0)


def test_a_program_from_another_arms_frame_replays_with_place_auto(wipe: sr.Demonstration) -> None:
    # The first case: recorded by an arm whose shoulder is its base
    # origin, the table 0.30 m below it (planar2's shoulder is 0.30 m up).
    demo, env = moved(wipe, (0.0, 0.0, -0.30))
    program = sr.segment(demo)
    with pytest.raises(sr.DataError, match=r"^unreachable at t="):
        sr.replay(program, env=env, arm="planar2", place=(0.0, 0.0, 0.0))
    trace = sr.replay(program, env=env, arm="planar2")
    m = sr.evaluate(trace, program, env=env)
    assert m["completed"] and m["contact_losses"] == 0 and m["force_rms_error_rel"] <= 0.10, m
    _, y, z, yaw = trace.place
    assert z > 0.1 and abs(y) < 1e-3 and yaw == 0.0
    # The trace stays in the program's frame: the tip presses the table at z = -0.30.
    contact = trace.mode == 2
    assert abs(float(np.median(trace.p[contact, 2])) + 0.30) < 3e-3


@pytest.mark.parametrize("case", range(3))
def test_programs_displaced_at_random_are_placed_and_replayed_on_planar2(
    wipe: sr.Demonstration, case: int
) -> None:
    rng = np.random.default_rng(100 + case)
    demo, env = moved(wipe, rng.uniform(-0.3, 0.3, 3))
    program = sr.segment(demo)
    assert choose_arm(program) == "planar2"  # one X-Z plane, at any y
    trace = sr.replay(program, env=env)
    m = sr.evaluate(trace, program, env=env)
    assert m["completed"] and m["contact_losses"] == 0 and m["force_rms_error_rel"] <= 0.10, (trace.place, m)


@pytest.mark.parametrize("case", range(3))
def test_programs_displaced_and_turned_are_placed_and_replayed_on_spatial3(
    wall: sr.Demonstration, case: int
) -> None:
    rng = np.random.default_rng(200 + case)
    demo, env = moved(wall, rng.uniform(-0.3, 0.3, 3), float(rng.uniform(-180.0, 180.0)))
    program = sr.segment(demo)
    trace = sr.replay(program, env=env, arm="spatial3")
    m = sr.evaluate(trace, program, env=env)
    assert m["completed"] and m["contact_losses"] == 0 and m["force_rms_error_rel"] <= 0.10, (trace.place, m)
    assert trace.place[3] == 0.0  # auto translates only


def test_an_explicit_placement_is_used_and_stored(wipe: sr.Demonstration, tmp_path: Path) -> None:
    demo, env = moved(wipe, (0.05, 0.0, -0.10))
    program = sr.segment(demo)
    trace = sr.replay(program, env=env, place=(-0.05, 0.0, 0.10))
    assert trace.place == pytest.approx((-0.05, 0.0, 0.10, 0.0))
    m = sr.evaluate(trace, program, env=env)
    assert m["completed"] and m["contact_losses"] == 0
    trace.save(tmp_path / "t.npz")
    assert sr.ReplayTrace.load(tmp_path / "t.npz").place == pytest.approx(trace.place)


def long_stroke(tmp_path: Path) -> Path:
    """A wipe that starts within planar2's reach (x = 0.41 m) and strokes out
    to x = 0.85 m, past it."""
    demo = sr.datasets.synthetic_contact_task(
        0,
        surfaces=[
            {
                "point": [0.45, 0.0, 0.0],
                "normal": [0.0, 0.0, 1.0],
                "stiffness": 2e4,
                "damping": 50.0,
                "friction": 0.3,
            }
        ],
        lateral_amplitude=0.0,
        strokes=1,
        stroke_length=0.40,
        stroke_time=3.0,
    )
    path = tmp_path / "program.json"
    sr.segment(demo).save(path)
    return path


UNREACHABLE = re.compile(
    r"^error: unreachable at t=\d+\.\d{3} s, \((-?\d+\.\d{3}), (-?\d+\.\d{3}), (-?\d+\.\d{3})\) m: "
    r"planar2 reaches (\d\.\d\d)–(\d\.\d\d) m from its shoulder at \(0\.000, 0\.000, 0\.300\) m$"
)


def test_a_stroke_that_leaves_the_reach_is_refused_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    program = long_stroke(tmp_path)
    out = tmp_path / "trace.npz"
    code = cli.main(["-q", "replay", str(program), "--arm", "planar2", "--place", "0,0,0", "-o", str(out)])
    _, err = capsys.readouterr()
    assert code != 0 and not out.exists()
    lines = err.splitlines()
    assert len(lines) == 1, err
    match = UNREACHABLE.match(lines[0])
    assert match, lines[0]
    x, _, z, near, far = (float(v) for v in match.groups())
    # The first point refused lies past the band's outer radius, on the stroke.
    assert np.hypot(x, z - 0.30) > far - 0.01 and x > 0.6
    # The start is within reach: only the stroke leaves it.
    start = sr.TaskProgram.load(program).start_pose
    assert near < np.hypot(start[0], start[2] - 0.30) < far


def test_a_yaw_on_planar2_and_a_malformed_place_are_one_line_errors(
    wipe: sr.Demonstration, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "program.json"
    sr.segment(wipe).save(path)
    out = tmp_path / "trace.npz"
    for place, fragment in [
        ("0,0,0,10", "a yaw needs"),
        ("0,0", "X,Y,Z"),
        ("1,x,2", "X,Y,Z"),
        ("0,nan,0", "place[1]"),
    ]:
        code = cli.main(["-q", "replay", str(path), "--arm", "planar2", "--place", place, "-o", str(out)])
        _, err = capsys.readouterr()
        assert code != 0 and not out.exists() and len(err.splitlines()) == 1, err
        assert err.startswith("error: ") and fragment in err, err


def test_the_cli_prints_the_placement(
    wipe: sr.Demonstration, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    demo, _ = moved(wipe, (0.0, 0.0, -0.30))
    path = tmp_path / "program.json"
    sr.segment(demo).save(path)
    out = tmp_path / "trace.npz"
    assert cli.main(["-q", "replay", str(path), "-o", str(out)]) == 0
    printed, _ = capsys.readouterr()
    line = next(ln for ln in printed.splitlines() if "placed on" in ln)
    stored = sr.ReplayTrace.load(out).place
    x, y, z, yaw = stored
    assert line.strip() == f"placed on planar2 at ({x:.3f}, {y:.3f}, {z:.3f}) m, yaw {yaw:.1f} deg"
    assert stored[2] > 0.1


def test_parse_place() -> None:
    assert parse_place("auto") is None
    assert parse_place(" 0.1, -0.2,0.3 ,45") == (0.1, -0.2, 0.3, 45.0)
    assert parse_place([0, 0, 1]) == (0.0, 0.0, 1.0, 0.0)
    for bad in ("", "1,2", "1,2,3,4,5", [1.0, 2.0], "a,b,c", object()):
        with pytest.raises(sr.DataError):
            parse_place(bad)
