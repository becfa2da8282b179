//! The delay between the force and the pose streams (two sensors, two
//! clocks, a force held at its own rate): estimated from a physical fact
//! of contact, reported, and corrected when it is significant.
//!
//! While the tool presses on a surface, the push along the surface's normal
//! follows the tool's position (the surface's and the tool's compliance in
//! series: `f_n = α + βᵀ p`). A force stream late by `τ` pairs each push
//! with the position of `τ` earlier. Over every single-surface contact
//! part's firmly pressed force samples (chosen once, by the force: every
//! shift then explains the same pushes, so no shift is favoured by the
//! choice), each part with its own `α, β`, the delay is the shift of the
//! positions that leaves the least residual, found on a coarse grid and
//! then sample by sample, refined between samples by a parabola. Its
//! standard error comes from the curvature of that residual and the
//! residuals' own correlation length (a held force's steps, the
//! smoothing), so a flat minimum (a contact whose position barely moves)
//! is not trusted.
//!
//! A surface's damping `d` also makes the push lead the position, by `d/k`
//! (a few ms on a table): a delay below [`AnalysisSettings::delay_min`]
//! is reported but not corrected.

use super::recording::Recording;
use super::settings::AnalysisSettings;
use super::surface::{correlation_length, pressed_samples};
use super::vec::dot;
use crate::program::StreamDelay;
use nalgebra::{Matrix4, Vector4};

/// One contact part's firmly pressed force samples and their pushes.
struct Pushes {
    /// Sample indices of the pushes.
    idx: Vec<usize>,
    /// The push along the surface's normal at each, N.
    y: Vec<f64>,
    /// The positions' centre (for conditioning), m.
    centre: [f64; 3],
}

impl Pushes {
    /// The regressors `[1, p − centre]` of the position `j` samples before push `k`.
    fn phi(&self, rec: &Recording, i: usize, j: isize) -> Vector4<f64> {
        let p = &rec.ps[(i as isize - j) as usize];
        Vector4::new(1.0, p[0] - self.centre[0], p[1] - self.centre[1], p[2] - self.centre[2])
    }

    /// The coefficients `[α, β]` and residual sum of squares of the pushes
    /// on the positions `j` samples earlier, with a ridge of `ridge` (m²)
    /// per sample on `β` (a direction the tool hardly moves along explains
    /// nothing); `None` if singular.
    fn fit(&self, rec: &Recording, j: isize, ridge: f64) -> Option<(Vector4<f64>, f64)> {
        let mut m = Matrix4::zeros();
        for k in 1..4 {
            m[(k, k)] = ridge * self.idx.len() as f64;
        }
        let (mut b, mut yy) = (Vector4::zeros(), 0.0);
        for (&i, &y) in self.idx.iter().zip(&self.y) {
            let phi = self.phi(rec, i, j);
            m += phi * phi.transpose();
            b += phi * y;
            yy += y * y;
        }
        let c = m.cholesky()?.solve(&b);
        Some((c, (yy - c.dot(&b)).max(0.0)))
    }
}

/// The estimated delay of the force behind the pose, s, and its standard
/// error, s (`None`: the minimum lies at the edge of the search, or the
/// residual is flat); `None` without a contact to estimate it from.
/// `r` is the force with the free-space force removed; `parts` the contact
/// parts against one surface, `(first, last)` and the surface's normal (at
/// an edge or a corner the motion into one surface slides along the other,
/// whose friction makes the position lag the push: the push is not a
/// function of the position alone there).
pub fn estimate_delay(
    rec: &Recording,
    r: &[[f64; 3]],
    parts: &[((usize, usize), [f64; 3])],
    s: &AnalysisSettings,
) -> Option<(f64, Option<f64>)> {
    let n = rec.len();
    let reach = rec.samples(s.delay_max, 1);
    if n <= 2 * reach + 2 {
        return None;
    }
    let ridge = rec.position_noise.iter().map(|x| x * x).sum::<f64>() / 3.0;
    let pushes: Vec<Pushes> = parts
        .iter()
        .filter_map(|&((a, b), normal)| {
            let idx: Vec<usize> = pressed_samples(r, a, b, s)
                .into_iter()
                .filter(|&i| i >= reach && i + reach < n)
                .collect();
            if idx.len() < 10 {
                return None;
            }
            let centre = std::array::from_fn(|c| idx.iter().map(|&i| rec.ps[i][c]).sum::<f64>() / idx.len() as f64);
            let y = idx.iter().map(|&i| dot(&r[i], &normal)).collect();
            Some(Pushes { idx, y, centre })
        })
        .collect();
    if pushes.is_empty() {
        return None;
    }
    let rss = |j: isize| -> f64 {
        pushes
            .iter()
            .map(|c| c.fit(rec, j, ridge).map_or(f64::INFINITY, |x| x.1))
            .sum()
    };
    // A coarse grid, then every sample around its minimum.
    let reach = reach as isize;
    let step = (reach / 25).max(1);
    let coarse = (-reach..=reach)
        .step_by(step as usize)
        .map(|j| (j, rss(j)))
        .min_by(|a, b| a.1.total_cmp(&b.1))?
        .0;
    let fine: Vec<(isize, f64)> = ((coarse - step).max(-reach)..=(coarse + step).min(reach))
        .map(|j| (j, rss(j)))
        .collect();
    let k = fine.iter().enumerate().min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?.0;
    let (j, best) = fine[k];
    if j.abs() == reach || k == 0 || k + 1 == fine.len() || !best.is_finite() {
        return Some((j as f64 * rec.dt, None));
    }
    let (lo, hi) = (fine[k - 1].1, fine[k + 1].1);
    let curvature = (lo - 2.0 * best + hi) / 2.0;
    if !(curvature > 0.0 && curvature.is_finite()) {
        return Some((j as f64 * rec.dt, None));
    }
    let offset = (0.5 * (lo - hi) / (2.0 * curvature)).clamp(-0.5, 0.5);
    // The residuals at the best shift, for their correlation length.
    let mut resid = Vec::new();
    for c in &pushes {
        let Some((coef, _)) = c.fit(rec, j, ridge) else {
            continue;
        };
        resid.extend(c.idx.iter().zip(&c.y).map(|(&i, &y)| y - coef.dot(&c.phi(rec, i, j))));
    }
    if resid.is_empty() {
        return Some((j as f64 * rec.dt, None));
    }
    let count = resid.len() as f64;
    let length = correlation_length(&resid, 1) as f64;
    let sigma2 = best / count;
    let std_err = (length * sigma2 / curvature).sqrt() * rec.dt;
    Some(((j as f64 + offset) * rec.dt, Some(std_err)))
}

/// The delay to report, and whether to correct it: a delay given by the
/// user (`force_delay`) is corrected as given; an estimated one when it
/// is at least `delay_min` and `significance_sigmas` standard errors.
pub fn decide_delay(estimate: Option<(f64, Option<f64>)>, s: &AnalysisSettings) -> Option<StreamDelay> {
    if let Some(given) = s.force_delay {
        return Some(StreamDelay {
            delay: given,
            std_err: None,
            corrected: given != 0.0,
            given: true,
        });
    }
    let (delay, std_err) = estimate?;
    let corrected = std_err.is_some_and(|se| delay.abs() >= s.delay_min && delay.abs() >= s.significance_sigmas * se);
    Some(StreamDelay {
        delay,
        std_err,
        corrected,
        given: false,
    })
}

/// `f` (row-major N×3, uniform period `dt`) moved earlier by `delay` s:
/// `f'(t) = f(t + delay)`, linear between samples, held at the ends.
pub fn shift_force(f: &[f64], dt: f64, delay: f64) -> Vec<f64> {
    let n = f.len() / 3;
    let mut out = vec![0.0; f.len()];
    if n == 0 {
        return out;
    }
    let step = delay / dt;
    for i in 0..n {
        let x = (i as f64 + step).clamp(0.0, (n - 1) as f64);
        let k = (x.floor() as usize).min(n - 1);
        let u = x - k as f64;
        let k1 = (k + 1).min(n - 1);
        for c in 0..3 {
            out[3 * i + c] = (1.0 - u) * f[3 * k + c] + u * f[3 * k1 + c];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A press whose push follows the height through a 20 kN/m surface
    /// (`f_z = k (0.1 − z)`), the force stream late by `delay` (analytic).
    fn press(delay: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (k, dt) = (2.0e4, 1e-3);
        let push = |t: f64| 5.0 + 3.0 * (2.0 * t).sin() + 1.5 * (5.3 * t).cos();
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * dt).collect();
        let p = t
            .iter()
            .flat_map(|&x| [0.02 * x, 0.01 * (1.1 * x).sin(), 0.1 - push(x) / k])
            .collect();
        let f = t.iter().flat_map(|&x| [0.0, 0.0, push(x - delay)]).collect();
        (t, p, f)
    }

    #[test]
    fn the_delay_of_a_press_is_found_to_a_tenth_of_a_millisecond() {
        let s = AnalysisSettings::default();
        for delay in [0.0, 0.0237, -0.041] {
            let (t, p, f) = press(delay);
            let rec = Recording::new(&t, &p, &f, 1e-3, [1e-6; 3], &s).unwrap();
            let r = rec.f.clone();
            let (d, se) = estimate_delay(&rec, &r, &[((0, 3999), [0.0, 0.0, 1.0])], &s).unwrap();
            assert!((d - delay).abs() < 1e-4, "{d} for {delay}");
            assert!(se.is_some_and(|x| x < 1e-3), "{se:?}");
        }
    }

    #[test]
    fn a_push_the_position_does_not_follow_is_not_trusted() {
        // The height does not move: nothing identifies a delay.
        let s = AnalysisSettings::default();
        let (t, mut p, f) = press(0.03);
        for row in p.chunks_exact_mut(3) {
            row[2] = 0.1;
        }
        let rec = Recording::new(&t, &p, &f, 1e-3, [1e-6; 3], &s).unwrap();
        let r = rec.f.clone();
        let d = decide_delay(estimate_delay(&rec, &r, &[((0, 3999), [0.0, 0.0, 1.0])], &s), &s);
        assert!(d.is_none_or(|d| !d.corrected), "{d:?}");
    }

    #[test]
    fn shifting_a_ramp_moves_it_by_the_delay() {
        let dt = 0.01;
        let f: Vec<f64> = (0..100).flat_map(|i| [i as f64 * dt, 0.0, -(i as f64) * dt]).collect();
        let g = shift_force(&f, dt, 0.035);
        for i in 0..90 {
            assert!((g[3 * i] - (i as f64 * dt + 0.035)).abs() < 1e-12);
            assert!((g[3 * i + 2] + (i as f64 * dt + 0.035)).abs() < 1e-12);
        }
        // Held at the end.
        assert!((g[3 * 99] - 0.99).abs() < 1e-12);
    }

    #[test]
    fn a_given_delay_is_corrected_as_given_and_a_small_one_only_reported() {
        let s = AnalysisSettings::default();
        let d = decide_delay(Some((0.002, Some(1e-4))), &s).unwrap();
        assert!(!d.corrected && !d.given);
        let d = decide_delay(Some((0.030, Some(0.002))), &s).unwrap();
        assert!(d.corrected);
        let d = decide_delay(Some((0.030, Some(0.02))), &s).unwrap();
        assert!(!d.corrected, "not significant at 3 standard errors");
        let d = decide_delay(Some((0.030, None)), &s).unwrap();
        assert!(!d.corrected, "no standard error: not trusted");
        let g = AnalysisSettings {
            force_delay: Some(0.01),
            ..AnalysisSettings::default()
        };
        let d = decide_delay(None, &g).unwrap();
        assert!(d.corrected && d.given && d.delay == 0.01);
    }
}
