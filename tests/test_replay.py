"""Replay and evaluation of task programs on the simulated arm.

The demonstrations are analytic (``datasets.synthetic_contact_task``: a
compliant plane with Coulomb friction, independent of the simulator); the
replays are scored on the simulator's TRUE contact force.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay import datasets
from segreplay.arm_choice import choose_arm
from segreplay.replay_environment import default_environment, demonstrated_environment
from segreplay.trace import MODES


def _table(dz: float = 0.0, k: float = 2e4, tilt_deg: float = 0.0) -> dict[str, Any]:
    a = np.radians(tilt_deg)
    return {
        "surfaces": [
            {
                "shape": "plane",
                "point": [0.45, 0.0, dz],
                "normal": [float(np.sin(a)), 0.0, float(np.cos(a))],
                "stiffness": k,
                "damping": 50.0,
                "friction": 0.3,
            }
        ]
    }


@pytest.fixture(scope="module")
def program() -> sr.TaskProgram:
    plane = {
        "point": [0.45, 0.0, 0.0],
        "normal": [0.0, 0.0, 1.0],
        "stiffness": 2e4,
        "damping": 50.0,
        "friction": 0.3,
    }
    demo = datasets.synthetic_contact_task(3, surfaces=[plane], lateral_amplitude=0.0)
    return sr.segment(demo)


@pytest.fixture(scope="module")
def nominal(program: sr.TaskProgram) -> sr.ReplayTrace:
    return sr.replay(program, env=_table())


def test_replay_in_the_demonstrated_environment(program: sr.TaskProgram, nominal: sr.ReplayTrace) -> None:
    m = sr.evaluate(nominal, program)
    assert m["completed"] and "reason" not in m
    assert m["contact_segments"] == 1
    assert m["contact_losses"] == 0
    assert m["force_rms_error_rel"] <= 0.10
    assert m["path_rms_error"] < 0.005
    # The trace's phases go free → (approach) → contact → lift → free.
    phases = [MODES[c] for c in nominal.mode[np.r_[0, np.flatnonzero(np.diff(nominal.mode)) + 1]]]
    assert phases[0] == "free" and "contact" in phases and phases[-1] == "free"
    assert phases.index("lift") > phases.index("contact")


@pytest.mark.parametrize(
    ("label", "env"),
    [
        ("2 cm lower", _table(dz=-0.02)),
        ("tilted 5 deg", _table(tilt_deg=5.0)),
        ("4x softer", _table(k=5e3)),
        ("4x stiffer", _table(k=8e4)),
    ],
)
def test_replay_generalises_where_playback_does_not(
    program: sr.TaskProgram, label: str, env: dict[str, Any]
) -> None:
    m = sr.evaluate(sr.replay(program, env=env), program)
    assert m["completed"], label
    assert m["contact_losses"] == 0, (label, m)
    assert m["force_rms_error_rel"] <= 0.20, (label, m)
    pb = sr.evaluate(sr.replay(program, env=env, baseline="playback"), program)
    if label == "2 cm lower":
        assert pb["contact_losses"] > 0 or pb["impact_peak"] < 0.5, pb
    if "stiff" in label or "soft" in label:
        assert pb["force_rms_error_rel"] >= 2 * m["force_rms_error_rel"], (label, pb, m)


def test_a_missing_surface_is_reported(program: sr.TaskProgram) -> None:
    tr = sr.replay(program, env=_table(dz=-0.10))
    m = sr.evaluate(tr, program)
    assert not m["completed"]
    assert "no contact found" in m["reason"]
    assert m["force_rms_error_rel"] is None
    assert np.all(tr.penetration <= 0.0)


def test_trace_round_trips_and_metrics_match(
    tmp_path: Path, program: sr.TaskProgram, nominal: sr.ReplayTrace
) -> None:
    path = tmp_path / "trace.npz"
    nominal.save(path)
    back = sr.ReplayTrace.load(path)
    for key in ("t", "p", "f", "q", "tau", "f_true", "segment", "mode", "p_set", "f_set"):
        np.testing.assert_array_equal(getattr(back, key), getattr(nominal, key))
    assert back.end == nominal.end and back.env == nominal.env
    assert sr.evaluate(back, program) == sr.evaluate(nominal, program)


def test_replay_is_deterministic(program: sr.TaskProgram, nominal: sr.ReplayTrace) -> None:
    again = sr.replay(program, env=_table())
    np.testing.assert_array_equal(again.f_true, nominal.f_true)


def test_bad_input_is_a_data_error(program: sr.TaskProgram, tmp_path: Path) -> None:
    with pytest.raises(sr.DataError, match="arm"):
        sr.replay(program, arm="scara")  # type: ignore[arg-type]
    with pytest.raises(sr.DataError, match="planes: unknown field"):
        sr.replay(program, env={"planes": []})
    with pytest.raises(
        sr.DataError, match=r"surfaces\[0\]\.stifness: unknown field \(did you mean stiffness\?\)"
    ):
        sr.replay(program, env={"surfaces": [{"shape": "plane", "stifness": 1.0}]})
    bad = default_environment()
    bad["surfaces"][0]["stiffness"] = -1.0
    with pytest.raises(sr.DataError, match="stiffness"):
        sr.replay(program, env=bad)
    with pytest.raises(sr.DataError, match="search_distance"):
        sr.replay(program, search_distance=-1.0)
    with pytest.raises(sr.DataError, match="unknown setting"):
        sr.replay(program, stifness=1.0)
    with pytest.raises(sr.DataError, match="baseline"):
        sr.replay(program, baseline="record")  # type: ignore[arg-type]
    (tmp_path / "env.json").write_text("{not json", encoding="utf-8")
    with pytest.raises(sr.DataError, match="not valid JSON"):
        sr.replay(program, env=tmp_path / "env.json")
    (tmp_path / "junk.npz").write_bytes(b"PK\x03\x04 truncated")
    with pytest.raises(sr.DataError):
        sr.ReplayTrace.load(tmp_path / "junk.npz")


def test_the_demonstrated_environment_is_recovered_from_the_program(program: sr.TaskProgram) -> None:
    env = demonstrated_environment(program)
    (plane,) = env["surfaces"]
    assert np.degrees(np.arccos(min(1.0, float(np.dot(plane["normal"], [0.0, 0.0, 1.0]))))) < 1.0
    assert abs(plane["point"][2]) < 1e-3  # the force onset is on the surface
    assert abs(plane["stiffness"] - 2e4) / 2e4 < 0.1
    assert choose_arm(program) == "planar2"
    m = sr.evaluate(sr.replay(program), program)
    assert m["completed"] and m["contact_losses"] == 0 and m["force_rms_error_rel"] <= 0.10


def test_an_edge_is_replayed_pushing_into_both_surfaces() -> None:
    demo = datasets.synthetic_contact_task(0, scenario="edge")
    program = sr.segment(demo)
    (contact,) = program.contact_segments
    assert contact.constrained_directions is not None and len(contact.constrained_directions) == 2
    keys = ("point", "normal", "stiffness", "damping", "friction")
    env = {"surfaces": [{k: s[k] for k in keys} for s in demo.truth["surfaces"]]}
    trace = sr.replay(program, env=env)
    assert trace.arm == "spatial3"
    m = sr.evaluate(trace, program)
    assert m["completed"] and m["contact_losses"] == 0
    assert m["force_rms_error_rel"] <= 0.10  # both surfaces' forces against their profiles
    rows = trace.mode == MODES.index("contact")
    for s in demo.truth["surfaces"]:
        pushed = -(trace.f_true[rows] @ np.asarray(s["normal"]))
        assert np.median(pushed) > 3.0  # each wall of the edge is pushed


@pytest.mark.parametrize("seed", range(3))
def test_two_touches_replay_without_a_loss(seed: int) -> None:
    """Two separate touches: the second one's impact is its own first touch, not the tail of the
    first contact (the tool still touches for a few ms after the switch to free motion); counting
    from that tail turned the free flight in between into a contact loss on every seed."""
    demo = datasets.synthetic_contact_task(seed=seed, contacts=2)
    program = sr.segment(demo)
    assert [s.kind for s in program.segments].count("contact") == 2
    trace = sr.replay(program)
    m = sr.evaluate(trace, program)
    assert m["completed"] and m["contact_segments"] == 2 and m["contact_losses"] == 0, m
    assert m["force_rms_error_rel"] <= 0.10, m
    # The truth agrees: after each first touch (+100 ms) the normal force stays above 0.5 N.
    fn = -(trace.f_true @ np.array([0.0, 0.0, 1.0]))
    for k, seg in enumerate(program.segments):
        if seg.kind == "contact":
            rows = np.flatnonzero((trace.segment == k) & (trace.mode == MODES.index("contact")))
            settled = rows[trace.t[rows] >= trace.t[rows[0]] + 0.1]
            assert fn[settled].min() > 0.5, (k, fn[settled].min())
