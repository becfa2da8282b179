//! Singular value decomposition of 3×3 matrices, fast and batched.
//!
//! The method follows McAdams et al., "Computing the Singular Value
//! Decomposition of 3×3 matrices with minimal branching and elementary
//! floating point operations" (UW-Madison TR1690, 2011):
//!
//! 1. scale `A` by an exact power of two so that `max|aᵢⱼ| ∈ [1, 2)` (no
//!    overflow or underflow in `AᵀA` for inputs from 1e-300 to 1e300);
//! 2. cyclic Jacobi sweeps accumulate `V` until `B = A V` has orthogonal
//!    columns;
//! 3. the columns are sorted by norm, descending, with `V`'s;
//! 4. `B` is reduced by Givens QR, `B = U R`: `U` is orthogonal by
//!    construction (also when columns vanish) and `diag(R)` holds `σ`.
//!
//! McAdams diagonalises `AᵀA` with approximate (quaternion) Givens angles
//! tuned for `f32` and a fixed sweep count. For `f64` we rotate the columns
//! of `A` itself (one-sided Jacobi, Hestenes 1958) with the exact symmetric
//! Schur angle of Golub & Van Loan (§8.5.2) in a division-light form, and
//! sweep until every column pair is orthogonal to `eps` relative to the
//! columns' norms in every lane. Forming `AᵀA` would square the condition
//! number: for `σ = (1, 1e-9, 0)` it leaves `R₁₂ ≈ eps/σ₂` and a 1e-7
//! reconstruction error. Here `|σ̂ᵢ − σᵢ| ≲ eps·σ_max` and `U`, `V` are
//! orthogonal to a few ulps.
//!
//! All of it is branch-free per matrix and written over [`Lane`], so four
//! matrices are decomposed at once in 256-bit registers where the CPU has AVX2.

use super::lanes::{dispatch, F64x4, Lane, Simd};
#[cfg(target_arch = "x86_64")]
use super::lanes_avx2::{Avx2x4, Pair};
use crate::error::{check_finite, CoreError, Result};
use crate::uninit::as_uninit;
use std::mem::MaybeUninit;

/// The decomposition `A = U diag(s) Vᵀ` of one 3×3 matrix (row-major arrays).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Svd3 {
    /// Left singular vectors as columns.
    pub u: [[f64; 3]; 3],
    /// Singular values, descending, non-negative.
    pub s: [f64; 3],
    /// Right singular vectors as rows (`Vᵀ`), as `numpy.linalg.svd` returns them.
    pub vt: [[f64; 3]; 3],
}

/// Convergence settings of the Jacobi sweeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Svd3Config {
    eps: f64,
    max_sweeps: usize,
}

impl Default for Svd3Config {
    /// `eps` = machine epsilon, at most 12 sweeps (4–6 are typical).
    fn default() -> Self {
        Svd3Config {
            eps: f64::EPSILON,
            max_sweeps: 12,
        }
    }
}

impl Svd3Config {
    /// Stop sweeping when every pair of columns of `A V` has
    /// `|cos ∠| ≤ eps`, after at most `max_sweeps` sweeps. `eps` must lie in `[1e-17, 1e-2]` and
    /// `max_sweeps` in `1..=64`.
    pub fn try_new(eps: f64, max_sweeps: usize) -> Result<Self> {
        if !(1e-17..=1e-2).contains(&eps) {
            return Err(CoreError::data(
                "eps",
                None,
                format!("must lie in [1e-17, 1e-2], got {eps}"),
            ));
        }
        if !(1..=64).contains(&max_sweeps) {
            return Err(CoreError::data(
                "max_sweeps",
                None,
                format!("must lie in 1..=64, got {max_sweeps}"),
            ));
        }
        Ok(Svd3Config { eps, max_sweeps })
    }

    /// The relative off-diagonal tolerance.
    pub fn eps(&self) -> f64 {
        self.eps
    }

    /// The sweep limit.
    pub fn max_sweeps(&self) -> usize {
        self.max_sweeps
    }
}

/// The SVD of one matrix with the default configuration. Non-finite entries
/// give non-finite results (no panic); use [`svd3_batch`] for checked input.
pub fn svd3(a: &[[f64; 3]; 3]) -> Svd3 {
    let m: [f64; 9] = std::array::from_fn(|e| a[e / 3][e % 3]);
    let (u, s, v) = kernel::<f64>(&m, &Svd3Config::default());
    Svd3 {
        u: std::array::from_fn(|r| std::array::from_fn(|c| u[r][c])),
        s,
        vt: std::array::from_fn(|r| std::array::from_fn(|c| v[c][r])),
    }
}

/// SVDs of `n = a.len() / 9` row-major 3×3 matrices with the default
/// configuration: `u` (9n), `s` (3n), `vt` (9n) receive `U`, `σ`, `Vᵀ`.
///
/// Errors: lengths that do not match, or a non-finite entry (the index of
/// the first bad matrix is reported).
pub fn svd3_batch(a: &[f64], u: &mut [f64], s: &mut [f64], vt: &mut [f64]) -> Result<()> {
    svd3_batch_with(a, u, s, vt, &Svd3Config::default())
}

/// [`svd3_batch`] with explicit convergence settings.
pub fn svd3_batch_with(a: &[f64], u: &mut [f64], s: &mut [f64], vt: &mut [f64], cfg: &Svd3Config) -> Result<()> {
    svd3_batch_into(a, as_uninit(u), as_uninit(s), as_uninit(vt), cfg)
}

/// [`svd3_batch_with`] into uninitialised outputs (e.g. `Vec::spare_capacity_mut`
/// or a fresh NumPy array), so that a caller need not zero 21 values per
/// matrix that are overwritten anyway. On `Ok` every element of `u`, `s` and
/// `vt` has been written; on `Err` none has.
pub fn svd3_batch_into(
    a: &[f64],
    u: &mut [MaybeUninit<f64>],
    s: &mut [MaybeUninit<f64>],
    vt: &mut [MaybeUninit<f64>],
    cfg: &Svd3Config,
) -> Result<()> {
    if a.len() % 9 != 0 {
        return Err(CoreError::shape(
            "a",
            "(n,3,3) values (a multiple of 9)",
            format!("{} values", a.len()),
        ));
    }
    let n = a.len() / 9;
    for (name, len, per) in [("u", u.len(), 9), ("s", s.len(), 3), ("vt", vt.len(), 9)] {
        if len != per * n {
            return Err(CoreError::shape(
                name,
                format!("{} values for {n} matrices", per * n),
                format!("{len}"),
            ));
        }
    }
    check_finite("a", a, 9)?;
    match dispatch() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: dispatch() verified at run time that this CPU has AVX2 and FMA.
        Simd::Avx2Fma => unsafe { batch_avx2(a, u, s, vt, cfg) },
        _ => batch::<F64x4<false>>(a, u, s, vt, cfg),
    }
    Ok(())
}

type Out<'a> = &'a mut [MaybeUninit<f64>];

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn batch_avx2(a: &[f64], u: Out, s: Out, vt: Out, cfg: &Svd3Config) {
    // Two groups of four: two Jacobi chains in flight hide sqrt/div latency.
    batch::<Pair<Avx2x4>>(a, u, s, vt, cfg);
}

#[inline(always)]
fn batch<L: Lane>(a: &[f64], u: Out, s: Out, vt: Out, cfg: &Svd3Config) {
    let lanes = L::LANES;
    let n = a.len() / 9;
    let full = n / lanes * lanes;
    // Records (9 matrix entries, 3 singular values) in and out of the lanes
    // by 4×4 transposes where the lane type has them.
    for base in (0..full).step_by(lanes) {
        let m = L::load_records::<9>(&a[base * 9..]);
        let (uu, ss, vv) = kernel::<L>(&m, cfg);
        let ue: [L; 9] = std::array::from_fn(|e| uu[e / 3][e % 3]);
        let ve: [L; 9] = std::array::from_fn(|e| vv[e % 3][e / 3]); // Vᵀ
        L::store_records(&ue, &mut u[base * 9..]);
        L::store_records(&ve, &mut vt[base * 9..]);
        L::store_records(&ss, &mut s[base * 3..]);
    }
    for i in full..n {
        let m: [f64; 9] = std::array::from_fn(|e| a[i * 9 + e]);
        let (uu, ss, vv) = kernel::<f64>(&m, cfg);
        for r in 0..3 {
            for c in 0..3 {
                u[i * 9 + r * 3 + c].write(uu[r][c]);
                vt[i * 9 + r * 3 + c].write(vv[c][r]);
            }
            s[i * 3 + r].write(ss[r]);
        }
    }
}

type Mat<L> = [[L; 3]; 3];

/// Decomposes the row-major matrix `a` (one per lane): returns `(U, σ, V)`.
#[inline(always)]
fn kernel<L: Lane>(a: &[L; 9], cfg: &Svd3Config) -> (Mat<L>, [L; 3], Mat<L>) {
    let zero = L::splat(0.0);
    let one = L::splat(1.0);

    // 1. Exact power-of-two scaling.
    let mut amax = a[0].abs();
    for x in &a[1..] {
        amax = amax.max(x.abs());
    }
    let scale = amax.pow2_normalizer();
    let mut b: Mat<L> = [[zero; 3]; 3];
    for r in 0..3 {
        for c in 0..3 {
            b[r][c] = a[3 * r + c] * scale;
        }
    }

    // Entries this small lose bits in the rotation angles, which form fourth
    // powers (`d² + 4γ²`, `h (|d| + h)` with `d, γ ~ |x|²`): only then do
    // the rotations rescale each pair (the angles are
    // scale-invariant); every other group of lanes takes the fast path.
    let mut small = one;
    for row in &b {
        for x in row {
            let ax = x.abs();
            small = small.min(L::select(ax.le(zero), one, ax));
        }
    }
    if L::all(L::splat(SUBNORMAL_SAFE).le(small)) {
        finish::<L, false>(b, scale, cfg)
    } else {
        finish::<L, true>(b, scale, cfg)
    }
}

/// Smallest non-zero magnitude (after the global scaling to `[1, 2)`) whose
/// fourth powers stay well inside the normal range (`1e-280 ≫ 2.2e-308`).
const SUBNORMAL_SAFE: f64 = 1e-70;

/// Steps 2–4 of [`kernel`] on the scaled matrix `b`; `SCALED` rescales each
/// rotation's pair by a power of two (for entries below [`SUBNORMAL_SAFE`]).
#[inline(always)]
fn finish<L: Lane, const SCALED: bool>(mut b: Mat<L>, scale: L, cfg: &Svd3Config) -> (Mat<L>, [L; 3], Mat<L>) {
    let zero = L::splat(0.0);
    let one = L::splat(1.0);
    // 2. One-sided Jacobi: rotate B's columns until they are orthogonal.
    let mut v: Mat<L> = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
    // Stop once every column pair is orthogonal to `eps` relative to the
    // columns' norms, measured after the sweep (a dozen FMAs: cheaper than
    // the extra sweep that a test at rotation time would need).
    let tol = L::splat(cfg.eps * cfg.eps);
    for _ in 0..cfg.max_sweeps {
        jacobi_rotate::<L, SCALED>(&mut b, &mut v, 0, 1);
        jacobi_rotate::<L, SCALED>(&mut b, &mut v, 0, 2);
        jacobi_rotate::<L, SCALED>(&mut b, &mut v, 1, 2);
        if orthogonal(&b, tol) {
            break;
        }
    }

    // 3. Sort by column norm (= σ) descending, permuting V's columns too.
    let mut norm2 = [zero; 3];
    for c in 0..3 {
        let acc = b[0][c] * b[0][c];
        norm2[c] = b[2][c].mul_add(b[2][c], b[1][c].mul_add(b[1][c], acc));
    }
    sort_step(&mut norm2, &mut v, &mut b, 0, 1);
    sort_step(&mut norm2, &mut v, &mut b, 1, 2);
    sort_step(&mut norm2, &mut v, &mut b, 0, 1);

    // 4. B = U R by Givens QR: U orthogonal even when columns vanish.
    let mut r = b;
    let mut u: Mat<L> = [[one, zero, zero], [zero, one, zero], [zero, zero, one]];
    givens_qr_step::<L, SCALED>(&mut r, &mut u, 0, 1, 0);
    givens_qr_step::<L, SCALED>(&mut r, &mut u, 0, 2, 0);
    givens_qr_step::<L, SCALED>(&mut r, &mut u, 1, 2, 1);

    // R₂₂ carries the sign of det; R₀₀ and R₁₁ are ≥ 0 unless a rotation was
    // skipped on an underflowing column. Make every σ ≥ 0, flipping U's column.
    for k in 0..3 {
        let neg = r[k][k].lt(zero);
        r[k][k] = r[k][k].abs();
        for row in u.iter_mut() {
            row[k] = L::select(neg, -row[k], row[k]);
        }
    }
    let inv_scale = one / scale;
    // The columns were sorted by norm, and |R_ii| equals those norms up to
    // rounding: near-equal σ can come out of order by an ulp, which clamping
    // repairs without moving anything by more than that ulp.
    let s0 = r[0][0] * inv_scale;
    let s1 = (r[1][1] * inv_scale).min(s0);
    let s2 = (r[2][2] * inv_scale).min(s1);
    let sig = [s0, s1, s2];
    (u, sig, v)
}

/// Whether, in every lane, every pair of `b`'s columns satisfies
/// `(b_p·b_q)² ≤ tol·|b_p|²·|b_q|²`.
#[inline(always)]
fn orthogonal<L: Lane>(b: &Mat<L>, tol: L) -> bool {
    let mut gram = [[L::splat(0.0); 3]; 3];
    for p in 0..3 {
        for q in p..3 {
            let mut acc = b[0][p] * b[0][q];
            acc = b[1][p].mul_add(b[1][q], acc);
            gram[p][q] = b[2][p].mul_add(b[2][q], acc);
        }
    }
    let ok01 = (gram[0][1] * gram[0][1]).le(tol * gram[0][0] * gram[1][1]);
    let ok02 = (gram[0][2] * gram[0][2]).le(tol * gram[0][0] * gram[2][2]);
    let ok12 = (gram[1][2] * gram[1][2]).le(tol * gram[1][1] * gram[2][2]);
    L::all(ok01) && L::all(ok02) && L::all(ok12)
}

/// One Jacobi rotation of columns p and q of `b` (and of `v`) that makes
/// them orthogonal (Hestenes' one-sided Jacobi).
///
/// With `α = |b_p|²`, `β = |b_q|²`, `γ = b_p·b_q`, `d = β − α` and
/// `h = √(d² + 4γ²)`, Golub & Van Loan's symmetric Schur angle (§8.5.2),
/// `t = tan θ = sgn(d)·2γ / (|d| + h)`, gives `1 + t² = 2h / (|d| + h)`, so
///
/// `c = (|d| + h) / w`, `s = sgn(d)·2γ / w`, `w = √(2h(|d| + h))`:
///
/// two square roots and one division on the critical path (the textbook form
/// needs two of each), and no `0/0`: `h = 0` selects the identity.
/// Working on `B` rather than `BᵀB` keeps small singular values accurate
/// relative to themselves (Demmel & Veselić 1992).
#[inline(always)]
fn jacobi_rotate<L: Lane, const SCALED: bool>(b: &mut Mat<L>, v: &mut Mat<L>, p: usize, q: usize) {
    let zero = L::splat(0.0);
    let one = L::splat(1.0);
    // The angle is scale-invariant: with SCALED, compute it on the pair
    // scaled by a power of two, so that tiny columns (1e-160 after the global
    // scaling) do not square into subnormals and lose precision (found by
    // hypothesis).
    let sc = if SCALED {
        let mut amax = b[0][p].abs().max(b[0][q].abs());
        for row in &b[1..] {
            amax = amax.max(row[p].abs()).max(row[q].abs());
        }
        amax.pow2_normalizer()
    } else {
        one
    };
    let (xp0, xq0) = (b[0][p] * sc, b[0][q] * sc);
    let mut alpha = xp0 * xp0;
    let mut beta = xq0 * xq0;
    let mut gamma = xp0 * xq0;
    for row in &b[1..] {
        let (xp, xq) = (row[p] * sc, row[q] * sc);
        alpha = xp.mul_add(xp, alpha);
        beta = xq.mul_add(xq, beta);
        gamma = xp.mul_add(xq, gamma);
    }
    let d = beta - alpha;
    let two_g = gamma + gamma;
    let h = d.mul_add(d, two_g * two_g).sqrt();
    let den = d.abs() + h;
    let w = (h * den + h * den).sqrt();
    let skip = w.le(zero); // γ = 0 and α = β: nothing to rotate
    let inv = one / L::select(skip, one, w);
    let c = L::select(skip, one, den * inv);
    let sn = L::select(skip, zero, two_g.mul_add(one.copysign(d), zero) * inv);
    for m in [b, v] {
        for row in m.iter_mut() {
            let (xp, xq) = (row[p], row[q]);
            row[p] = c * xp - sn * xq;
            row[q] = sn * xp + c * xq;
        }
    }
}

/// A Givens rotation of rows (i, j) of `r` that zeroes `r[j][col]`; the
/// transposed rotation is accumulated into the columns of `u` (`B = U R`).
#[inline(always)]
fn givens_qr_step<L: Lane, const SCALED: bool>(r: &mut Mat<L>, u: &mut Mat<L>, i: usize, j: usize, col: usize) {
    let zero = L::splat(0.0);
    let one = L::splat(1.0);
    // With SCALED, by a power of two so that tiny entries do not square into subnormals.
    let sc = if SCALED {
        r[i][col].abs().max(r[j][col].abs()).pow2_normalizer()
    } else {
        one
    };
    let (a, b) = (r[i][col] * sc, r[j][col] * sc);
    let h = a.mul_add(a, b * b).sqrt();
    let tiny = h.le(zero);
    let inv = one / L::select(tiny, one, h);
    let c = L::select(tiny, one, a * inv);
    let s = L::select(tiny, zero, b * inv);
    let (upper, lower) = r.split_at_mut(j); // i < j
    for (x, y) in upper[i][col..].iter_mut().zip(&mut lower[0][col..]) {
        let (xv, yv) = (*x, *y);
        *x = c * xv + s * yv;
        *y = c * yv - s * xv;
    }
    for row in u.iter_mut() {
        let (x, y) = (row[i], row[j]);
        row[i] = c * x + s * y;
        row[j] = c * y - s * x;
    }
}

/// One compare-exchange of a descending sort network on `key`: where
/// `key[i] < key[j]`, swaps them and columns i and j of `x` and `y`.
/// (Always called with literal indices, so that it unrolls into registers.)
#[inline(always)]
fn sort_step<L: Lane>(key: &mut [L; 3], x: &mut Mat<L>, y: &mut Mat<L>, i: usize, j: usize) {
    let m = key[i].lt(key[j]);
    let (ki, kj) = (key[i], key[j]);
    key[i] = L::select(m, kj, ki);
    key[j] = L::select(m, ki, kj);
    for mat in [x, y] {
        for row in mat.iter_mut() {
            let (a, b) = (row[i], row[j]);
            row[i] = L::select(m, b, a);
            row[j] = L::select(m, a, b);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reconstruct(d: &Svd3) -> [[f64; 3]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|c| (0..3).map(|k| d.u[r][k] * d.s[k] * d.vt[k][c]).sum()))
    }

    #[test]
    fn diagonal_and_permuted() {
        let a = [[1.0, 0.0, 0.0], [0.0, -3.0, 0.0], [0.0, 0.0, 2.0]];
        let d = svd3(&a);
        assert_eq!(d.s, [3.0, 2.0, 1.0]);
        let b = reconstruct(&d);
        for r in 0..3 {
            for c in 0..3 {
                assert!((a[r][c] - b[r][c]).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn zero_matrix_is_identity_frames() {
        let d = svd3(&[[0.0; 3]; 3]);
        assert_eq!(d.s, [0.0; 3]);
        assert!(d.u.iter().flatten().all(|x| x.is_finite()));
    }

    #[test]
    fn config_bounds() {
        assert!(Svd3Config::try_new(1e-20, 8).is_err());
        assert!(Svd3Config::try_new(1e-15, 0).is_err());
        assert!(Svd3Config::try_new(1e-15, 8).is_ok());
    }

    #[test]
    fn batch_checks_lengths_and_finiteness() {
        let mut u = vec![0.0; 18];
        let mut s = vec![0.0; 6];
        let mut vt = vec![0.0; 18];
        let mut a = vec![1.0; 18];
        assert!(matches!(
            svd3_batch(&a[..17], &mut u, &mut s, &mut vt),
            Err(CoreError::Shape { .. })
        ));
        assert!(matches!(
            svd3_batch(&a, &mut u[..9], &mut s, &mut vt),
            Err(CoreError::Shape { .. })
        ));
        a[12] = f64::NAN;
        let err = svd3_batch(&a, &mut u, &mut s, &mut vt).unwrap_err();
        assert_eq!(err, CoreError::data("a", Some(1), "non-finite value NaN"));
    }

    #[test]
    fn uninitialised_outputs_match_the_initialised_path() {
        // 11 matrices: two full groups of lanes and a scalar tail.
        let a: Vec<f64> = (0..99).map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0).collect();
        let (mut u, mut s, mut vt) = (vec![f64::NAN; 99], vec![f64::NAN; 33], vec![f64::NAN; 99]);
        svd3_batch(&a, &mut u, &mut s, &mut vt).unwrap();
        let (mut u2, mut s2, mut vt2) = (Vec::with_capacity(99), Vec::with_capacity(33), Vec::with_capacity(99));
        svd3_batch_into(
            &a,
            &mut u2.spare_capacity_mut()[..99],
            &mut s2.spare_capacity_mut()[..33],
            &mut vt2.spare_capacity_mut()[..99],
            &Svd3Config::default(),
        )
        .unwrap();
        // SAFETY: svd3_batch_into returned Ok, so it wrote every value.
        unsafe {
            u2.set_len(99);
            s2.set_len(33);
            vt2.set_len(99);
        }
        assert!(u.iter().chain(&s).chain(&vt).all(|x| x.is_finite()));
        assert_eq!((u, s, vt), (u2, s2, vt2));
    }
}
