//! svd3 regressions: one case per bug found, each named for what broke.
#![allow(clippy::needless_range_loop)] // explicit (row, col) indices read best here

use segreplay::linalg::{svd3, svd3_batch};

/// Found by hypothesis: entries ~1e-162 beside a 1 underflow in the Givens
/// QR (`a² + b² = 0`), the rotation was skipped and R₁₁ stayed negative,
/// giving σ₁ = −1.4e-162.
#[test]
fn underflowing_column_gives_non_negative_sigma() {
    let t = -1.363_923_11e-162;
    let a = [[1.0, t, t], [t, t, t], [t, t, t]];
    let d = svd3(&a);
    assert!(d.s.iter().all(|&s| s >= 0.0), "{:?}", d.s);
    let flat: Vec<f64> = (0..8).flat_map(|_| a.iter().flatten().copied()).collect();
    let (mut u, mut s, mut vt) = (vec![0.0; 72], vec![0.0; 24], vec![0.0; 72]);
    svd3_batch(&flat, &mut u, &mut s, &mut vt).unwrap();
    assert!(s.iter().all(|&x| x >= 0.0), "{s:?}");
}

/// The first Jacobi angle formula lost the sign of γ (`copysign` of 2γ onto
/// sgn(d) instead of multiplying), rotating the wrong way on ~half of all
/// random matrices.
#[test]
fn rotation_sign_follows_the_inner_product() {
    let a = [[0.133, -0.111, 0.755], [0.492, -0.111, 0.046], [0.3, 0.7, -0.2]];
    let d = svd3(&a);
    for r in 0..3 {
        for c in 0..3 {
            let rec: f64 = (0..3).map(|k| d.u[r][k] * d.s[k] * d.vt[k][c]).sum();
            assert!((rec - a[r][c]).abs() < 1e-14, "({r},{c}) {rec} vs {}", a[r][c]);
        }
    }
}

/// Forming AᵀA squared the conditioning: σ = (1, 1e-9, 0) left a 3e-10
/// reconstruction error. One-sided Jacobi on A keeps it at rounding level.
#[test]
fn graded_singular_values_reconstruct() {
    let (c, s) = (0.6f64, 0.8f64);
    // A = R diag(1, 1e-9, 0) Qᵀ with simple rotations R (about z), Q (about x).
    let rz = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
    let qx = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
    let sv = [1.0, 1e-9, 0.0];
    let mut a = [[0.0; 3]; 3];
    for r in 0..3 {
        for col in 0..3 {
            a[r][col] = (0..3).map(|k| rz[r][k] * sv[k] * qx[col][k]).sum();
        }
    }
    let d = svd3(&a);
    assert!((d.s[1] - 1e-9).abs() < 1e-15 * 1.0, "{:?}", d.s);
    for r in 0..3 {
        for col in 0..3 {
            let rec: f64 = (0..3).map(|k| d.u[r][k] * d.s[k] * d.vt[k][col]).sum();
            assert!((rec - a[r][col]).abs() < 1e-15);
        }
    }
}

/// Found by hypothesis: `[[2.2e-16, t, t], [t, t, t], [t, t, t]]` with
/// t = 4.9e-175 scales to columns of ~4e-159 whose squares are subnormal;
/// the Jacobi and Givens angles lost precision and U was orthogonal only to
/// 1.3e-7. Angles are now computed on power-of-two-scaled pairs.
#[test]
fn subnormal_squares_keep_u_orthogonal() {
    let t = 4.919_206_99e-175;
    let a = [[2.220_446_05e-16, t, t], [t, t, t], [t, t, t]];
    let d = svd3(&a);
    for x in 0..3 {
        for y in 0..3 {
            let uu: f64 = (0..3).map(|k| d.u[k][x] * d.u[k][y]).sum();
            let vv: f64 = (0..3).map(|k| d.vt[x][k] * d.vt[y][k]).sum();
            let e = if x == y { 1.0 } else { 0.0 };
            assert!((uu - e).abs() < 1e-14 && (vv - e).abs() < 1e-14, "({x},{y}) {uu} {vv}");
        }
    }
    let flat: Vec<f64> = (0..8).flat_map(|_| a.iter().flatten().copied()).collect();
    let (mut u, mut s, mut vt) = (vec![0.0; 72], vec![0.0; 24], vec![0.0; 72]);
    svd3_batch(&flat, &mut u, &mut s, &mut vt).unwrap();
    for m in 0..8 {
        for x in 0..3 {
            for y in 0..3 {
                let uu: f64 = (0..3).map(|k| u[m * 9 + k * 3 + x] * u[m * 9 + k * 3 + y]).sum();
                let e = if x == y { 1.0 } else { 0.0 };
                assert!((uu - e).abs() < 1e-14, "batch {m} ({x},{y}) {uu}");
            }
        }
    }
}

/// hypothesis (tests/test_linalg.py) found this after the fast path for
/// well-scaled lanes was added: entries of 3.5e-76 next to 1024 are not
/// subnormal themselves, but the rotation angles form their fourth powers.
#[test]
fn tiny_block_next_to_a_large_entry_keeps_u_orthogonal() {
    let t = 3.4919246e-76;
    let a = [[1024.0, t, t], [t, t, t], [t, t, t]];
    let d = svd3(&a);
    let u = nalgebra::Matrix3::from_fn(|r, c| d.u[r][c]);
    let err = (u.transpose() * u - nalgebra::Matrix3::identity()).abs().max();
    assert!(err <= 1e-12, "U orthogonality error {err}");
}
