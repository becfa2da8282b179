//! The constraint of a whole segment from one pooled fit (DESIGN.md §
//! Constraints), rather than from per-window decisions.
//!
//! A tool pressed on a stiff surface moves along the normal only as much as
//! the push varies (`ΔF/k`: tens of µm over seconds, a few µm inside one
//! 0.3 s window, near the position noise). Windows are then rarely
//! identifiable along the normal, and at an edge a window sees one
//! combination of the two normals at a time. Over the whole segment the
//! push varies enough: one fit `g = c + K (p − p̄)` over all of its samples
//! identifies `K` along every direction the tool moved in.
//!
//! Friction (DESIGN.md: it tilts the force, and leaks into `K` at stroke
//! reversals) is handled before the fit. While sliding, Coulomb friction on
//! the environment lies along the sliding velocity `v̂`, which is tangent to
//! every surface touched, so `g = f − (f·v̂) v̂` is the constraint force
//! alone; samples where the tool sticks or turns (slow, where the bristle
//! spring and the reversal act) or moves into / out of the surface (`v̂`
//! along the force) are left out. Without sliding (a press) all samples are
//! used and each constrained direction must carry push
//! ([`surface_count`](super::constraints::surface_count)'s test).
//!
//! The fit uses only the directions these samples moved in (by more than
//! `snr` position-noise levels), not those the whole recording excited: a
//! press with a sideways wobble moves along x only during the approach, and
//! fitting x on noise tilts K. When the sliding samples did not move along
//! the push (the tool sinks in while it sticks, and slides only in the
//! wobble), the fit falls back to all samples with the push test.
//!
//! A press's single normal is the push's own response, the row `uᵀK` (`u`
//! the mean push), not the top singular vector of `K`: while the tool sticks
//! or creeps, the tangential rows carry friction that correlates with the
//! position, and with a tremor of a few µm such a row dominated `K` (normals
//! 29–63° off). It is kept only where the data pin its tilt (see `pinned`);
//! otherwise the normal is the push direction, not identified.

use super::vec::{dot, mat_mul, matvec_t, projector, quad, M3};
use super::windows::Constraint;
use crate::linalg::svd3;
use nalgebra::DMatrix;

/// The recording as the pooled fit needs it.
pub struct PoolInput<'a> {
    /// Smoothed positions, m.
    pub p: &'a [[f64; 3]],
    /// Velocities, m/s.
    pub v: &'a [[f64; 3]],
    /// Forces with the free-space force removed, N.
    pub f: &'a [[f64; 3]],
    /// The directions the recording moved in (the fit's regressors).
    pub excited: &'a [[f64; 3]],
    /// Position noise σ per base axis, m.
    pub noise_std: [f64; 3],
}

/// Settings of [`pooled_constraint`].
pub struct PoolSettings {
    /// A direction is constrained when its stiffness is at least this
    /// fraction of the largest.
    pub ratio: f64,
    /// Push share of [`AnalysisSettings::push_share`](super::AnalysisSettings::push_share).
    pub push_share: f64,
    /// A constrained direction must have moved this many noise σ.
    pub snr: f64,
    /// Samples left out at each end of the span (onset / release transients).
    pub margin: usize,
    /// Samples per independent residual (the smoothing window).
    pub correlation: usize,
    /// Sliding: faster than this, m/s ([`AnalysisSettings::slide_speed_min`](super::AnalysisSettings::slide_speed_min)).
    pub slide_speed_min: f64,
    /// … and than this fraction of the 90th-percentile speed.
    pub slide_speed_fraction: f64,
    /// … and across the force: `|v̂·ĝ| ≤` this.
    pub slide_across_max: f64,
    /// Largest tilt of a press's normal the data may leave uncertain, rad.
    pub tilt_tolerance: f64,
    /// Standard errors of a significant test.
    pub significance: f64,
}

/// A segment's pooled constraint.
#[derive(Clone, Debug, PartialEq)]
pub struct Pooled {
    /// Directions (by decreasing stiffness, sign not yet fixed) and stiffness.
    pub constraint: Constraint,
    /// Every constrained direction moved more than `snr` noise σ.
    pub identified: bool,
    /// The count is settled: the next direction moved enough to show it is
    /// soft (within 3 standard errors). A short stretch that did not is no
    /// evidence of a change of the constrained set.
    pub conclusive: bool,
    /// The samples that entered the fit.
    pub samples: Vec<usize>,
    /// The fit's error model, for the stiffness and tilt of any direction.
    pub errors: FitErrors,
}

/// The pooled fit's stiffness and what its residuals say of its precision.
#[derive(Clone, Debug, PartialEq)]
pub struct FitErrors {
    /// The fitted stiffness `K`, N/m.
    pub k: M3,
    /// Residual force covariance, N².
    pub resid: M3,
    /// `C_pp⁺` on the excited span, 1/m².
    pub pinv: M3,
    /// Independent samples (samples over the correlation length).
    pub n_eff: f64,
}

impl FitErrors {
    /// `dᵀ K d`, N/m.
    pub fn stiffness(&self, d: &[f64; 3]) -> f64 {
        quad(&self.k, d)
    }

    /// Standard error of `dᵀ K d`, N/m.
    pub fn stiffness_se(&self, d: &[f64; 3]) -> f64 {
        (quad(&self.resid, d).max(0.0) * quad(&self.pinv, d).max(0.0) / self.n_eff).sqrt()
    }

    /// Standard error of the tilt of the normal `d` from the stiffness
    /// (`|dᵀ K t| / dᵀ K d` across it), rad.
    pub fn tilt_se(&self, d: &[f64; 3]) -> f64 {
        self.span_tilt_se(d, &[*d])
    }

    /// Standard error of the tilt of `d`, one of the orthonormal `span`,
    /// out of that span (toward the free directions), rad: what an edge's
    /// pair pins (inside the span an isotropic edge leaves them free).
    pub fn span_tilt_se(&self, d: &[f64; 3], span: &[[f64; 3]]) -> f64 {
        let pr = projector(span);
        let across: M3 = std::array::from_fn(|a| std::array::from_fn(|b| f64::from(a == b) - pr[a][b]));
        let widest = svd3(&mat_mul(&mat_mul(&across, &self.pinv), &across)).s[0].max(0.0);
        let kd = quad(&self.k, d);
        if kd <= 0.0 {
            return std::f64::consts::FRAC_PI_2;
        }
        ((quad(&self.resid, d).max(0.0) * widest / self.n_eff).sqrt() / kd).atan()
    }
}

/// The samples of `a..=b` (less the margin) that enter the fit, each with
/// its force `g` (bias removed; friction removed when sliding), whether
/// they are the sliding ones, and whether the tool slid at all.
fn samples(
    r: &PoolInput,
    (a, b): (usize, usize),
    s: &PoolSettings,
    allow_sliding: bool,
) -> (Vec<usize>, Vec<[f64; 3]>, bool, bool) {
    let (lo, hi) = if b >= a + 2 * s.margin + 4 * s.correlation {
        (a + s.margin, b - s.margin)
    } else {
        (a, b)
    };
    let g = |i: usize| -> [f64; 3] { r.f[i] };
    let speed = |i: usize| dot(&r.v[i], &r.v[i]).sqrt();
    let mut speeds: Vec<f64> = (lo..=hi).map(speed).collect();
    let fast = super::detection::quantile(&mut speeds, 0.9);
    // Sliding: well above the stick speed (1 cm/s, far above the velocity
    // noise of a smoothed position) and at a fair fraction of the stroke
    // speed, tangentially (|v̂·ĝ| ≤ 0.5; friction alone tilts by ≤ atan μ).
    let slide_min = (s.slide_speed_fraction * fast).max(s.slide_speed_min);
    let sliding: Vec<usize> = (lo..=hi)
        .filter(|&i| {
            let (sp, gi) = (speed(i), g(i));
            let gn = dot(&gi, &gi).sqrt();
            sp >= slide_min && gn > 0.0 && dot(&r.v[i], &gi).abs() <= s.slide_across_max * sp * gn
        })
        .collect();
    let slid = sliding.len() >= 4 * s.correlation.max(1);
    if allow_sliding && slid {
        let forces = sliding
            .iter()
            .map(|&i| {
                let (gi, sp) = (g(i), speed(i));
                let vh = r.v[i].map(|x| x / sp);
                let along = dot(&gi, &vh);
                std::array::from_fn(|c| gi[c] - along * vh[c])
            })
            .collect();
        (sliding, forces, true, true)
    } else {
        let idx: Vec<usize> = (lo..=hi).collect();
        let forces = idx.iter().map(|&i| g(i)).collect();
        (idx, forces, false, slid)
    }
}

/// The principal directions of the samples' position covariance `cpp` whose
/// RMS excursion exceeds `snr` times the position noise along them (and
/// 1e-4 of the largest), largest first.
fn local_excitation(cpp: &M3, noise: &dyn Fn(&[f64; 3]) -> f64, snr: f64) -> Vec<[f64; 3]> {
    let d = svd3(cpp); // symmetric PSD: V = U, σ = eigenvalues
    let top = d.s[0].max(0.0).sqrt();
    (0..3)
        .map(|j| d.vt[j])
        .zip(d.s)
        .filter(|(dir, s)| {
            let rms = s.max(0.0).sqrt();
            rms > snr * noise(dir) && rms > 1e-4 * top
        })
        .map(|(dir, _)| dir)
        .collect()
}

/// The constraint of the span `a..=b` from one fit over it (module docs).
/// `None` when too few samples or no excited direction.
pub fn pooled_constraint(r: &PoolInput, span: (usize, usize), s: &PoolSettings) -> Option<Pooled> {
    let fit = pooled_fit(r, span, s, true);
    // A press with a wobble: the sliding samples may not move along the
    // push (the tool moves into the surface while it sticks); then all
    // samples, with the push test (friction is not removed).
    if fit.as_ref().is_some_and(|x| x.sliding && !x.push_excited) {
        return pooled_fit(r, span, s, false).map(|x| x.pooled);
    }
    fit.map(|x| x.pooled)
}

/// A pooled fit and how it was made.
struct Fit {
    pooled: Pooled,
    sliding: bool,
    /// The samples moved along the mean push by more than the noise allows.
    push_excited: bool,
}

fn pooled_fit(r: &PoolInput, span: (usize, usize), s: &PoolSettings, allow_sliding: bool) -> Option<Fit> {
    let (idx, g, sliding, slid) = samples(r, span, s, allow_sliding);
    let n = idx.len();
    if r.excited.is_empty() || n < 5.max(2 * s.correlation) {
        return None;
    }
    let nf = n as f64;
    let pm: [f64; 3] = std::array::from_fn(|c| idx.iter().map(|&i| r.p[i][c]).sum::<f64>() / nf);
    let gm: [f64; 3] = std::array::from_fn(|c| g.iter().map(|x| x[c]).sum::<f64>() / nf);
    let (mut cpp, mut cgp, mut cgg) = ([[0.0; 3]; 3], [[0.0; 3]; 3], [[0.0; 3]; 3]);
    for (k, &i) in idx.iter().enumerate() {
        let dp: [f64; 3] = std::array::from_fn(|c| r.p[i][c] - pm[c]);
        let dg: [f64; 3] = std::array::from_fn(|c| g[k][c] - gm[c]);
        for a in 0..3 {
            for b in 0..3 {
                cpp[a][b] += dp[a] * dp[b] / nf;
                cgp[a][b] += dg[a] * dp[b] / nf;
                cgg[a][b] += dg[a] * dg[b] / nf;
            }
        }
    }
    // The directions these samples moved in: a direction the recording
    // excited elsewhere (the approach) may not move here (a press: only
    // the normal and the wobble do), and fitting it on noise tilts K.
    let noise = |dir: &[f64; 3]| (0..3).map(|a| (dir[a] * r.noise_std[a]).powi(2)).sum::<f64>().sqrt();
    let excited = local_excitation(&cpp, &noise, s.snr);
    let nr = excited.len();
    if nr == 0 {
        return None;
    }
    // K = C_gp D (Dᵀ C_pp D)⁻¹ Dᵀ over the excited directions D.
    let d = DMatrix::from_fn(3, nr, |a, j| excited[j][a]);
    let cpp_m = DMatrix::from_fn(3, 3, |a, b| cpp[a][b]);
    let a_m = d.transpose() * &cpp_m * &d;
    let a_inv = a_m.clone().cholesky()?.inverse();
    let pinv = &d * a_inv * d.transpose(); // C_pp⁺ on the excited span
    let k_m = DMatrix::from_fn(3, 3, |a, b| cgp[a][b]) * &pinv;
    let k: M3 = std::array::from_fn(|a| std::array::from_fn(|b| k_m[(a, b)]));
    if k.iter().flatten().any(|x| !x.is_finite()) {
        return None;
    }
    let kt: M3 = std::array::from_fn(|a| std::array::from_fn(|b| k[b][a]));
    let resid: M3 = {
        let kck = mat_mul(&mat_mul(&k, &cpp), &kt);
        std::array::from_fn(|a| std::array::from_fn(|b| cgg[a][b] - kck[a][b]))
    };
    let pinv3: M3 = std::array::from_fn(|a| std::array::from_fn(|b| pinv[(a, b)]));
    let n_eff = (nf / s.correlation.max(1) as f64).max(1.0);
    // Standard error of dᵀK d: residual force along d over the partial excursion.
    let std_err = |dir: &[f64; 3]| (quad(&resid, dir).max(0.0) * quad(&pinv3, dir).max(0.0) / n_eff).sqrt();
    let rms = |dir: &[f64; 3]| quad(&cpp, dir).max(0.0).sqrt();
    let gn = dot(&gm, &gm).sqrt().max(f64::MIN_POSITIVE);
    let u = gm.map(|x| x / gn);
    let push_excited = quad(&cpp, &u).max(0.0).sqrt() > s.snr * noise(&u);
    let sym: M3 = std::array::from_fn(|a| std::array::from_fn(|b| 0.5 * (k[a][b] + k[b][a])));

    // Candidate c: the constrained subspace E from the rows Eᵀ K (friction
    // left in the tangential rows drops out), then the principal directions
    // of sym(K) inside E.
    let candidate = |c: usize| -> Vec<[f64; 3]> {
        if c == 1 && !sliding {
            // A press: no sliding friction was removed, and while the tool
            // sticks or creeps the tangential rows of K carry the bristle and
            // creep friction, large and position-correlated when the wobble
            // is small: the top singular vector of K can be such a row. The
            // normal is the push's own response, the row uᵀK.
            let n = matvec_t(&k, &u);
            let nn = dot(&n, &n).sqrt();
            if nn > 0.0 && nn.is_finite() {
                return vec![n.map(|x| x / nn)];
            }
        }
        let mut e: Vec<[f64; 3]> = svd3(&k).vt[..c].to_vec();
        for _ in 0..6 {
            e = svd3(&mat_mul(&projector(&e), &k)).vt[..c].to_vec();
        }
        if c == 1 {
            return e;
        }
        let pr = projector(&e);
        svd3(&mat_mul(&mat_mul(&pr, &sym), &pr)).vt[..c].to_vec()
    };
    // A press's normal d from the stiffness is kept only when it is
    // physical (stiff, within 45° of the push: μ ≤ 1) and pinned: its tilt
    // toward the least-excited direction across it, |dᵀK t| / dᵀK d, has a
    // standard error below 1/significance of the tilt tolerance; a wobble of a few µm
    // (near the position noise) leaves it to chance and to the creep
    // friction. With a single excited direction, within the tilt tolerance of the push.
    let pinned = |d: &[f64; 3]| -> bool {
        let kd = quad(&k, d);
        if nr == 1 {
            // One excited direction: K d' ∝ its column for every d' across,
            // so the normal is that direction by construction, and nothing
            // across it is tested. Kept only if the push agrees with it.
            return kd > 0.0 && dot(d, &u).abs() >= s.tilt_tolerance.cos();
        }
        let across: M3 = std::array::from_fn(|a| std::array::from_fn(|b| f64::from(a == b) - d[a] * d[b]));
        let widest = svd3(&mat_mul(&mat_mul(&across, &pinv3), &across)).s[0].max(0.0);
        let se = (quad(&resid, d).max(0.0) * widest / n_eff).sqrt();
        kd > 0.0
            && dot(d, &u).abs() >= std::f64::consts::FRAC_1_SQRT_2
            && s.significance * se <= s.tilt_tolerance.tan() * kd
    };
    let mut soft_shown = true; // the direction after the accepted ones is confidently soft
    for c in (1..=nr.min(3)).rev() {
        // Where the tool never slid, a second stiff direction cannot be
        // told from stiction: the stuck tool's bristle makes the tangential
        // rows of K as stiff as a surface's (a tremor of 30–100 µm on a
        // press read as an edge 35° off the push). A press is one surface,
        // along its push unless the data pin the normal (below); an edge is
        // found by sliding along it.
        if c >= 2 && !slid {
            continue;
        }
        let dirs = candidate(c);
        let stiff: Vec<f64> = dirs.iter().map(|x| quad(&k, x)).collect();
        let top = stiff.iter().fold(0.0f64, |m, &x| m.max(x));
        let excited = dirs.iter().all(|x| rms(x) > s.snr * noise(x));
        let inside = dirs.iter().map(|x| dot(x, &u).powi(2)).sum::<f64>().sqrt();
        let pushes = sliding || dirs.iter().all(|x| dot(x, &u).abs() >= s.push_share);
        let strong = top > 0.0 && stiff.iter().all(|&x| x >= s.ratio * top);
        if c == 1 || (strong && excited && pushes && inside >= 1.0 - 0.5 * s.push_share) {
            let mut identified = excited && top > 0.0;
            let mut dirs = dirs;
            if c == 1 && !sliding && !pinned(&dirs[0]) {
                // The data do not pin a press's normal better than its push
                // does (module docs): the push direction, not identified.
                dirs = vec![u];
                identified = false;
            }
            // Two directions about equally stiff (an edge of two equal
            // surfaces: K isotropic in their plane, only the plane is
            // identifiable): the pair of the plane that shares the push
            // evenly, ±45° about the force in it, so that each carries push.
            let spread = stiff.iter().fold(0.0f64, |m, &x| m.max(top - x));
            let err = dirs.iter().map(&std_err).fold(0.0f64, f64::max);
            let dirs = if c == 2 && spread < (s.significance * err).max(0.1 * top) {
                even_pair(&dirs, &u)
            } else {
                dirs
            };
            let stiffness = dirs.iter().map(|x| quad(&k, x).max(0.0)).collect();
            return Some(Fit {
                pooled: Pooled {
                    constraint: Constraint {
                        directions: dirs,
                        stiffness,
                        windows_used: n,
                    },
                    identified,
                    // Without sliding the stick bristle reads as a tangential
                    // stiffness: no evidence against a sliding neighbour's set;
                    // nor is a part that did not move along every direction
                    // the recording excited (it cannot test them).
                    conclusive: soft_shown && sliding && nr >= r.excited.len(),
                    samples: idx,
                    errors: FitErrors {
                        k,
                        resid,
                        pinv: pinv3,
                        n_eff,
                    },
                },
                sliding,
                push_excited,
            });
        }
        // Is the weakest direction of this candidate shown to be soft?
        let weakest = (0..c).min_by(|&x, &y| stiff[x].total_cmp(&stiff[y])).unwrap_or(0);
        let w = &dirs[weakest];
        let top1 = quad(&k, &candidate(1)[0]).max(0.0);
        soft_shown = stiff[weakest] + s.significance * std_err(w) < s.ratio * top1 || !pushes;
    }
    None
}

/// The orthonormal pair spanning `e` (two directions) at ±45° about the
/// projection of `u` into it (`e` itself if `u` is orthogonal to it).
fn even_pair(e: &[[f64; 3]], u: &[f64; 3]) -> Vec<[f64; 3]> {
    let (a, b) = (dot(&e[0], u), dot(&e[1], u));
    let norm = (a * a + b * b).sqrt();
    if norm < 1e-9 {
        return e.to_vec();
    }
    let (ca, cb) = (a / norm, b / norm);
    let along: [f64; 3] = std::array::from_fn(|i| ca * e[0][i] + cb * e[1][i]);
    let across: [f64; 3] = std::array::from_fn(|i| -cb * e[0][i] + ca * e[1][i]);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    vec![
        std::array::from_fn(|i| h * (along[i] + across[i])),
        std::array::from_fn(|i| h * (along[i] - across[i])),
    ]
}

/// Largest principal angle between the spans of two direction sets, degrees.
pub fn span_angle_deg(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let pb = projector(b);
    a.iter()
        .map(|d| {
            let inside = quad(&pb, d).max(0.0).sqrt().min(1.0);
            inside.acos().to_degrees()
        })
        .fold(0.0, f64::max)
}
