//! The lane kernel of [`rolling_wls`](super): sliding sums, Crout LDLᵀ and
//! back substitution, written once over [`Lane`] and run on `Avx2x4` (AVX2 +
//! FMA), `F64x4<false>` (any CPU) and `f64` (the last `N mod 4` windows).
//!
//! Lane `l` owns the windows `l·seg .. (l+1)·seg`; the lanes slide in lock step.
//! A block of `B` steps (`B = min(4W, 4096 − W)` for `W ≤ 2048`, else `4W`) picks
//! a new reference row, recomputes the sums from scratch, then slides them. The
//! samples are copied into lane-interleaved buffers first (one vector load per
//! column afterwards): the whole block at once for `W ≤ 2048`, else 128 entering
//! and 128 leaving samples at a time, so memory never grows with `W`. Samples
//! outside the data get weight 0, so edges take the interior's code path.

use std::mem::MaybeUninit;

use crate::linalg::lanes::{dispatch, F64x4, Lane, Simd};
#[cfg(target_arch = "x86_64")]
use crate::linalg::lanes_avx2::Avx2x4;

use super::{Kernel, MAX_K, MAX_M};

/// The validated problem, columns in internal order (intercept first).
pub(super) struct Problem<'a> {
    pub phi: &'a [f64],
    pub y: &'a [f64],
    pub w: Option<&'a [f64]>,
    pub n: usize,
    pub k: usize,
    pub m: usize,
    pub window: usize,
    pub half: usize,
    pub ridge: [f64; MAX_K], // per internal column
    pub any_ridge: bool,
    pub c0: usize,          // user column of the intercept (internal column 0)
    pub kappa: Option<f64>, // the intercept's value, if there is one
    pub rtol: f64,
    pub diagnostics: bool, // rank and cond wanted (else `Out::rank`/`cond` are empty)
}

/// Where the windows' results go (indexed by sample).
pub(super) struct Out<'a> {
    pub theta: &'a mut [MaybeUninit<f64>], // every element written once
    pub rank: &'a mut [usize],             // empty unless `Problem::diagnostics`
    pub cond: &'a mut [f64],               // empty unless `Problem::diagnostics`
}

/// The transposition `0 ↔ c0` between internal and user columns.
#[inline(always)]
pub(super) fn swap(c: usize, c0: usize) -> usize {
    if c == 0 {
        c0
    } else if c == c0 {
        0
    } else {
        c
    }
}

const MAX_KK: usize = MAX_K * (MAX_K + 1) / 2;
const MAX_KM: usize = MAX_K * MAX_M;
const MAX_KPM: usize = MAX_K + MAX_M;
const MAX_LANES: usize = 4;
/// The sums are recomputed from scratch every `BLOCK·W` windows (at most).
const BLOCK: usize = 4;
/// Samples copied into the lane-interleaved buffers at a time (large `W`).
const CHUNK: usize = 128;
/// Slots of the single buffer of a block (small `W`).
const WHOLE: usize = 4096;

/// Solves every window of `p` into `out` on the lanes `kernel` asks for.
pub(super) fn run_all(p: &Problem, kernel: Kernel, out: &mut Out) {
    let simd = dispatch();
    let seg = if kernel == Kernel::Scalar { 0 } else { p.n / MAX_LANES };
    if seg > 0 {
        match (kernel, simd) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: dispatch() checked that the CPU has AVX2 and FMA.
            (Kernel::Auto, Simd::Avx2Fma) => unsafe { run_avx2(p, seg, out) },
            _ => run_dims::<F64x4<false>>(p, 0, seg, seg, out),
        }
    }
    run_dims::<f64>(p, MAX_LANES * seg, 0, p.n - MAX_LANES * seg, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2(p: &Problem, seg: usize, out: &mut Out) {
    run_dims::<Avx2x4>(p, 0, seg, seg, out)
}

/// The impedance models (c+K, c+K+B, c+K+B+M with m = 3) get compile-time
/// sizes, so the short loops unroll; `0` means a run-time size.
#[inline(always)]
fn run_dims<L: Lane>(p: &Problem, first: usize, seg: usize, count: usize, out: &mut Out) {
    match (p.k, p.m) {
        (4, 3) => run::<L, 4, 3>(p, first, seg, count, out),
        (7, 3) => run::<L, 7, 3>(p, first, seg, count, out),
        (10, 3) => run::<L, 10, 3>(p, first, seg, count, out),
        _ => run::<L, 0, 0>(p, first, seg, count, out),
    }
}

/// `for $j in 0..$k $body`, with `$j` a literal for `$j < 10`, so that the loops
/// of the body get constant bounds and unroll; later rows use a run-time `$j`.
macro_rules! rows {
    ($k:expr, |$j:ident| $body:block) => {{
        let k = $k;
        rows!(@ k, $j, $body, 0 1 2 3 4 5 6 7 8 9);
        for $j in 10..k $body
    }};
    (@ $k:ident, $j:ident, $body:block, $($n:literal)*) => {
        $( if $n < $k { let $j: usize = $n; $body } )*
    };
}

/// Per-lane scratch of one kernel call (allocated once per call).
struct Sums<L> {
    s: [L; MAX_KK],          // packed upper triangle of Σ w φ'φ'ᵀ, row-major
    t: [L; MAX_KM],          // Σ w φ' y'ᵀ, (k, m)
    e: [L; MAX_K * MAX_KPM], // Crout rows E = D R and forward-substituted rhs, (k, k+m)
    z: [L; MAX_KM],          // the solution, (k, m)
    npos: L,                 // samples of positive weight
    r: [L; MAX_K],           // reference row (0 in the intercept column)
    yr: [L; MAX_M],          // reference output
    g: [L; MAX_K],           // θ_0 = gᵀθ' + y_r/κ: the intercept in local coordinates
    pr: [L; MAX_KK],         // the ridge in local coordinates, packed like `s`
    qr: [L; MAX_KM],         // its right-hand side, (k, m): subtracted from `t`
    inv: [L; MAX_K],         // inverse pivots
    pv: [[L; MAX_K]; 2],     // the entering and the leaving sample
    yv: [[L; MAX_M]; 2],
}

// `run`, `factor` and `solve` are inlined into the `target_feature` caller in
// release; debug builds give them frames of their own (inlined there, the
// expanded rows overflow a test thread's stack).

/// Lane `l` solves the windows `first + l·seg + t`, `t < count`. The buffers
/// hold samples as `x[(slot·(k+m+1) + column)·LANES + lane]`, at most `WHOLE`
/// (or `2·CHUNK` for large `W`) slots.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline(never))]
fn run<L: Lane, const K: usize, const M: usize>(p: &Problem, first: usize, seg: usize, count: usize, out: &mut Out) {
    if count == 0 {
        return;
    }
    let (k, m) = (if K == 0 { p.k } else { K }, if M == 0 { p.m } else { M });
    let (w, lanes, nc, z0) = (p.window, L::LANES, k + m + 1, L::splat(0.0));
    let (zk, zm) = ([z0; MAX_K], [z0; MAX_M]);
    let st = &mut *Box::new(Sums {
        s: [z0; MAX_KK],
        t: [z0; MAX_KM],
        e: [z0; MAX_K * MAX_KPM],
        z: [z0; MAX_KM],
        npos: z0,
        r: zk,
        yr: zm,
        g: zk,
        pr: [z0; MAX_KK],
        qr: [z0; MAX_KM],
        inv: zk,
        pv: [zk; 2],
        yv: [zm; 2],
    });
    // A block's samples fit one buffer (each copied once) unless W is large;
    // then the entering and the leaving samples go through two chunk buffers.
    let whole = 2 * w <= WHOLE;
    let block = if whole { (WHOLE - w).min(BLOCK * w) } else { BLOCK * w };
    let slot = |s: usize| s * nc * lanes;
    let mut xa = vec![0.0; slot(if whole { block + w } else { CHUNK })];
    let mut xb = vec![0.0; if whole { 0 } else { slot(CHUNK) }];
    let lo = |t: usize| (first + t) as isize - p.half as isize; // lane 0's window start at step t
    let mut lane_out = split_lanes(out, k * m, first, seg, count, lanes);
    for t0 in (0..count).step_by(block) {
        // Reference and sums from scratch over the window of step t0.
        let steps = block.min(count - t0);
        if whole {
            interleave(p, k, m, lanes, lo(t0), seg, steps + w - 1, &mut xa);
            set_reference(p, k, m, &xa[slot(p.half)..], st);
        } else {
            interleave(p, k, m, lanes, (first + t0) as isize, seg, 1, &mut xa);
            set_reference(p, k, m, &xa, st);
        }
        if p.any_ridge {
            set_ridge(p, k, m, st);
        }
        st.s[..k * (k + 1) / 2].fill(z0);
        st.t[..k * m].fill(z0);
        st.npos = z0;
        let c = if whole { w } else { CHUNK };
        for q0 in (0..w).step_by(c) {
            let c = c.min(w - q0);
            if !whole {
                interleave(p, k, m, lanes, lo(t0) + q0 as isize, seg, c, &mut xa);
            }
            for q in (0..c).step_by(2) {
                let wa = load(k, m, &xa[slot(q)..], st, 0);
                let wb = if q + 1 < c {
                    load(k, m, &xa[slot(q + 1)..], st, 1)
                } else {
                    z0
                };
                rank2(k, m, st, wa, wb);
            }
        }
        for r in 0..steps {
            if r > 0 {
                // Slide: add the entering sample, remove the leaving one.
                let c = (r - 1) % CHUNK;
                if !whole && c == 0 {
                    let n = CHUNK.min(steps - r);
                    interleave(p, k, m, lanes, lo(t0 + r) + w as isize - 1, seg, n, &mut xa);
                    interleave(p, k, m, lanes, lo(t0 + r) - 1, seg, n, &mut xb);
                }
                let (enter, leave) = if whole { (r + w - 1, r - 1) } else { (c, c) };
                let wa = load(k, m, &xa[slot(enter)..], st, 0);
                let wb = load(k, m, &(if whole { &xa } else { &xb })[slot(leave)..], st, 1);
                rank2(k, m, st, wa, -wb);
            }
            solve(p, k, m, t0 + r, st, &mut lane_out);
        }
    }
}

/// The outputs of each lane: lane `l` writes the windows `first + l·seg + t`,
/// `t < count` (disjoint: `count ≤ seg` when there are several lanes).
fn split_lanes<'a>(
    out: &'a mut Out,
    km: usize,
    first: usize,
    seg: usize,
    count: usize,
    lanes: usize,
) -> [Out<'a>; MAX_LANES] {
    let mut lane_out: [Out; MAX_LANES] = std::array::from_fn(|_| Out {
        theta: &mut [],
        rank: &mut [],
        cond: &mut [],
    });
    let diagnostics = !out.rank.is_empty();
    let (mut theta, mut rank, mut cond) = (
        &mut out.theta[first * km..],
        &mut out.rank[if diagnostics { first } else { 0 }..],
        &mut out.cond[if diagnostics { first } else { 0 }..],
    );
    for (l, o) in lane_out.iter_mut().enumerate().take(lanes) {
        let step = if l + 1 < lanes { seg } else { count };
        let (a, rest) = std::mem::take(&mut theta).split_at_mut(step * km);
        (o.theta, theta) = (&mut a[..count * km], rest);
        if diagnostics {
            let (a, rest) = std::mem::take(&mut rank).split_at_mut(step);
            (o.rank, rank) = (&mut a[..count], rest);
            let (a, rest) = std::mem::take(&mut cond).split_at_mut(step);
            (o.cond, cond) = (&mut a[..count], rest);
        }
    }
    lane_out
}

/// Copies `slots` samples from `lo + l·seg` on (lane `l`) into `x`, the
/// intercept swapped into column 0; samples outside `[0, N)` get weight 0.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn interleave(p: &Problem, k: usize, m: usize, lanes: usize, lo: isize, seg: usize, slots: usize, x: &mut [f64]) {
    let nc = k + m + 1;
    for l in 0..lanes {
        let j0 = lo + (l * seg) as isize;
        for (s, xs) in x.chunks_exact_mut(nc * lanes).take(slots).enumerate() {
            let j = j0 + s as isize;
            if j < 0 || j >= p.n as isize {
                (0..nc).for_each(|c| xs[c * lanes + l] = 0.0);
                continue;
            }
            let j = j as usize;
            let values = p.phi[j * k..][..k].iter().chain(&p.y[j * m..][..m]);
            for (c, &v) in values.enumerate() {
                xs[c * lanes + l] = v;
            }
            xs[(k + m) * lanes + l] = p.w.map_or(1.0, |w| w[j]);
        }
    }
    if p.kappa.is_some() && p.c0 != 0 {
        for xs in x.chunks_exact_mut(nc * lanes).take(slots) {
            let (a, b) = xs.split_at_mut(p.c0 * lanes);
            a[..lanes].swap_with_slice(&mut b[..lanes]);
        }
    }
}

/// The reference of a block: the row of its first window's centre (at `xs`),
/// 0 in the intercept column; `g` follows from it.
#[inline(always)]
fn set_reference<L: Lane>(p: &Problem, k: usize, m: usize, xs: &[f64], st: &mut Sums<L>) {
    let Some(kappa) = p.kappa else { return };
    let lanes = L::LANES;
    (st.r[0], st.g[0]) = (L::splat(0.0), L::splat(1.0));
    for c in 1..k {
        st.r[c] = L::load(&xs[c * lanes..]);
        st.g[c] = st.r[c] * L::splat(-1.0 / kappa);
    }
    for o in 0..m {
        st.yr[o] = L::load(&xs[(k + o) * lanes..]);
    }
}

/// The ridge in the local coordinates of the block's reference (constant
/// until the next reference): `P = diag(ρ_c) (c ≠ 0) + ρ₀ggᵀ`, since the
/// intercept's `ρ₀θ₀² = ρ₀(gᵀθ' + y_r/κ)²`, and its right-hand side
/// `Q = (ρ₀/κ) g y_rᵀ` (without an intercept `P = diag(ρ_c)`, `Q = 0`).
#[inline(always)]
fn set_ridge<L: Lane>(p: &Problem, k: usize, m: usize, st: &mut Sums<L>) {
    let (z0, rho0) = (L::splat(0.0), L::splat(p.ridge[0]));
    let mut packed = 0;
    for j in 0..k {
        for i in j..k {
            let mut a = if p.kappa.is_some() {
                rho0 * st.g[j] * st.g[i]
            } else {
                z0
            };
            if i == j && (p.kappa.is_none() || j != 0) {
                a += L::splat(p.ridge[j]);
            }
            st.pr[packed] = a;
            packed += 1;
        }
    }
    let rho = L::splat(p.ridge[0] / p.kappa.unwrap_or(1.0));
    for j in 0..k {
        for o in 0..m {
            st.qr[j * m + o] = if p.kappa.is_some() {
                rho * st.g[j] * st.yr[o]
            } else {
                z0
            };
        }
    }
}

/// Loads the sample at `xs`, about the reference, into `pv[slot]`, `yv[slot]`
/// and returns its weight.
#[inline(always)]
fn load<L: Lane>(k: usize, m: usize, xs: &[f64], st: &mut Sums<L>, slot: usize) -> L {
    let lanes = L::LANES;
    let xs = &xs[..(k + m + 1) * lanes];
    let (pv, yv) = (&mut st.pv[slot], &mut st.yv[slot]);
    for ((v, x), &r) in pv.iter_mut().zip(xs.chunks_exact(lanes)).zip(&st.r).take(k) {
        *v = L::load(x) - r;
    }
    for ((v, x), &r) in yv
        .iter_mut()
        .zip(xs[k * lanes..].chunks_exact(lanes))
        .zip(&st.yr)
        .take(m)
    {
        *v = L::load(x) - r;
    }
    L::load(&xs[(k + m) * lanes..])
}

/// `S += wa·a aᵀ + wb·b bᵀ`, `T += wa·a yaᵀ + wb·b ybᵀ` in one pass over the sums.
#[inline(always)]
fn rank2<L: Lane>(k: usize, m: usize, st: &mut Sums<L>, wa: L, wb: L) {
    let (z0, one) = (L::splat(0.0), L::splat(1.0));
    st.npos += L::select(z0.lt(wa), one, z0) - L::select(wb.lt(z0), one, z0) + L::select(z0.lt(wb), one, z0);
    let ([a, b], [ya, yb]) = (&st.pv, &st.yv);
    rows!(k, |c| {
        let off = c * k - c * c.saturating_sub(1) / 2;
        let (ua, ub) = (wa * a[c], wb * b[c]);
        for d in c..k {
            st.s[off + d - c] = ua.mul_add(a[d], ub.mul_add(b[d], st.s[off + d - c]));
        }
        for o in 0..m {
            st.t[c * m + o] = ua.mul_add(ya[o], ub.mul_add(yb[o], st.t[c * m + o]));
        }
    });
}

/// Packed entry of the normal matrix in local coordinates, with the ridge
/// (see [`set_ridge`]) when `ridged`.
#[inline(always)]
fn entry<L: Lane>(st: &Sums<L>, packed: usize, ridged: bool) -> L {
    if ridged {
        st.s[packed] + st.pr[packed]
    } else {
        st.s[packed]
    }
}

/// Crout LDLᵀ `A = Rᵀ D R` (R unit upper; Golub & Van Loan §4.1) of the normal
/// matrix, row by row as dot products, so the sums stay in registers. With
/// `RHS` the `m` right-hand sides ride along as extra columns (forward
/// substitution) and the solution is left in `st.z`.
///
/// Jacobi equilibration `Â = D A D`, `D = diag(A)^(-1/2)` (van der Sluis 1969)
/// is applied implicitly: the pivots of `Â` are `d_j / A_jj`, and LDLᵀ commutes
/// with diagonal scaling (its rounding errors are bounded in terms of `κ(Â)`,
/// not `κ(A)`: Demmel 1989), so only the pivot test needs it. A pivot of `Â` at
/// or below `tol` gets `inv = 0`: the column is dropped (no elimination with it,
/// coefficient 0). With `centred` (intercept in column 0) the later pivots are
/// taken relative to the column's weighted variance in the window (its diagonal
/// once the intercept is eliminated): those of the correlation matrix, whatever
/// the reference; a variance at or below `tol·A_jj` is a zero pivot.
/// Returns (pivots above `tol`, min and max of 1/pivot over them).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline(never))]
fn factor<L: Lane, const RIDGED: bool, const RHS: bool>(
    p: &Problem,
    k: usize,
    m: usize,
    st: &mut Sums<L>,
    tol: f64,
    centred: bool,
) -> (L, L, L) {
    let (z0, one, tolv) = (L::splat(0.0), L::splat(1.0), L::splat(tol));
    let (mut rank, mut lo, mut hi) = (z0, L::splat(f64::INFINITY), z0);
    let (n, ncol) = (k + m, if RHS { k + m } else { k });
    let mut coef = [z0; MAX_K];
    rows!(k, |j| {
        let off = j * k - j * j.saturating_sub(1) / 2; // packed offset of row j
        for (q, cq) in coef.iter_mut().enumerate().take(j) {
            *cq = st.e[q * n + j] * st.inv[q];
        }
        let ajj = entry(st, off, RIDGED);
        for i in j..ncol {
            let mut acc = if i < k {
                entry(st, off + i - j, RIDGED)
            } else if RIDGED && p.kappa.is_some() {
                st.t[j * m + i - k] - st.qr[j * m + i - k]
            } else {
                st.t[j * m + i - k]
            };
            for (q, &cq) in coef.iter().enumerate().take(j) {
                acc = (-cq).mul_add(st.e[q * n + i], acc);
            }
            st.e[j * n + i] = acc;
        }
        // Pivot of Â: rel = d / var; ok ⇔ var > tol·A_jj and rel > tol.
        let d = st.e[j * n + j];
        let var = if centred && j > 0 {
            (-coef[0]).mul_add(st.e[j], ajj)
        } else {
            ajj
        };
        let ok = (tolv * var).lt(L::select((tolv * ajj).lt(var), d, L::splat(f64::NEG_INFINITY)));
        let iv = L::select(ok, one / d, z0);
        let u = var * iv; // 1 / rel (0 when dropped)
        (st.inv[j], rank, lo, hi) = (iv, rank + L::select(ok, one, z0), lo.min(u), hi.max(u));
    });
    if RHS {
        // Back substitution R x = D⁻¹u by columns: once x_j is known it leaves
        // every earlier row (short dependency chains).
        for j in 0..k {
            for o in 0..m {
                st.z[j * m + o] = st.e[j * n + k + o];
            }
        }
        rows!(k, |jj| {
            let j = k - 1 - jj;
            for o in 0..m {
                let x = st.z[j * m + o] * st.inv[j];
                st.z[j * m + o] = x;
                for i in 0..j {
                    st.z[i * m + o] = (-st.e[i * n + j]).mul_add(x, st.z[i * m + o]);
                }
            }
        });
    }
    (rank, lo, hi)
}

/// Solves the windows of step `t` and writes their θ, rank and cond.
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline(never))]
fn solve<L: Lane>(p: &Problem, k: usize, m: usize, t: usize, st: &mut Sums<L>, out: &mut [Out; MAX_LANES]) {
    let (kf, centred) = (L::splat(k as f64), p.kappa.is_some());
    // With a ridge the unridged factorisation only serves the diagnostics.
    let (rank, lo, hi) = if !p.any_ridge {
        factor::<L, false, true>(p, k, m, st, p.rtol, centred)
    } else if p.diagnostics {
        factor::<L, false, false>(p, k, m, st, p.rtol, centred)
    } else {
        (kf, L::splat(1.0), L::splat(1.0))
    };
    let rank = rank.min(st.npos);
    let mut solved = rank;
    if p.any_ridge {
        // Positive definite unless a penalty-free column is degenerate: only a
        // numerically zero pivot stops it.
        let tol = 16.0 * k as f64 * f64::EPSILON;
        solved = factor::<L, true, true>(p, k, m, st, tol, false).0.min(st.npos);
    }
    // Back to the original coordinates: θ_0 = θ'_0 + (y_r − Σ_c r_c θ_c)/κ.
    if let Some(kappa) = p.kappa {
        for j in 0..m {
            let mut acc = st.yr[j];
            for c in 1..k {
                acc = (-st.r[c]).mul_add(st.z[c * m + j], acc);
            }
            st.z[j] += acc * L::splat(1.0 / kappa);
        }
    }
    if !L::all(kf.le(solved)) {
        let (bad, nan) = (solved.lt(kf), L::splat(f64::NAN));
        st.z[..k * m].iter_mut().for_each(|z| *z = L::select(bad, nan, *z));
    }
    if p.c0 != 0 {
        let (a, b) = st.z.split_at_mut(p.c0 * m); // rows 0 and c0 to user order
        a[..m].swap_with_slice(&mut b[..m]);
    }
    let km = k * m;
    let mut rows: [&mut [MaybeUninit<f64>]; MAX_LANES] = std::array::from_fn(|_| &mut [][..]);
    for (row, o) in rows.iter_mut().zip(out.iter_mut()).take(L::LANES) {
        *row = &mut o.theta[t * km..][..km];
    }
    // Four columns at a time by a 4×4 transpose (one store per lane), the
    // rest lane by lane.
    let mut c0 = 0;
    if L::LANES == 4 {
        while c0 + 4 <= km {
            let z = &st.z[c0..c0 + 4];
            let r = L::transpose4([z[0], z[1], z[2], z[3]]);
            for (row, v) in rows.iter_mut().zip(r) {
                v.store_uninit(&mut row[c0..c0 + 4]);
            }
            c0 += 4;
        }
    }
    let mut buf = [0.0; MAX_LANES];
    for (c, z) in st.z[..km].iter().enumerate().skip(c0) {
        z.store(&mut buf);
        for (row, &x) in rows.iter_mut().zip(&buf).take(L::LANES) {
            row[c].write(x);
        }
    }
    if !p.diagnostics {
        return;
    }
    let cond = L::select(kf.le(rank), hi / lo, L::splat(f64::INFINITY)); // max/min pivot
    let (mut rb, mut cb) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
    rank.store(&mut rb);
    cond.store(&mut cb);
    for ((o, &r), &c) in out.iter_mut().zip(&rb).zip(&cb).take(L::LANES) {
        (o.rank[t], o.cond[t]) = (r as usize, c);
    }
}
