"""The accuracy benchmark of segreplay.estimate_impedance (the issue's spec), its diagnostics
and its input errors.

Ground truth comes from ``segreplay.datasets.synthetic_impedance``: a tool excited by
independent 5–20 Hz random motion (0.1 mm RMS along the stiff direction, 1 mm along the
others) around a 0.5 m offset, against a linear environment ``f = c + K p + B p' + M p''``
with an anisotropic, slightly non-symmetric K (2e4 / 500 / ~0 N/m). Accuracy is scored
ONLY on windows the estimator flags ``identifiable`` and not ``edge``, pooled over
``SEEDS``; every accuracy test also requires that most windows are scored, so an
estimator cannot pass by declaring everything unidentifiable.

Run ``pytest -s tests/test_estimation.py`` to read the measured figures.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pytest

import segreplay as sr
from segreplay.datasets import SyntheticImpedance, synthetic_impedance

SEEDS = range(5)
WINDOW = 0.3  # s
NOISE: dict[str, Any] = {"force_noise": 0.2, "position_noise": 1e-5}  # N, m
MIN_SCORED = 0.8  # share of the non-edge windows that must be identifiable on well-excited data

Array = np.ndarray


# ----------------------------------------------------------------------------- helpers


def _estimate(d: SyntheticImpedance, model: Any = "K", **kw: Any) -> Any:
    return sr.estimate_impedance(d, window=kw.pop("window", WINDOW), model=model, **kw)


def _scored(est: Any) -> Array:
    """Windows that count: flagged identifiable and not clipped by the ends."""
    return np.asarray(est.identifiable, dtype=bool) & ~np.asarray(est.edge, dtype=bool)  # type: ignore[no-any-return]


def _rel_frob(estimated: Array, truth: Array) -> Array:
    """‖X̂ − X‖_F / ‖X‖_F per window."""
    return np.asarray(np.linalg.norm(estimated - truth, axis=(-2, -1)) / np.linalg.norm(truth))


def _angle_deg(a: Array, b: Array) -> Array:
    """Angle between unit vectors, sign-insensitive (singular vectors have no sign), degrees."""
    cos = np.abs(np.sum(a * b, axis=-1)) / (np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1))
    return np.asarray(np.degrees(np.arccos(np.clip(cos, 0.0, 1.0))))


def _stiffest(k: Array) -> Array:
    """First right singular vector (the stiffest displacement direction) of each 3×3 matrix."""
    return np.linalg.svd(k)[2][..., 0, :]


def _rotation(rng: np.random.Generator) -> Array:
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def _environment(seed: int) -> tuple[Array, Array]:
    """K = R diag(2e4, 500, 0) Rᵀ + a 400 N/m skew part and B = R diag(50, 5, 0) Rᵀ N·s/m, R random."""
    rng = np.random.default_rng(1000 + seed)
    rot = _rotation(rng)
    s = rng.standard_normal(3)
    s *= 400.0 / np.linalg.norm(s)
    skew = np.array([[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]])
    k = rot @ np.diag([2e4, 500.0, 0.0]) @ rot.T + skew
    b = rot @ np.diag([50.0, 5.0, 0.0]) @ rot.T
    return k, b


def _pooled(
    make: Callable[[int], SyntheticImpedance], model: str, metric: Callable[[Any, SyntheticImpedance], Array]
) -> tuple[Array, float]:
    """``metric`` on the scored windows of every seed, concatenated, and the scored share
    of the non-edge windows."""
    values, scored, interior = [], 0, 0
    for seed in SEEDS:
        d = make(seed)
        est = _estimate(d, model)
        mask = _scored(est)
        values.append(metric(est, d)[mask])
        scored += int(mask.sum())
        interior += int((~np.asarray(est.edge)).sum())
    return np.concatenate(values), scored / max(interior, 1)


def _summary(name: str, x: Array) -> str:
    return f"{name}: median {np.median(x):.3g}, p95 {np.percentile(x, 95):.3g}, max {np.max(x):.3g}"


def _reference_fit(
    p: Array, f: Array, window: int, extra: Sequence[Array] = (), at: Array | None = None
) -> tuple[Array, Array]:
    """Independent reference: per-window LAPACK least squares (``np.linalg.lstsq``) of
    ``f ≈ c + K p + Σ_q X_q x_q`` over ``[i − ⌊W/2⌋, i − ⌊W/2⌋ + W) ∩ [0, N)`` (DESIGN.md),
    every column centred on its window mean (the offset would otherwise cost digits).

    Returns ``c (n, 3)`` and ``mats (n, 1 + len(extra), 3, 3)`` (``mats[:, 0]`` is K) for
    the windows ``at`` (default: all).
    """
    n = len(p)
    idx = np.arange(n) if at is None else np.asarray(at)
    regs = [p, *extra]
    q = len(regs)
    c_out = np.full((len(idx), 3), np.nan)
    m_out = np.full((len(idx), q, 3, 3), np.nan)
    for row, i in enumerate(idx):
        lo, hi = max(i - window // 2, 0), min(i - window // 2 + window, n)
        x = np.hstack([r[lo:hi] for r in regs])
        y = f[lo:hi]
        xm, ym = x.mean(axis=0), y.mean(axis=0)
        theta, _, rank, _ = np.linalg.lstsq(x - xm, y - ym, rcond=None)
        if rank < 3 * q:
            continue
        mats = theta.T.reshape(3, q, 3).transpose(1, 0, 2)  # mats[q][a, b] = ∂f_a / ∂x_{q,b}
        m_out[row] = mats
        c_out[row] = ym - np.einsum("qab,qb->a", mats, xm.reshape(q, 3))
    return c_out, m_out


def _default(seed: int, **kw: Any) -> SyntheticImpedance:
    return synthetic_impedance(seed, **kw)


# ----------------------------------------------------------------------------- contract


def test_result_shapes_and_nan_convention() -> None:
    """Shapes of every field; B and M are NaN where the model does not fit them; a
    SyntheticImpedance and the same arrays as t=, p=, f= give the same estimate."""
    d = synthetic_impedance(0, **NOISE)
    n = len(d.t)
    est = sr.estimate_impedance(d, window=WINDOW, model="K")
    same = sr.estimate_impedance(t=d.t, p=d.p, f=d.f, window=WINDOW, model="K")
    assert np.array_equal(est.t, d.t)
    assert est.c.shape == (n, 3) and est.K.shape == est.B.shape == est.M.shape == (n, 3, 3)
    for name in ("identifiable", "cond", "rank", "edge"):
        assert np.shape(getattr(est, name)) == (n,), name
    assert est.identifiable.dtype == bool and est.edge.dtype == bool
    assert est.excitation.shape == (n, 3) and est.noise_std.shape == (3,)
    assert np.all(np.isnan(est.B)) and np.all(np.isnan(est.M))
    for name in ("c", "K", "identifiable", "cond", "rank", "edge", "excitation", "noise_std"):
        assert np.array_equal(getattr(est, name), getattr(same, name), equal_nan=True), name

    kb = sr.estimate_impedance(d, window=WINDOW, model="KB")
    ok = _scored(kb)
    assert ok.any() and np.all(np.isfinite(kb.B[ok])) and np.all(np.isnan(kb.M))
    kbm = sr.estimate_impedance(d, window=WINDOW, model="KBM")
    ok = _scored(kbm)
    assert ok.any() and np.all(np.isfinite(kbm.B[ok])) and np.all(np.isfinite(kbm.M[ok]))


def test_edge_windows() -> None:
    """A W-sample window is clipped for the first ⌊W/2⌋ and last W − ⌊W/2⌋ − 1 samples:
    W − 1 edge windows in all (±2 for the seconds→samples rounding), at both ends only."""
    d = synthetic_impedance(0)
    est = _estimate(d)
    w = round(WINDOW * d.rate)
    edge = np.asarray(est.edge)
    assert abs(int(edge.sum()) - (w - 1)) <= 2
    assert edge[0] and edge[-1] and not edge[w // 2 + 2 : len(edge) - w // 2 - 2].any()


# ----------------------------------------------------------------------------- accuracy, model K


def test_k_noise_free() -> None:
    """Benchmark: model "K", noise-free default environment, 0.3 s windows, 5 seeds.
    Asserts median ‖K̂ − K‖_F/‖K‖_F ≤ 2 % and the stiffest direction (first right singular
    vector of K̂) within 1° of the truth's in EVERY scored window; ≥ 80 % of the non-edge
    windows scored."""
    err, share = _pooled(_default, "K", lambda est, d: _rel_frob(est.K, d.K))
    ang, _ = _pooled(_default, "K", lambda est, d: _angle_deg(_stiffest(est.K), _stiffest(d.K)))
    print(f"\nK noise-free: scored {share:.1%}; {_summary('rel err', err)}; {_summary('angle deg', ang)}")
    assert share >= MIN_SCORED
    assert np.median(err) <= 0.02
    assert np.max(ang) <= 1.0


def test_k_noisy() -> None:
    """Benchmark: model "K", force noise σ = 0.2 N and position noise σ = 1e-5 m (errors in
    variables), 0.3 s windows, 5 seeds. Asserts median relative Frobenius error ≤ 5 %, its
    95th percentile ≤ 10 %, and the stiffest-direction error: median ≤ 1° and 95th
    percentile ≤ 1° as well; ≥ 80 % of the non-edge windows scored."""

    def make(seed: int) -> SyntheticImpedance:
        return synthetic_impedance(seed, **NOISE)

    err, share = _pooled(make, "K", lambda est, d: _rel_frob(est.K, d.K))
    ang, _ = _pooled(make, "K", lambda est, d: _angle_deg(_stiffest(est.K), _stiffest(d.K)))
    print(f"\nK noisy: scored {share:.1%}; {_summary('rel err', err)}; {_summary('angle deg', ang)}")
    assert share >= MIN_SCORED
    assert np.median(err) <= 0.05
    assert np.percentile(err, 95) <= 0.10
    assert np.median(ang) <= 1.0
    assert np.percentile(ang, 95) <= 1.0


def test_k_at_100_hz() -> None:
    """Benchmark: a 100 Hz recording (3 s, 300 samples) with the same 0.3 s window (30
    samples): model "K" noise-free within 5 % (median), ≥ 80 % of the non-edge windows
    scored. Windows are in seconds, so nothing else changes. The motion is band-limited to
    1–5 Hz here: at 100 Hz, 5–20 Hz motion reaches 0.4 of the Nyquist frequency and cannot be
    told from white position noise, so the estimated noise (an upper bound) would flag the
    windows; that case is covered below with the sensor noise given."""

    def make(seed: int) -> SyntheticImpedance:
        return synthetic_impedance(seed, rate=100.0, band=(1.0, 5.0))

    err, share = _pooled(make, "K", lambda est, d: _rel_frob(est.K, d.K))
    print(f"\nK at 100 Hz: scored {share:.1%}; {_summary('rel err', err)}")
    assert share >= MIN_SCORED
    assert np.median(err) <= 0.05


def test_k_at_100_hz_fast_motion_with_known_noise() -> None:
    """5–20 Hz motion at 100 Hz: the estimate is exact, and with the sensor's noise given
    (here 0) the windows are flagged identifiable; with the noise estimated they are not
    (conservatively), never the other way round."""
    for seed in SEEDS[:2]:
        d = synthetic_impedance(seed, rate=100.0)
        known = sr.estimate_impedance(d, window=0.3, model="K", position_noise=0.0)
        mask = known.identifiable & ~known.edge
        assert mask.mean() >= MIN_SCORED * (~known.edge).mean()
        assert np.median(_rel_frob(known.K, d.K)[mask]) <= 1e-6
        guessed = sr.estimate_impedance(d, window=0.3, model="K")
        assert guessed.noise_std.max() >= 1e-5  # the motion leaks into the estimate: an upper bound
        np.testing.assert_allclose(guessed.K[mask], known.K[mask], rtol=1e-9, atol=1e-6)


def test_errors_in_variables_bias() -> None:
    """Benchmark: bias of the stiffness along the stiff direction v, k̂ = vᵀK̂v / vᵀKv, from
    position noise σ_p = 1e-5 m against σ_p = 0, at 0.1 mm RMS stiff excitation (the same
    seeds, so the same motion: a paired comparison), no force noise, model "K". The bias is
    the median over the windows scored in both runs of k̂(σ_p)/k̂(0) − 1, pooled over 5
    seeds. Asserts |bias| ≤ 3 %.

    Ordinary least squares on the raw recording attenuates the slope by
    σ_x²/(σ_x² + σ_p²) ≈ 1/(1 + 0.01), about −1 %, more in windows that moved less.
    Measured with the independent raw-sample ``_reference_fit`` (every 10th interior
    window, 5 seeds; printed by this test): median −1.18 %, mean −1.31 %.
    estimate_impedance: not measured yet (its compiled core was not built when this
    was written); ``pytest -s`` prints it.
    """
    v_bias, ref_bias = [], []
    interior = 0
    for seed in SEEDS:
        clean = synthetic_impedance(seed)
        noisy = synthetic_impedance(seed, position_noise=1e-5)
        v = clean.stiff_direction
        truth = v @ clean.K @ v
        e0, e1 = _estimate(clean), _estimate(noisy)
        both = _scored(e0) & _scored(e1)
        interior += int((~np.asarray(e0.edge)).sum())
        k0 = np.einsum("a,nab,b->n", v, e0.K, v) / truth
        k1 = np.einsum("a,nab,b->n", v, e1.K, v) / truth
        v_bias.append((k1 / k0 - 1.0)[both])
        # the raw per-window lstsq, for comparison (every 10th interior window)
        w = round(WINDOW * clean.rate)
        at = np.arange(w, len(clean.t) - w, 10)
        r0 = _reference_fit(clean.p, clean.f, w, at=at)[1][:, 0]
        r1 = _reference_fit(noisy.p, noisy.f, w, at=at)[1][:, 0]
        ref_bias.append(np.einsum("a,nab,b->n", v, r1, v) / np.einsum("a,nab,b->n", v, r0, v) - 1.0)
    bias, ref = np.concatenate(v_bias), np.concatenate(ref_bias)
    print(
        f"\nEIV stiff-axis bias, sigma_p = 1e-5 m at 0.1 mm RMS: estimate_impedance median "
        f"{np.median(bias):+.2%} (mean {np.mean(bias):+.2%}, n = {len(bias)}); raw lstsq reference median "
        f"{np.median(ref):+.2%}"
        f" (mean {np.mean(ref):+.2%})"
    )
    assert len(bias) >= MIN_SCORED * interior
    assert abs(np.median(bias)) <= 0.03


# ----------------------------------------------------------------------------- damping and mass


def test_kb_recovers_damping() -> None:
    """Benchmark: environment with damping B = R diag(50, 5, 0) Rᵀ N·s/m, no mass, model
    "KB". Noise-free: median K error ≤ 5 % and median ‖B̂ − B‖_F/‖B‖_F ≤ 10 %. With the
    default noise: K ≤ 10 %, B ≤ 15 % (medians). Model "K" on the same data is printed
    for contrast."""
    lines = []
    for noise in ({}, NOISE):
        ek, eb, ek_k = [], [], []
        scored = interior = 0
        for seed in SEEDS:
            k, b = _environment(seed)
            d = synthetic_impedance(seed, K=k, B=b, **noise)
            est = _estimate(d, "KB")
            m = _scored(est)
            ek.append(_rel_frob(est.K[m], k))
            eb.append(_rel_frob(est.B[m], b))
            scored += int(m.sum())
            interior += int((~np.asarray(est.edge)).sum())
            only_k = _estimate(d, "K")
            ek_k.append(_rel_frob(only_k.K[_scored(only_k)], k))
        errs = {name: np.concatenate(x) for name, x in (("K", ek), ("B", eb), ("K|model K", ek_k))}
        label = "noise-free" if not noise else "noisy"
        lines.append((label, scored / interior, errs))
        print(f"\nKB {label}: scored {scored / interior:.1%}")
        for name, x in errs.items():
            print(f"  {_summary(name + ' rel err', x)}")
    (_, share0, clean), (_, share1, noisy) = lines
    assert share0 >= MIN_SCORED and share1 >= MIN_SCORED
    assert np.median(clean["K"]) <= 0.05 and np.median(clean["B"]) <= 0.10
    assert np.median(noisy["K"]) <= 0.10 and np.median(noisy["B"]) <= 0.15


def test_kbm_recovers_mass() -> None:
    """Benchmark: environment with damping B = R diag(50, 5, 0) Rᵀ N·s/m and mass
    M = 0.5 kg·I, model "KBM", default derivative filter. Noise-free: median K error ≤ 5 %,
    B ≤ 20 %, M ≤ 10 %, and KBM's K beats the models that ignore the mass ("K", "KB") on
    the same data; with the default noise, K ≤ 10 % (B and M printed only: position noise
    differentiated twice biases M, and how far is the derivative filter's trade-off).

    On exact data the only error left is the derivative filter's: the model holds
    between the smoothed signals for K, but a Savitzky–Golay second derivative is not
    the smoothed second derivative (a 21 ms cubic filter's p'' gain is 0.89 at 20 Hz).
    """
    results: dict[str, dict[str, list[Array]]] = {}
    m_true = 0.5 * np.eye(3)
    for noise_name, noise in (("noise-free", {}), ("noisy", NOISE)):
        for seed in SEEDS:
            k, b = _environment(seed)
            d = synthetic_impedance(seed, K=k, B=b, M=m_true, **noise)
            for model in ("K", "KB", "KBM"):
                est = _estimate(d, model)
                m = _scored(est)
                r = results.setdefault(f"{model} {noise_name}", {})
                r.setdefault("K", []).append(_rel_frob(est.K[m], k))
                if model != "K":
                    r.setdefault("B", []).append(_rel_frob(est.B[m], b))
                if model == "KBM":
                    r.setdefault("M", []).append(_rel_frob(est.M[m], m_true))
    med: dict[str, dict[str, float]] = {}
    print()
    for key, r in results.items():
        med[key] = {}
        for name, xs in r.items():
            x = np.concatenate(xs)
            med[key][name] = float(np.median(x)) if len(x) else np.inf
            print(f"  {key}: {_summary(name + ' rel err', x)} (n = {len(x)})")
    clean = med["KBM noise-free"]
    assert clean["K"] <= 0.05 and clean["B"] <= 0.20 and clean["M"] <= 0.10
    assert clean["K"] < med["KB noise-free"]["K"] and clean["K"] < med["K noise-free"]["K"]
    assert med["KBM noisy"]["K"] <= 0.10


# ----------------------------------------------------------------------------- numerics and diagnostics


def test_matches_lapack_lstsq_on_exact_data() -> None:
    """Cross-check against the independent per-window ``np.linalg.lstsq`` reference on a
    long (20 s) noise-free record with a large offset (0.45, −0.3, 0.8) m: every scored
    window's K and c agree with it, and with the truth, within 1e-6 relative.

    Why noise-free: the estimator smooths p and f with a Savitzky–Golay filter before
    regressing (and may, by design, fit in the excited subspace only), so on noisy data it
    legitimately differs from a raw-sample lstsq at the noise level. On exact data
    ``f = c + K p`` any linear filter applied to both sides keeps the relation exact, so
    both must return the truth to rounding: a failure here is numerics (offset not
    centred, sliding sums drifting over 20 000 samples), not a modelling choice.
    """
    d = synthetic_impedance(11, duration=20.0, offset=(0.45, -0.3, 0.8))
    est = _estimate(d)
    w = round(WINDOW * d.rate)
    at = np.arange(0, len(d.t), 97)
    at = at[_scored(est)[at]]
    assert len(at) >= 0.8 * len(np.arange(0, len(d.t), 97)) - 4
    c_ref, m_ref = _reference_fit(d.p, d.f, w, at=at)
    k_ref = m_ref[:, 0]
    scale_c = np.linalg.norm(d.K) * np.linalg.norm(d.offset)
    err_ref = _rel_frob(est.K[at], k_ref)
    print(
        f"\nvs lstsq (exact data, 20 s): max K rel diff {err_ref.max():.2e}, "
        f"reference vs truth {_rel_frob(k_ref, d.K).max():.2e}"
    )
    assert err_ref.max() <= 1e-6
    assert _rel_frob(k_ref, d.K).max() <= 1e-6
    assert np.abs(est.c[at] - c_ref).max() <= 1e-6 * scale_c
    assert np.abs(est.c[at] - d.c).max() <= 1e-6 * scale_c


def test_excitation_and_noise_diagnostics() -> None:
    """``excitation`` is the RMS displacement along the window's principal directions
    (descending): it matches the square roots of the eigenvalues of the window covariance
    of the true motion within 5 % (the estimator may compute it on smoothed p). On
    noise-free data the window's least excitation sits near the 0.1 mm stiff RMS.
    ``noise_std`` recovers σ_p = 1e-5 m per axis within 30 %, and is smaller on
    noise-free data."""
    clean = synthetic_impedance(5)
    noisy = synthetic_impedance(5, position_noise=1e-5)
    e0, e1 = _estimate(clean), _estimate(noisy)
    w = round(WINDOW * clean.rate)
    at = np.arange(w, len(clean.t) - w, 50)
    ref = np.empty((len(at), 3))
    for row, i in enumerate(at):
        seg = clean.p_true[i - w // 2 : i - w // 2 + w]
        ref[row] = np.sqrt(np.clip(np.linalg.eigvalsh(np.cov(seg.T, bias=True))[::-1], 0, None))
    exc = np.asarray(e0.excitation)
    assert np.all(np.diff(exc, axis=1) <= 1e-15)
    rel = np.abs(exc[at] - ref) / ref
    print(f"\nexcitation vs window covariance: max rel diff {rel.max():.2e}")
    print(f"noise_std: noise-free {e0.noise_std}, sigma_p = 1e-5 -> {e1.noise_std}")
    assert rel.max() <= 0.05
    assert np.allclose(e1.noise_std, 1e-5, rtol=0.3)
    assert np.all(e0.noise_std < e1.noise_std)


@pytest.mark.parametrize("noise", [{}, NOISE], ids=["noise-free", "noisy"])
def test_planar_motion_is_not_silently_wrong(noise: dict[str, Any]) -> None:
    """A planar case: the motion and the environment lie in the x–z plane and p_y is
    exactly constant (0.1 m), as on a planar arm; with noise, p_y moves by the position
    noise only. The y stiffness cannot be known. Asserts:

    - no window reports a confident K_yy: finite, flagged identifiable, and with a
      least excitation above the estimator's own noise level, tol = max(1 nm,
      2 max(noise_std));
    - identifiable is all False, or the y direction is reported unexcited (every
      window's least excitation ≤ tol);
    - the noise level that judgement rests on is honest: with σ_p = 1e-5 m,
      noise_std is within [0.5, 2] σ_p on y and ≤ 2 σ_p on every axis (a fit of
      K_yy to pure position noise, with noise_std 0, must not pass);
    - where windows are identifiable, the x–z block of K is right (median ≤ 2 %
      noise-free, ≤ 5 % noisy): what can be known is still estimated.
    """
    th = 0.4
    axes = np.array([[np.cos(th), 0.0, -np.sin(th)], [0.0, 1.0, 0.0], [np.sin(th), 0.0, np.cos(th)]])
    k = 2e4 * np.outer(axes[:, 0], axes[:, 0]) + 500.0 * np.outer(axes[:, 2], axes[:, 2])
    k[0, 2] += 300.0  # a non-symmetric (friction-like) part, still in the plane
    d = synthetic_impedance(3, K=k, axes=axes, soft_rms=(0.0, 1e-3), offset=(0.45, 0.1, 0.25), **noise)
    assert np.all(d.p_true[:, 1] == 0.1)
    est = _estimate(d)
    noise_std = np.asarray(est.noise_std)
    tol = max(1e-9, 2 * float(noise_std.max()))
    ident = np.asarray(est.identifiable, dtype=bool)
    least = np.asarray(est.excitation)[:, 2]
    confident_yy = ident & np.isfinite(est.K[:, 1, 1]) & (least > tol)
    scored = _scored(est)
    xz = np.ix_([0, 2], [0, 2])
    err = _rel_frob(est.K[scored][:, [0, 2]][:, :, [0, 2]], k[xz]) if scored.any() else np.array([0.0])
    print(
        f"\nplanar {'noisy' if noise else 'noise-free'}: identifiable {ident.mean():.1%}, "
        f"least excitation max {least.max():.2e} m (tol {tol:.1e}), "
        f"K_yy finite in {np.isfinite(est.K[:, 1, 1]).mean():.1%}, "
        f"x-z block {_summary('rel err', err)}"
    )
    if noise:
        sigma = d.position_noise
        assert 0.5 * sigma <= noise_std[1] <= 2 * sigma and np.all(noise_std <= 2 * sigma), noise_std
    assert not confident_yy.any(), f"{confident_yy.sum()} windows report a confident K_yy"
    assert (not ident.any()) or np.all(least <= tol)
    assert np.median(err) <= (0.05 if noise else 0.02)


# ----------------------------------------------------------------------------- input errors


def _arrays(n: int = 1000) -> tuple[Array, Array, Array]:
    d = synthetic_impedance(0, duration=n / 1000.0)
    return d.t.copy(), d.p.copy(), d.f.copy()


def _raises(field: str, index: int | None = None, **kw: Any) -> sr.DataError:
    with pytest.raises(sr.DataError) as info:
        sr.estimate_impedance(**kw)
    err = info.value
    assert isinstance(err, ValueError) and isinstance(err, sr.SegreplayError)
    assert err.field == field, (err.field, str(err))
    if index is not None:
        assert err.index == index, (err.index, str(err))
    return err


@pytest.mark.parametrize(("field", "row"), [("t", 10), ("p", 123), ("f", 57)])
def test_nan_names_field_and_index(field: str, row: int) -> None:
    t, p, f = _arrays()
    arrays: dict[str, Any] = {"t": t, "p": p, "f": f}
    if field == "t":
        arrays["t"][row] = np.nan
    else:
        arrays[field][row, 1] = np.nan
    _raises(field, row, **arrays, window=WINDOW)


@pytest.mark.parametrize(
    ("field", "shape"),
    [("p", (1000, 2)), ("f", (999, 3)), ("p", (1000,)), ("t", (1000, 1)), ("f", (1000, 3, 1))],
)
def test_wrong_shape_names_field(field: str, shape: tuple[int, ...]) -> None:
    t, p, f = _arrays()
    arrays: dict[str, Any] = {"t": t, "p": p, "f": f}
    arrays[field] = np.zeros(shape)
    _raises(field, **arrays, window=WINDOW)


@pytest.mark.parametrize("kind", ["repeat", "backwards"])
def test_non_increasing_time_names_first_bad_index(kind: str) -> None:
    """The index is that of the first sample not later than its predecessor (t[i] ≤ t[i−1])."""
    t, p, f = _arrays()
    if kind == "repeat":
        t[200] = t[199]
    else:
        t[500:] -= 0.01  # t[500] jumps back by 10 samples
    _raises("t", 200 if kind == "repeat" else 500, t=t, p=p, f=f, window=WINDOW)


def test_non_uniform_time_says_resample() -> None:
    t, p, f = _arrays()
    t[600:] += 0.5e-3  # one step of 1.5 dt
    err = _raises("t", t=t, p=p, f=f, window=WINDOW)
    assert "resampl" in str(err).lower()


@pytest.mark.parametrize(
    ("model", "window"),
    [("K", 0.002), ("KB", 0.004), ("KBM", 0.005), ("K", 10.0), ("K", 0.0), ("K", -0.3), ("K", float("nan"))],
)
def test_bad_window(model: str, window: float) -> None:
    """Shorter than the model's regressor count (4, 7, 10 samples at 1 kHz), longer than
    the 1 s of data, or not a positive duration."""
    t, p, f = _arrays()
    _raises("window", t=t, p=p, f=f, window=window, model=model)


@pytest.mark.parametrize("model", ["KM", "k", "", "KBMX"])
def test_unknown_model(model: str) -> None:
    t, p, f = _arrays()
    _raises("model", t=t, p=p, f=f, window=WINDOW, model=model)
