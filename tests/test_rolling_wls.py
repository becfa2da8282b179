"""segreplay.rolling_wls against LAPACK: every window (edges included) equals
``numpy.linalg.lstsq`` of the same weighted window, the ridge as extra rows;
the diagnostics flag rank-deficient windows; bad input is a one-line DataError."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import segreplay as sr


def lstsq_window(
    phi: np.ndarray, y: np.ndarray, window: int, w: np.ndarray | None, ridge: np.ndarray, i: int
) -> np.ndarray:
    """min Σ w‖y − θᵀφ‖² + Σ ρ_c θ_c² over the window of sample i, by LAPACK (gelsd)."""
    n, k = phi.shape
    lo, hi = max(0, i - window // 2), min(n, i - window // 2 + window)
    sw = np.sqrt(np.ones(hi - lo) if w is None else w[lo:hi])[:, None]
    a = np.vstack([sw * phi[lo:hi], np.diag(np.sqrt(np.broadcast_to(ridge, (k,))))])
    b = np.vstack([sw * y[lo:hi], np.zeros((k, y.shape[1]))])
    return np.linalg.lstsq(a, b, rcond=None)[0]


def data(seed: int, n: int, k: int, m: int, offset: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    phi = np.hstack([np.ones((n, 1)), offset + rng.standard_normal((n, k - 1))])
    y = phi @ rng.uniform(-3, 3, (k, m)) + 0.1 * rng.standard_normal((n, m))
    return phi, y, rng.uniform(0.05, 2.0, n)


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


@pytest.mark.parametrize("ridge", [0.0, 1e-9, 0.3, "per-column"])
@pytest.mark.parametrize("weighted", [False, True])
def test_every_window_equals_lapack_lstsq(ridge: float | str, weighted: bool) -> None:
    n, k, m, window = 157, 10, 3, 40  # N not a multiple of the 4 SIMD lanes
    phi, y, w = data(1, n, k, m)
    r = np.linspace(0.0, 0.5, k) if ridge == "per-column" else np.array([ridge])
    weights = w if weighted else None
    theta = sr.rolling_wls(phi, y, window, weights=weights, ridge=r)
    theta_d, diag = sr.rolling_wls_diagnostics(phi, y, window, weights=weights, ridge=r)
    assert theta.shape == (n, k, m)
    assert np.array_equal(theta, theta_d, equal_nan=True)  # θ does not depend on the diagnostics
    for i in range(n):
        assert rel(theta[i], lstsq_window(phi, y, window, weights, r, i)) < 1e-8, i
    assert (diag.rank == k).all() and np.isfinite(diag.cond).all()
    lo, hi = window // 2, n - (window - window // 2) + 1
    assert not diag.edge[lo:hi].any() and diag.edge[:lo].all() and diag.edge[hi:].all()
    assert np.array_equal(diag.n_samples, [min(n, i - lo + window) - max(0, i - lo) for i in range(n)])


def test_large_offset_and_tiny_excursions_keep_the_stiffness() -> None:
    # c + K p with p = 0.5 m + 1e-5 m excursions: the intercept is handled about
    # a local reference, so the normal equations do not square the offset away.
    rng = np.random.default_rng(2)
    n, window = 3000, 300
    p = 0.5 + 1e-5 * rng.standard_normal((n, 3))
    k_true = np.array([[2e4, 50.0, 0.0], [-30.0, 500.0, 10.0], [0.0, 5.0, 800.0]])
    f = 3.0 + (p - 0.5) @ k_true.T
    phi = np.hstack([np.ones((n, 1)), p])
    for call in (sr.rolling_wls, lambda *a, **kw: sr.rolling_wls_diagnostics(*a, **kw)[0]):
        theta = call(phi, f, window, ridge=np.array([0.0, 1e-12, 1e-12, 1e-12]))
        k_hat = theta[:, 1:, :].transpose(0, 2, 1)  # K[i, a, b] = ∂f_a/∂p_b
        err = np.linalg.norm(k_hat - k_true, axis=(1, 2)) / np.linalg.norm(k_true)
        assert err.max() < 1e-3, err.max()


def test_rank_deficient_windows_are_flagged_never_silently_wrong() -> None:
    # A planar arm: the y column never moves (constant 0.2, collinear with the intercept).
    n, window = 120, 30
    phi, y, _ = data(3, n, 4, 3)
    phi[:, 2] = 0.2
    theta, diag = sr.rolling_wls_diagnostics(phi, y, window)
    assert (diag.rank == 3).all() and np.isinf(diag.cond).all()
    assert np.isnan(theta).all() and np.isnan(sr.rolling_wls(phi, y, window)).all()
    theta_r, diag_r = sr.rolling_wls_diagnostics(phi, y, window, ridge=0.5)
    assert (diag_r.rank == 3).all()  # the rank is that of the unridged problem
    assert np.array_equal(theta_r, sr.rolling_wls(phi, y, window, ridge=0.5))
    for i in range(0, n, 7):
        assert rel(theta_r[i], lstsq_window(phi, y, window, None, np.array([0.5]), i)) < 1e-8, i


def test_windows_with_fewer_than_k_samples_are_nan() -> None:
    phi, y, w = data(4, 50, 6, 2)
    w[:12] = 0.0  # the first windows hold fewer than 6 samples of positive weight
    theta, diag = sr.rolling_wls_diagnostics(phi, y, 10, weights=w, ridge=0.1)
    positive = np.array([(w[max(0, i - 5) : i + 5] > 0).sum() for i in range(50)])
    assert np.isnan(theta[positive < 6]).all() and np.isfinite(theta[positive >= 6]).all()
    assert (diag.rank[positive < 6] < 6).all()


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    k=st.integers(1, 7),
    m=st.integers(1, 4),
    extra=st.integers(0, 30),
    window_frac=st.floats(0.0, 1.0),
    ridge=st.sampled_from([0.0, 1e-6, 0.5]),
)
def test_property_equals_lapack(
    seed: int, k: int, m: int, extra: int, window_frac: float, ridge: float
) -> None:
    n = k + 3 + extra
    phi, y, w = data(seed, n, k, m, offset=2.0)
    window = k + 3 + int(window_frac * (n - k - 3))
    theta = sr.rolling_wls(phi, y, window, weights=w, ridge=ridge)
    theta_d, diag = sr.rolling_wls_diagnostics(phi, y, window, weights=w, ridge=ridge)
    assert np.array_equal(theta, theta_d, equal_nan=True)
    for i in range(n):
        want = lstsq_window(phi, y, window, w, np.array([ridge]), i)
        if diag.n_samples[i] >= k and (ridge > 0 or diag.rank[i] == k):
            scale = max(1.0, float(diag.cond[i]) if np.isfinite(diag.cond[i]) else 1.0)
            assert rel(theta[i], want) < 1e-8 * scale, (i, diag.cond[i])
        else:
            assert np.isnan(theta[i]).all()


@pytest.mark.parametrize(
    "change, field, index",
    [
        (lambda a: a["phi"].__setitem__((17, 2), np.nan), "phi", 17),
        (lambda a: a["y"].__setitem__((5, 0), np.inf), "y", 5),
        (lambda a: a["weights"].__setitem__(9, -1.0), "weights", 9),
        (lambda a: a.__setitem__("y", a["y"][:-1]), "y", None),
        (lambda a: a.__setitem__("window", 3), "window", None),
        (lambda a: a.__setitem__("window", 41), "window", None),
        (lambda a: a.__setitem__("window", True), "window", None),
        (lambda a: a.__setitem__("ridge", -1.0), "ridge", None),
        (lambda a: a.__setitem__("ridge", np.ones(3)), "ridge", None),
    ],
)
def test_bad_input_is_a_data_error_naming_it(change: object, field: str, index: int | None) -> None:
    phi, y, w = data(5, 40, 4, 2)
    args: dict[str, object] = {"phi": phi, "y": y, "window": 10, "weights": w, "ridge": 0.0}
    change(args)  # type: ignore[operator]
    for call in (sr.rolling_wls, sr.rolling_wls_diagnostics):
        with pytest.raises(sr.DataError) as e:
            call(**args)  # type: ignore[arg-type]
        msg = str(e.value)
        assert "\n" not in msg and msg.startswith(field) and e.value.field == field, msg
        if index is not None:
            assert e.value.index == index and str(index) in msg, msg
