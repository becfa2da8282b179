"""preprocess: a known signal, jittered, held, biased and sign-flipped, is
recovered on a uniform grid within stated tolerances; the report says what
was done and round-trips through JSON."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import segreplay as sr
from segreplay.preprocess import Preprocessing, detect_holds

BIAS = np.array([0.8, -0.4, 1.5])  # sensor offset, N
SIGMA_F = 0.05  # force noise, N
SIGMA_P = 1e-5  # position noise, m
DURATION = 4.0


def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


def p_true(t: np.ndarray) -> np.ndarray:
    """Still until 0.5 s, then a smooth stroke (x) and descent (z)."""
    s = smoothstep((t - 0.5) / 1.0)
    x = 0.4 + 0.05 * np.sin(0.5 * np.pi * np.clip(t - 0.5, 0.0, None)) ** 2  # |x''| ≤ 0.13 m/s²
    return np.column_stack([x, np.zeros_like(t), 0.3 - 0.02 * s])


def f_true(t: np.ndarray) -> np.ndarray:
    """Free space until 1 s; pressing (−z, up to 10 N) with friction (x) until 3.5 s."""
    c = smoothstep((t - 1.0) / 0.3) * (1.0 - smoothstep((t - 3.2) / 0.3))
    return np.column_stack([-3.0 * c, np.zeros_like(t), -10.0 * c])


def recording(
    rng: np.random.Generator, rate: float, hold: int, force_on: str = "environment"
) -> sr.Demonstration:
    """Jittered timestamps (±30 % of a step), noisy p, and a force sensor updating every ``hold``
    samples (zero-order hold) with a bias, reported on the environment or on the tool."""
    n = int(DURATION * rate) + 1
    t = (np.arange(n) + rng.uniform(-0.3, 0.3, n)) / rate
    t -= t[0]
    p = p_true(t) + SIGMA_P * rng.standard_normal((n, 3))
    last_update = (np.arange(n) // hold) * hold
    measured = f_true(t[last_update]) + SIGMA_F * rng.standard_normal((n, 3))[last_update]
    f = (-measured if force_on == "tool" else measured) + BIAS
    truth = {"contact_intervals": [[1.0, 3.5]]}
    return sr.Demonstration(t, p, f, truth=truth)


@pytest.mark.parametrize(("rate", "hold"), [(1000.0, 4), (500.0, 2), (200.0, 1), (50.0, 1)])
@pytest.mark.parametrize("force_on", ["environment", "tool"])
def test_recovers_known_signal(rng: np.random.Generator, rate: float, hold: int, force_on: str) -> None:
    raw = recording(rng, rate, hold, force_on)
    clean, rep = sr.preprocess(raw, force_on=force_on)  # type: ignore[arg-type]

    # a uniform grid at the median rate (within 2 %), covering the recording
    assert rep.resampled and rep.jitter > 0.3
    assert rep.rate == pytest.approx(rate, rel=0.02)
    steps = np.diff(clean.t)
    np.testing.assert_allclose(steps, 1.0 / rep.rate, rtol=1e-9)
    assert clean.t[0] == raw.t[0] and raw.t[-1] - 1.0 / rep.rate < clean.t[-1] <= raw.t[-1]

    # held force samples found and interpolated
    assert rep.force_hold == hold
    assert rep.holds_interpolated == (hold > 1)
    assert rep.force_update_rate == pytest.approx(rate / hold, rel=0.05)

    # the bias, on the free-space start (0–1 s: slow motion, < 0.08 m/s; the rolling window
    # of ≥ 10 samples may reach past the contact onset), within 4 σ / √(updates in 1 s); the
    # sign convention is the environment's
    sign = -1.0 if force_on == "tool" else 1.0
    assert rep.force_negated == (force_on == "tool")
    assert rep.bias is not None and rep.bias_interval is not None
    assert rep.bias_interval[0] == clean.t[0] and 0.9 < rep.bias_interval[1] < 1.0 + max(10 / rate, 0.05)
    n_quiet = 1.0 * rate / hold
    np.testing.assert_allclose(rep.bias, sign * BIAS, atol=4 * SIGMA_F / np.sqrt(n_quiet))

    # the force: noise-level RMS error against the truth (interpolating held samples
    # averages neighbouring noise, so ≤ 1.3 σ), no systematic error in contact
    err = clean.f - f_true(clean.t)
    assert np.sqrt(np.mean(err**2)) < 1.3 * SIGMA_F
    contact = (clean.t > 1.5) & (clean.t < 3.0)
    assert np.abs(err[contact].mean(axis=0)).max() < 0.03
    # positions: noise plus the linear-interpolation error h² max|p''| / 8 between input
    # samples up to h = 1.6 steps apart (max|p''| ≈ 0.13 m/s²; bound taken with 0.5)
    p_err = np.abs(clean.p - p_true(clean.t)).max()
    assert p_err < 5 * SIGMA_P + (1.6 / rate) ** 2 * 0.5 / 8

    assert clean.truth == raw.truth
    assert clean.meta["preprocessing"] == rep.to_dict()
    sr.estimate_impedance(clean, window=max(0.3, 12 / rate))  # accepted: uniform time


def test_uniform_clean_recording_is_left_alone() -> None:
    t = np.arange(2000) * 1e-3
    f = f_true(t)  # exact zeros in free space: no bias to remove, no holds (varies in contact)
    d = sr.Demonstration(t, p_true(t), f)
    clean, rep = sr.preprocess(d)
    assert not rep.resampled and not rep.holds_interpolated and rep.force_hold == 1
    # (noiseless: the quiet part runs into the first 0.1 mN of the contact ramp)
    assert rep.bias is not None and np.abs(rep.bias).max() < 1e-4
    np.testing.assert_array_equal(clean.t, d.t)
    np.testing.assert_allclose(clean.f, d.f, atol=1e-4)
    np.testing.assert_array_equal(clean.p, d.p)


def test_explicit_rate_and_joints_resampled(rng: np.random.Generator) -> None:
    t = np.arange(1001) * 1e-3
    q = np.column_stack([np.sin(t), np.cos(t)])
    d = sr.Demonstration(t, p_true(t), f_true(t), q=q, tau=2 * q)
    clean, rep = sr.preprocess(d, rate=100.0, remove_bias=False)
    assert rep.resampled and rep.rate == 100.0 and rep.n_out == 101 and rep.bias is None
    assert clean.q is not None and clean.tau is not None
    np.testing.assert_allclose(clean.q, np.column_stack([np.sin(clean.t), np.cos(clean.t)]), atol=2e-7)
    np.testing.assert_allclose(clean.tau, 2 * clean.q)
    _, rep = sr.preprocess(d, rate=20.0, remove_bias=False)
    assert any("outside the tested" in n for n in rep.notes)


def test_bias_interval_and_no_quiet_part(rng: np.random.Generator) -> None:
    t = np.arange(3000) * 1e-3
    f = np.column_stack([np.sin(40 * t), np.cos(33 * t), 5 * np.sin(7 * t)]) + 0.01 * rng.standard_normal(
        (3000, 3)
    )
    moving = np.column_stack([0.5 * t, np.zeros_like(t), np.full_like(t, 0.3)])  # 0.5 m/s throughout
    d = sr.Demonstration(t, moving, f + BIAS)
    _, rep = sr.preprocess(d)
    assert rep.bias is None and any("no quiet free-space part" in n for n in rep.notes)
    _, rep = sr.preprocess(d, bias_interval=(0.0, 3.0))
    assert rep.bias_interval == [0.0, 2.999]
    np.testing.assert_allclose(rep.bias, np.median(f + BIAS, axis=0))
    with pytest.raises(sr.DataError, match="bias_interval") as e:
        sr.preprocess(d, bias_interval=(5.0, 6.0))
    assert e.value.field == "bias_interval"


def test_gap_is_reported(rng: np.random.Generator) -> None:
    t = np.concatenate([np.arange(500), np.arange(600, 1000)]) * 1e-3
    _, rep = sr.preprocess(sr.Demonstration(t, p_true(t), f_true(t)))
    assert rep.max_gap == pytest.approx(0.101)
    assert any("gap of 0.101 s" in n for n in rep.notes)


def test_bad_arguments() -> None:
    t = np.arange(10) * 1e-3
    d = sr.Demonstration(t, np.zeros((10, 3)), np.zeros((10, 3)))
    with pytest.raises(sr.DataError, match="force_on") as e:
        sr.preprocess(d, force_on="sensor")  # type: ignore[arg-type]
    assert e.value.field == "force_on"
    for bad in (0.0, -5.0, float("nan")):
        with pytest.raises(sr.DataError, match="rate"):
            sr.preprocess(d, rate=bad)
    with pytest.raises(sr.DataError, match="fewer than 2 samples"):
        sr.preprocess(d, rate=50.0)
    with pytest.raises(sr.DataError, match="at least 2 samples"):
        sr.preprocess(sr.Demonstration(t[:1], np.zeros((1, 3)), np.zeros((1, 3))))
    with pytest.raises(sr.DataError, match="not a Preprocessing record"):
        Preprocessing.from_dict({"rate": 1.0})


def test_report_round_trips_through_json_and_files(rng: np.random.Generator, tmp_path: Path) -> None:
    clean, rep = sr.preprocess(recording(rng, 500.0, 2))
    back = Preprocessing.from_dict(json.loads(json.dumps(rep.to_dict())))
    assert back == rep
    clean.save(tmp_path / "clean.npz")
    assert sr.Demonstration.load(tmp_path / "clean.npz").meta["preprocessing"] == rep.to_dict()


def test_detect_holds() -> None:
    f = np.repeat(np.arange(12.0), 3)[:, None] * np.ones((1, 3))
    knots, run = detect_holds(f)
    assert run == 3.0 and knots.sum() == 12 and knots[::3].all()
    # a constant stretch (20 samples) inside the held stream stays constant
    g = np.concatenate([f[:18], np.full((20, 3), 99.0), f[18:] + 10])
    knots, run = detect_holds(g)
    assert run == 3.0 and knots[18] and knots[37] and not knots[19:37].any()
    # noiseless piecewise-constant data (two long runs) are not a held sensor
    h = np.repeat([[0.0, 0.0, -0.5], [0.0, 0.0, -5.5]], 500, axis=0)
    assert detect_holds(h)[1] == 1.0
    clean, rep = sr.preprocess(sr.Demonstration(np.arange(1000) * 1e-3, np.zeros((1000, 3)), h))
    assert not rep.holds_interpolated and rep.bias == [0.0, 0.0, -0.5]
    np.testing.assert_array_equal(clean.f, h - [0.0, 0.0, -0.5])


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**31),
    rate=st.sampled_from([50.0, 100.0, 250.0, 1000.0]),
    jitter=st.floats(0.0, 0.45),
)
def test_piecewise_linear_signals_are_resampled_exactly(seed: int, rate: float, jitter: float) -> None:
    """Linear interpolation is exact for linear signals, whatever the jitter: p(t) = a + b t."""
    rng = np.random.default_rng(seed)
    n = 200
    t = (np.arange(n) + rng.uniform(-jitter, jitter, n)) / rate
    a, b = rng.standard_normal(3), rng.standard_normal(3)
    d = sr.Demonstration(t, a + np.outer(t, b), np.outer(t, b))
    clean, rep = sr.preprocess(d, remove_bias=False)
    np.testing.assert_allclose(clean.p, a + np.outer(clean.t, b), atol=1e-12)
    np.testing.assert_allclose(clean.f, np.outer(clean.t, b), atol=1e-12)
    # uniform within the 1e-6 relative jitter below which the input is kept as it is
    np.testing.assert_allclose(np.diff(clean.t), 1.0 / rep.rate, rtol=2e-6)
    assert clean.t[0] == t[0] and clean.t[-1] <= t[-1]


@pytest.mark.parametrize("drift", [0.3, 1.0, 2.0])
@pytest.mark.parametrize("seed", [0, 1])
def test_a_drifting_bias_is_removed(seed: int, drift: float) -> None:
    """A strain-gauge sensor warming up: on the analytic wipe (rest, touch, wipe, lift, return, rest),
    the bias moves linearly by ``drift`` N over the recording. The change between the first and the
    last quiet part is removed as a linear drift, and the segmentation finds the true contact
    (segmenting the raw recording, 0.5 N of drift kept the contact on to the end: boundaries
    1.6–2.4 s off, normals 46–62° off)."""
    from segreplay.datasets import synthetic_contact_task
    from segreplay.scoring import segmentation_scores

    demo = synthetic_contact_task(seed=seed)
    ramp = np.outer((demo.t - demo.t[0]) / (demo.t[-1] - demo.t[0]), [0.3, -0.2, 1.0]) * drift
    drifting = sr.Demonstration(demo.t, demo.p, demo.f + ramp + BIAS, truth=demo.truth)
    clean, rep = sr.preprocess(drifting)
    assert rep.bias_drift is not None and rep.bias_drift_interval is not None and rep.bias_interval
    # The drift between the middles of the two quiet parts, against the ramp's own change there.
    mids = [0.5 * sum(rep.bias_interval), 0.5 * sum(rep.bias_drift_interval)]
    want = np.array([0.3, -0.2, 1.0]) * drift * (mids[1] - mids[0]) / (demo.t[-1] - demo.t[0])
    np.testing.assert_allclose(rep.bias_drift, want, atol=0.02)
    assert any("drift" in n for n in rep.notes)
    s = segmentation_scores(sr.segment(clean), clean.truth)
    assert s["contacts_found"] == s["contacts_true"] == 1, s
    assert s["boundary_error_max_s"] <= 0.020 and s["normal_error_deg"] <= 1.0, s
    # Without any drift model (preprocess keeps it, the analysis assumes a constant free-space
    # force), 2 N of drift keeps the contact on: the test can tell (the smaller drifts stay
    # under f_off once the start's bias is removed).
    kept, rep_kept = sr.preprocess(drifting, drift=False)
    assert rep_kept.bias_drift is None
    if drift >= 2.0:
        constant = sr.segment(kept, settings={"free_space": "constant"})
        assert segmentation_scores(constant, kept.truth)["boundary_error_max_s"] > 0.1
        # The analysis's own free-space model measures the drift on the free parts instead.
        own = segmentation_scores(sr.segment(kept), kept.truth)
        assert own["contacts_found"] == 1 and own["boundary_error_max_s"] <= 0.020, own


def test_a_recording_that_ends_pressing_has_no_drift(rng: np.random.Generator) -> None:
    """The last quiet part is a light press (2 N held to the end, under the 10 N contact): far
    from the start's bias compared with the noise, but not free space, so nothing is removed as
    drift — only the start's constant bias."""
    raw = recording(rng, 1000.0, 1)
    t = raw.t
    hold = smoothstep((t - 3.6) / 0.1)[:, None] * np.array([0.0, 0.0, -2.0])
    ends_pressing = sr.Demonstration(t, raw.p, raw.f + hold, truth=raw.truth)
    _, rep = sr.preprocess(ends_pressing)
    assert rep.bias_drift is None
    np.testing.assert_allclose(rep.bias or [], BIAS, atol=0.02)
