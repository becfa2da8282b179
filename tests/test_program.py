"""sr.segment and TaskProgram: accuracy on the analytic wiping demonstrations,
the per-sample analysis, and the JSON form (exact round trip, schema checks)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import segreplay as sr
from segreplay.datasets import synthetic_contact_task
from segreplay.program import TaskProgram


def _angle_deg(a: Any, b: Any) -> float:
    return float(np.degrees(np.arccos(np.clip(np.dot(a, b), -1.0, 1.0))))


def _contact_groups(prog: TaskProgram) -> list[tuple[float, float]]:
    groups: list[tuple[float, float]] = []
    prev = False
    for s in prog.segments:
        if s.kind == "contact" and prev:
            groups[-1] = (groups[-1][0], s.t_end)
        elif s.kind == "contact":
            groups.append((s.t_start, s.t_end))
        prev = s.kind == "contact"
    return groups


@pytest.fixture(scope="module")
def table() -> tuple[sr.Demonstration, TaskProgram]:
    demo = synthetic_contact_task(seed=0, strokes=2)
    return demo, sr.segment(demo)


@pytest.mark.parametrize(
    ("kwargs", "n_dirs"),
    [
        ({"scenario": "table"}, 1),
        ({"scenario": "tilted", "tilt_deg": 10.0}, 1),
        ({"scenario": "wall"}, 1),
        ({"scenario": "edge"}, 2),
        ({"scenario": "table", "rate": 100.0}, 1),
        ({"scenario": "table", "force_bias": (0.4, -0.3, 0.5)}, 1),
        ({"scenario": "table", "contacts": 2}, 1),
    ],
)
def test_targets_on_synthetic_demonstrations(kwargs: dict[str, Any], n_dirs: int) -> None:
    demo = synthetic_contact_task(seed=3, **kwargs)
    prog = sr.segment(demo)
    truth = demo.truth
    groups = _contact_groups(prog)
    assert len(groups) == len(truth["contact_intervals"]) == len(prog.contact_segments)
    for (a, b), (ta, tb) in zip(groups, truth["contact_intervals"], strict=True):
        assert abs(a - ta) <= 0.020 and abs(b - tb) <= 0.020
    for seg in prog.contact_segments:
        assert seg.constrained_directions is not None and seg.direction_stiffness is not None
        assert len(seg.constrained_directions) == n_dirs
        for surf, d, k in zip(
            truth["surfaces"], seg.constrained_directions, seg.direction_stiffness, strict=False
        ):
            assert _angle_deg(d, surf["normal"]) <= 2.0
            assert abs(k / surf["stiffness"] - 1.0) <= 0.25
        assert seg.normal is not None
        assert _angle_deg(seg.normal, truth["surface_normal"]) <= 2.0


def test_normal_points_out_of_the_surface_against_the_force(
    table: tuple[sr.Demonstration, TaskProgram],
) -> None:
    demo, prog = table
    seg = prog.contact_segments[0]
    assert seg.normal is not None and seg.force_profile is not None
    inside = (demo.t >= seg.t_start) & (demo.t <= seg.t_end)
    assert float(demo.f[inside].mean(axis=0) @ seg.normal) < 0
    assert seg.normal[2] > 0.999
    assert (seg.force_profile.force >= 0).all()
    assert 4.0 < float(np.median(seg.force_profile.force)) < 16.0
    assert seg.identified is True


def test_analysis_per_sample(table: tuple[sr.Demonstration, TaskProgram]) -> None:
    demo, _ = table
    prog, an = sr.segment(demo, return_analysis=True)
    n = len(demo)
    assert an.contact.shape == an.raw_contact.shape == (n,)
    assert an.singular_values.shape == (n, 3) and an.K.shape == (n, 3, 3)
    assert an.n_constrained.shape == (n,)
    seg = prog.contact_segments[0]
    mid = (demo.t > seg.t_start + 0.5) & (demo.t < seg.t_end - 0.5)
    assert an.contact[mid].all()
    ok = mid & an.identifiable
    assert np.mean(an.n_constrained[ok] == 1) > 0.9
    assert (an.n_constrained[demo.t < 0.4] == 0).all()
    # The hysteresis mask lies inside the refined one (refinement only widens).
    assert not (an.raw_contact & ~an.contact).any()


def test_save_load_round_trips_exactly(tmp_path: Path, table: tuple[sr.Demonstration, TaskProgram]) -> None:
    _, prog = table
    path = tmp_path / "program.json"
    prog.save(path)
    back = TaskProgram.load(path)
    assert back == prog
    assert back.to_dict() == prog.to_dict()
    path2 = tmp_path / "again.json"
    back.save(path2)
    assert path.read_bytes() == path2.read_bytes()
    data = json.loads(path.read_text())
    assert data["format"] == "segreplay.program" and data["version"] == 1
    assert tuple(data) == ("format", "version", "start_pose", "source", "analysis", "segments")
    kinds = [s["kind"] for s in data["segments"]]
    assert kinds == ["free", "contact", "free"]
    head = ("kind", "t_start", "t_end", "path", "exit")
    assert tuple(data["segments"][0]) == head
    assert tuple(data["segments"][1]) == (
        *head,
        *("normal", "constrained_directions", "stiffness_estimate", "direction_stiffness"),
        *("identified", "normal_std_err_deg", "stiffness_interval"),
        *("force_profile", "tangential_path"),
    )
    # An identified segment carries no reason; its uncertainty is a standard error and an interval.
    seg = data["segments"][1]
    assert seg["identified"] and "unidentified_reason" not in seg
    lo, hi = seg["stiffness_interval"]
    assert 0.0 <= lo <= seg["stiffness_estimate"] <= hi and 0.0 < seg["normal_std_err_deg"] < 5.0
    # The views are read-only.
    with pytest.raises(ValueError):
        back.segments[1].path.p[0, 0] = 1.0


def test_source_hash(tmp_path: Path) -> None:
    demo = synthetic_contact_task(seed=1, strokes=2, rate=200.0)
    csv = tmp_path / "demo.npz"
    demo.save(csv)
    prog = sr.segment(sr.Demonstration.load(csv), source=csv)
    import hashlib

    assert prog.source.sha256 == hashlib.sha256(csv.read_bytes()).hexdigest()
    assert prog.source.path == str(csv)


def _edit(d: dict[str, Any], path: str, value: Any) -> None:
    keys = path.split(".")
    for k in keys[:-1]:
        d = d[int(k)] if isinstance(d, list) else d[k]
    if value is _DELETE:
        del d[keys[-1]]
    elif isinstance(d, list):
        d[int(keys[-1])] = value
    else:
        d[keys[-1]] = value


_DELETE = object()


@pytest.mark.parametrize(
    ("path", "value", "field"),
    [
        ("format", "other.program", "format"),
        ("version", 2, "version"),
        ("version", True, "version"),
        ("segments", [], "segments"),
        ("segments.1.normal", [0.0, 0.0, 2.0], "segments[1].normal"),
        ("segments.1.normal", [0.0, 1.0], "segments[1].normal"),
        ("segments.1.normal", "up", "segments[1].normal"),
        ("segments.1.stiffness_estimate", _DELETE, "segments[1].stiffness_estimate"),
        ("segments.1.stiffness_estimate", "stiff", "segments[1].stiffness_estimate"),
        ("segments.1.stiffness_estimate", -3.0, "segments[1].stiffness_estimate"),
        ("segments.1.kind", "sliding", "segments[1].kind"),
        ("segments.1.t_end", 0.0, "segments[1].t_end"),
        ("segments.0.extra", 1, "segments[0].extra"),
        ("segments.1.stifness_estimate", 1.0, "segments[1].stifness_estimate"),
        ("segments.1.force_profile.extra", 1.0, "segments[1].force_profile.extra"),
        ("analysis.wndow", 0.3, "analysis.wndow"),
        ("segments.0.exit.type", "never", "segments[0].exit.type"),
        ("segments.0.path.t.2", 0.0, "segments[0].path.t"),
        ("segments.1.identified", 1, "segments[1].identified"),
        ("segments.1.force_profile.directions", [], "segments[1].force_profile.directions"),
        ("segments.1.force_profile.directions.0.2", -1.0, "segments[1].force_profile.directions[0]"),
        ("segments.1.force_profile.directions.0.2", 1e9, "segments[1].force_profile.directions[0]"),
        ("segments.1.force_profile.directions.0", [1.0], "segments[1].force_profile.directions[0]"),
        ("analysis.f_off", 1e9, "analysis.f_off"),
        ("analysis", _DELETE, "analysis"),
        ("start_pose", [0.0, 0.0], "start_pose"),
    ],
)
def test_load_refuses_invalid_programs(
    tmp_path: Path, table: tuple[sr.Demonstration, TaskProgram], path: str, value: Any, field: str
) -> None:
    _, prog = table
    d = prog.to_dict()
    _edit(d, path, value)
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    with pytest.raises(sr.DataError) as e:
        TaskProgram.load(bad)
    assert e.value.field.startswith(field.split("[")[0])
    assert field in str(e.value)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("text", ["{", "[1, 2]", '{"format": "segreplay.program", "version": 1, "x": NaN}'])
def test_load_refuses_non_json_and_nan(tmp_path: Path, text: str) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text(text)
    with pytest.raises(sr.DataError):
        TaskProgram.load(bad)


def test_nan_in_json_is_named(tmp_path: Path, table: tuple[sr.Demonstration, TaskProgram]) -> None:
    _, prog = table
    text = json.dumps(prog.to_dict()).replace('"stiffness_estimate": ', '"stiffness_estimate": NaN, "x": ', 1)
    bad = tmp_path / "nan.json"
    bad.write_text(text)
    with pytest.raises(sr.DataError, match="NaN"):
        TaskProgram.load(bad)


def test_a_program_cannot_hold_a_nan(tmp_path: Path, table: tuple[sr.Demonstration, TaskProgram]) -> None:
    """The core refuses non-finite numbers when it parses, so no view of one exists to be saved."""
    _, prog = table
    d = prog.to_dict()
    d["segments"][1]["stiffness_estimate"] = float("nan")
    with pytest.raises(sr.DataError, match="non-finite"):
        TaskProgram.from_dict(d)
    text = json.dumps(prog.to_dict()).replace('"identified": true', '"identified": NaN', 1)
    (tmp_path / "nan.json").write_text(text)
    with pytest.raises(sr.DataError, match="non-finite number NaN"):
        TaskProgram.load(tmp_path / "nan.json")


def test_an_old_program_without_per_direction_profiles_is_read(
    tmp_path: Path, table: tuple[sr.Demonstration, TaskProgram]
) -> None:
    """Version-1 programs written before 859963f have ``force_profile`` without ``directions``:
    each constrained direction is given the normal's profile."""
    _, prog = table
    d = prog.to_dict()
    for s in d["segments"]:
        if s["kind"] == "contact":
            del s["force_profile"]["directions"]
    old = tmp_path / "old.json"
    old.write_text(json.dumps(d))
    assert TaskProgram.load(old) == prog


def test_segment_refuses_bad_input() -> None:
    demo = synthetic_contact_task(seed=0, strokes=2, rate=200.0)
    with pytest.raises(sr.DataError, match="f_off"):
        sr.segment(demo, f_on=1.0, f_off=2.0)
    with pytest.raises(sr.DataError, match="constrained_ratio"):
        sr.segment(demo, constrained_ratio=0.0)
    with pytest.raises(sr.DataError, match="model"):
        sr.segment(demo, model="X")  # type: ignore[call-overload]
    t = demo.t.copy()
    t[50] += 0.3 * (t[1] - t[0])
    with pytest.raises(sr.DataError) as e:
        sr.segment(sr.Demonstration(t=t, p=demo.p, f=demo.f))
    assert e.value.field == "t"


def test_synthetic_truth_is_consistent() -> None:
    demo = synthetic_contact_task(
        seed=2, scenario="tilted", tilt_deg=10.0, force_noise=0.0, position_noise=0.0
    )
    n = np.asarray(demo.truth["surface_normal"])
    assert _angle_deg(n, [0.0, 0.0, 1.0]) == pytest.approx(10.0)
    ((a, b),) = demo.truth["contact_intervals"]
    inside = (demo.t >= a) & (demo.t <= b)
    pen = (np.asarray(demo.truth["surface_point"]) - demo.p) @ n
    assert (pen[inside] > 0).all() and (pen[~inside] <= 0).all()
    fn = -(demo.f @ n)
    assert fn[inside].max() < 16.0 and np.median(fn[inside]) > 5.0
    again = synthetic_contact_task(
        seed=2, scenario="tilted", tilt_deg=10.0, force_noise=0.0, position_noise=0.0
    )
    assert np.array_equal(again.p, demo.p) and np.array_equal(again.f, demo.f)


def test_table_to_edge_transition_segments_at_the_wall_contact() -> None:
    demo = synthetic_contact_task(seed=1, scenario="table_to_edge")
    prog = sr.segment(demo)
    contacts = prog.contact_segments
    counts = [len(s.constrained_directions) for s in contacts if s.constrained_directions is not None]
    assert counts == [1, 2, 1]
    (on, off) = demo.truth["edge_intervals"][0]
    assert abs(contacts[1].t_start - on) <= 0.020
    assert abs(contacts[1].t_end - off) <= 0.020
    # Entering the edge is a guarded move towards the wall.
    wall = np.asarray(demo.truth["surfaces"][1]["normal"])
    assert contacts[0].exit.type == "force_above"
    assert contacts[0].exit.direction is not None
    assert float(np.dot(contacts[0].exit.direction, -wall)) > 0.99


def test_boundaries_beat_the_lagging_estimator(table: tuple[sr.Demonstration, TaskProgram]) -> None:
    # Where the window estimate first reports a constraint lags the touch by
    # about half a window (the poster's transient misestimation); the
    # program's boundary sits at the force onset.
    demo, _ = table
    prog, an = sr.segment(demo, return_analysis=True)
    ((t_on, _),) = demo.truth["contact_intervals"]
    first = demo.t[np.argmax((an.n_constrained >= 1) & (demo.t > t_on - 0.5))]
    assert first - t_on > 0.05
    assert abs(prog.contact_segments[0].t_start - t_on) <= 0.005


finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)


@settings(max_examples=50, deadline=None)
@given(
    t0=st.floats(min_value=-1e3, max_value=1e3, allow_nan=False),
    span=st.floats(min_value=1e-6, max_value=1e3, allow_nan=False),
    k=st.floats(min_value=0.0, max_value=1e9, allow_nan=False),
    xyz=st.lists(finite, min_size=3, max_size=3),
    angle=st.floats(min_value=0.0, max_value=6.283, allow_nan=False),
)
def test_json_round_trip_is_exact(t0: float, span: float, k: float, xyz: list[float], angle: float) -> None:
    t1 = t0 + span
    if not t1 > t0:
        return
    n = [float(np.sin(angle)), 0.0, float(np.cos(angle))]
    norm = float(np.linalg.norm(n))
    n = [c / norm for c in n]
    path = {"t": [t0, t1], "p": [xyz, xyz]}
    d: dict[str, Any] = {
        "format": "segreplay.program",
        "version": 1,
        "start_pose": xyz,
        "source": {"sha256": None, "path": None},
        "analysis": {
            "f_on": 1.0,
            "f_off": 0.5,
            "dwell": 0.03,
            "window": 0.3,
            "model": "K",
            "constrained_ratio": 0.2,
            "min_segment": 0.3,
            "onset_sigmas": 4.0,
            "force_bias": [0.0, 0.1, -0.2],
            "force_noise": 0.05,
            "sample_rate": 1000.0,
            "path_rate": 100.0,
        },
        "segments": [
            {
                "kind": "contact",
                "t_start": t0,
                "t_end": t1,
                "path": path,
                "exit": {"type": "force_below", "threshold": 0.5, "dwell": 0.03},
                "normal": n,
                "constrained_directions": [n],
                "stiffness_estimate": k,
                "direction_stiffness": [k],
                "identified": True,
                "force_profile": {"t": [t0, t1], "force": [k * 1e-9, 3.0], "directions": [[k * 1e-9, 3.0]]},
                "tangential_path": path,
            }
        ],
    }
    import tempfile

    prog = TaskProgram.from_dict(d)
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "p.json"
        prog.save(f)
        back = TaskProgram.load(f)
    assert back.to_dict() == d


def test_recording_that_starts_and_ends_in_contact() -> None:
    demo = synthetic_contact_task(seed=0)
    inside = (demo.t > 3.0) & (demo.t < 5.0)
    cut = sr.Demonstration(t=demo.t[inside] - demo.t[inside][0], p=demo.p[inside], f=demo.f[inside])
    with pytest.warns(sr.SegreplayWarning, match="no free space"):
        prog = sr.segment(cut)
    assert [s.kind for s in prog.segments] == ["contact"]
    assert prog.analysis.bias_source == "none"
    assert prog.analysis.force_bias == (0.0, 0.0, 0.0)  # no free space: no bias removed
    assert prog.segments[0].normal is not None
    assert _angle_deg(prog.segments[0].normal, [0.0, 0.0, 1.0]) < 2.0


def test_force_bias_is_estimated_and_reported() -> None:
    demo = synthetic_contact_task(seed=0, strokes=2, force_bias=(0.4, -0.3, 0.5))
    prog = sr.segment(demo)
    assert np.allclose(prog.analysis.force_bias, (0.4, -0.3, 0.5), atol=0.01)
    given_bias = sr.segment(demo, force_bias=(0.4, -0.3, 0.5))
    assert given_bias.analysis.force_bias == (0.4, -0.3, 0.5)


def test_a_recording_without_force_is_one_free_segment() -> None:
    """A force channel that is exactly zero (no sensor signal) has no noise and no scale to set the
    automatic thresholds from: the analysis finds no contact (it used to refuse its own f_off = f_on = 0)."""
    n = 2000
    t = np.arange(n) / 1000.0
    p = 0.3 + np.cumsum(np.random.default_rng(0).standard_normal((n, 3)) * 1e-4, axis=0)
    program = sr.segment(sr.Demonstration(t=t, p=p, f=np.zeros((n, 3))))
    assert [s.kind for s in program.segments] == ["free"]
    assert 0.0 < program.analysis.f_off < program.analysis.f_on
    assert TaskProgram.from_dict(program.to_dict()) == program


@pytest.mark.parametrize("seed", range(4))
def test_a_press_without_strokes(seed: int) -> None:
    """Press, hold with a sideways wobble, lift (no wiping strokes): the wobble slides, but the tool
    moves into the surface mostly while it sticks, so the pooled fit over the sliding samples does not
    see the normal; the wobble's straight path leaves the normal to the push with its friction
    removed, confirmed by the stiffness. The normal within 2.5°, one contact, and the replay presses
    without losing contact. (Measured: normal 0.16–2.23° on seeds 0–5, 2.23° on seed 0 where the
    earlier stiffness-only normal was 1.45°; the stiffness along it is 0–35 % off, not asserted.)"""
    from segreplay.scoring import segmentation_scores

    demo = synthetic_contact_task(seed=seed, strokes=0)
    program = sr.segment(demo)
    s = segmentation_scores(program, demo.truth)
    assert [seg.kind for seg in program.segments].count("contact") == s["contacts_true"] == 1
    assert s["normal_error_deg"] <= 2.5, s
    assert s["boundary_error_max_s"] <= 0.020, s
    m = sr.evaluate(sr.replay(program), program)
    assert m["completed"] and m["contact_losses"] == 0, m
    assert m["force_rms_error_rel"] <= 0.10, m


@pytest.mark.parametrize("wobble", [1e-5, 3e-5, 1e-4, 3e-4])
@pytest.mark.parametrize("seed", range(4))
def test_a_press_with_a_tremor(seed: int, wobble: float) -> None:
    """A press whose sideways wobble is a tremor of 10–300 µm (a few position-noise levels at the
    small end): the tangential rows of K then carry creep friction, and the top singular vector of K
    was such a row — normals 29–63° off on 4 of these 16 cases. A press's normal is the push's
    response uᵀK, kept only where the data pin its tilt (else the push direction). Seed 1 at 30 and
    100 µm still came out as an edge 35–37° off the push: the stuck bristle made the tangential rows
    as stiff as the surface. Without sliding a second stiff direction is not taken for a surface
    (an edge is found by sliding along it): the 16 cases are 0.1–2.8° off, one contact each, and
    the replay presses without loss."""
    from segreplay.scoring import segmentation_scores

    demo = synthetic_contact_task(seed=seed, strokes=0, lateral_amplitude=wobble)
    program = sr.segment(demo)
    s = segmentation_scores(program, demo.truth)
    assert [seg.kind for seg in program.segments].count("contact") == s["contacts_true"] == 1
    assert s["normal_error_deg"] <= 5.0, s
    assert s["boundary_error_max_s"] <= 0.020, s
    if wobble == 1e-4:
        m = sr.evaluate(sr.replay(program), program)
        assert m["completed"] and m["contact_losses"] == 0, m


@pytest.mark.parametrize("force_std", [0.2, 0.3, 0.5])
@pytest.mark.parametrize("seed", [0, 11])
def test_a_noisy_force_sensor_keeps_the_boundaries(seed: int, force_std: float) -> None:
    """The simulated teacher's wipe with a noisy force sensor (σ 0.2–0.5 N, 4–10× the default): the
    person's release plateaus near 1 N for ~100 ms before the tool leaves, under the per-sample level
    of 4σ, and noise dips ended the walk early — the release was 92–189 ms early. The boundaries are
    now refined on a short moving average (≤ 20 ms) through dips shorter than 5 ms, against the
    quietest free stretch next to the contact (not the release's own tail). Measured: 8–23 ms."""
    from segreplay.scoring import segmentation_scores

    demo = sr.simulate_demonstration("wipe", seed=seed, noise={"force_std": force_std})
    program = sr.segment(demo)
    s = segmentation_scores(program, demo.truth)
    assert [seg.kind for seg in program.segments].count("contact") == s["contacts_true"] == 1
    assert s["boundary_error_max_s"] <= 0.025, s
