"""segreplay.datasets.synthetic_impedance: deterministic, the documented ground truth,
the requested excitation and band, noise only where it is said to be."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay.datasets import SyntheticImpedance, synthetic_impedance

ARRAYS = ("t", "p", "f", "p_true", "v_true", "a_true", "f_true", "K", "B", "M", "c", "f0", "axes")


def _model_force(d: SyntheticImpedance) -> np.ndarray:
    return d.c + d.p_true @ d.K.T + d.v_true @ d.B.T + d.a_true @ d.M.T


def _in_band_fraction(x: np.ndarray, rate: float, lo: float, hi: float) -> float:
    """Share of the (Hann-windowed periodogram) power of ``x`` between ``lo`` and ``hi`` Hz."""
    power = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(len(x)))) ** 2
    freq = np.fft.rfftfreq(len(x), 1.0 / rate)
    return float(power[(freq >= lo) & (freq <= hi)].sum() / power.sum())


def test_deterministic_for_a_seed() -> None:
    kw: dict[str, Any] = {"force_noise": 0.2, "position_noise": 1e-5}
    a, b, c = synthetic_impedance(3, **kw), synthetic_impedance(3, **kw), synthetic_impedance(4, **kw)
    for name in ARRAYS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert not np.array_equal(a.p, c.p) and not np.array_equal(a.K, c.K)


def test_shapes_and_parameters() -> None:
    d = synthetic_impedance(0, duration=2.0, rate=500.0, soft_rms=(1e-3, 2e-3))
    n = 1000
    assert d.t.shape == (n,) and np.allclose(np.diff(d.t), 1 / 500.0)
    for name in ("p", "f", "p_true", "v_true", "a_true", "f_true"):
        assert getattr(d, name).shape == (n, 3), name
    for name in ("K", "B", "M", "axes"):
        assert getattr(d, name).shape == (3, 3), name
    assert d.c.shape == d.f0.shape == d.stiff_direction.shape == d.offset.shape == (3,)
    assert (d.seed, d.duration, d.rate, d.stiff_rms, d.soft_rms) == (0, 2.0, 500.0, 1e-4, (1e-3, 2e-3))
    assert d.band == (5.0, 20.0) and np.array_equal(d.offset, [0.45, 0.0, 0.25])
    assert all(getattr(d, name).dtype == np.float64 for name in ARRAYS)
    with pytest.raises(ValueError):
        d.p[0, 0] = 1.0  # read-only


def test_default_environment() -> None:
    """K = R diag(2e4, 500, 0) Rᵀ + skew part of axial norm 400 N/m; B = M = 0; a bias of a few N."""
    for seed in range(5):
        d = synthetic_impedance(seed)
        sym, skew = (d.K + d.K.T) / 2, (d.K - d.K.T) / 2
        assert np.allclose(np.linalg.eigvalsh(sym), [0.0, 500.0, 2e4], atol=1e-8)
        axial = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
        assert np.linalg.norm(axial) == pytest.approx(400.0)
        assert np.all(d.B == 0) and np.all(d.M == 0)
        assert np.all(np.abs(d.f0) < 20.0)
        assert np.allclose(d.c, d.f0 - d.K @ d.offset)
        # the stiff direction is K's first right singular vector; the frame is right-handed
        v1 = np.linalg.svd(d.K)[2][0]
        assert abs(v1 @ d.stiff_direction) == pytest.approx(1.0, abs=1e-12)
        assert np.allclose(d.axes.T @ d.axes, np.eye(3), atol=1e-12)
        assert np.linalg.det(d.axes) == pytest.approx(1.0)


def test_force_is_the_model_on_the_true_motion_plus_the_noise() -> None:
    """f_true = c + K p_true + B p' + M p'' (rounding: |K p| ~ 1e4 N, so 1e-9 N), and the
    recorded signals differ from the noise-free ones by exactly the noise: the same seed
    with noise 0 gives the same motion and force, and the difference has the stated std."""
    env: dict[str, Any] = {"B": np.diag([50.0, 5.0, 1.0]), "M": 0.5 * np.eye(3)}
    clean = synthetic_impedance(7, **env)
    noisy = synthetic_impedance(7, **env, force_noise=0.2, position_noise=1e-5)
    assert np.abs(clean.f_true - _model_force(clean)).max() <= 1e-9
    assert np.array_equal(clean.f, clean.f_true) and np.array_equal(clean.p, clean.p_true)
    for name in ("p_true", "v_true", "a_true", "f_true", "K", "c"):
        assert np.array_equal(getattr(clean, name), getattr(noisy, name)), name
    df, dp = noisy.f - noisy.f_true, noisy.p - noisy.p_true
    assert np.allclose(df.std(axis=0), 0.2, rtol=0.1) and np.all(np.abs(df.mean(axis=0)) < 0.02)
    assert np.allclose(dp.std(axis=0), 1e-5, rtol=0.1) and np.all(np.abs(dp.mean(axis=0)) < 1e-6)
    # white and independent of each other
    assert abs(np.corrcoef(df[:, 0], dp[:, 0])[0, 1]) < 0.1
    assert abs(np.corrcoef(df[1:, 1], df[:-1, 1])[0, 1]) < 0.1


def test_derivatives_are_exact() -> None:
    """v_true and a_true are the analytic derivatives: central differences agree to their
    own truncation error (ω²h²/6 ≈ 0.3 % at 20 Hz and 1 kHz)."""
    d = synthetic_impedance(1)
    h = 1.0 / d.rate
    v_fd = (d.p_true[2:] - d.p_true[:-2]) / (2 * h)
    a_fd = (d.v_true[2:] - d.v_true[:-2]) / (2 * h)
    assert np.abs(v_fd - d.v_true[1:-1]).max() <= 3e-3 * np.abs(d.v_true).max()
    assert np.abs(a_fd - d.a_true[1:-1]).max() <= 3e-3 * np.abs(d.a_true).max()


@pytest.mark.parametrize("seed", range(5))
def test_excitation_rms_and_band(seed: int) -> None:
    """RMS along the stiff axis is stiff_rms within 10 % (exact by construction), along the
    others soft_rms; > 95 % of the power of each axis lies between 4 and 21 Hz."""
    d = synthetic_impedance(seed)
    x = (d.p_true - d.offset) @ d.axes
    rms = np.sqrt(np.mean(x**2, axis=0))
    assert rms[0] == pytest.approx(d.stiff_rms, rel=0.1)
    assert np.allclose(rms[1:], d.soft_rms, rtol=0.1)
    assert float(np.sqrt(np.mean(((d.p_true - d.offset) @ d.stiff_direction) ** 2))) == pytest.approx(
        1e-4, rel=0.1
    )
    for j in range(3):
        assert _in_band_fraction(x[:, j], d.rate, 4.0, 21.0) > 0.95, j
    # the three axes are independent signals
    corr = np.asarray(np.corrcoef(x.T))
    assert np.abs(corr[np.triu_indices(3, 1)]).max() < 0.3


def test_same_motion_at_another_rate() -> None:
    """The motion is a function of seed and band: sampling it at 100 Hz gives the 1 kHz
    motion at every tenth sample (up to the per-record RMS normalisation)."""
    fast, slow = synthetic_impedance(2, rate=1000.0), synthetic_impedance(2, rate=100.0)
    assert len(slow.t) == 300
    x_fast = (fast.p_true[::10] - fast.offset) @ fast.axes
    x_slow = (slow.p_true - slow.offset) @ slow.axes
    for j in range(3):
        assert abs(np.corrcoef(x_fast[:, j], x_slow[:, j])[0, 1]) > 0.99
    assert _in_band_fraction(x_slow[:, 0], 100.0, 4.0, 21.0) > 0.95


def test_planar_motion_is_exactly_planar() -> None:
    """With axes in the x–z plane plus y and soft_rms (0, …) along y, p_y is exactly constant."""
    th = 0.3
    axes = np.array([[np.cos(th), 0.0, -np.sin(th)], [0.0, 1.0, 0.0], [np.sin(th), 0.0, np.cos(th)]])
    d = synthetic_impedance(0, axes=axes, soft_rms=(0.0, 1e-3))
    assert np.all(d.p_true[:, 1] == d.offset[1])
    assert np.array_equal(d.axes, axes)
    assert np.ptp(d.p_true[:, 0]) > 1e-4 and np.ptp(d.p_true[:, 2]) > 1e-4


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"duration": 0.0}, "duration"),
        ({"rate": -1.0}, "rate"),
        ({"band": (20.0, 5.0)}, "band"),
        ({"rate": 30.0}, "band"),  # 20 Hz is above Nyquist
        ({"stiff_rms": -1e-4}, "stiff_rms"),
        ({"soft_rms": (1e-3, 1e-3, 1e-3)}, "soft_rms"),
        ({"force_noise": float("nan")}, "force_noise"),
        ({"position_noise": -1.0}, "position_noise"),
        ({"K": np.eye(2)}, "K"),
        ({"M": np.full((3, 3), np.inf)}, "M"),
        ({"offset": (0.0, 0.0)}, "offset"),
        ({"axes": np.ones((3, 3))}, "axes"),
    ],
)
def test_bad_parameters(kwargs: dict[str, object], field: str) -> None:
    with pytest.raises(sr.DataError) as e:
        synthetic_impedance(0, **kwargs)  # type: ignore[arg-type]
    assert e.value.field == field
