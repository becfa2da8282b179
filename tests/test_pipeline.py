"""Issue 4's targets on the built-in teacher (independent ground truth from the
simulation): demonstrate → segment → replay → evaluate.

Segmentation, per seed: one contact segment per true contact, boundaries
within 20 ms of the truth, the normal within 2°, the stiffness within 25 %
(an edge: two constrained directions, each within 2° of a true normal).
Replay in the demonstrated environment: completed, no contact loss, force
error ≤ 10 %; with the table 2 cm lower, tilted 5°, or 4× softer / stiffer:
completed, no loss, ≤ 20 %, where plain playback loses (or never makes)
contact on the moved table and has at least twice the force error on the
changed stiffness.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay.scoring import segmentation_scores

SEEDS = {"wipe": range(10), "tilted": range(10), "wall": range(10), "edge": range(10)}

# Known gaps, measured on this teacher (strict: an unexpected pass fails, so
# the list must shrink as the segmentation improves). None left since the
# pooled segment-level constraint (program/pooled.rs).
SEGMENTATION_GAPS: dict[tuple[str, int], str] = {}
REPLAY_GAPS: dict[tuple[str, int], str] = {}


def _cases(gaps: dict[tuple[str, int], str]) -> list[Any]:
    return [
        pytest.param(scenario, seed, marks=pytest.mark.xfail(strict=True, reason=gaps[(scenario, seed)]))
        if (scenario, seed) in gaps
        else (scenario, seed)
        for scenario, seeds in SEEDS.items()
        for seed in seeds
    ]


@cache
def _run(scenario: str, seed: int) -> tuple[sr.Demonstration, sr.TaskProgram]:
    demo = sr.simulate_demonstration(scenario, seed)
    return demo, sr.segment(demo)


def _env(demo: sr.Demonstration, **changes: Any) -> dict[str, Any]:
    keys = ("shape", "point", "normal", "stiffness", "damping", "friction")
    surfaces = [{k: s[k] for k in keys} for s in demo.truth["surfaces"]]
    surfaces[0].update(changes)
    return {"surfaces": surfaces}


@pytest.mark.parametrize(("scenario", "seed"), _cases(SEGMENTATION_GAPS))
def test_segmentation_meets_the_targets(scenario: str, seed: int) -> None:
    demo, program = _run(scenario, seed)
    s = segmentation_scores(program, demo.truth)
    contacts = [seg for seg in program.segments if seg.kind == "contact"]
    assert len(contacts) == s["contacts_true"], [seg.kind for seg in program.segments]
    assert s["boundary_error_max_s"] is not None and s["boundary_error_max_s"] <= 0.020, s
    assert s["stiffness_error_rel"] <= 0.25, s
    pressed = [p for p in demo.truth["surfaces"] if p.get("pressed")]
    for seg in contacts:
        assert seg.constrained_directions is not None
        assert len(seg.constrained_directions) == len(pressed), seg.constrained_directions
    if len(pressed) == 1:
        assert s["normal_error_deg"] <= 2.0, s
    else:
        # The teacher's edge: both surfaces 2e4 N/m, touched within ~2 ms and
        # pushed equally, so K is isotropic in their plane and only that plane
        # (the two constrained directions' span) is identifiable.
        assert s["subspace_error_deg"] <= 2.0, s


@pytest.mark.parametrize(("scenario", "seed"), _cases(REPLAY_GAPS))
def test_replay_in_the_demonstrated_environment(scenario: str, seed: int) -> None:
    demo, program = _run(scenario, seed)
    m = sr.evaluate(sr.replay(program, env=_env(demo), arm=demo.truth["arm"]), program)
    assert m["completed"], m
    assert m["contact_losses"] == 0, m
    assert m["force_rms_error_rel"] <= 0.10, m


def _tilted(deg: float) -> dict[str, Any]:
    a = np.radians(deg)
    return {"normal": [float(np.sin(a)), 0.0, float(np.cos(a))], "point": [0.45, 0.0, 0.0]}


@pytest.mark.parametrize(
    ("label", "change"),
    [
        ("2 cm lower", {"point": [0.0, 0.0, -0.02]}),
        ("tilted 5 deg", _tilted(5.0)),
        ("stiffness x0.25", {"stiffness": 5e3}),
        ("stiffness x4", {"stiffness": 8e4}),
    ],
)
def test_replay_generalises_to_a_changed_table(label: str, change: dict[str, Any]) -> None:
    demo, program = _run("wipe", 0)
    env = _env(demo, **change)
    m = sr.evaluate(sr.replay(program, env=env), program)
    assert m["completed"], (label, m)
    assert m["contact_losses"] == 0, (label, m)
    assert m["force_rms_error_rel"] <= 0.20, (label, m)
    pb = sr.evaluate(sr.replay(program, env=env, baseline="playback"), program)
    if "lower" in label:
        assert pb["contact_losses"] > 0 or pb["impact_peak"] < 0.5, pb
    if "stiffness" in label:
        assert pb["force_rms_error_rel"] >= 2.0 * m["force_rms_error_rel"], (label, pb, m)
