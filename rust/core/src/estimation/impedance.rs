//! Impedance estimation: for every sample, the environment's
//! `f = c + K p + B p' + M p''` fitted over a window of time (the poster's
//! "offline impedance estimation", DESIGN.md § Method).
//!
//! Pipeline:
//! 1. `t` must be uniform (within `uniform_rtol`); windows are in seconds.
//! 2. Savitzky–Golay filtering gives the smoothed position, velocity and
//!    acceleration; the *same* smoothing filter is applied to the force, so
//!    the linear model holds exactly between the filtered signals (an LTI
//!    filter commutes with `c + K p + …`) while the position noise entering
//!    the regressor — the errors-in-variables bias `K σ²_noise/σ²_motion` —
//!    shrinks by the filter's noise gain.
//! 3. Principal directions of the whole recording that hardly moved (a
//!    planar arm's y: RMS below `1e-4` of the largest, or no more than twice
//!    the position noise estimated along that direction, i.e. white-noise
//!    like) are *unexcited*: they are left out of the regression and
//!    reported, instead of being fitted to noise.
//! 4. Rolling weighted least squares ([`rolling_wls`](super::rolling_wls))
//!    on `φ = [1, q, q', q'']` with `q` the excited coordinates; the
//!    intercept is never penalised by the ridge.
//! 5. Per window: conditioning and rank (from the solver), the RMS excursion
//!    along the window's principal directions ([`rolling_excitation`]), and
//!    the verdict `identifiable`.

use super::excitation::{rolling_excitation, Excitation};
use super::rolling_wls::{rolling_wls_with, WlsConfig, RANK_RTOL};
use super::savgol::{check_uniform, SavGol};
use crate::error::{check_finite, CoreError, Result};
use crate::linalg::svd3;

/// Which terms of `f = c + K p + B p' + M p''` are fitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub enum Model {
    /// `c + K p`.
    K,
    /// `c + K p + B p'`.
    KB,
    /// `c + K p + B p' + M p''`.
    KBM,
}

impl Model {
    /// Number of 3-vector regressors besides the intercept (1, 2 or 3).
    pub fn terms(self) -> usize {
        match self {
            Model::K => 1,
            Model::KB => 2,
            Model::KBM => 3,
        }
    }

    /// Parses `"K"`, `"KB"`, `"KBM"`.
    pub fn parse(s: &str) -> Result<Model> {
        match s {
            "K" => Ok(Model::K),
            "KB" => Ok(Model::KB),
            "KBM" => Ok(Model::KBM),
            _ => Err(CoreError::data(
                "model",
                None,
                format!("expected \"K\", \"KB\" or \"KBM\", got {s:?}"),
            )),
        }
    }
}

/// Settings of [`estimate_impedance`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ImpedanceConfig {
    /// Estimation window, s.
    pub window: f64,
    /// The fitted model.
    pub model: Model,
    /// Ridge penalty on every coefficient but the intercept (0 = none:
    /// unidentifiable windows are then NaN rather than biased).
    pub ridge: f64,
    /// Savitzky–Golay window for smoothing and derivatives, s (widened to at
    /// least `order + 2` samples).
    pub derivative_window: f64,
    /// Savitzky–Golay polynomial order.
    pub derivative_order: usize,
    /// Largest relative step deviation of `t` from uniform sampling.
    pub uniform_rtol: f64,
    /// A window is identifiable only if its condition estimate is below this.
    pub cond_max: f64,
    /// A window is identifiable only if it moved more than this many times
    /// the position noise along each fitted direction (the errors-in-variables
    /// bias is about `1/snr²`).
    pub excitation_snr: f64,
    /// Position noise (m, standard deviation) of the sensor, if known;
    /// otherwise it is estimated from third differences of `p` (an upper
    /// bound when the motion has content near the Nyquist frequency).
    pub position_noise: Option<f64>,
    /// Directions whose RMS motion is below this fraction of the largest
    /// are unexcited.
    pub relative_excitation_min: f64,
}

impl Default for ImpedanceConfig {
    fn default() -> Self {
        ImpedanceConfig {
            window: 0.3,
            model: Model::K,
            ridge: 0.0,
            derivative_window: 0.031,
            derivative_order: 5,
            uniform_rtol: 0.01,
            cond_max: 1e10,
            excitation_snr: 3.0,
            position_noise: None,
            relative_excitation_min: 1e-4,
        }
    }
}

/// The estimate: per sample, the fitted impedance of the window around it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImpedanceEstimate {
    /// Force offset `c` (N).
    pub c: Vec<[f64; 3]>,
    /// Stiffness `K[i][a][b] = ∂f_a/∂p_b` (N/m); `K d = 0` along unexcited directions `d`.
    pub k: Vec<[[f64; 3]; 3]>,
    /// Damping (N·s/m); NaN when the model does not fit it.
    pub b: Vec<[[f64; 3]; 3]>,
    /// Mass (kg); NaN when the model does not fit it.
    pub m: Vec<[[f64; 3]; 3]>,
    /// Window length used, samples.
    pub window_samples: usize,
    /// Sampling period of `t`, s.
    pub dt: f64,
    /// Condition estimate of each window's equilibrated normal matrix.
    pub cond: Vec<f64>,
    /// Numerical rank of each window's normal matrix (full = `1 + terms·excited`).
    pub rank: Vec<usize>,
    /// Number of regressors `k` (full rank).
    pub n_regressors: usize,
    /// The window was clipped by the start or end of the data.
    pub edge: Vec<bool>,
    /// Full rank, well conditioned, and every excited direction moved by more
    /// than `excitation_snr` noise levels inside the window.
    pub identifiable: Vec<bool>,
    /// Per-window excursions along principal directions.
    pub excitation: Excitation,
    /// Estimated position noise (m, standard deviation) per base axis.
    pub noise_std: [f64; 3],
    /// Unit directions of the whole recording that were never excited (left
    /// out of the fit).
    pub unexcited: Vec<[f64; 3]>,
    /// Unit directions that were excited and fitted.
    pub excited: Vec<[f64; 3]>,
}

fn check_len(field: &str, len: usize, n: usize, cols: usize) -> Result<()> {
    if len == n * cols {
        Ok(())
    } else {
        Err(CoreError::shape(
            field,
            format!("(N,{cols}) with N = {n}"),
            format!("{} values", len),
        ))
    }
}

/// Estimates the impedance of the environment around every sample.
///
/// `t` (N), `p` (N,3) and `f` (N,3) row-major; `weights` (N) optional, ≥ 0.
/// Errors: non-finite or mis-shaped data, non-increasing or non-uniform `t`
/// (resample first), a window shorter than the model needs or longer than
/// the recording.
pub fn estimate_impedance(
    t: &[f64],
    p: &[f64],
    f: &[f64],
    weights: Option<&[f64]>,
    cfg: &ImpedanceConfig,
) -> Result<ImpedanceEstimate> {
    let n = t.len();
    check_len("p", p.len(), n, 3)?;
    check_len("f", f.len(), n, 3)?;
    check_finite("t", t, 1)?;
    check_finite("p", p, 3)?;
    check_finite("f", f, 3)?;
    if let Some(w) = weights {
        check_len("weights", w.len(), n, 1)?;
        check_finite("weights", w, 1)?;
        if let Some(i) = w.iter().position(|&x| x < 0.0) {
            return Err(CoreError::data("weights", Some(i), format!("negative weight {}", w[i])));
        }
    }
    for (name, v) in [("window", cfg.window), ("derivative_window", cfg.derivative_window)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CoreError::data(
                name,
                None,
                format!("must be a positive duration in s, got {v}"),
            ));
        }
    }
    if !(cfg.ridge.is_finite() && cfg.ridge >= 0.0) {
        return Err(CoreError::data(
            "ridge",
            None,
            format!("must be finite and ≥ 0, got {}", cfg.ridge),
        ));
    }
    let dt = check_uniform(t, cfg.uniform_rtol)?;

    // Savitzky–Golay: smoothed position, velocity, acceleration; smoothed force.
    let min_half = cfg.derivative_order / 2 + 1;
    let half = ((cfg.derivative_window / dt / 2.0).round() as usize).max(min_half);
    // `half > (n − 1) / 2` is `2 half + 1 > n` without overflow (a window of 1e300 s).
    if half > n.saturating_sub(1) / 2 {
        return Err(CoreError::data(
            "t",
            None,
            format!(
                "{n} samples are fewer than the {}-sample derivative filter",
                half.saturating_mul(2).saturating_add(1)
            ),
        ));
    }
    let sg = SavGol::new(half, cfg.derivative_order)?;
    let ps = sg.apply(p, n, 3, 0, dt)?;
    let fs = sg.apply(f, n, 3, 0, dt)?;
    let vs = if cfg.model.terms() >= 2 {
        sg.apply(p, n, 3, 1, dt)?
    } else {
        Vec::new()
    };
    let acc = if cfg.model.terms() >= 3 {
        sg.apply(p, n, 3, 2, dt)?
    } else {
        Vec::new()
    };

    // Principal directions of the whole recording's motion.
    let mean: [f64; 3] = std::array::from_fn(|a| (0..n).map(|i| p[3 * i + a]).sum::<f64>() / n as f64);
    let mut cov = [[0.0; 3]; 3];
    for i in 0..n {
        for a in 0..3 {
            for b in 0..3 {
                cov[a][b] += (p[3 * i + a] - mean[a]) * (p[3 * i + b] - mean[b]) / n as f64;
            }
        }
    }
    let dec = svd3(&cov);
    let dirs = dec.vt;

    // Position noise along each principal direction: given, or from the
    // median absolute third difference of the motion along it (for white
    // noise Δ³x has variance 20σ², and MAD/0.6745 estimates a σ). Along its
    // own direction, band-limited motion leaks little into this estimate,
    // which is why it is not done per base axis.
    let noise_dir: [f64; 3] = match cfg.position_noise {
        Some(sigma) => {
            if !(sigma.is_finite() && sigma >= 0.0) {
                return Err(CoreError::data(
                    "position_noise",
                    None,
                    format!("must be finite and ≥ 0, got {sigma}"),
                ));
            }
            [sigma; 3]
        }
        None => std::array::from_fn(|j| {
            let x = |i: usize| (0..3).map(|a| dirs[j][a] * p[3 * i + a]).sum::<f64>();
            let mut d3: Vec<f64> = (3..n)
                .map(|i| (x(i) - 3.0 * x(i - 1) + 3.0 * x(i - 2) - x(i - 3)).abs())
                .collect();
            if d3.is_empty() {
                return 0.0;
            }
            let mid = d3.len() / 2;
            let (_, med, _) = d3.select_nth_unstable_by(mid, |x, y| x.total_cmp(y));
            *med / 0.6745 / 20f64.sqrt()
        }),
    };
    // σ along any unit u: √Σⱼ (u·dⱼ)² σⱼ².
    let noise_along = |u: &[f64; 3]| -> f64 {
        (0..3)
            .map(|j| ((0..3).map(|a| u[a] * dirs[j][a]).sum::<f64>() * noise_dir[j]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let noise_std: [f64; 3] = std::array::from_fn(|a| {
        let mut e = [0.0; 3];
        e[a] = 1.0;
        noise_along(&e)
    });

    // Excited directions: white-noise-like motion has rms ≈ σ̂ (ratio ~1),
    // band-limited motion well below Nyquist has rms ≳ 4σ̂, so 2 separates
    // them; a known sensor noise is trusted with the full `excitation_snr`.
    let rms_max = dec.s[0].max(0.0).sqrt();
    let scale = mean.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1.0);
    let snr = if cfg.position_noise.is_some() {
        cfg.excitation_snr
    } else {
        2.0
    };
    let (mut excited, mut unexcited) = (Vec::new(), Vec::new());
    for j in 0..3 {
        let rms = dec.s[j].max(0.0).sqrt();
        if rms <= cfg.relative_excitation_min * rms_max || rms <= 1e-12 * scale || rms <= snr * noise_dir[j] {
            unexcited.push(dirs[j]);
        } else {
            excited.push(dirs[j]);
        }
    }
    let r = excited.len();
    let terms = cfg.model.terms();
    let k = 1 + terms * r;

    let window_samples = (cfg.window / dt).round() as usize;
    if window_samples < k.max(2) || window_samples > n {
        return Err(CoreError::data(
            "window",
            None,
            format!(
                "{} s is {window_samples} samples at dt = {dt:.3e} s; model {:?} needs {} ≤ window ≤ {n} samples",
                cfg.window,
                cfg.model,
                k.max(2)
            ),
        ));
    }

    // Regressor φ = [1, Dᵀ(p − p̄), Dᵀ p', Dᵀ p''] over the excited directions D.
    let mut phi = vec![0.0; n * k];
    let series: [&[f64]; 3] = [&ps, &vs, &acc];
    for i in 0..n {
        let row = &mut phi[i * k..(i + 1) * k];
        row[0] = 1.0;
        for (term, x) in series.iter().enumerate().take(terms) {
            let centre = if term == 0 { mean } else { [0.0; 3] };
            for (j, d) in excited.iter().enumerate() {
                row[1 + term * r + j] = (0..3).map(|a| d[a] * (x[3 * i + a] - centre[a])).sum();
            }
        }
    }
    let mut ridge = vec![cfg.ridge; k];
    ridge[0] = 0.0;
    let wls = WlsConfig {
        window: window_samples,
        ridge,
        rank_rtol: RANK_RTOL,
    };
    let mut theta = vec![0.0; n * k * 3];
    let diag = rolling_wls_with(&phi, &fs, n, k, 3, weights, &wls, &mut theta)?;

    // Back to the base frame: the coefficient row of (term, j) times dⱼᵀ.
    let nan3 = [[f64::NAN; 3]; 3];
    let mut est = ImpedanceEstimate {
        c: vec![[0.0; 3]; n],
        k: vec![[[0.0; 3]; 3]; n],
        b: vec![if terms >= 2 { [[0.0; 3]; 3] } else { nan3 }; n],
        m: vec![if terms >= 3 { [[0.0; 3]; 3] } else { nan3 }; n],
        window_samples,
        dt,
        n_regressors: k,
        noise_std,
        ..Default::default()
    };
    for i in 0..n {
        let th = &theta[i * k * 3..(i + 1) * k * 3]; // (k, 3): th[c*3 + out]
        let mut mats = [[[0.0; 3]; 3]; 3];
        for (term, mat) in mats.iter_mut().enumerate().take(terms) {
            for (j, d) in excited.iter().enumerate() {
                let row = 1 + term * r + j;
                for out in 0..3 {
                    for a in 0..3 {
                        mat[out][a] += th[row * 3 + out] * d[a];
                    }
                }
            }
        }
        // c is the intercept about the mean position: c = θ₀ − K p̄.
        est.c[i] = std::array::from_fn(|out| th[out] - (0..3).map(|a| mats[0][out][a] * mean[a]).sum::<f64>());
        est.k[i] = mats[0];
        if terms >= 2 {
            est.b[i] = mats[1];
        }
        if terms >= 3 {
            est.m[i] = mats[2];
        }
    }

    // Window excitation and the identifiability verdict.
    let ps3: Vec<[f64; 3]> = (0..n).map(|i| [ps[3 * i], ps[3 * i + 1], ps[3 * i + 2]]).collect();
    let excitation = rolling_excitation(&ps3, weights, window_samples);
    est.identifiable = (0..n)
        .map(|i| {
            // The r-th principal direction of the window, against the noise along it.
            let moved = r == 0 || {
                let d = excitation.directions[i][r - 1];
                excitation.rms[i][r - 1] > cfg.excitation_snr * noise_along(&d)
            };
            diag.rank[i] == k && diag.cond[i] < cfg.cond_max && moved && theta[i * k * 3].is_finite()
        })
        .collect();
    est.cond = diag.cond;
    est.rank = diag.rank;
    est.edge = diag.edge;
    est.excitation = excitation;
    est.excited = excited;
    est.unexcited = unexcited;
    Ok(est)
}
