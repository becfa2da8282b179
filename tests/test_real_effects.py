"""What real recordings do, reproduced on synthetic demonstrations with known truth.

Each test applies one effect of :mod:`segreplay.recording_effects` (also
``segreplay.datasets``) that made the analysis fail on recordings made on real
robots (``benches/ACCURACY.md``: onsets 0.1–2 s early, contacts split by
friction, normals up to 105° off) and checks the analysis against the truth
the synthetic demonstration carries. Where the fix is one setting of the
analysis, the test also shows that the effect breaks the analysis without it.
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay import datasets as ds
from segreplay.program import StreamDelay
from segreplay.scoring import segmentation_scores


def _angle(a: Any, b: Any) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    c = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def _paired(program: sr.TaskProgram, truth: dict[str, Any]) -> list[tuple[float, float, float]]:
    """(onset error, release error, normal error °) per true contact; the counts must agree."""
    segs = program.contact_segments
    true = truth["contact_intervals"]
    assert len(segs) == len(true), [(s.t_start, s.t_end) for s in segs]
    return [
        (s.t_start - iv[0], s.t_end - iv[1], _angle(s.normal, truth["surface_normal"]))
        for s, iv in zip(segs, true, strict=True)
    ]


def _iou(a: tuple[float, float], b: tuple[float, float]) -> float:
    inter = max(0.0, min(a[1], b[1]) - max(a[0], b[0]))
    return inter / (max(a[1], b[1]) - min(a[0], b[0]))


@pytest.mark.parametrize("seed", [0, 1])
def test_a_free_space_force_that_is_not_the_rest_bias(seed: int) -> None:
    """A bias that drifts by 2 N over the recording, and a 1 kg tool's inertia on a wrist sensor:
    the analysis measures the free-space force on the free parts (a local line, interpolated across
    the contacts) instead of removing the force at rest. With a constant free-space force the
    drift's 2 N keeps the release late (measured: 136–140 ms, normals 2.1–2.2°)."""
    demo = ds.synthetic_contact_task(seed)
    drifting = ds.add_free_space_force(demo, drift=(1.5, -1.0, 2.0), bias=(0.5, 0.3, -0.4))
    program = sr.segment(drifting)
    assert program.analysis.bias_source == "free_space"
    for on, off, normal in _paired(program, drifting.truth):
        assert abs(on) <= 0.01 and abs(off) <= 0.01 and normal <= 1.0
    constant = sr.segment(drifting, settings={"free_space": "constant"})
    assert max(abs(off) for _, off, _ in _paired(constant, drifting.truth)) > 0.05
    inertial = ds.add_free_space_force(demo, tool_mass=1.0)
    for on, off, normal in _paired(sr.segment(inertial), inertial.truth):
        assert abs(on) <= 0.01 and abs(off) <= 0.01 and normal <= 1.0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_light_contact_plateau_under_the_threshold_stays_contact(seed: int) -> None:
    """The simulated wipe with a very noisy force sensor (σ 0.5 N): its f_on is 10σ ≈ 4.9 N, above
    the 3.4 N plateau that the person holds for half a second after touching. The free-space force
    is measured only on free parts that last (not on the noise's dips under f_off inside the
    plateau), and the onset's reference stretch is one that is free by f_off: the onset is found at
    the touch, not at the end of the plateau (before: 0.50–0.57 s late)."""
    demo = sr.simulate_demonstration("wipe", seed=seed, noise={"force_std": 0.5})
    s = segmentation_scores(sr.segment(demo), demo.truth)
    assert s["contacts_found"] == s["contacts_true"] == 1
    assert s["boundary_error_max_s"] <= 0.03, s


@pytest.mark.parametrize("rate", [89.0, 20.0])
def test_a_force_held_at_a_slower_rate(rate: float) -> None:
    """A force sensor at 89 Hz or 20 Hz beside a 1 kHz pose (each value held): counts exact, the
    boundaries within two of the force's samples, the normals within 1° on the analytic table and
    within 3° on synthetic writing (strokes in every direction of a board, friction reversing)."""
    hold = 2.0 / rate + 0.005
    for seed in (0, 1):
        table = ds.hold_force(ds.synthetic_contact_task(seed), rate)
        for on, off, normal in _paired(sr.segment(table), table.truth):
            assert -hold <= on <= hold and -hold <= off <= hold and normal <= 1.0
        writing = ds.hold_force(ds.synthetic_writing(seed, words=3), rate)
        for on, off, normal in _paired(sr.segment(writing), writing.truth):
            assert -0.25 <= on <= hold and -hold <= off <= 0.25 and normal <= 3.0


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_strokes_in_every_direction_with_friction(seed: int) -> None:
    """Writing three words: the pen moves in every direction of the board, friction (μ 0.25)
    reverses with each stroke and a sideways force pushes off the sliding velocity. The normal is
    the plane the sliding path spans, fused with the push with its friction removed: every touch is
    one identified contact with its normal within 3° and a stated standard error that covers it.
    The board is flat: no contact gets a ``normal_path`` (the push leans with each stroke, by 30-44°
    once friction is removed along the velocity, and a replay would follow that lean)."""
    demo = ds.synthetic_writing(seed, words=3)
    program = sr.segment(demo)
    for (on, off, normal), seg in zip(_paired(program, demo.truth), program.contact_segments, strict=True):
        assert -0.05 <= on <= 0.05 and -0.05 <= off <= 0.05
        assert seg.identified and normal <= 3.0
        assert seg.normal_std_err_deg is not None and normal <= 3.0 * seg.normal_std_err_deg + 0.5
        assert seg.normal_path is None


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_one_straight_stroke_with_a_sideways_force(seed: int) -> None:
    """One straight stroke (the pen's path spans a line, not the board's plane) with friction and a
    sideways force of 0.3× the push off the sliding velocity: the stiffness alone put the 'normal'
    in the board's plane on real writing. One contact, its normal within 3° (the push with the
    friction along the stroke removed, confirmed by the stiffness), never a confident wrong one."""
    demo = ds.synthetic_writing(seed, words=1, single_stroke=True)
    program = sr.segment(demo)
    ((on, off, normal),) = _paired(program, demo.truth)
    assert -0.05 <= on <= 0.05 and -0.05 <= off <= 0.05 and normal <= 3.0
    seg = program.contact_segments[0]
    assert seg.identified or seg.unidentified_reason


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_compliant_tool_on_a_stiff_surface(seed: int) -> None:
    """A 1.5 kN/m tool between the recorded pose and a 20 kN/m table: the recorded pose moves with
    the force. One contact, its normal within 2°, and the stiffness that of the two in series
    (1395 N/m) within its stated interval widened by 10 %."""
    demo = ds.compliant_tool(ds.synthetic_contact_task(seed), 1500.0)
    program = sr.segment(demo)
    ((on, off, normal),) = _paired(program, demo.truth)
    assert abs(on) <= 0.01 and abs(off) <= 0.01 and normal <= 2.0
    seg = program.contact_segments[0]
    series = 1.0 / (1.0 / 1500.0 + 1.0 / demo.truth["stiffness"])
    assert seg.stiffness_interval is not None
    lo, hi = seg.stiffness_interval
    assert 0.9 * lo <= series <= 1.1 * hi and abs(seg.stiffness_estimate / series - 1.0) <= 0.1


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_light_repositioning_between_wipes_is_free(seed: int) -> None:
    """Four wipes; between them a hand that keeps pressing lightly while it lifts and moves the tool
    (a drag of 20 % of the contact force against the motion): exactly four contact segments, each
    overlapping its wipe by ≥ 0.9 (before the drag test: 6–8 segments, the drags 'contacts' with
    unidentified normals up to 123° off)."""
    demo = ds.guide_free_motion(ds.synthetic_contact_task(seed, contacts=4), 0.2)
    program = sr.segment(demo)
    segs = program.contact_segments
    assert len(segs) == 4
    for seg, iv in zip(segs, demo.truth["contact_intervals"], strict=True):
        assert _iou((seg.t_start, seg.t_end), (iv[0], iv[1])) >= 0.9
        assert _angle(seg.normal, demo.truth["surface_normal"]) <= 2.0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_recording_cut_to_the_contact(seed: int) -> None:
    """The recording cut 0.2 s inside the first onset and the last release, a 0.5 N sensor bias on
    it: there is no free space to measure a bias in, so none is removed (bias_source 'none'); at
    most two contact segments covering ≥ 90 % of it, normals within 20° of the push with its
    friction removed (here: the surface normal, within 3°), and the force profile keeps the
    contact force (it is not removed as 'bias')."""
    bias = np.array([0.5, -0.3, 0.4])
    demo = ds.cut_to_contact(ds.add_free_space_force(ds.synthetic_contact_task(seed), bias=tuple(bias)), 0.2)
    with pytest.warns(sr.SegreplayWarning, match="no free space"):
        program, analysis = sr.segment(demo, return_analysis=True)
    assert program.analysis.bias_source == "none" and analysis.bias_source == "none"
    segs = program.contact_segments
    assert 1 <= len(segs) <= 2
    covered = sum(s.t_end - s.t_start for s in segs) / (demo.t[-1] - demo.t[0])
    assert covered >= 0.9
    for seg in segs:
        assert _angle(seg.normal, demo.truth["surface_normal"]) <= 3.0
    pressed = -np.asarray(demo.f) @ np.asarray(demo.truth["surface_normal"], dtype=float)
    profile = np.asarray(segs[0].force_profile.force)
    assert abs(float(np.median(profile)) - float(np.median(pressed))) <= 0.1 * float(np.median(pressed))


@pytest.mark.parametrize("seed", [8, 9])
def test_a_slowly_erring_model_based_estimate(seed: int) -> None:
    """A robot's model-based force estimate: 16 presses resampled to 20 Hz, ~1 N of error varying
    over 3 s, 0.02 N of noise, with the default settings. Every press is found (overlap ≥ 0.5), no
    contact segment is longer than three times the longest press (no merging over minutes), and the
    median normal is within 10° of the surface's. (Seeds 0–7 were looked at while building this:
    16 of 16 found on 7 of them, 15 on seed 0, whose longest segment is 2.3 s, just over the 2.25 s
    bound; seeds 8–12 were not: 16 of 16 each, longest ≤ 1.35 s, median normals 5.0–8.6°.) With a
    constant free-space force the error merges them."""
    demo = ds.model_based_estimate(ds.synthetic_contact_task(seed, contacts=16, strokes=0), seed=seed)
    true = demo.truth["contact_intervals"]
    longest = max(b - a for a, b in true)

    def check(program: sr.TaskProgram) -> bool:
        segs = program.contact_segments
        spans = [(s.t_start, s.t_end) for s in segs]
        found = all(max((_iou(sp, (a, b)) for sp in spans), default=0.0) >= 0.5 for a, b in true)
        short = all(b - a <= 3.0 * longest for a, b in spans)
        normal = float(np.median([_angle(s.normal, demo.truth["surface_normal"]) for s in segs]))
        return found and short and normal <= 10.0

    assert check(sr.segment(demo))
    with warnings.catch_warnings():
        # A constant free-space force can merge everything (no free part left: a warning).
        warnings.simplefilter("ignore", sr.SegreplayWarning)
        assert not check(sr.segment(demo, settings={"free_space": "constant"}))


@pytest.mark.parametrize(("seed", "delay"), [(2, 0.04), (3, -0.03), (4, 0.12)])
def test_a_force_stream_out_of_step_with_the_pose(seed: int, delay: float) -> None:
    """The force stream late (or early) against the pose, as two sensors on two clocks are: the
    delay is estimated from the contacts (the push follows the tool's height into the surface),
    reported in ``analysis.stream_delay`` and corrected, so the boundaries are those of the aligned
    recording. Told that there is no delay (``force_delay = 0``), the boundaries move with the
    force by about the delay."""
    for demo in (ds.synthetic_contact_task(seed), ds.synthetic_writing(seed, words=2)):
        late = ds.delay_force(demo, delay)
        program = sr.segment(late)
        sd = program.analysis.stream_delay
        assert sd is not None and sd.corrected and not sd.given and sd.std_err is not None
        # Within 4 ms (a surface's damping leads the push by d/k, ~3 ms here) and its error.
        assert abs(sd.delay - delay) <= 0.004 + 3.0 * sd.std_err, (sd, delay)
        for on, off, normal in _paired(program, demo.truth):
            assert abs(on) <= 0.02 and abs(off) <= 0.02 and normal <= 2.0, (on, off, normal)
        told = sr.segment(late, settings={"force_delay": 0.0})
        assert told.analysis.stream_delay == StreamDelay(0.0, None, False, True)
        worst = max(max(abs(on), abs(off)) for on, off, _ in _paired(told, demo.truth))
        assert worst >= 0.6 * abs(delay), worst


@pytest.mark.parametrize("seed", [0, 1])
def test_aligned_streams_are_left_alone(seed: int) -> None:
    """Streams already aligned: a delay under ``delay_min`` (the push of a damped surface leads
    the height by d/k, a few ms) is reported and not corrected, on the teacher's simulated arm and on
    the synthetic demonstrations."""
    for demo in (
        sr.simulate_demonstration("wipe", seed=seed),
        ds.synthetic_contact_task(seed),
        ds.synthetic_writing(seed, words=1),
    ):
        sd = sr.segment(demo).analysis.stream_delay
        assert sd is not None and not sd.corrected and abs(sd.delay) < 0.005, sd


@pytest.mark.parametrize("factor", [0.2, 5.0])
def test_no_threshold_is_a_fixed_number_of_newtons(factor: float) -> None:
    """The same recordings with the force scaled by 0.2 and by 5 (a lighter or a heavier hand, a
    sensor in other units): the same boundaries, to the sample."""
    for demo in (ds.synthetic_contact_task(0), ds.synthetic_writing(1, words=3)):
        a = sr.segment(demo)
        b = sr.segment(ds.scale_force(demo, factor))
        assert [s.kind for s in a.segments] == [s.kind for s in b.segments]
        for x, y in zip(a.segments, b.segments, strict=True):
            assert abs(x.t_start - y.t_start) <= 1.5e-3 and abs(x.t_end - y.t_end) <= 1.5e-3


def test_analyze_says_when_no_bias_was_measured(tmp_path: Path) -> None:
    """``segreplay analyze`` of a recording cut to the contact: one warning line on stderr, and the
    summary names the free-space force's source; a recording with free space gets no warning."""
    cut = ds.cut_to_contact(ds.synthetic_contact_task(0, rate=500.0), 0.2)
    cut.save(tmp_path / "cut.csv")
    full = ds.synthetic_contact_task(0, rate=500.0)
    full.save(tmp_path / "full.csv")
    env = dict(os.environ)
    for name, source, lines in (("cut", "none", 1), ("full", "free_space", 0)):
        cmd = [sys.executable, "-m", "segreplay", "-q", "analyze", str(tmp_path / f"{name}.csv")]
        r = subprocess.run(
            [*cmd, "-o", str(tmp_path / f"{name}.json")],
            capture_output=True,
            text=True,
            env=env,
            timeout=300,
            check=False,
        )
        assert r.returncode == 0, r.stderr
        assert f"free-space force: {source}" in r.stdout
        warnings = [line for line in r.stderr.splitlines() if line.startswith("warning:")]
        assert len(warnings) == lines and len(r.stderr.splitlines()) == lines, r.stderr
        assert sr.TaskProgram.load(tmp_path / f"{name}.json").analysis.bias_source == source


@pytest.mark.parametrize(
    "call",
    [
        lambda d: ds.hold_force(d, float("nan")),
        lambda d: ds.add_free_space_force(d, drift=(1.0, float("inf"), 0.0)),
        lambda d: ds.add_free_space_force(d, pose_gain=np.ones(4)),
        lambda d: ds.add_free_space_force(d, tool_mass=-1.0),
        lambda d: ds.compliant_tool(d, 0.0),
        lambda d: ds.guide_free_motion(d, float("nan")),
        lambda d: ds.cut_to_contact(d, -1.0),
        lambda d: ds.model_based_estimate(d, error=-1.0),
        lambda d: ds.model_based_estimate(d, seed=-1),
        lambda d: ds.delay_force(d, float("nan")),
        lambda d: ds.scale_force(d, -2.0),
        lambda d: ds.synthetic_writing(words=0),
    ],
)
def test_effects_refuse_bad_arguments_in_one_line(call: Any) -> None:
    demo = ds.synthetic_contact_task(0, rate=200.0, strokes=1)
    with pytest.raises(sr.DataError) as e:
        call(demo)
    assert "\n" not in str(e.value) and e.value.field
