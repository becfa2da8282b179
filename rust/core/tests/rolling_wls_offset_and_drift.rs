//! Invariant: rolling WLS loses no accuracy to offsets or to long runs (a 0.5 m
//! offset with 1e-5 m excursions, 10⁶ samples), its diagnostics do not depend on
//! offsets, and unidentifiable windows are reported (rank < k) and NaN, or the
//! ridge solution when a ridge is set — never silently wrong.

use nalgebra::DMatrix;
use segreplay::estimation::rolling_wls::{rolling_wls, WlsDiagnostics};
use segreplay::rng::Rng;

const K_TRUE: [[f64; 3]; 3] = [[2.0e4, 1.5e3, -4.0e2], [8.0e2, 1.2e4, 3.0e2], [-5.0e2, 2.0e2, 3.0e4]];
const C_TRUE: [f64; 3] = [1.5, -2.0, 7.0];

/// φ = [1, p], f = c + K p + noise: (phi, f) row-major, k = 4, m = 3.
fn contact(n: usize, offset: [f64; 3], excursion: f64, noise: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut r = Rng::new(seed);
    let (mut phi, mut f) = (Vec::with_capacity(4 * n), Vec::with_capacity(3 * n));
    for i in 0..n {
        let slow = (i as f64 * 1e-3).sin();
        let p: [f64; 3] = std::array::from_fn(|a| offset[a] + excursion * (r.symmetric() + 0.3 * slow));
        phi.push(1.0);
        phi.extend(p);
        for a in 0..3 {
            f.push(C_TRUE[a] + (0..3).map(|b| K_TRUE[a][b] * p[b]).sum::<f64>() + noise * r.symmetric());
        }
    }
    (phi, f)
}

/// Batch reference on data centred on the window mean (the intercept absorbs
/// the means exactly), by SVD: returns the (k-1)×m slope block.
fn centred_batch(phi: &[f64], y: &[f64], k: usize, m: usize, lo: usize, hi: usize) -> DMatrix<f64> {
    let rows = hi - lo;
    let mean = |v: &[f64], cols: usize, c: usize| (lo..hi).map(|j| v[j * cols + c]).sum::<f64>() / rows as f64;
    let x = DMatrix::from_fn(rows, k - 1, |r, c| phi[(lo + r) * k + c + 1] - mean(phi, k, c + 1));
    let b = DMatrix::from_fn(rows, m, |r, o| y[(lo + r) * m + o] - mean(y, m, o));
    let svd = x.svd(true, true);
    let eps = svd.singular_values.max() * 1e-13;
    svd.solve(&b, eps).unwrap()
}

fn slopes(theta: &[f64], i: usize) -> DMatrix<f64> {
    DMatrix::from_fn(3, 3, |c, o| theta[i * 12 + (c + 1) * 3 + o])
}

fn run(
    phi: &[f64],
    y: &[f64],
    n: usize,
    k: usize,
    w: Option<&[f64]>,
    window: usize,
    ridge: &[f64],
) -> (Vec<f64>, WlsDiagnostics) {
    let mut theta = vec![0.0; n * k * 3];
    let diag = rolling_wls(phi, y, n, k, 3, w, window, ridge, &mut theta).unwrap();
    (theta, diag)
}

#[test]
fn large_offset_tiny_excursion_keeps_its_digits() {
    // A tool resting on a stiff table: 0.5 m offset, 10 µm excursions.
    let (n, window) = (2003, 50);
    let (phi, f) = contact(n, [0.5, 0.3, 0.2], 1e-5, 1e-9, 11);
    let (theta, diag) = run(&phi, &f, n, 4, None, window, &[0.0]);
    let kt = DMatrix::from_fn(3, 3, |c, o| K_TRUE[o][c]); // θ[1 + c][o] = K[o][c]
    for i in 0..n {
        assert_eq!(diag.rank[i], 4);
        let got = slopes(&theta, i);
        assert!(
            (&got - &kt).norm() < 1e-3 * kt.norm(),
            "window {i}: K off by more than 0.1 %"
        );
        let lo = i.saturating_sub(window / 2);
        let hi = (i + window - window / 2).min(n);
        let want = centred_batch(&phi, &f, 4, 3, lo, hi);
        assert!(
            (&got - &want).norm() < 1e-8 * want.norm(),
            "window {i}: differs from the centred batch solve"
        );
        let c0: Vec<f64> = (0..3).map(|o| theta[i * 12 + o]).collect();
        for o in 0..3 {
            assert!((c0[o] - C_TRUE[o]).abs() < 1e-3 * 2e4, "intercept {o}: {}", c0[o]);
        }
    }
}

#[test]
fn a_million_samples_do_not_drift() {
    let (n, window) = (1_000_003, 100);
    let (phi, f) = contact(n, [0.5, -0.4, 0.25], 1e-3, 1e-2, 12);
    let (theta, diag) = run(&phi, &f, n, 4, None, window, &[0.0]);
    let late = (n - 300..n).chain([n / 2, n / 2 + 1, 4 * (n / 4) - 1]);
    for i in late {
        let lo = i.saturating_sub(window / 2);
        let hi = (i + window - window / 2).min(n);
        let want = centred_batch(&phi, &f, 4, 3, lo, hi);
        let got = slopes(&theta, i);
        assert!(
            (&got - &want).norm() < 1e-8 * want.norm(),
            "window {i}: {:e}",
            (&got - &want).norm() / want.norm()
        );
        assert_eq!(diag.rank[i], 4);
    }
}

#[test]
fn long_windows_match_too() {
    // W > 2048 takes the chunked path (buffers that do not grow with W).
    for (n, window) in [(5001, 2101), (2500, 2500), (4100, 2048)] {
        let (phi, f) = contact(n, [0.5, 0.3, 0.2], 1e-4, 1e-3, 17);
        let (theta, diag) = run(&phi, &f, n, 4, None, window, &[0.0]);
        for i in (0..n).step_by(n / 5).chain([n - 1, n / 4, n / 4 + 1, 3 * n / 4 - 1]) {
            let lo = i.saturating_sub(window / 2);
            let hi = (i + window - window / 2).min(n);
            let want = centred_batch(&phi, &f, 4, 3, lo, hi);
            let got = slopes(&theta, i);
            assert!(
                (&got - &want).norm() < 1e-8 * want.norm(),
                "n={n} W={window} window {i}"
            );
            assert_eq!(diag.rank[i], 4);
        }
    }
}

#[test]
fn cond_and_rank_do_not_depend_on_offsets() {
    let (n, window) = (400, 30);
    let (phi, f) = contact(n, [0.0; 3], 1e-2, 1e-3, 13);
    let shifted: Vec<f64> = phi
        .iter()
        .enumerate()
        .map(|(j, &v)| if j % 4 == 0 { v } else { v + 0.7 })
        .collect();
    let (_, a) = run(&phi, &f, n, 4, None, window, &[0.0]);
    let (_, b) = run(&shifted, &f, n, 4, None, window, &[0.0]);
    assert_eq!(a.rank, b.rank);
    for (x, y) in a.cond.iter().zip(&b.cond) {
        assert!((x - y).abs() < 1e-6 * y, "{x} vs {y}");
    }
}

/// A planar arm: p_y stops moving (constant) in the middle of the run.
fn planar(n: usize, stuck: std::ops::Range<usize>) -> (Vec<f64>, Vec<f64>) {
    let (mut phi, f) = contact(n, [0.5, 0.3, 0.2], 1e-2, 1e-3, 14);
    for i in stuck {
        phi[i * 4 + 2] = 0.31;
    }
    (phi, f)
}

#[test]
fn unexcited_direction_is_rank_deficient_and_nan() {
    let (n, window, stuck) = (300, 20, 100..200);
    let (phi, f) = planar(n, stuck.clone());
    let (theta, diag) = run(&phi, &f, n, 4, None, window, &[0.0]);
    for i in 0..n {
        let inside = i >= stuck.start + window / 2 && i + window - window / 2 <= stuck.end;
        if inside {
            assert_eq!((diag.rank[i], diag.cond[i]), (3, f64::INFINITY), "window {i}");
            assert!(theta[i * 12..(i + 1) * 12].iter().all(|v| v.is_nan()));
        } else if i + window < stuck.start || i > stuck.end + window {
            assert_eq!(diag.rank[i], 4);
            assert!(theta[i * 12..(i + 1) * 12].iter().all(|v| v.is_finite()));
        }
    }
}

#[test]
fn unexcited_direction_with_ridge_is_the_ridge_solution() {
    let (n, window, stuck) = (300, 20, 100..200);
    let (phi, f) = planar(n, stuck.clone());
    let ridge = [0.0, 1e-2, 1e-2, 1e-2];
    let (theta, diag) = run(&phi, &f, n, 4, None, window, &ridge);
    for i in stuck.start + window / 2..stuck.end - window / 2 {
        assert_eq!(diag.rank[i], 3);
        // Reference: the augmented least-squares problem on the raw window.
        let lo = i - window / 2;
        let mut x = DMatrix::zeros(window + 4, 4);
        let mut b = DMatrix::zeros(window + 4, 3);
        for r in 0..window {
            for c in 0..4 {
                x[(r, c)] = phi[(lo + r) * 4 + c];
            }
            for o in 0..3 {
                b[(r, o)] = f[(lo + r) * 3 + o];
            }
        }
        for c in 0..4 {
            x[(window + c, c)] = ridge[c].sqrt();
        }
        let want = x.svd(true, true).solve(&b, 1e-13).unwrap();
        let got = DMatrix::from_fn(4, 3, |c, o| theta[i * 12 + c * 3 + o]);
        assert!(
            (&got - &want).norm() < 1e-7 * want.norm(),
            "window {i}: {got} vs {want}"
        );
    }
}

#[test]
fn a_column_zero_everywhere_never_gives_numbers_without_ridge() {
    let n = 120;
    let (mut phi, f) = contact(n, [0.5, 0.3, 0.2], 1e-2, 1e-3, 15);
    (0..n).for_each(|i| phi[i * 4 + 2] = 0.0); // p_y ≡ 0: not an intercept, never excited
    let (theta, diag) = run(&phi, &f, n, 4, None, 16, &[0.0]);
    assert!(diag.rank.iter().all(|&r| r == 3) && theta.iter().all(|v| v.is_nan()));
    let (theta, _) = run(&phi, &f, n, 4, None, 16, &[0.0, 0.0, 1.0, 0.0]);
    assert!(theta.iter().all(|v| v.is_finite()));
    assert!(
        (0..n).all(|i| (0..3).all(|o| theta[i * 12 + 2 * 3 + o] == 0.0)),
        "its coefficient is the ridge's 0"
    );
}

#[test]
fn too_few_weighted_samples_are_nan_even_with_ridge() {
    let (n, window) = (200, 12);
    let (phi, f) = contact(n, [0.5, 0.3, 0.2], 1e-2, 1e-3, 16);
    let mut w = vec![1.0; n];
    w[50..150].iter_mut().for_each(|x| *x = 0.0);
    w[100] = 2.0; // one sample: 1 < k
    for ridge in [0.0, 1.0] {
        let (theta, diag) = run(&phi, &f, n, 4, Some(&w), window, &[ridge]);
        for i in 50 + window / 2..150 - window / 2 {
            assert!(diag.rank[i] <= 1 && diag.cond[i] == f64::INFINITY, "window {i}");
            assert!(theta[i * 12..(i + 1) * 12].iter().all(|v| v.is_nan()));
        }
        assert!(theta[..40 * 12].iter().all(|v| v.is_finite()));
    }
}
