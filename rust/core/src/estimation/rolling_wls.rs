//! Rolling weighted least squares: for every sample `i`, the ridge-regularised
//! weighted least-squares fit over the window `[i − ⌊W/2⌋, i − ⌊W/2⌋ + W) ∩ [0, N)`
//! (DESIGN.md, Method / Impedance estimation).
//!
//! Method. The normal equations `S = Σ w φ'φ'ᵀ`, `T = Σ w φ' y'ᵀ` slide by one
//! rank-2 update per window (add the entering sample, subtract the leaving one)
//! and are recomputed from scratch every `W` windows, so rounding cannot drift.
//! When `φ` has an intercept (a column equal to one non-zero `κ` everywhere) the
//! other columns and `y` are taken about a local reference `r` (the row of the
//! centre sample at each recompute): a tool moving micrometres around a 0.5 m
//! offset keeps its digits (Golub & Van Loan, *Matrix Computations*, §5.3: the
//! normal equations square the condition number, centring removes the offset's
//! share of it). Each window is solved by Jacobi equilibration (van der Sluis
//! 1969) and an LDLᵀ factorisation with a pivot tolerance that doubles as the
//! rank and condition diagnostic.
//!
//! Layout. The windows are cut into four contiguous segments, one per lane of
//! [`F64x4`]; the lanes slide in lock step, so the update and the solve are
//! vectorised with no transposition. A sample a lane must not use (outside the
//! data) is added with weight 0 at a clamped index: edges and interior share one
//! code path. The last `N mod 4` windows run the same code with `L = f64`.

use crate::error::{check_finite, CoreError, Result};
use crate::linalg::lanes::{dispatch, F64x4, Lane, Simd};
#[cfg(target_arch = "x86_64")]
use crate::linalg::lanes_avx2::Avx2x4;

/// Largest number of regressors `k` (columns of `φ`).
pub const MAX_K: usize = 32;
/// Largest number of outputs `m` (columns of `y`).
pub const MAX_M: usize = 16;
/// Default [`WlsConfig::rank_rtol`].
pub const RANK_RTOL: f64 = 1e-10;

/// Settings of [`rolling_wls_with`].
#[derive(Clone, Debug, PartialEq)]
pub struct WlsConfig {
    /// Window length `W`, `k ≤ W ≤ N`.
    pub window: usize,
    /// Ridge penalty: one value for every column, or one per column (`k`
    /// values; `0` for the intercept leaves it unpenalised). Finite, `≥ 0`.
    pub ridge: Vec<f64>,
    /// Rank tolerance `τ`: a pivot of the LDLᵀ of the equilibrated (unit
    /// diagonal) normal matrix at or below `τ` counts as rank deficient: a column
    /// whose part outside the span of the preceding columns is below `√τ` (1e-5)
    /// of its norm. With an intercept the pivots are relative to each column's
    /// weighted variance in the window (see [`WlsDiagnostics::cond`]).
    pub rank_rtol: f64,
}

impl WlsConfig {
    /// Window `window`, no ridge, [`RANK_RTOL`].
    pub fn new(window: usize) -> Self {
        WlsConfig {
            window,
            ridge: vec![0.0],
            rank_rtol: RANK_RTOL,
        }
    }
}

/// Per-window diagnostics (index `i` = the window of sample `i`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WlsDiagnostics {
    /// Samples inside the (clipped) window.
    pub n_samples: Vec<usize>,
    /// Numerical rank of the unridged normal matrix: pivots above `rank_rtol`,
    /// and at most the number of samples with positive weight.
    pub rank: Vec<usize>,
    /// `max pivot / min pivot` of the LDLᵀ of the unridged equilibrated normal
    /// matrix `Â = D S D`, a lower bound on its 2-norm condition number (the
    /// square of that of the weighted, column-scaled regressor); `∞` when
    /// `rank < k`. With an intercept, `Â` is the weighted correlation matrix of
    /// the other columns (centred on their window mean, unit variance) bordered
    /// by the intercept, so it does not depend on offsets or units.
    pub cond: Vec<f64>,
    /// The window was clipped by the start or the end of the data.
    pub edge: Vec<bool>,
}

/// Which kernel to run (tests compare them; users want [`Kernel::Auto`]).
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// 4 lanes, AVX2+FMA when the CPU has it.
    Auto,
    /// `L = f64` for every window.
    Scalar,
    /// 4 lanes without FMA, whatever the CPU.
    Baseline4,
}

/// Rolling WLS on flat row-major slices: `phi` (n,k), `y` (n,m), `weights` (n)
/// or `None` for ones, `ridge` of length 1 or `k`; writes `theta_out` (n,k,m),
/// `theta[i,c,j]` being the coefficient of `φ_c` for output `j` in the window of
/// sample `i` (`y_j ≈ Σ_c θ[i,c,j] φ_c`). Windows with fewer than `k` samples of
/// positive weight, and rank-deficient windows when every ridge is 0, are NaN.
#[allow(clippy::too_many_arguments)]
pub fn rolling_wls(
    phi: &[f64],
    y: &[f64],
    n: usize,
    k: usize,
    m: usize,
    weights: Option<&[f64]>,
    window: usize,
    ridge: &[f64],
    theta_out: &mut [f64],
) -> Result<WlsDiagnostics> {
    let cfg = WlsConfig {
        window,
        ridge: ridge.to_vec(),
        rank_rtol: RANK_RTOL,
    };
    rolling_wls_with(phi, y, n, k, m, weights, &cfg, theta_out)
}

/// [`rolling_wls`] with a full [`WlsConfig`].
#[allow(clippy::too_many_arguments)]
pub fn rolling_wls_with(
    phi: &[f64],
    y: &[f64],
    n: usize,
    k: usize,
    m: usize,
    weights: Option<&[f64]>,
    cfg: &WlsConfig,
    theta_out: &mut [f64],
) -> Result<WlsDiagnostics> {
    rolling_wls_kernel(phi, y, n, k, m, weights, cfg, theta_out, Kernel::Auto)
}

fn expect_len(field: &str, len: usize, dims: &[usize], names: &str) -> Result<()> {
    let want = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    let shape = dims.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(",");
    let shape = if dims.len() == 1 {
        format!("({shape},)")
    } else {
        format!("({shape})")
    };
    match want {
        Some(w) if w == len => Ok(()),
        _ => Err(CoreError::shape(
            field,
            format!("{names} = {shape}"),
            format!("{len} values"),
        )),
    }
}

/// Exponent bits: all set for ±∞ and NaN.
const EXP: u64 = 0x7ff << 52;

/// [`check_finite`], with a branch-free (vectorised) pass first.
fn finite(field: &str, values: &[f64], row_len: usize) -> Result<()> {
    if values.iter().fold(false, |bad, v| bad | (v.to_bits() & EXP == EXP)) {
        check_finite(field, values, row_len)?;
    }
    Ok(())
}

/// [`rolling_wls_with`] on a chosen [`Kernel`] (for tests).
#[doc(hidden)]
#[allow(clippy::too_many_arguments)]
pub fn rolling_wls_kernel(
    phi: &[f64],
    y: &[f64],
    n: usize,
    k: usize,
    m: usize,
    weights: Option<&[f64]>,
    cfg: &WlsConfig,
    theta_out: &mut [f64],
    kernel: Kernel,
) -> Result<WlsDiagnostics> {
    if k == 0 || k > MAX_K {
        return Err(CoreError::data(
            "phi",
            None,
            format!("k = {k} regressors, expected 1 ≤ k ≤ {MAX_K}"),
        ));
    }
    if m == 0 || m > MAX_M {
        return Err(CoreError::data(
            "y",
            None,
            format!("m = {m} outputs, expected 1 ≤ m ≤ {MAX_M}"),
        ));
    }
    expect_len("phi", phi.len(), &[n, k], "(N,k)")?;
    expect_len("y", y.len(), &[n, m], "(N,m)")?;
    if let Some(w) = weights {
        expect_len("weights", w.len(), &[n], "(N,)")?;
    }
    expect_len("theta_out", theta_out.len(), &[n, k, m], "(N,k,m)")?;
    let window = cfg.window;
    if window < k || window > n {
        let why = format!("window = {window} must be in [k, N] = [{k}, {n}]");
        return Err(CoreError::data("window", None, why));
    }
    if cfg.ridge.len() != 1 && cfg.ridge.len() != k {
        return Err(CoreError::shape(
            "ridge",
            format!("1 or k = {k} values"),
            format!("{} values", cfg.ridge.len()),
        ));
    }
    if let Some(c) = cfg.ridge.iter().position(|r| !(r.is_finite() && *r >= 0.0)) {
        let why = format!("ridge must be finite and ≥ 0, got {} (column {c})", cfg.ridge[c]);
        return Err(CoreError::data("ridge", None, why));
    }
    if !(cfg.rank_rtol > 0.0 && cfg.rank_rtol < 1.0) {
        return Err(CoreError::data(
            "rank_rtol",
            None,
            format!("must be in (0, 1), got {}", cfg.rank_rtol),
        ));
    }
    // One pass over φ: finiteness, and the columns that vary (an intercept,
    // the first column equal to one non-zero value everywhere, does not).
    let (mut bad, mut varies) = (false, [false; MAX_K]);
    for row in phi.chunks_exact(k) {
        for ((v, &x), &x0) in varies.iter_mut().zip(row).zip(phi) {
            bad |= x.to_bits() & EXP == EXP;
            *v |= x != x0;
        }
    }
    if bad {
        check_finite("phi", phi, k)?;
    }
    finite("y", y, m)?;
    if let Some(w) = weights {
        finite("weights", w, 1)?;
        if let Some(i) = w.iter().position(|&v| v < 0.0) {
            return Err(CoreError::data("weights", Some(i), format!("negative weight {}", w[i])));
        }
    }
    // Internally the intercept is column 0 (columns 0 and c0 swap), eliminated first.
    let icpt = (0..k).find(|&c| phi[c] != 0.0 && !varies[c]);
    let c0 = icpt.unwrap_or(0);
    let mut ridge = [0.0; MAX_K];
    for (c, r) in ridge[..k].iter_mut().enumerate() {
        *r = cfg.ridge[if cfg.ridge.len() == 1 { 0 } else { swap(c, c0) }];
    }
    let p = Problem {
        phi,
        y,
        w: weights,
        n,
        k,
        m,
        window,
        half: window / 2,
        ridge,
        any_ridge: ridge.iter().any(|&r| r > 0.0),
        c0,
        kappa: icpt.map(|c| phi[c]),
        rtol: cfg.rank_rtol,
    };
    let mut diag = WlsDiagnostics {
        rank: vec![0; n],
        cond: vec![0.0; n],
        ..Default::default()
    };
    for i in 0..n {
        let lo = i.saturating_sub(p.half);
        let ns = (i + window - p.half).min(n) - lo;
        diag.n_samples.push(ns);
        diag.edge.push(ns < window);
    }
    let mut out = Out {
        theta: theta_out,
        rank: &mut diag.rank,
        cond: &mut diag.cond,
    };
    let simd = dispatch();
    let lanes = match (kernel, simd) {
        (Kernel::Scalar, _) => 1,
        (Kernel::Auto, Simd::Avx2Fma) => AVX2_LANES,
        _ => 4,
    };
    let seg = if lanes > 1 { n / lanes } else { 0 };
    if seg > 0 {
        match (kernel, simd) {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: dispatch() checked that the CPU has AVX2 and FMA.
            (Kernel::Auto, Simd::Avx2Fma) => unsafe { run_avx2(&p, seg, &mut out) },
            _ => run_dims::<F64x4<false>>(&p, 0, seg, seg, &mut out),
        }
    }
    run_dims::<f64>(&p, lanes * seg, 0, n - lanes * seg, &mut out);
    Ok(diag)
}

struct Problem<'a> {
    phi: &'a [f64],
    y: &'a [f64],
    w: Option<&'a [f64]>,
    n: usize,
    k: usize,
    m: usize,
    window: usize,
    half: usize,
    ridge: [f64; MAX_K], // per internal column
    any_ridge: bool,
    c0: usize,          // user column of the intercept (internal column 0)
    kappa: Option<f64>, // the intercept's value, if there is one
    rtol: f64,
}

/// The transposition `0 ↔ c0` between internal and user columns.
#[inline(always)]
fn swap(c: usize, c0: usize) -> usize {
    if c == 0 {
        c0
    } else if c == c0 {
        0
    } else {
        c
    }
}

struct Out<'a> {
    theta: &'a mut [f64],
    rank: &'a mut [usize],
    cond: &'a mut [f64],
}

#[cfg(target_arch = "x86_64")]
type Avx2Lanes = Avx2x4;
#[cfg(target_arch = "x86_64")]
const AVX2_LANES: usize = <Avx2Lanes as Lane>::LANES;
#[cfg(not(target_arch = "x86_64"))]
const AVX2_LANES: usize = 4;

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2(p: &Problem, seg: usize, out: &mut Out) {
    run_dims::<Avx2Lanes>(p, 0, seg, seg, out)
}

/// A dimension known at compile time ([`Fix`]) or at run time ([`Dyn`]).
trait Dim: Copy {
    fn new(n: usize) -> Self;
    fn n(self) -> usize;
}
#[derive(Clone, Copy)]
struct Fix<const N: usize>;
impl<const N: usize> Dim for Fix<N> {
    #[inline(always)]
    fn new(_: usize) -> Self {
        Fix
    }
    #[inline(always)]
    fn n(self) -> usize {
        N
    }
}
#[derive(Clone, Copy)]
struct Dyn(usize);
impl Dim for Dyn {
    #[inline(always)]
    fn new(n: usize) -> Self {
        Dyn(n)
    }
    #[inline(always)]
    fn n(self) -> usize {
        self.0
    }
}

/// The impedance models (c+K, c+K+B, c+K+B+M; m = 3) get compile-time sizes, so
/// the short loops of the update and the solve unroll; the rest run-time sizes.
#[inline(always)]
fn run_dims<L: Lane>(p: &Problem, first: usize, seg: usize, count: usize, out: &mut Out) {
    match (p.k, p.m) {
        (4, 3) => run::<L, Fix<4>, Fix<3>>(p, first, seg, count, out),
        (7, 3) => run::<L, Fix<7>, Fix<3>>(p, first, seg, count, out),
        (10, 3) => run::<L, Fix<10>, Fix<3>>(p, first, seg, count, out),
        _ => run::<L, Dyn, Dyn>(p, first, seg, count, out),
    }
}

const MAX_KK: usize = MAX_K * (MAX_K + 1) / 2;
const MAX_KM: usize = MAX_K * MAX_M;
/// The sums are recomputed from scratch every `BLOCK·W` windows.
const BLOCK: usize = 4;
const MAX_KPM: usize = MAX_K + MAX_M;
/// Most lanes of a lane type (`Pair<Avx2x4>`).
const MAX_LANES: usize = 8;

/// `for $j in 0..$k $body`, with `$j` a literal for `$j < 10`, so that the loops
/// of the body get constant bounds and unroll (k ≤ 10 covers the impedance
/// models); later rows run with a run-time `$j`.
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
    inv: [L; MAX_K],         // inverse pivots
    pv: [[L; MAX_K]; 2],     // the entering and the leaving sample
    yv: [[L; MAX_M]; 2],
    zb: [f64; (MAX_KM + 2) * MAX_LANES], // θ, rank, cond with the lanes contiguous
}

/// Lane `l` solves the windows `first + l·seg + step`, `step < count`, in
/// blocks of `W` steps: each block copies the samples it touches into `x`,
/// lane-interleaved (`x[((slot·(k+m+1) + column)·LANES + lane]`, slot 0 =
/// sample `first + l·seg + t0 − ⌊W/2⌋`), recomputes the sums from scratch and
/// slides them `W − 1` times.
// Inlined into the `target_feature` caller in release; own frames in debug
// builds (inlined there, the expanded rows overflow a test thread's stack).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline(never))]
fn run<L: Lane, K: Dim, M: Dim>(p: &Problem, first: usize, seg: usize, count: usize, out: &mut Out) {
    if count == 0 {
        return;
    }
    let (k, m, w, lanes) = (K::new(p.k).n(), M::new(p.m).n(), p.window, L::LANES);
    let nc = k + m + 1;
    let z0 = L::splat(0.0);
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
        inv: zk,
        pv: [zk; 2],
        yv: [zm; 2],
        zb: [0.0; (MAX_KM + 2) * MAX_LANES],
    });
    let block = BLOCK * w;
    let mut x = vec![0.0; (block + w) * nc * lanes];
    for t0 in (0..count).step_by(block) {
        let steps = block.min(count - t0);
        let lo = (first + t0) as isize - p.half as isize;
        interleave(p, k, m, lanes, lo, seg, steps + w - 1, &mut x);
        set_reference(p, k, m, &x[p.half * nc * lanes..], st);
        st.s[..k * (k + 1) / 2].fill(z0);
        st.t[..k * m].fill(z0);
        st.npos = z0;
        for q in (0..w).step_by(2) {
            let wa = load(k, m, &x[q * nc * lanes..], st, 0);
            let wb = if q + 1 < w {
                load(k, m, &x[(q + 1) * nc * lanes..], st, 1)
            } else {
                z0
            };
            rank2(k, m, st, wa, wb);
        }
        for t in 0..steps {
            if t > 0 {
                let wa = load(k, m, &x[(t + w - 1) * nc * lanes..], st, 0);
                let wb = load(k, m, &x[(t - 1) * nc * lanes..], st, 1);
                rank2(k, m, st, wa, -wb);
            }
            let i: [usize; MAX_LANES] = std::array::from_fn(|l| first + (l % lanes) * seg + t0 + t);
            solve(p, k, m, &i, st, out);
        }
    }
}

/// Copies `slots` samples from `lo + l·seg` on (lane `l`) into `x`, the
/// intercept swapped into column 0; samples outside `[0, N)` get weight 0 and
/// values 0, so edges take the interior's code path.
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
            let (row, yrow) = (&p.phi[j * k..][..k], &p.y[j * m..][..m]);
            for c in 0..k {
                xs[c * lanes + l] = row[c];
            }
            for o in 0..m {
                xs[(k + o) * lanes + l] = yrow[o];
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

/// The reference of a block: the row of its first window's centre (sample `xs`,
/// intercept column kept at 0); `g` follows from it.
#[inline(always)]
fn set_reference<L: Lane>(p: &Problem, k: usize, m: usize, xs: &[f64], st: &mut Sums<L>) {
    let Some(kappa) = p.kappa else { return };
    let lanes = L::LANES;
    for c in 0..k {
        st.r[c] = if c == 0 {
            L::splat(0.0)
        } else {
            L::load(&xs[c * lanes..])
        };
        st.g[c] = if c == 0 {
            L::splat(1.0)
        } else {
            st.r[c] * L::splat(-1.0 / kappa)
        };
    }
    for o in 0..m {
        st.yr[o] = L::load(&xs[(k + o) * lanes..]);
    }
}

/// Loads the sample at `xs` about the reference into `pv[slot]`, `yv[slot]`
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

/// Entry `(j, i)`, `i ≥ j`, of the normal matrix in local coordinates, with the
/// ridge when `ridged` (the intercept's penalty ρ₀θ₀² = ρ₀(gᵀθ' + y_r/κ)² adds ρ₀ggᵀ).
#[inline(always)]
fn entry<L: Lane>(p: &Problem, st: &Sums<L>, packed: usize, j: usize, i: usize, ridged: bool) -> L {
    let mut a = st.s[packed];
    if ridged {
        if p.kappa.is_some() {
            a += L::splat(p.ridge[0]) * st.g[j] * st.g[i];
        }
        if i == j && (p.kappa.is_none() || j != 0) {
            a += L::splat(p.ridge[j]);
        }
    }
    a
}

/// Crout LDLᵀ `A = Rᵀ D R` (R unit upper; Golub & Van Loan §4.1) of the normal
/// matrix, row by row as dot products, so the sums stay in registers. With
/// `rhs` the `m` right-hand sides ride along as extra columns (forward
/// substitution) and the solution is left in `st.z`.
///
/// Jacobi equilibration `Â = D A D`, `D = diag(A)^(-1/2)` (van der Sluis 1969)
/// is applied implicitly: the pivots of `Â` are `d_j / A_jj`, and LDLᵀ commutes
/// with diagonal scaling (its rounding errors are bounded by `κ(Â)`, not
/// `κ(A)`: Demmel 1989), so only the pivot test needs it. A pivot of `Â` at or
/// below `tol` gets `inv = 0`: the column is dropped (no elimination with it,
/// coefficient 0). With `centred` (intercept in column 0) the later pivots are
/// taken relative to the column's weighted variance in the window (its diagonal
/// once the intercept is eliminated): the pivots of the correlation matrix,
/// whatever the reference; a variance at or below `tol·A_jj` is a zero pivot.
/// Returns (pivots above `tol`, min, max of 1/pivot over them) of `Â`.
#[allow(clippy::too_many_arguments)]
// Inlined into the `target_feature` caller in release; own frames in debug
// builds (inlined there, the expanded rows overflow a test thread's stack).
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
    let (ridged, rhs) = (RIDGED, RHS);
    let (z0, one, tolv) = (L::splat(0.0), L::splat(1.0), L::splat(tol));
    let (mut rank, mut lo, mut hi) = (z0, L::splat(f64::INFINITY), z0);
    let (n, ncol) = (k + m, if rhs { k + m } else { k });
    let rho = L::splat(p.ridge[0] / p.kappa.unwrap_or(1.0));
    let mut coef = [z0; MAX_K];
    rows!(k, |j| {
        let off = j * k - j * j.saturating_sub(1) / 2; // packed offset of row j
        for (q, cq) in coef.iter_mut().enumerate().take(j) {
            *cq = st.e[q * n + j] * st.inv[q];
        }
        let ajj = entry(p, st, off, j, j, ridged);
        for i in j..ncol {
            let mut acc = if i < k {
                entry(p, st, off + i - j, j, i, ridged)
            } else {
                let b = st.t[j * m + i - k];
                if ridged && p.kappa.is_some() {
                    b - rho * st.g[j] * st.yr[i - k]
                } else {
                    b
                }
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
    if rhs {
        // Back substitution R x = D⁻¹u by columns: once x_j is known it leaves
        // every earlier row (short dependency chains, sums in registers).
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

/// Solves the windows `i` and writes θ, rank and cond.
// Inlined into the `target_feature` caller in release; own frames in debug
// builds (inlined there, the expanded rows overflow a test thread's stack).
#[cfg_attr(not(debug_assertions), inline(always))]
#[cfg_attr(debug_assertions, inline(never))]
fn solve<L: Lane>(p: &Problem, k: usize, m: usize, i: &[usize; MAX_LANES], st: &mut Sums<L>, out: &mut Out) {
    let kf = L::splat(k as f64);
    let centred = p.kappa.is_some();
    let (rank, lo, hi) = if p.any_ridge {
        factor::<L, false, false>(p, k, m, st, p.rtol, centred)
    } else {
        factor::<L, false, true>(p, k, m, st, p.rtol, centred)
    };
    let rank = rank.min(st.npos);
    let cond = L::select(kf.le(rank), hi / lo, L::splat(f64::INFINITY)); // max/min pivot
    let mut solved = rank;
    if p.any_ridge {
        // The ridged matrix is positive definite unless a penalty-free column is
        // degenerate: only a numerically zero pivot stops it.
        solved = factor::<L, true, true>(p, k, m, st, 16.0 * k as f64 * f64::EPSILON, false)
            .0
            .min(st.npos);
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
    let mut buf = [0.0; MAX_LANES];
    for c in 0..k {
        let row = swap(c, p.c0) * m;
        for j in 0..m {
            st.z[c * m + j].store(&mut buf);
            for (&il, &x) in i.iter().zip(&buf).take(L::LANES) {
                out.theta[il * k * m + row + j] = x;
            }
        }
    }
    let (mut rb, mut cb) = ([0.0; MAX_LANES], [0.0; MAX_LANES]);
    rank.store(&mut rb);
    cond.store(&mut cb);
    for (l, &il) in i.iter().enumerate().take(L::LANES) {
        out.rank[il] = rb[l] as usize;
        out.cond[il] = cb[l];
    }
}
