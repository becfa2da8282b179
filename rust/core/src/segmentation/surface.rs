//! The surface under one stretch of contact, from the motion and the force
//! together — the physical facts the stiffness alone misses on real
//! recordings (friction reversing at every stroke, held force samples, a
//! compliant tool):
//!
//! - sliding motion lies in the surface: the normal is across every
//!   direction the tool slid far along;
//! - Coulomb friction on the environment lies along the sliding velocity,
//!   so `g = r − (r·v̂) v̂` is the constraint force alone, along the normal;
//! - the push is into the surface: the normal points against the mean `g`.
//!
//! Both facts enter one least-squares estimate of the normal `n`:
//!
//! ```text
//! J(n) = Σ (n·(p − p̄))² / σ_δ²  +  Σ (|g|² − (g·n)²) / σ_t²
//! ```
//!
//! with `σ_δ` the excursion across the path (penetration variation,
//! curvature, noise: the smallest excited principal excursion) and `σ_t` the
//! force left across the normal (unmodelled friction: the two smaller
//! principal values of `g`). The minimiser is the eigenvector of the
//! smallest eigenvalue of `C_pp/σ_δ² − C_gg/σ_t²`; its curvature gives the
//! standard error of the normal's tilt, with the samples' correlation
//! length counted. A directions the tool never moved in is no evidence
//! either way (it adds nothing to `C_pp`), so a planar arm's y is left to
//! the force.
//!
//! The path *pins* the normal only when it spans a plane: its second
//! excursion across the normal well above the excursion along the push
//! (which a compliant tool's deflection and the penetration produce). A
//! straight stroke does not: its tilt about the stroke rests on the force
//! alone, which on real recordings carries sideways forces off the
//! velocity; the caller decides from other evidence.

use super::detection::quantile;
use super::recording::Recording;
use super::settings::AnalysisSettings;
use super::vec::{dot, norm, projector, quad, scale, sub, sym_eigen, unit, M3};

/// The surface fitted to a stretch of contact.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceFit {
    /// Unit normal, out of the surface (against the push).
    pub normal: [f64; 3],
    /// Standard error of the normal's tilt (the larger of the two), degrees.
    pub normal_se_deg: f64,
    /// Height `n·p` of the surface (the firmly pressed samples' height
    /// extrapolated to zero normal force), m.
    pub level: f64,
    /// 95 % spread of those samples' height about that fit, m.
    pub band: f64,
    /// How deep the tool is in at the pressed samples' median force, m.
    pub penetration: f64,
    /// RMS excursion of the samples along the surface, m.
    pub extent: f64,
    /// The sliding path spans a plane that fixes the normal (module docs).
    pub pinned: bool,
    /// The tool slid (enough sliding samples to remove friction).
    pub sliding: bool,
    /// Unit mean push (`−r`), raw.
    pub push: [f64; 3],
    /// Unit mean push with the friction along the sliding velocity removed.
    pub push_free: [f64; 3],
    /// Median friction over normal force of the sliding samples (`NaN`
    /// without sliding).
    pub friction: f64,
    /// The samples that entered the fit.
    pub samples: Vec<usize>,
    /// The sliding samples among them.
    pub slide: Vec<usize>,
}

/// Which samples of `a..=b` slide: fast (above `slide_speed_min` and
/// `slide_speed_fraction` of the 90th-percentile speed) and across the force.
pub fn sliding_samples(rec: &Recording, r: &[[f64; 3]], a: usize, b: usize, s: &AnalysisSettings) -> Vec<usize> {
    let speed = |i: usize| norm(&rec.v[i]);
    let mut speeds: Vec<f64> = (a..=b).map(speed).collect();
    let fast = quantile(&mut speeds, 0.9);
    let min = (s.slide_speed_fraction * fast).max(s.slide_speed_min);
    (a..=b)
        .filter(|&i| {
            let (sp, gn) = (speed(i), norm(&r[i]));
            sp >= min && gn > 0.0 && dot(&rec.v[i], &r[i]).abs() <= s.slide_across_max * sp * gn
        })
        .collect()
}

/// The force with the Coulomb friction along the velocity removed.
fn friction_free(rec: &Recording, r: &[f64; 3], i: usize) -> [f64; 3] {
    let vh = unit(&rec.v[i]);
    sub(r, &scale(&vh, dot(r, &vh)))
}

fn second_moment(x: impl Iterator<Item = [f64; 3]>, centre: &[f64; 3]) -> (M3, usize) {
    let mut m = [[0.0; 3]; 3];
    let mut n = 0usize;
    for v in x {
        let d = sub(&v, centre);
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += d[a] * d[b];
            }
        }
        n += 1;
    }
    let k = n.max(1) as f64;
    (m.map(|row| row.map(|x| x / k)), n)
}

/// Samples per independent residual: the first lag at which the
/// autocorrelation of `x` falls below one half (at least `floor`, at most a
/// tenth of the samples).
pub fn correlation_length(x: &[f64], floor: usize) -> usize {
    let n = x.len();
    let m = x.iter().sum::<f64>() / n.max(1) as f64;
    let var: f64 = x.iter().map(|v| (v - m).powi(2)).sum();
    if var <= 0.0 || n < 4 {
        return floor.max(1);
    }
    let cap = (n / 10).max(floor).max(1);
    let mut lag = 1;
    while lag < cap {
        let c: f64 = (0..n - lag).map(|i| (x[i] - m) * (x[i + lag] - m)).sum();
        if c < 0.5 * var {
            break;
        }
        lag *= 2;
    }
    lag.clamp(floor.max(1), cap)
}

/// The firmly pressed samples of contact `a..=b`: the force above the free
/// space, along the contact's mean push, at least `pressed_fraction` of its
/// 95th percentile ([`AnalysisSettings::pressed_fraction`]). Along the push,
/// not its magnitude: a force estimate's error across the push (often as
/// large as its error along it) does not make a lifted tool look pressed.
pub fn pressed_samples(r: &[[f64; 3]], a: usize, b: usize, s: &AnalysisSettings) -> Vec<usize> {
    let push = unit(&sum_rows(r[a..=b].iter().copied()));
    if !push.iter().all(|x| x.is_finite()) || norm(&push) == 0.0 {
        return Vec::new();
    }
    let mut along: Vec<f64> = r[a..=b].iter().map(|x| dot(x, &push)).collect();
    let firm = s.pressed_fraction * quantile(&mut along, 0.95);
    (a..=b).filter(|&i| dot(&r[i], &push) >= firm).collect()
}

/// The surface under samples `idx` (module docs); `r` the force with the
/// free-space force removed. `None` with fewer than ten samples or no push.
pub fn fit_surface(rec: &Recording, r: &[[f64; 3]], idx: &[usize], s: &AnalysisSettings) -> Option<SurfaceFit> {
    let (a, b) = (*idx.first()?, *idx.last()?);
    let slide: Vec<usize> = sliding_samples(rec, r, a, b, s)
        .into_iter()
        .filter(|i| idx.binary_search(i).is_ok())
        .collect();
    fit_surface_with(rec, r, idx, &slide, s)
}

/// [`fit_surface`] with the sliding samples given (a subset of the sorted
/// `idx`): several contacts fitted as one surface each keep their own.
pub fn fit_surface_with(
    rec: &Recording,
    r: &[[f64; 3]],
    idx: &[usize],
    slide: &[usize],
    s: &AnalysisSettings,
) -> Option<SurfaceFit> {
    if idx.len() < 10 {
        return None;
    }
    let push = unit(&scale(&sum_rows(idx.iter().map(|&i| r[i])), -1.0));
    if !push.iter().all(|x| x.is_finite()) || norm(&push) == 0.0 {
        return None;
    }
    let sliding = slide.len() >= 4 * rec.smoothing;
    let g: Vec<[f64; 3]> = if sliding {
        slide.iter().map(|&i| friction_free(rec, &r[i], i)).collect()
    } else {
        idx.iter().map(|&i| r[i]).collect()
    };
    let push_free = unit(&scale(&sum_rows(g.iter().copied()), -1.0));
    let friction = if sliding {
        let mut mu: Vec<f64> = slide
            .iter()
            .zip(&g)
            .map(|(&i, gi)| dot(&r[i], &unit(&rec.v[i])).abs() / norm(gi).max(f64::MIN_POSITIVE))
            .collect();
        quantile(&mut mu, 0.5)
    } else {
        f64::NAN
    };
    let points: Vec<[f64; 3]> = idx.iter().map(|&i| rec.ps[i]).collect();
    let mut fit = fused_normal(rec, &points, &g, &push_free, s);
    // A compliant tool (or surface) moves the recorded pose along the normal
    // with the force: take that out (the compliance of the first pass's
    // heights against the normal force) and fit again.
    let (_, _, c) = zero_force_level(
        &idx.iter()
            .map(|&i| (-dot(&r[i], &fit.normal), dot(&rec.ps[i], &fit.normal)))
            .collect::<Vec<_>>(),
    );
    if c > 0.0 {
        let n0 = fit.normal;
        let corrected: Vec<[f64; 3]> = idx
            .iter()
            .map(|&i| {
                let lift = -c * dot(&r[i], &n0);
                std::array::from_fn(|a| rec.ps[i][a] + lift * n0[a])
            })
            .collect();
        fit = fused_normal(rec, &corrected, &g, &push_free, s);
    }
    let Fused {
        normal: n,
        se_deg: normal_se_deg,
        cpp,
    } = fit;
    // The surface's height: where the pressed samples' height extrapolates
    // to zero normal force (`h = level − F_n / k`, the penetration of a
    // compliant contact or tool removed), and the band of their residuals.
    let mut mags: Vec<f64> = idx.iter().map(|&i| norm(&r[i])).collect();
    let med = quantile(&mut mags, 0.5);
    let pairs: Vec<(f64, f64, bool)> = idx
        .iter()
        .map(|&i| (-dot(&r[i], &n), dot(&rec.ps[i], &n), norm(&r[i]) >= med))
        .collect();
    let extent = (cpp[0][0] + cpp[1][1] + cpp[2][2] - quad(&cpp, &n)).max(0.0).sqrt();
    let mut forces: Vec<f64> = pairs.iter().filter(|x| x.2).map(|x| x.0).collect();
    let f_med = quantile(&mut forces, 0.5).max(0.0);
    let noise_n = rec.position_noise_along(&n);
    // The pressed samples first; then every sample on that surface (a wider
    // range of force pins the compliance: the light touches near the onset
    // and the release), twice.
    let pressed: Vec<(f64, f64)> = pairs.iter().filter(|x| x.2).map(|x| (x.0, x.1)).collect();
    let (mut level, mut band, mut compliance) = zero_force_level(&pressed);
    for _ in 0..2 {
        let tol = tolerance(band, compliance * f_med, extent, noise_n, s);
        let on: Vec<(f64, f64)> = pairs
            .iter()
            .filter(|x| x.1 - (level - compliance * x.0) <= tol)
            .map(|x| (x.0, x.1))
            .collect();
        if on.len() < pressed.len() {
            break;
        }
        let (l, _, c) = zero_force_level(&on);
        let mut res: Vec<f64> = pressed.iter().map(|&(f, h)| (h - (l - c * f)).abs()).collect();
        (level, band, compliance) = (l, quantile(&mut res, 0.95), c);
    }
    let penetration = compliance * f_med;
    // Pinned: the second excursion across n against the excursion along the push.
    let across = {
        let pr = projector(&[n]);
        let q: M3 = std::array::from_fn(|i| std::array::from_fn(|j| f64::from(i == j) - pr[i][j]));
        let c = super::vec::mat_mul(&super::vec::mat_mul(&q, &cpp), &q);
        sym_eigen(&c).0[1].max(0.0).sqrt()
    };
    let along_push = quad(&cpp, &push).max(0.0).sqrt();
    let snr = s.impedance.excitation_snr;
    let pinned = across >= s.plane_ratio * along_push.max(snr * rec.position_noise_along(&push));
    Some(SurfaceFit {
        normal: n,
        normal_se_deg,
        level,
        band,
        penetration,
        extent,
        pinned,
        sliding,
        push,
        push_free,
        friction,
        samples: idx.to_vec(),
        slide: slide.to_vec(),
    })
}

/// The fused normal of `points` and friction-free forces `g` (module docs).
struct Fused {
    normal: [f64; 3],
    se_deg: f64,
    cpp: M3,
}

fn fused_normal(
    rec: &Recording,
    points: &[[f64; 3]],
    g: &[[f64; 3]],
    push_free: &[f64; 3],
    s: &AnalysisSettings,
) -> Fused {
    let pm = mean_rows(points.iter().copied());
    let (cpp, np) = second_moment(points.iter().copied(), &pm);
    let (cgg, _) = second_moment(g.iter().copied(), &[0.0; 3]);
    let (lp, ep) = sym_eigen(&cpp);
    let snr = s.impedance.excitation_snr;
    let sd2 = (0..3)
        .filter(|&j| lp[j].max(0.0).sqrt() > snr * rec.position_noise_along(&ep[j]))
        .map(|j| lp[j])
        .fold(f64::INFINITY, f64::min);
    let noise2 = rec.position_noise.iter().map(|x| x * x).sum::<f64>().max(1e-24);
    let sd2 = if sd2.is_finite() { sd2.max(noise2) } else { noise2 };
    let (lg, _) = sym_eigen(&cgg);
    let st2 = (0.5 * (lg[0] + lg[1])).max(1e-12 * lg[2]).max(f64::MIN_POSITIVE);
    let amat: M3 = std::array::from_fn(|i| std::array::from_fn(|j| cpp[i][j] / sd2 - cgg[i][j] / st2));
    let (la, ea) = sym_eigen(&amat);
    let mut n = ea[0];
    if dot(&n, push_free) < 0.0 {
        n = scale(&n, -1.0);
    }
    // Heights along n and their correlation length (for the standard error).
    let h: Vec<f64> = points.iter().map(|x| dot(x, &n)).collect();
    let corr = correlation_length(&h, rec.smoothing);
    let n_eff = (np as f64 / corr as f64).max(1.0);
    // Curvature of J across n: the Hessian in the plane of ea[1], ea[2].
    let (h1, h2) = ((la[1] - la[0]).max(0.0), (la[2] - la[0]).max(0.0));
    let var_tilt = 1.0 / (n_eff * h1.min(h2)).max(f64::MIN_POSITIVE);
    Fused {
        normal: n,
        se_deg: var_tilt.sqrt().min(std::f64::consts::FRAC_PI_2).to_degrees(),
        cpp,
    }
}

/// How far above a surface's level the tool may be and still touch it, m:
/// the fit's own band (`surface_band_factor` times its 95 % residual), at
/// least `surface_band_noise_sigmas` position-noise σ and
/// `surface_lift_fraction` of its extent along the surface, plus the
/// penetration at its typical force.
pub fn tolerance(band: f64, penetration: f64, extent: f64, noise_along: f64, s: &AnalysisSettings) -> f64 {
    (s.surface_band_factor * band)
        .max(s.surface_band_noise_sigmas * noise_along)
        .max(s.surface_lift_fraction * extent)
        .max(1e-9)
        + penetration
}

impl SurfaceFit {
    /// The height above [`level`](Self::level) that still touches the
    /// surface ([`tolerance`]), m; `noise_along` the position noise along
    /// the normal.
    pub fn tolerance(&self, noise_along: f64, s: &AnalysisSettings) -> f64 {
        tolerance(self.band, self.penetration, self.extent, noise_along, s)
    }
}

/// The height at zero force of `(F_n, h)` pairs, by least squares of
/// `h = level − c F_n` with the compliance `c ≥ 0` (a surface does not pull
/// the tool up as it pushes harder): the level, the 95 % spread of the
/// residuals and `c` (m/N).
fn zero_force_level(pairs: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = pairs.len().max(1) as f64;
    let (fm, hm) = pairs.iter().fold((0.0, 0.0), |(a, b), &(f, h)| (a + f / n, b + h / n));
    let (sfh, sff) = pairs.iter().fold((0.0, 0.0), |(a, b), &(f, h)| {
        (a + (f - fm) * (h - hm), b + (f - fm).powi(2))
    });
    let c = if sff > 0.0 { (-sfh / sff).max(0.0) } else { 0.0 };
    let mut res: Vec<f64> = pairs.iter().map(|&(f, h)| h - (hm - c * (f - fm))).collect();
    let mid = quantile(&mut res, 0.5);
    let mut dev: Vec<f64> = res.iter().map(|x| (x - mid).abs()).collect();
    (hm + c * fm + mid, quantile(&mut dev, 0.95), c)
}

fn sum_rows(x: impl Iterator<Item = [f64; 3]>) -> [f64; 3] {
    let mut s = [0.0; 3];
    for v in x {
        for a in 0..3 {
            s[a] += v[a];
        }
    }
    s
}

fn mean_rows(x: impl ExactSizeIterator<Item = [f64; 3]>) -> [f64; 3] {
    super::vec::mean(x)
}
