//! Excitation: how far, and along which directions, the tool moved inside
//! each estimation window.
//!
//! A stiffness can only be identified along directions in which the position
//! actually varied by more than its noise. A planar arm never moves in y; a
//! tool resting on a table barely moves along the surface: the window's
//! weighted position covariance says so, and its principal axes (from
//! [`svd3`](crate::linalg::svd3)) give the RMS excursion per direction.

use crate::linalg::svd3_batch;

/// Per-window RMS excursions along the principal directions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Excitation {
    /// RMS displacement (m) along each principal direction, descending; row `i`
    /// is the window of sample `i`.
    pub rms: Vec<[f64; 3]>,
    /// The principal directions as rows (`directions[i][j]` goes with
    /// `rms[i][j]`), unit vectors in the base frame.
    pub directions: Vec<[[f64; 3]; 3]>,
}

/// Rolling weighted covariance of the (N,3) positions `p` over the windows
/// `[i − ⌊W/2⌋, i − ⌊W/2⌋ + W) ∩ [0, N)`, decomposed per window.
///
/// Sums are taken about the global mean and recomputed every `window`
/// samples, so neither a large offset nor a long recording costs accuracy.
/// Inputs are assumed checked (finite, matching lengths, `window ≥ 1`).
pub fn rolling_excitation(p: &[[f64; 3]], weights: Option<&[f64]>, window: usize) -> Excitation {
    let n = p.len();
    if n == 0 {
        return Excitation::default();
    }
    let w = |j: usize| weights.map_or(1.0, |w| w[j]);
    let mean = {
        let mut s = [0.0; 3];
        for q in p {
            for a in 0..3 {
                s[a] += q[a];
            }
        }
        s.map(|x| x / n as f64)
    };
    let d = |j: usize| -> [f64; 3] { std::array::from_fn(|a| p[j][a] - mean[a]) };
    // Running sums over the current window: Σw, Σw·d, Σw·d dᵀ (upper triangle).
    let mut sw = 0.0;
    let mut s1 = [0.0; 3];
    let mut s2 = [0.0; 6];
    let add = |j: usize, sign: f64, sw: &mut f64, s1: &mut [f64; 3], s2: &mut [f64; 6]| {
        let wj = sign * w(j);
        let x = d(j);
        *sw += wj;
        for a in 0..3 {
            s1[a] += wj * x[a];
        }
        let mut e = 0;
        for a in 0..3 {
            for b in a..3 {
                s2[e] += wj * x[a] * x[b];
                e += 1;
            }
        }
    };
    let half = window / 2;
    let bounds = |i: usize| ((i.saturating_sub(half)), (i + window - half).min(n));
    let mut cov = vec![0.0; 9 * n];
    let (mut lo, mut hi) = (0, 0);
    for i in 0..n {
        let (nlo, nhi) = bounds(i);
        if i % window == 0 {
            sw = 0.0;
            s1 = [0.0; 3];
            s2 = [0.0; 6];
            for j in nlo..nhi {
                add(j, 1.0, &mut sw, &mut s1, &mut s2);
            }
        } else {
            for j in lo..nlo {
                add(j, -1.0, &mut sw, &mut s1, &mut s2);
            }
            for j in hi..nhi {
                add(j, 1.0, &mut sw, &mut s1, &mut s2);
            }
        }
        (lo, hi) = (nlo, nhi);
        let c = &mut cov[9 * i..9 * i + 9];
        if sw > 0.0 {
            let m: [f64; 3] = s1.map(|x| x / sw);
            let mut e = 0;
            for a in 0..3 {
                for b in a..3 {
                    // Clamp rounding below zero on the diagonal.
                    let v = s2[e] / sw - m[a] * m[b];
                    let v = if a == b { v.max(0.0) } else { v };
                    c[3 * a + b] = v;
                    c[3 * b + a] = v;
                    e += 1;
                }
            }
        }
    }
    let (mut u, mut s, mut vt) = (vec![0.0; 9 * n], vec![0.0; 3 * n], vec![0.0; 9 * n]);
    // The covariance is finite by construction, so the checked SVD cannot fail.
    if svd3_batch(&cov, &mut u, &mut s, &mut vt).is_err() {
        s.iter_mut().for_each(|x| *x = f64::NAN);
    }
    let rms = (0..n)
        .map(|i| std::array::from_fn(|j| s[3 * i + j].max(0.0).sqrt()))
        .collect();
    // For a symmetric PSD matrix the right singular vectors are its eigenvectors.
    let directions = (0..n)
        .map(|i| std::array::from_fn(|r| std::array::from_fn(|c| vt[9 * i + 3 * r + c])))
        .collect();
    Excitation { rms, directions }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_motion_has_one_excited_direction() {
        // Motion along (1, 1, 0)/√2 with amplitude 1e-3 around a 0.5 m offset.
        let n = 2000;
        let p: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let s = 1e-3 * (i as f64 * 0.05).sin();
                [0.5 + s / 2f64.sqrt(), 0.5 + s / 2f64.sqrt(), 0.25]
            })
            .collect();
        let ex = rolling_excitation(&p, None, 300);
        let mid = n / 2;
        let rms = 1e-3 / 2f64.sqrt(); // RMS of a sine over whole periods, approximately
        assert!((ex.rms[mid][0] - rms).abs() < 0.1 * rms, "{:?}", ex.rms[mid]);
        assert!(ex.rms[mid][1] < 1e-12 && ex.rms[mid][2] < 1e-12);
        let d = ex.directions[mid][0];
        assert!((d[0].abs() - 0.5f64.sqrt()).abs() < 1e-9 && d[2].abs() < 1e-9);
    }

    #[test]
    fn matches_direct_covariance_with_weights_and_edges() {
        let n = 157;
        let p: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let x = i as f64;
                [(x * 0.3).sin(), (x * 0.11).cos() * 2.0, 0.01 * x]
            })
            .collect();
        let w: Vec<f64> = (0..n).map(|i| 1.0 + (i % 3) as f64).collect();
        let window = 20;
        let ex = rolling_excitation(&p, Some(&w), window);
        for i in [0usize, 5, 9, 10, 11, 80, 146, 150, 156] {
            let (lo, hi) = (i.saturating_sub(window / 2), (i + window - window / 2).min(n));
            let sw: f64 = (lo..hi).map(|j| w[j]).sum();
            let m: [f64; 3] = std::array::from_fn(|a| (lo..hi).map(|j| w[j] * p[j][a]).sum::<f64>() / sw);
            let cov = nalgebra::Matrix3::from_fn(|a, b| {
                (lo..hi)
                    .map(|j| w[j] * (p[j][a] - m[a]) * (p[j][b] - m[b]))
                    .sum::<f64>()
                    / sw
            });
            let mut eig: Vec<f64> = cov.symmetric_eigenvalues().iter().map(|x| x.max(0.0).sqrt()).collect();
            eig.sort_by(|a, b| b.partial_cmp(a).unwrap());
            for j in 0..3 {
                assert!(
                    (ex.rms[i][j] - eig[j]).abs() < 1e-9 * eig[0],
                    "window {i}: {:?} vs {eig:?}",
                    ex.rms[i]
                );
            }
        }
    }
}
