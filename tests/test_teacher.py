"""The simulated teacher against independent ground truth: the force trace,
textbook forward kinematics, and reruns (bit for bit)."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import segreplay as sr

L1, L2, SHOULDER = 0.40, 0.35, 0.30


@cache
def run(scenario: str = "wipe", seed: int = 0) -> sr.TeacherRun:
    return sr.simulate_teacher(scenario, seed)


def phase(demo: sr.Demonstration, name: str) -> tuple[float, float]:
    p = next(p for p in demo.truth["phases"] if p["name"] == name)
    return p["t_start"], p["t_end"]


def fk(q: np.ndarray) -> np.ndarray:
    """Textbook two-link kinematics (Siciliano et al. 2009), on a yaw joint for spatial3."""
    yaw, (q1, q2) = (np.zeros(len(q)), q.T) if q.shape[1] == 2 else (q[:, 0], q[:, 1:].T)
    r = L1 * np.cos(q1) + L2 * np.cos(q1 + q2)
    z = SHOULDER + L1 * np.sin(q1) + L2 * np.sin(q1 + q2)
    return np.column_stack([r * np.cos(yaw), r * np.sin(yaw), z])


@pytest.mark.parametrize("seed", range(10))
def test_one_contact_whose_edges_are_where_the_true_force_is_nonzero(seed: int) -> None:
    r = run("wipe", seed)
    demo = r.demo
    intervals = demo.truth["contact_intervals"]
    assert len(intervals) == 1
    on = np.flatnonzero(np.abs(r.force_true).sum(axis=1) > 0)
    assert len(on) == on[-1] - on[0] + 1  # one unbroken run of force
    t0, t1 = intervals[0]
    assert demo.t[on[0]] == t0
    assert 0.0 <= t1 - demo.t[on[-1]] <= 5.5e-3
    pen = np.flatnonzero(r.penetration[:, 0] > 0)
    assert (demo.t[pen[0]], demo.t[pen[-1]]) == (t0, t1)
    assert phase(demo, "descend")[0] < t0 < phase(demo, "press")[0]
    assert phase(demo, "lift")[0] < t1 < phase(demo, "lift")[1]


@pytest.mark.parametrize("seed", range(10))
def test_push_is_5_to_15_newtons_while_wiping(seed: int) -> None:
    r = run("wipe", seed)
    a, b = phase(r.demo, "wipe")
    wiping = (r.demo.t >= a) & (r.demo.t < b)
    normal = -r.force_true[wiping, 2]  # pressing down: fz < 0 on the table
    assert normal.min() >= 5.0
    assert normal.max() <= 15.0
    np.testing.assert_allclose(normal, r.normal_force[wiping, 0], atol=1e-9)
    # Friction (μ = 0.3) tilts the force by up to atan(0.3) = 16.7° while sliding.
    tilt = np.degrees(np.arctan2(np.hypot(r.force_true[wiping, 0], r.force_true[wiping, 1]), normal))
    assert 16.0 < tilt.max() <= np.degrees(np.arctan(0.3)) + 1e-6
    # The recorded force is the true force plus σ = 0.05 N of noise.
    assert np.std(r.demo.f - r.force_true) == pytest.approx(0.05, rel=0.05)


@settings(max_examples=4, deadline=None, derandomize=True)
@given(seed=st.integers(min_value=10, max_value=2**64 - 1))
def test_any_seed_gives_one_contact_pressed_at_5_to_15_newtons(seed: int) -> None:
    r = sr.simulate_teacher("wipe", seed)
    assert r.demo.truth["seed"] == seed
    assert len(r.demo.truth["contact_intervals"]) == 1
    a, b = phase(r.demo, "wipe")
    wiping = (r.demo.t >= a) & (r.demo.t < b)
    assert 5.0 <= r.normal_force[wiping, 0].min() <= r.normal_force[wiping, 0].max() <= 15.0


def test_truth_format_is_json_and_names_the_surface() -> None:
    demo = run().demo
    truth = json.loads(json.dumps(demo.truth))
    assert truth == demo.truth
    assert truth["scenario"] == "wipe" and truth["arm"] == "planar2" and truth["rate"] == 1000.0
    assert truth["surface_normal"] == [0.0, 0.0, 1.0]
    assert truth["surface_point"] == [0.0, 0.0, 0.0]
    assert (truth["stiffness"], truth["damping"], truth["friction"]) == (2e4, 50.0, 0.3)
    assert truth["constrained_directions"] == [[0.0, 0.0, 1.0]]
    (surface,) = truth["surfaces"]
    assert surface["pressed"] and surface["contact_intervals"] == truth["contact_intervals"]
    assert [p["name"] for p in truth["phases"]][:5] == ["rest", "approach", "descend", "press", "wipe"]
    assert 6.0 <= demo.t[-1] <= 12.5
    np.testing.assert_allclose(np.diff(demo.t), 1e-3, atol=1e-12)


def test_same_seed_same_bits() -> None:
    a = sr.simulate_teacher("wipe", 5)
    b = sr.simulate_teacher("wipe", 5)
    for name in ("t", "p", "f", "q", "tau"):
        assert np.array_equal(getattr(a.demo, name), getattr(b.demo, name))
    assert np.array_equal(a.force_true, b.force_true)
    assert a.demo.truth == b.demo.truth
    assert a.demo.truth != run("wipe", 4).demo.truth


@pytest.mark.parametrize(("scenario", "seed"), [("wipe", 1), ("tilted", 0), ("wall", 0), ("edge", 0)])
def test_positions_are_forward_kinematics_of_q(scenario: str, seed: int) -> None:
    demo = run(scenario, seed).demo
    assert demo.q is not None and demo.tau is not None
    assert demo.q.shape == (len(demo), 2 if scenario in ("wipe", "tilted") else 3)
    err = demo.p - fk(demo.q)
    assert np.std(err) == pytest.approx(2e-6, rel=0.05)
    assert np.abs(err).max() < 6 * 2e-6


@pytest.mark.parametrize("scenario", sr.teacher.SCENARIOS)
def test_every_scenario_presses_into_its_surfaces_only(scenario: str) -> None:
    r = run(scenario, 0)
    truth = r.demo.truth
    assert len(truth["contact_intervals"]) == 1
    a, b = phase(r.demo, "wipe")
    wiping = (r.demo.t >= a) & (r.demo.t < b)
    pressed = [s for s in truth["surfaces"] if s["pressed"]]
    assert len(pressed) == (2 if scenario == "edge" else 1)
    # A curved surface has no one normal: its mean over the contact (surface_normal).
    assert truth["constrained_directions"] == [s.get("normal", truth["surface_normal"]) for s in pressed]
    for i, s in enumerate(truth["surfaces"]):
        if not s["pressed"]:
            assert s["contact_intervals"] == [] and r.penetration[:, i].max() == 0.0
            continue
        assert len(s["contact_intervals"]) == 1
        fn = r.normal_force[wiping, i]
        assert fn.min() >= 5.0 and fn.max() <= 15.0
    if scenario == "tilted":
        assert np.degrees(np.arccos(truth["surface_normal"][2])) == pytest.approx(10.0)
    if scenario == "wall":
        assert truth["surface_normal"] == [-1.0, 0.0, 0.0]


def test_env_moves_and_softens_the_table() -> None:
    env = {"surfaces": [{"point": [0.4, 0.0, -0.02], "stiffness": 5e3, "friction": 0.2}]}
    r = sr.simulate_teacher("wipe", 2, env=env)
    truth = r.demo.truth
    assert truth["surface_point"] == [0.4, 0.0, -0.02]
    assert (truth["stiffness"], truth["damping"], truth["friction"]) == (5e3, 50.0, 0.2)
    assert len(truth["contact_intervals"]) == 1
    i = int(np.searchsorted(r.demo.t, truth["contact_intervals"][0][0]))
    assert r.demo.p[i, 2] == pytest.approx(-0.02, abs=1e-4)


def test_noise_override() -> None:
    demo = sr.simulate_demonstration("wipe", 0, noise={"force_std": 0.0, "position_std": 0.0})
    r = run("wipe", 0)
    np.testing.assert_array_equal(demo.f, r.force_true)
    np.testing.assert_allclose(demo.p, fk(demo.q), atol=1e-12)
    biased = sr.simulate_demonstration("wipe", 0, noise={"force_bias": [0.5, 0.0, -1.0]})
    assert biased.f[:100].mean(axis=0) == pytest.approx([0.5, 0.0, -1.0], abs=0.02)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"scenario": "mop"}, "scenario"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"env": {"surfaces": [{"stiffness": -1.0}]}}, "env.surfaces[0].stiffness"),
        ({"env": {"surfaces": [{"normal": [0, 0, 0]}]}}, "env.surfaces[0].normal"),
        ({"env": {"surfaces": [{"point": [0.4, 0.0, float("nan")]}]}}, "env.surfaces[0].point[2]"),
        ({"env": {"surfaces": [{"shape": "box"}]}}, "env.surfaces[0].shape"),
        ({"env": {"surfaces": [{"colour": "red"}]}}, "env.surfaces[0].colour"),
        ({"env": {"surfaces": []}}, "env.surfaces"),
        ({"env": {"tables": []}}, "env.tables"),
        ({"env": {"surfaces": [{"point": [0.4, 0.0, -0.6]}]}}, "env.surfaces"),
        ({"scenario": "edge", "env": {"surfaces": [{}]}}, "env.surfaces"),
        ({"noise": {"force_std": -0.1}}, "noise.force_std"),
        ({"noise": {"force_bias": [1.0]}}, "noise.force_bias"),
        ({"noise": {"hum": 1.0}}, "noise.hum"),
        ({"inertia_ratio": 0.0}, "inertia_ratio"),
    ],
)
def test_bad_arguments_raise_data_error_naming_the_field(kwargs: dict, field: str) -> None:
    with pytest.raises(sr.DataError) as info:
        sr.simulate_demonstration(**kwargs)
    assert info.value.field == field
    assert isinstance(info.value, ValueError)


def test_round_trips_through_npz_with_truth(tmp_path: Path) -> None:
    demo = run().demo
    demo.save(tmp_path / "demo.npz")
    back = sr.Demonstration.load(tmp_path / "demo.npz")
    assert back.truth == demo.truth
    assert np.array_equal(back.p, demo.p)
