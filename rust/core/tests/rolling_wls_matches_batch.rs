//! Invariant: rolling WLS equals an independent batch least-squares solve
//! (nalgebra SVD of the weighted window, ridge as augmented rows) on every
//! window, edges included; the SIMD and scalar kernels agree; bad input errors.

use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use segreplay::estimation::rolling_wls::{
    rolling_wls, rolling_wls_kernel, rolling_wls_theta_kernel, rolling_wls_with, Kernel, WlsConfig, WlsDiagnostics,
};
use segreplay::rng::Rng;
use segreplay::CoreError;

struct Data {
    phi: Vec<f64>,
    y: Vec<f64>,
    w: Vec<f64>,
    n: usize,
    k: usize,
    m: usize,
}

/// Column 0 is the intercept `kappa` (unless 0); the others random around `offset`.
fn data(seed: u64, n: usize, k: usize, m: usize, kappa: f64, offset: f64) -> Data {
    let mut r = Rng::new(seed);
    let theta: Vec<f64> = (0..k * m).map(|_| r.symmetric() * 3.0).collect();
    let mut phi = vec![0.0; n * k];
    let mut y = vec![0.0; n * m];
    for i in 0..n {
        for c in 0..k {
            phi[i * k + c] = if c == 0 && kappa != 0.0 {
                kappa
            } else {
                offset + r.symmetric()
            };
        }
        for j in 0..m {
            let fit: f64 = (0..k).map(|c| phi[i * k + c] * theta[c * m + j]).sum();
            y[i * m + j] = fit + 0.1 * r.symmetric();
        }
    }
    let w = (0..n).map(|_| 1.05 + r.symmetric()).collect();
    Data { phi, y, w, n, k, m }
}

/// min Σ w‖y − θᵀφ‖² + Σ ρ_c θ_c² over the window of `i`, by SVD of the augmented system.
fn batch(d: &Data, w: Option<&[f64]>, window: usize, ridge: &[f64], i: usize) -> DMatrix<f64> {
    let lo = i.saturating_sub(window / 2);
    let hi = (i + window - window / 2).min(d.n);
    let rows = hi - lo + d.k;
    let mut x = DMatrix::zeros(rows, d.k);
    let mut b = DMatrix::zeros(rows, d.m);
    for (r, j) in (lo..hi).enumerate() {
        let sw = w.map_or(1.0, |w| w[j]).sqrt();
        for c in 0..d.k {
            x[(r, c)] = sw * d.phi[j * d.k + c];
        }
        for o in 0..d.m {
            b[(r, o)] = sw * d.y[j * d.m + o];
        }
    }
    for c in 0..d.k {
        x[(hi - lo + c, c)] = ridge[if ridge.len() == 1 { 0 } else { c }].sqrt();
    }
    let svd = x.svd(true, true);
    let eps = svd.singular_values.max() * 1e-13;
    svd.solve(&b, eps).unwrap()
}

/// 2-norm condition number of the window's weighted (and ridge-augmented)
/// regressor with unit-norm columns: the conditioning that bounds any
/// normal-equations solve (independent of the kernel's own diagnostics).
fn scaled_condition(d: &Data, w: Option<&[f64]>, window: usize, ridge: &[f64], i: usize) -> f64 {
    let lo = i.saturating_sub(window / 2);
    let hi = (i + window - window / 2).min(d.n);
    let mut x = DMatrix::zeros(hi - lo + d.k, d.k);
    for (r, j) in (lo..hi).enumerate() {
        let sw = w.map_or(1.0, |w| w[j]).sqrt();
        for c in 0..d.k {
            x[(r, c)] = sw * d.phi[j * d.k + c];
        }
    }
    for c in 0..d.k {
        x[(hi - lo + c, c)] = ridge[if ridge.len() == 1 { 0 } else { c }].sqrt();
        let norm = x.column(c).norm();
        x.column_mut(c).scale_mut(1.0 / norm);
    }
    let s = x.singular_values();
    s.max() / s.min()
}

/// Error allowed against the batch (SVD) solve: 1e-8 on well-conditioned
/// windows, the design target. The rolling kernel solves the normal equations,
/// whose forward error is `c·κ²·u` (Higham 2002 §20.4; Golub & Van Loan
/// §5.3.7), with κ the [`scaled_condition`] and `c` growing with the rounding
/// of the sums slid since their last recompute (≤ 4W steps): 20 000 cases
/// drawn as the proptest draws them (ridge 0) gave `c` ≤ 12 for κ > 100, so
/// 64 leaves margin. The bound
/// exceeds 1e-8 only for κ > 840 (e.g. `W = k` windows interpolating nearly
/// collinear samples); no normal-equations method, the NumPy prefix-sum
/// reference included, is within 1e-8 of LAPACK there.
fn tolerance(kappa: f64) -> f64 {
    1e-8f64.max(64.0 * kappa * kappa * f64::EPSILON)
}

fn run(d: &Data, w: Option<&[f64]>, window: usize, ridge: &[f64]) -> (Vec<f64>, WlsDiagnostics) {
    let mut theta = vec![0.0; d.n * d.k * d.m];
    let diag = rolling_wls(&d.phi, &d.y, d.n, d.k, d.m, w, window, ridge, &mut theta).unwrap();
    (theta, diag)
}

/// Frobenius relative error of window `i` against the batch solve.
fn rel_err(d: &Data, theta: &[f64], want: &DMatrix<f64>, i: usize) -> f64 {
    let (k, m) = (d.k, d.m);
    let got = &theta[i * k * m..(i + 1) * k * m];
    let mut num = 0.0;
    for c in 0..k {
        for j in 0..m {
            num += (got[c * m + j] - want[(c, j)]).powi(2);
        }
    }
    num.sqrt() / want.norm().max(1e-300)
}

fn assert_matches(d: &Data, w: Option<&[f64]>, window: usize, ridge: &[f64], tol: f64) {
    let (theta, diag) = run(d, w, window, ridge);
    for i in 0..d.n {
        let e = rel_err(d, &theta, &batch(d, w, window, ridge, i), i);
        assert!(e < tol, "window {i}: relative error {e:e}");
        assert_eq!(diag.rank[i], d.k);
        assert!(diag.cond[i].is_finite() && diag.cond[i] >= 1.0);
        let lo = i.saturating_sub(window / 2);
        let ns = (i + window - window / 2).min(d.n) - lo;
        assert_eq!((diag.n_samples[i], diag.edge[i]), (ns, ns < window));
    }
}

#[test]
fn weighted_windows_with_edges_equal_batch() {
    let d = data(1, 203, 5, 3, 1.0, 0.0);
    assert_matches(&d, Some(&d.w), 21, &[0.0], 1e-8);
    assert_matches(&d, None, 20, &[0.0], 1e-8);
}

#[test]
fn no_intercept_and_scaled_intercept() {
    let d = data(2, 97, 4, 2, 0.0, 0.3);
    assert_matches(&d, Some(&d.w), 15, &[0.0], 1e-8);
    let d = data(3, 97, 4, 2, -2.5, 0.3);
    assert_matches(&d, Some(&d.w), 16, &[0.0], 1e-8);
}

#[test]
fn small_inputs_window_equal_to_n() {
    for (n, k, window) in [(1, 1, 1), (3, 2, 3), (6, 3, 6), (9, 3, 5)] {
        let d = data(4 + n as u64, n, k, 2, 1.0, 0.0);
        let (theta, diag) = run(&d, Some(&d.w), window, &[0.0]);
        for i in 0..n {
            if diag.rank[i] == k {
                assert!(rel_err(&d, &theta, &batch(&d, Some(&d.w), window, &[0.0], i), i) < 1e-8);
            } else {
                assert!(diag.n_samples[i] < k && theta[i * k * 2].is_nan());
            }
        }
    }
}

#[test]
fn ridge_per_column_equals_augmented_batch() {
    // Offset columns make the intercept's penalty non-diagonal in local coordinates.
    let d = data(5, 150, 4, 3, 1.0, 2.0);
    assert_matches(&d, Some(&d.w), 25, &[3.0, 0.5, 0.0, 7.0], 1e-8);
    assert_matches(&d, Some(&d.w), 25, &[0.0, 0.5, 0.0, 7.0], 1e-8);
    assert_matches(&d, None, 24, &[2.0], 1e-8);
    let d = data(6, 80, 3, 2, 0.0, 1.0);
    assert_matches(&d, Some(&d.w), 12, &[4.0, 0.0, 1.0], 1e-8);
}

#[test]
fn simd_baseline_and_scalar_kernels_agree() {
    // (k, m) = (4|7|10, 3) run compile-time sizes, the others run-time sizes.
    let cases = [
        (4 * 60 + 3, 31, 0.0, 6, 3),
        (4 * 7 + 1, 9, 0.2, 4, 3),
        (4 * 100 + 2, 100, 0.0, 10, 3),
    ];
    for (n, window, ridge, k, m) in cases
        .into_iter()
        .chain([(4 * 30 + 1, 12, 0.0, 7, 3), (83, 15, 0.5, 3, 2)])
    {
        let d = data(7, n, k, m, 1.0, 0.5);
        let cfg = WlsConfig {
            ridge: vec![ridge],
            ..WlsConfig::new(window)
        };
        let mut out = [vec![0.0; n * k * m], vec![0.0; n * k * m], vec![0.0; n * k * m]];
        let mut diags = vec![];
        for (o, kernel) in out.iter_mut().zip([Kernel::Auto, Kernel::Baseline4, Kernel::Scalar]) {
            diags.push(rolling_wls_kernel(&d.phi, &d.y, n, k, m, Some(&d.w), &cfg, o, kernel).unwrap());
        }
        for v in 1..3 {
            assert_eq!(diags[0].rank, diags[v].rank);
            let close = |a: f64, b: f64, tol: f64| a == b || a.is_nan() && b.is_nan() || (a - b).abs() <= tol * b.abs();
            for (&a, &b) in out[0].iter().zip(&out[v]) {
                assert!(close(a, b, 1e-10) || (a - b).abs() < 1e-12, "{a} vs {b}");
            }
            for (&a, &b) in diags[0].cond.iter().zip(&diags[v].cond) {
                assert!(close(a, b, 1e-8), "cond {a} vs {b}");
            }
        }
    }
}

#[test]
fn theta_without_diagnostics_is_the_same_bits() {
    // With a ridge the θ-only call skips the unridged factorisation; θ must
    // not change: every kernel, with and without an intercept and weights,
    // rank-deficient windows (a second constant column) and edges included.
    let mut deficient = data(12, 4 * 25 + 3, 4, 3, 1.0, 0.5);
    (0..deficient.n).for_each(|i| deficient.phi[i * 4 + 2] = 0.25);
    let cases = [
        (data(13, 4 * 100 + 2, 10, 3, 1.0, 0.5), 100),
        (data(14, 4 * 30 + 1, 7, 3, 0.0, 0.2), 12),
        (data(15, 83, 3, 2, 2.0, 1.0), 15),
        (deficient, 10),
    ];
    for (d, window) in &cases {
        let (n, k, m) = (d.n, d.k, d.m);
        for ridge in [
            vec![0.0],
            vec![1e-9],
            vec![0.5],
            (0..k).map(|c| 0.1 * c as f64).collect(),
        ] {
            let cfg = WlsConfig {
                ridge,
                ..WlsConfig::new(*window)
            };
            for kernel in [Kernel::Auto, Kernel::Baseline4, Kernel::Scalar] {
                for w in [None, Some(&d.w[..])] {
                    let (mut a, mut b) = (vec![0.0; n * k * m], vec![1.0; n * k * m]);
                    rolling_wls_kernel(&d.phi, &d.y, n, k, m, w, &cfg, &mut a, kernel).unwrap();
                    rolling_wls_theta_kernel(&d.phi, &d.y, n, k, m, w, &cfg, &mut b, kernel).unwrap();
                    let same = a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits());
                    assert!(
                        same,
                        "k = {k}, ridge {:?}, {kernel:?}, weights {}",
                        cfg.ridge,
                        w.is_some()
                    );
                    // With a ridge every full window is solved (only an unridged
                    // rank-deficient one, or a short edge window, is NaN).
                    if cfg.ridge.iter().any(|&r| r > 0.0) {
                        let full = &a[window / 2 * k * m..(n - window) * k * m];
                        assert!(full.iter().all(|v| v.is_finite()), "k = {k}, ridge {:?}", cfg.ridge);
                    }
                }
            }
        }
    }
}

/// `d` with its columns rotated right by `by`: the intercept moves to column `by`.
fn rotate(d: &Data, by: usize) -> Data {
    let k = d.k;
    let phi = (0..d.n * k).map(|j| d.phi[j / k * k + (j % k + k - by) % k]).collect();
    Data {
        phi,
        y: d.y.clone(),
        w: d.w.clone(),
        n: d.n,
        k,
        m: d.m,
    }
}

#[test]
fn the_intercept_may_be_any_column() {
    let d = rotate(&data(9, 120, 5, 3, 2.0, 1.5), 2);
    assert!((0..120).all(|i| d.phi[i * 5 + 2] == 2.0));
    assert_matches(&d, Some(&d.w), 17, &[0.0], 1e-8);
    assert_matches(&d, Some(&d.w), 17, &[0.3, 0.1, 2.0, 0.0, 0.7], 1e-8);
    let d = rotate(&data(10, 64, 4, 3, 1.0, 0.2), 3); // k = 4, m = 3: compile-time sizes
    assert_matches(&d, None, 16, &[0.1, 0.0, 0.2, 1.0], 1e-8);
}

#[test]
fn two_constant_columns_are_rank_deficient() {
    let mut d = data(11, 60, 4, 2, 1.0, 0.0);
    (0..60).for_each(|i| d.phi[i * 4 + 3] = 0.25);
    let (theta, diag) = run(&d, None, 10, &[0.0]);
    assert!(diag.rank.iter().all(|&r| r == 3) && theta.iter().all(|v| v.is_nan()));
    let (theta, diag) = run(&d, None, 10, &[0.5]);
    for i in 0..60 {
        assert_eq!((diag.rank[i], diag.cond[i]), (3, f64::INFINITY));
        assert!(
            rel_err(&d, &theta, &batch(&d, None, 10, &[0.5], i), i) < 1e-8,
            "window {i}"
        );
    }
}

#[test]
fn regression_ill_conditioned_exact_windows() {
    // proptest seed 415: W = k = 3, so every window interpolates 3 samples;
    // window 18's are nearly collinear (κ ≈ 7.9e3), and its error (1.0e-8, the
    // same in debug and release, and the same before 59e39ba) is that of any
    // normal-equations solve there: 0.7·κ²·u. Recomputed from scratch it is
    // 1.5e-9; the slides since the block's recompute account for the rest.
    let d = data(415, 31, 3, 2, 1.0, 0.0);
    let (theta, diag) = run(&d, Some(&d.w), 3, &[0.0]);
    let kappa = scaled_condition(&d, Some(&d.w), 3, &[0.0], 18);
    assert!((7e3..9e3).contains(&kappa), "κ = {kappa:e}");
    for i in 1..30 {
        let kappa = scaled_condition(&d, Some(&d.w), 3, &[0.0], i);
        let e = rel_err(&d, &theta, &batch(&d, Some(&d.w), 3, &[0.0], i), i);
        assert!(e < tolerance(kappa), "window {i}: {e:e} (κ = {kappa:e})");
        assert_eq!(diag.rank[i], 3);
    }
}

proptest! {
    // Cases are drawn from a fresh random seed every run (proptest's default);
    // failures found are replayed first from the `.proptest-regressions` file.
    #![proptest_config(ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        ..ProptestConfig::with_cases(48)
    })]
    #[test]
    fn proptest_equals_batch(seed in 0u64..1000, k in 1usize..6, m in 1usize..4, extra in 0usize..40,
                             wfrac in 0.0f64..1.0, ridge in prop_oneof![Just(0.0), 0.01f64..2.0]) {
        let n = k + extra;
        let window = k + ((n - k) as f64 * wfrac) as usize;
        let d = data(seed, n, k, m, 1.0, 0.0);
        let (theta, diag) = run(&d, Some(&d.w), window, &[ridge]);
        for i in 0..n {
            if diag.n_samples[i] < k {
                prop_assert!(diag.rank[i] < k && theta[i * k * m].is_nan());
                continue;
            }
            let e = rel_err(&d, &theta, &batch(&d, Some(&d.w), window, &[ridge], i), i);
            let kappa = scaled_condition(&d, Some(&d.w), window, &[ridge], i);
            prop_assert!(e < tolerance(kappa), "n={} W={} window {}: {:e} (κ = {:e})", n, window, i, e, kappa);
        }
    }
}

fn err(d: &Data, n: usize, w: Option<&[f64]>, cfg: &WlsConfig, out_len: usize) -> CoreError {
    let mut theta = vec![0.0; out_len];
    rolling_wls_with(&d.phi, &d.y, n, d.k, d.m, w, cfg, &mut theta).unwrap_err()
}

fn field(e: &CoreError) -> (&str, Option<usize>) {
    match e {
        CoreError::Data { field, index, .. } => (field, *index),
        CoreError::Shape { field, .. } => (field, None),
        CoreError::Unreachable { .. } => ("unreachable", None),
    }
}

#[test]
fn every_bad_input_is_an_error() {
    let d = data(8, 100, 10, 3, 1.0, 0.0);
    let cfg = WlsConfig::new(20);
    let full = 100 * 30;
    let e = err(&d, 99, None, &cfg, full);
    assert_eq!(e.to_string(), "phi: expected (N,k) = (99,10), got 1000 values");
    let mut t = vec![0.0; full];
    let e = rolling_wls(&d.phi[..990], &d.y, 100, 10, 3, None, 20, &[0.0], &mut t).unwrap_err();
    assert_eq!(e.to_string(), "phi: expected (N,k) = (100,10), got 990 values");
    let e = rolling_wls(&d.phi, &d.y[..299], 100, 10, 3, None, 20, &[0.0], &mut t).unwrap_err();
    assert_eq!(field(&e), ("y", None));
    assert_eq!(field(&err(&d, 100, Some(&d.w[..99]), &cfg, full)), ("weights", None));
    assert_eq!(
        err(&d, 100, None, &cfg, full - 1).to_string(),
        "theta_out: expected (N,k,m) = (100,10,3), got 2999 values"
    );
    for k in [0, 33] {
        let e = rolling_wls(&d.phi, &d.y, 100, k, 3, None, 20, &[0.0], &mut t).unwrap_err();
        assert_eq!(field(&e), ("phi", None), "{e}");
    }
    for m in [0, 17] {
        let e = rolling_wls(&d.phi, &d.y, 100, 10, m, None, 20, &[0.0], &mut t).unwrap_err();
        assert_eq!(field(&e), ("y", None), "{e}");
    }
    for window in [9, 101] {
        let e = err(&d, 100, None, &WlsConfig::new(window), full);
        assert_eq!(
            e.to_string(),
            format!("window: window = {window} must be in [k, N] = [10, 100]")
        );
    }
    let ridged = |r: Vec<f64>| WlsConfig {
        ridge: r,
        ..WlsConfig::new(20)
    };
    assert_eq!(
        err(&d, 100, None, &ridged(vec![0.0; 2]), full).to_string(),
        "ridge: expected 1 or k = 10 values, got 2 values"
    );
    for bad in [-1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(field(&err(&d, 100, None, &ridged(vec![bad]), full)), ("ridge", None));
    }
    for bad in [0.0, 1.0, f64::NAN] {
        let cfg = WlsConfig {
            rank_rtol: bad,
            ..WlsConfig::new(20)
        };
        assert_eq!(field(&err(&d, 100, None, &cfg, full)), ("rank_rtol", None));
    }
    let mut w = d.w.clone();
    w[37] = -0.5;
    assert_eq!(field(&err(&d, 100, Some(&w), &cfg, full)), ("weights", Some(37)));
    w[37] = f64::NAN;
    assert_eq!(field(&err(&d, 100, Some(&w), &cfg, full)), ("weights", Some(37)));
    let mut bad = data(8, 100, 10, 3, 1.0, 0.0);
    bad.phi[42 * 10 + 3] = f64::INFINITY;
    assert_eq!(field(&err(&bad, 100, None, &cfg, full)), ("phi", Some(42)));
    let mut bad = data(8, 100, 10, 3, 1.0, 0.0);
    bad.y[17 * 3 + 2] = f64::NAN;
    assert_eq!(field(&err(&bad, 100, None, &cfg, full)), ("y", Some(17)));
    // n = 0 has no valid window; overflowing shapes are shape errors, not panics.
    let e = rolling_wls(&[], &[], 0, 1, 1, None, 1, &[0.0], &mut []).unwrap_err();
    assert_eq!(field(&e), ("window", None));
    let e = rolling_wls(&[], &[], usize::MAX, 2, 1, None, 1, &[0.0], &mut []).unwrap_err();
    assert_eq!(field(&e), ("phi", None));
}
