"""Following the surface a replay meets (issue 11, part 3): the teacher's table
program replayed on eight perturbed tables, scored on the simulator's true
contact force against the targets; plain playback as the baseline.

The replay settings were tuned on the teacher's seeds 0, 1 and 2; these tests
use other seeds.
"""

from __future__ import annotations

import copy
from functools import cache
from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay.replay_environment import demonstrated_environment
from segreplay.trace import MODES

#: The perturbations of the demonstrated table (issue 11's targets).
CASES = (
    "2 cm higher",
    "2 cm lower",
    "tilted -10 deg",
    "tilted +10 deg",
    "stiffness x0.25",
    "stiffness x4",
    "friction 0.1",
    "friction 0.8",
)
#: Seeds the settings were not tuned on.
SEEDS = (5, 9)


def perturbed(env: dict[str, Any], case: str) -> dict[str, Any]:
    """The demonstrated table ``env`` changed by ``case``: moved along its
    normal, tilted about an axis parallel to y through its point, or with
    another stiffness or friction."""
    out = copy.deepcopy(env)
    s = out["surfaces"][0]
    p, n = np.asarray(s["point"], dtype=float), np.asarray(s["normal"], dtype=float)
    if case.startswith("2 cm"):
        p = p + (0.02 if "higher" in case else -0.02) * n
    elif case.startswith("tilted"):
        a = np.radians(float(case.split()[1]))
        turn = np.array([[np.cos(a), 0.0, np.sin(a)], [0.0, 1.0, 0.0], [-np.sin(a), 0.0, np.cos(a)]])
        n = turn @ n
    elif case.startswith("stiffness"):
        s["stiffness"] *= float(case.split("x")[1])
    else:
        s["friction"] = float(case.split()[1])
    s["point"], s["normal"] = p.tolist(), n.tolist()
    return out


@cache
def teacher(seed: int) -> tuple[sr.TaskProgram, sr.Demonstration]:
    demo = sr.simulate_demonstration("wipe", seed)
    return sr.segment(demo), demo


def teacher_table(seed: int) -> dict[str, Any]:
    """The table the program knows: the demonstrated environment (through the
    touch-down point, the estimated stiffness)."""
    return demonstrated_environment(teacher(seed)[0])


def demo_duration(program: sr.TaskProgram) -> float:
    return program.segments[-1].t_end - program.segments[0].t_start


def contact_rows(trace: sr.ReplayTrace) -> np.ndarray:
    """The contact ticks that command a push (the tick a contact begins still
    carries the approach's zero force)."""
    pushing = np.linalg.norm(trace.f_set, axis=1) > 0.0
    return np.flatnonzero((trace.mode == MODES.index("contact")) & pushing)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("case", CASES)
def test_the_replay_holds_the_demonstrated_force_on_a_perturbed_table(case: str, seed: int) -> None:
    program, _ = teacher(seed)
    env = perturbed(teacher_table(seed), case)
    trace = sr.replay(program, env=env)
    m = sr.evaluate(trace, program)
    peak = max(float(np.max(s.force_profile.force)) for s in program.contact_segments if s.force_profile)
    assert m["completed"], (case, m)
    assert m["contact_losses"] == 0, (case, m)
    assert m["force_rms_error_rel"] <= 0.10, (case, m)
    assert m["impact_peak"] <= 1.5 * peak, (case, m, peak)
    assert trace.t[-1] - trace.t[0] <= 1.3 * demo_duration(program), case
    # The pushed direction turned onto the true table's normal (ground truth
    # of the scene), within 2 degrees once the wipe has run for a second.
    rows = contact_rows(trace)
    late = rows[trace.t[rows] >= trace.t[rows[0]] + 1.0]
    n_true = np.asarray(env["surfaces"][0]["normal"])
    pushed = -trace.f_set[late] / np.linalg.norm(trace.f_set[late], axis=1, keepdims=True)
    assert np.degrees(np.arccos(np.clip(pushed @ n_true, -1.0, 1.0))).max() <= 2.0, case


@pytest.mark.parametrize("seed", SEEDS)
def test_plain_playback_fails_on_most_perturbed_tables(seed: int) -> None:
    program, _ = teacher(seed)
    failed = []
    for case in CASES:
        m = sr.evaluate(
            sr.replay(program, env=perturbed(teacher_table(seed), case), baseline="playback"), program
        )
        err = m["force_rms_error_rel"]
        if not m["completed"] or m["contact_losses"] > 0 or err is None or err > 0.20:
            failed.append(case)
    assert len(failed) >= 6, failed


def test_the_followed_normal_stays_within_its_bound() -> None:
    program, _ = teacher(SEEDS[0])
    env = perturbed(teacher_table(SEEDS[0]), "tilted +10 deg")
    trace = sr.replay(program, env=env, follow_max_angle=4.0)
    rows = contact_rows(trace)
    pushed = -trace.f_set[rows] / np.linalg.norm(trace.f_set[rows], axis=1, keepdims=True)
    n_program = np.asarray(program.contact_segments[0].normal)
    angle = np.degrees(np.arccos(np.clip(pushed @ n_program / np.linalg.norm(n_program), -1.0, 1.0)))
    assert angle.max() <= 4.0 + 1e-6
    assert angle.max() >= 3.9  # the table's 10 degrees pull it to the bound
    # Without following, the push stays along the program's normal.
    fixed = sr.replay(program, env=env, follow_max_angle=0.0)
    rows = contact_rows(fixed)
    pushed = -fixed.f_set[rows] / np.linalg.norm(fixed.f_set[rows], axis=1, keepdims=True)
    assert np.allclose(pushed @ (n_program / np.linalg.norm(n_program)), 1.0, atol=1e-9)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("follow_max_angle", 90.0),
        ("follow_max_angle", float("nan")),
        ("follow_time_constant", -1.0),
        ("approach_slow_speed", 0.0),
        ("approach_slow_distance", -0.01),
    ],
)
def test_bad_follow_settings_are_data_errors(key: str, value: float) -> None:
    program, _ = teacher(SEEDS[0])
    with pytest.raises(sr.DataError, match=key):
        sr.replay(program, **{key: value})
