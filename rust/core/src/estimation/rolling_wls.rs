//! Rolling weighted least squares: for every sample `i`, the ridge-regularised
//! weighted least-squares fit over the window `[i − ⌊W/2⌋, i − ⌊W/2⌋ + W) ∩ [0, N)`
//! (DESIGN.md, Method / Impedance estimation).
//!
//! Method. The normal equations `S = Σ w φ'φ'ᵀ`, `T = Σ w φ' y'ᵀ` slide by one
//! rank-2 update per window (add the entering sample, subtract the leaving one)
//! and are recomputed from scratch every `W`…`4W` windows, so rounding cannot
//! drift (amortised `O(k²)` per window).
//! When `φ` has an intercept (a column equal to one non-zero `κ` everywhere) the
//! other columns and `y` are taken about a local reference `r` (the centre row
//! of the first window at each recompute): a tool moving micrometres around a
//! 0.5 m offset keeps its digits (the normal equations square the condition
//! number, Golub & Van Loan §5.3; centring removes the offset's share of it).
//! The reparametrisation is exact: `θ_c` (c ≠ 0) is unchanged and
//! `θ_0 = θ'_0 + (y_r − Σ_c r_c θ_c)/κ`; a ridge on `θ_0` becomes
//! `ρ₀(gᵀθ' + y_r/κ)²` with `g = (1, −r_1/κ, …)` and is added as such.
//! Each window is solved by a Jacobi-equilibrated LDLᵀ (Crout) whose pivots give
//! the rank and condition diagnostics (see [`WlsDiagnostics`]).
//!
//! Layout. The windows are cut into four contiguous segments, one per SIMD
//! lane; the lanes slide in lock step, so the update and the solve are
//! vectorised without transposition; the last `N mod 4` windows run the same
//! code on `f64`. Work per window: `O(k²)` for the sums, `O(k³ + k²m)` for the
//! solve; no allocation per window.

mod kernel;

use std::mem::MaybeUninit;

use crate::error::{check_finite, CoreError, Result};
use crate::uninit::as_uninit;
use kernel::{swap, Out, Problem};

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
    /// Rank tolerance `τ ∈ (0, 1)`: a pivot of the LDLᵀ of the equilibrated
    /// (unit-diagonal) normal matrix at or below `τ` is rank deficient, i.e. a
    /// column whose part outside the span of the preceding columns is below
    /// `√τ` (1e-5 by default) of its norm. With an intercept the pivots are
    /// relative to each column's weighted variance in the window, and a column
    /// whose variance is below `τ` times its mean square is rank deficient.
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
    /// Numerical rank of the unridged normal matrix: the pivots above
    /// `rank_rtol`, and at most the number of samples of positive weight.
    pub rank: Vec<usize>,
    /// `max pivot / min pivot` of the LDLᵀ of the unridged equilibrated normal
    /// matrix `Â = D S D`: a lower bound on its 2-norm condition number, which
    /// is the square of that of the weighted, column-scaled regressor; `∞` when
    /// `rank < k`. With an intercept, `Â` is the weighted correlation matrix of
    /// the other columns (centred on their window mean, unit variance) bordered
    /// by the intercept: it does not depend on offsets, units or the reference.
    pub cond: Vec<f64>,
    /// The window was clipped by the start or the end of the data.
    pub edge: Vec<bool>,
}

/// Which kernel to run (tests compare them; users want [`Kernel::Auto`]).
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// 4 lanes, AVX2 + FMA when the CPU has them.
    Auto,
    /// `f64` for every window.
    Scalar,
    /// 4 portable lanes without FMA, whatever the CPU.
    Baseline4,
}

/// Rolling WLS on flat row-major slices: `phi` (n,k), `y` (n,m), `weights` (n)
/// or `None` for ones, `ridge` of length 1 or `k`; writes `theta_out` (n,k,m),
/// `theta[i,c,j]` being the coefficient of `φ_c` for output `j` in the window of
/// sample `i` (`y_j ≈ Σ_c θ[i,c,j] φ_c`). A window is NaN when it has fewer than
/// `k` samples of positive weight, or when it is rank deficient and every ridge
/// is 0; with a ridge, rank-deficient windows get the ridge solution.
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

/// [`rolling_wls_with`] into an uninitialised `theta_out` (e.g. a fresh
/// NumPy array): on `Ok` every element has been written, on `Err` none.
#[allow(clippy::too_many_arguments)]
pub fn rolling_wls_into(
    phi: &[f64],
    y: &[f64],
    n: usize,
    k: usize,
    m: usize,
    weights: Option<&[f64]>,
    cfg: &WlsConfig,
    theta_out: &mut [MaybeUninit<f64>],
) -> Result<WlsDiagnostics> {
    let diag = run(phi, y, n, k, m, weights, cfg, theta_out, Kernel::Auto, true)?;
    Ok(diag.unwrap_or_default())
}

/// [`rolling_wls_into`] without the diagnostics, for callers that want θ
/// only: with a ridge, each window then factors only its ridged normal
/// matrix (the unridged one, which only the rank and cond diagnostics need,
/// is skipped). θ is bit for bit the same as with diagnostics.
#[allow(clippy::too_many_arguments)]
pub fn rolling_wls_theta_into(
    phi: &[f64],
    y: &[f64],
    n: usize,
    k: usize,
    m: usize,
    weights: Option<&[f64]>,
    cfg: &WlsConfig,
    theta_out: &mut [MaybeUninit<f64>],
) -> Result<()> {
    run(phi, y, n, k, m, weights, cfg, theta_out, Kernel::Auto, false).map(|_| ())
}

/// One pass over φ (`n ≥ 1` rows of `k`): whether an entry is non-finite,
/// and which columns vary (for the intercept). The impedance models' `k`
/// get compile-time rows, so the pass vectorises across the columns.
fn scan_phi(phi: &[f64], k: usize) -> (bool, [bool; MAX_K]) {
    match k {
        4 => scan_rows::<4>(phi),
        7 => scan_rows::<7>(phi),
        10 => scan_rows::<10>(phi),
        _ => {
            let (mut bad, mut varies) = (false, [false; MAX_K]);
            for row in phi.chunks_exact(k) {
                for ((v, &x), &x0) in varies.iter_mut().zip(row).zip(phi) {
                    bad |= x.to_bits() & EXP == EXP;
                    *v |= x != x0;
                }
            }
            (bad, varies)
        }
    }
}

/// All exponent bits: ±∞ or NaN.
const EXP: u64 = 0x7ff << 52;

fn scan_rows<const K: usize>(phi: &[f64]) -> (bool, [bool; MAX_K]) {
    let first = phi.first_chunk::<K>().copied().unwrap_or([0.0; K]).map(f64::to_bits);
    let (mut inf, mut diff) = ([0u64; K], [0u64; K]);
    // (`chunks_exact(K)` always yields `[f64; K]`s.)
    for row in phi.chunks_exact(K).filter_map(|r| <&[f64; K]>::try_from(r).ok()) {
        for c in 0..K {
            let b = row[c].to_bits();
            inf[c] |= u64::from(b & EXP == EXP);
            // Bitwise: for the first value κ ≠ 0 (an intercept candidate)
            // equal bits ⇔ equal values.
            diff[c] |= b ^ first[c];
        }
    }
    let mut varies = [false; MAX_K];
    for c in 0..K {
        varies[c] = diff[c] != 0;
    }
    (inf.iter().any(|&x| x != 0), varies)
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
    let diag = run(phi, y, n, k, m, weights, cfg, as_uninit(theta_out), kernel, true)?;
    Ok(diag.unwrap_or_default())
}

/// [`rolling_wls_theta_into`] on a chosen [`Kernel`] (for tests).
#[doc(hidden)]
#[allow(clippy::too_many_arguments)]
pub fn rolling_wls_theta_kernel(
    phi: &[f64],
    y: &[f64],
    n: usize,
    k: usize,
    m: usize,
    weights: Option<&[f64]>,
    cfg: &WlsConfig,
    theta_out: &mut [f64],
    kernel: Kernel,
) -> Result<()> {
    run(phi, y, n, k, m, weights, cfg, as_uninit(theta_out), kernel, false).map(|_| ())
}

#[allow(clippy::too_many_arguments)]
fn run(
    phi: &[f64],
    y: &[f64],
    n: usize,
    k: usize,
    m: usize,
    weights: Option<&[f64]>,
    cfg: &WlsConfig,
    theta_out: &mut [MaybeUninit<f64>],
    kernel: Kernel,
    diagnostics: bool,
) -> Result<Option<WlsDiagnostics>> {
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
    let nr = cfg.ridge.len();
    if nr != 1 && nr != k {
        return Err(CoreError::shape(
            "ridge",
            format!("1 or k = {k} values"),
            format!("{nr} values"),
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
    let (bad, varies) = scan_phi(phi, k);
    if bad {
        check_finite("phi", phi, k)?;
    }
    check_finite("y", y, m)?;
    if let Some(w) = weights {
        check_finite("weights", w, 1)?;
        if let Some(i) = w.iter().position(|&v| v < 0.0) {
            return Err(CoreError::data("weights", Some(i), format!("negative weight {}", w[i])));
        }
    }
    // The intercept: the first column equal to one non-zero value everywhere.
    // Internally it is column 0 (columns 0 and c0 swap) and is eliminated first.
    let icpt = (0..k).find(|&c| phi[c] != 0.0 && !varies[c]);
    let c0 = icpt.unwrap_or(0);
    let mut ridge = [0.0; MAX_K];
    for (c, r) in ridge[..k].iter_mut().enumerate() {
        *r = cfg.ridge[if nr == 1 { 0 } else { swap(c, c0) }];
    }
    let half = window / 2;
    let p = Problem {
        phi,
        y,
        w: weights,
        n,
        k,
        m,
        window,
        half,
        ridge,
        any_ridge: ridge.iter().any(|&r| r > 0.0),
        c0,
        kappa: icpt.map(|c| phi[c]),
        rtol: cfg.rank_rtol,
        diagnostics,
    };
    if !diagnostics {
        let mut out = Out {
            theta: theta_out,
            rank: &mut [],
            cond: &mut [],
        };
        kernel::run_all(&p, kernel, &mut out);
        return Ok(None);
    }
    let mut diag = WlsDiagnostics {
        rank: vec![0; n],
        cond: vec![0.0; n],
        ..Default::default()
    };
    diag.n_samples = (0..n)
        .map(|i| (i + window - half).min(n) - i.saturating_sub(half))
        .collect();
    diag.edge = diag.n_samples.iter().map(|&ns| ns < window).collect();
    let mut out = Out {
        theta: theta_out,
        rank: &mut diag.rank,
        cond: &mut diag.cond,
    };
    kernel::run_all(&p, kernel, &mut out);
    Ok(Some(diag))
}
