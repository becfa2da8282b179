//! Boundaries at the force onset and release (DESIGN.md § Segmentation:
//! not where the lagging estimator changes, nor where the hysteresis
//! threshold is crossed).
//!
//! A local change-point test: each boundary is walked outward from the
//! hysteresis crossing while the force along the contact's mean push stays
//! above the free-space force *just outside the contact* — the median of a
//! short reference stretch there, the nearest one that is free by the
//! hysteresis's own `f_off` (nine tenths of it below) — by more than that stretch's own noise
//! (`onset_sigmas` σ of its sample-to-sample noise) and slow wander
//! (`onset_wander_factor` × its spread beyond that noise). The free-space force near a surface
//! is not the force at rest (a pen's weight and its cable in another pose, a
//! drift), so the reference is local, not the recording's bias. The walk
//! never crosses a neighbouring contact, goes on through dips shorter than
//! `onset_sustain`, and stops where the tool is off the contact's surface.
//! A noisy sensor (its level above `noisy_fraction` of the force scale) is
//! walked on a moving average of at most `max_smoothing`.

use super::detection::{quantile, surface_tolerance, Detection};
use super::recording::Recording;
use super::settings::AnalysisSettings;
use super::surface::{fit_surface, pressed_samples};
use super::vec::{dot, unit};

fn mad(x: &mut [f64]) -> f64 {
    let m = quantile(x, 0.5);
    let mut d: Vec<f64> = x.iter().map(|v| (v - m).abs()).collect();
    1.4826 * quantile(&mut d, 0.5)
}

/// One side of a contact being refined.
struct Walk<'a> {
    /// Force along the push, prefix sums over `lo..=hi` for moving averages.
    cum: &'a [f64],
    lo: usize,
    hi: usize,
    smooth: usize,
    /// The walk is allowed at sample `i` (the tool on the surface).
    on_surface: &'a dyn Fn(usize) -> bool,
    sustain: usize,
}

impl Walk<'_> {
    fn avg(&self, i: usize) -> f64 {
        let (x, y) = (
            i.saturating_sub(self.smooth / 2).max(self.lo),
            (i + self.smooth - 1 - self.smooth / 2).min(self.hi),
        );
        (self.cum[y + 1 - self.lo] - self.cum[x - self.lo]) / (y + 1 - x) as f64
    }

    /// The last sample of `steps` (from `from`) whose force is above
    /// `base + level`, before it fails `sustain` times in a row.
    fn run(&self, steps: impl Iterator<Item = usize>, from: usize, base: f64, level: f64) -> usize {
        let (mut last, mut below) = (from, 0);
        for i in steps {
            if self.avg(i) - base > level && (self.on_surface)(i) {
                (last, below) = (i, 0);
            } else {
                below += 1;
                if below >= self.sustain {
                    break;
                }
            }
        }
        last
    }
}

/// The refined `(onset, release)` of every contact of `det` (module docs);
/// `r` the force with the free-space force removed.
pub fn refine(rec: &Recording, r: &[[f64; 3]], det: &Detection, s: &AnalysisSettings) -> Vec<(usize, usize)> {
    let n = rec.len();
    let reference = rec.samples(s.onset_reference, 3);
    let gap = rec.samples(s.onset_gap, 1);
    let sustain = rec.samples(s.onset_sustain, 2);
    let max_smooth = rec.samples(s.max_smoothing, 1);
    let mut out: Vec<(usize, usize)> = Vec::with_capacity(det.contacts.len());
    for (k, &(a, b)) in det.contacts.iter().enumerate() {
        let mut sum = [0.0; 3];
        for x in &r[a..=b] {
            for c in 0..3 {
                sum[c] += x[c];
            }
        }
        let u = unit(&sum);
        let lo = out.last().map_or(0, |&(_, e)| e + 1).min(a);
        let hi = det.contacts.get(k + 1).map_or(n - 1, |&(na, _)| na - 1).max(b);
        let along: Vec<f64> = (lo..=hi).map(|i| dot(&r[i], &u)).collect();
        let mut cum = Vec::with_capacity(along.len() + 1);
        cum.push(0.0);
        for x in &along {
            cum.push(cum.last().copied().unwrap_or(0.0) + x);
        }
        // The surface of the contact's firmly pressed samples: the walk stops off it.
        let pressed = pressed_samples(r, a, b, s);
        let fit = fit_surface(rec, r, &pressed, s);
        let on_surface = |i: usize| {
            fit.as_ref().is_none_or(|f| {
                dot(&rec.ps[i], &f.normal) - f.level <= surface_tolerance(f, rec.position_noise_along(&f.normal), s)
            })
        };
        // The free-space force just outside the boundary, and its noise.
        let level_of = |x0: usize, x1: usize| -> (f64, f64, f64) {
            if x1 <= x0 + 2 {
                return (0.0, det.noise, 0.0);
            }
            let mut refv: Vec<f64> = along[x0 - lo..x1 - lo].to_vec();
            let mut diffs: Vec<f64> = refv.windows(2).map(|w| w[1] - w[0]).collect();
            let white = (mad(&mut diffs) / 2f64.sqrt()).max(det.noise);
            // The slow wander: the spread beyond the white noise.
            let spread = mad(&mut refv.clone());
            let wander = (spread * spread - white * white).max(0.0).sqrt();
            (quantile(&mut refv, 0.5), white, wander)
        };
        let level = |white: f64, wander: f64, smooth: usize| {
            (s.onset_sigmas * white / (smooth as f64).sqrt())
                .max(s.onset_wander_factor * wander)
                .max(1e-3 * det.f_on)
        };
        // A noisy sensor: average up to max_smoothing so the level nears noisy_fraction of the scale.
        let smooth_for = |white: f64| {
            let (lvl, floor) = (s.onset_sigmas * white, s.noisy_fraction * det.scale);
            if floor > 0.0 && lvl > floor {
                ((lvl / floor).powi(2).ceil().min(max_smooth as f64) as usize).max(1)
            } else {
                1
            }
        };
        // The reference is the nearest stretch outside that is free by the
        // hysteresis's own standard (nine tenths of it below `f_off`): a
        // plateau of light contact under `f_on` belongs to the contact, not
        // to its reference, nor does a stretch that still holds part of it.
        let step = (reference / 4).max(1);
        let pressed_median = |x0: usize, x1: usize| {
            let mut v: Vec<f64> = along[x0 - lo..x1 - lo].to_vec();
            x1 > x0 && quantile(&mut v, 0.9) >= det.f_off
        };
        let mut x1 = a.saturating_sub(gap).max(lo);
        while x1 >= lo + reference + step && pressed_median(x1 - reference, x1) {
            x1 -= step;
        }
        // Of that stretch and the next few farther out (up to one more
        // reference length), the one that wanders least: a gradual release's
        // tail is a ramp, not free space's wander.
        let quietest = |windows: &mut dyn Iterator<Item = (usize, usize)>| {
            windows
                .filter(|&(x, y)| y > x + 2 && !pressed_median(x, y))
                .map(|(x, y)| level_of(x, y))
                .reduce(|best, c| if c.2 < best.2 { c } else { best })
        };
        let (b0, w0, v0) = quietest(&mut (0..=4).map_while(|k| {
            let end = x1.checked_sub(k * step).filter(|&e| k == 0 || e >= lo + reference)?;
            Some((end.saturating_sub(reference).max(lo), end))
        }))
        .unwrap_or_else(|| level_of(x1.saturating_sub(reference).max(lo), x1));
        let mut x0 = (b + 1 + gap).min(hi + 1);
        while x0 + reference + step <= hi + 1 && pressed_median(x0, x0 + reference) {
            x0 += step;
        }
        let (b1, w1, v1) = quietest(&mut (0..=4).map_while(|k| {
            let start = x0 + k * step;
            (k == 0 || start + reference <= hi + 1).then(|| (start.min(hi + 1), (start + reference).min(hi + 1)))
        }))
        .unwrap_or_else(|| level_of(x0, (x0 + reference).min(hi + 1)));
        let (sm0, sm1) = (smooth_for(w0), smooth_for(w1));
        let walk = |smooth: usize| Walk {
            cum: &cum,
            lo,
            hi,
            smooth,
            on_surface: &on_surface,
            sustain,
        };
        let start = walk(sm0).run((lo..a).rev(), a, b0, level(w0, v0, sm0));
        let end = walk(sm1).run(b + 1..=hi, b, b1, level(w1, v1, sm1));
        out.push((start, end));
    }
    out
}
