//! Finding contact from the force alone: the free-space bias and noise, the
//! force hysteresis (`f_on > f_off`, minimum dwell), and the refinement of
//! each contact's boundaries back to the force onset and forward to the
//! release (DESIGN.md § Segmentation).

/// Force statistics of a recording.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceStats {
    /// Free-space bias, N (component-wise median of the free samples).
    pub bias: [f64; 3],
    /// Noise standard deviation per axis, N (median of the three axes).
    pub noise: f64,
    /// 95th percentile of the bias-free force magnitude, N.
    pub scale: f64,
}

/// `q`-quantile (0..1) of `v` (by selection; `v` is reordered).
pub fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let k = ((v.len() - 1) as f64 * q).round() as usize;
    let (_, x, _) = v.select_nth_unstable_by(k, |a, b| a.total_cmp(b));
    *x
}

fn median_of<I: Iterator<Item = f64>>(it: I) -> f64 {
    let mut v: Vec<f64> = it.collect();
    quantile(&mut v, 0.5)
}

fn norm_minus(f: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((f[0] - b[0]).powi(2) + (f[1] - b[1]).powi(2) + (f[2] - b[2]).powi(2)).sqrt()
}

/// Bias, noise and scale from the samples selected by `free`.
pub fn force_stats(f: &[[f64; 3]], free: &[bool]) -> ForceStats {
    let bias: [f64; 3] = std::array::from_fn(|a| median_of((0..f.len()).filter(|&i| free[i]).map(|i| f[i][a])));
    // White noise: the first difference has variance 2σ²; MAD/0.6745 ≈ σ.
    let axis_noise: Vec<f64> = (0..3)
        .map(|a| {
            // Exact zeros are a sensor holding its value (slower than the
            // position stream), not noise-free samples: they are skipped.
            median_of(
                (1..f.len())
                    .filter(|&i| free[i] && free[i - 1])
                    .map(|i| (f[i][a] - f[i - 1][a]).abs())
                    .filter(|&d| d > 0.0),
            ) / 0.6745
                / 2f64.sqrt()
        })
        .collect();
    let noise = median_of(axis_noise.into_iter().filter(|x| x.is_finite()));
    // Free space looks like noise about the bias. Samples that spread far
    // more (a recording that starts in contact: its quietest samples are a
    // light push) give no bias: none is removed rather than a wrong one.
    let spread = (0..3)
        .map(|a| median_of((0..f.len()).filter(|&i| free[i]).map(|i| (f[i][a] - bias[a]).abs())) / 0.6745)
        .fold(0.0f64, f64::max);
    let bias = if spread > 10.0 * noise + 1e-12 { [0.0; 3] } else { bias };
    let mut mags: Vec<f64> = f.iter().map(|x| norm_minus(x, &bias)).collect();
    let scale = quantile(&mut mags, 0.95);
    ForceStats {
        bias: bias.map(|x| if x.is_finite() { x } else { 0.0 }),
        noise: if noise.is_finite() { noise } else { 0.0 },
        scale,
    }
}

/// A first guess of the free samples: the 30 % with the smallest force.
pub fn quiet_samples(f: &[[f64; 3]]) -> Vec<bool> {
    let mags: Vec<f64> = f.iter().map(|x| norm_minus(x, &[0.0; 3])).collect();
    let mut sorted = mags.clone();
    let level = quantile(&mut sorted, 0.3);
    mags.iter().map(|&m| m <= level).collect()
}

/// The force magnitude with `bias` removed.
pub fn magnitude(f: &[[f64; 3]], bias: &[f64; 3]) -> Vec<f64> {
    f.iter().map(|x| norm_minus(x, bias)).collect()
}

/// Contact intervals `(first, last)` sample (inclusive) by hysteresis on `m`:
/// on at `m ≥ f_on`, off after `m < f_off`; contacts shorter than `dwell`
/// samples are dropped and gaps shorter than `dwell` bridged.
pub fn hysteresis_intervals(m: &[f64], f_on: f64, f_off: f64, dwell: usize) -> Vec<(usize, usize)> {
    let mut raw = Vec::new();
    let mut start = None;
    for (i, &x) in m.iter().enumerate() {
        match start {
            None if x >= f_on => start = Some(i),
            Some(s) if x < f_off => {
                raw.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        raw.push((s, m.len() - 1));
    }
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for (a, b) in raw {
        match merged.last_mut() {
            Some(last) if a - last.1 - 1 < dwell => last.1 = b,
            _ => merged.push((a, b)),
        }
    }
    merged.retain(|&(a, b)| b - a + 1 >= dwell.max(1));
    merged
}

/// Moves each interval's start back to the force onset and its end forward
/// to the release: the first / last sample whose force along the interval's
/// mean force direction, averaged over `smooth` samples (centred), exceeds
/// `level` (N), never crossing a neighbour. The walk goes on through dips
/// below `level` shorter than `sustain` samples (noise near the level, not
/// the release).
pub fn refine_boundaries(
    f: &[[f64; 3]],
    bias: &[f64; 3],
    intervals: &[(usize, usize)],
    level: f64,
    smooth: usize,
    sustain: usize,
) -> Vec<(usize, usize)> {
    let n = f.len();
    let (smooth, sustain) = (smooth.max(1), sustain.max(1));
    let mut out: Vec<(usize, usize)> = Vec::with_capacity(intervals.len());
    for (k, &(a, b)) in intervals.iter().enumerate() {
        let mut u = [0.0; 3];
        for x in &f[a..=b] {
            for c in 0..3 {
                u[c] += x[c] - bias[c];
            }
        }
        let norm = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt().max(f64::MIN_POSITIVE);
        let lo = out.last().map_or(0, |&(_, e)| e + 1);
        let hi = intervals.get(k + 1).map_or(n - 1, |&(na, _)| na - 1);
        // Prefix sums of the force along u over lo..=hi, for the averages.
        let mut cum = Vec::with_capacity(hi - lo + 2);
        cum.push(0.0);
        for x in &f[lo..=hi] {
            let s: f64 = (0..3).map(|c| (x[c] - bias[c]) * u[c] / norm).sum();
            cum.push(cum.last().copied().unwrap_or(0.0) + s);
        }
        let avg = |i: usize| {
            let (x, y) = (
                i.saturating_sub(smooth / 2).max(lo),
                (i + smooth - 1 - smooth / 2).min(hi),
            );
            (cum[y + 1 - lo] - cum[x - lo]) / (y + 1 - x) as f64
        };
        let start = last_above((lo..a).rev(), a, |i| avg(i) > level, sustain);
        let end = last_above(b + 1..=hi, b, |i| avg(i) > level, sustain);
        out.push((start, end));
    }
    out
}

/// Walks `steps` from `from`: the last step where `above` holds before it
/// fails `sustain` times in a row (`from` if it never holds).
fn last_above(steps: impl Iterator<Item = usize>, from: usize, above: impl Fn(usize) -> bool, sustain: usize) -> usize {
    let (mut last, mut below) = (from, 0);
    for i in steps {
        if above(i) {
            (last, below) = (i, 0);
        } else {
            below += 1;
            if below >= sustain {
                break;
            }
        }
    }
    last
}

/// The mask of `intervals` dilated by `margin` samples on each side, negated:
/// samples safely away from any contact.
pub fn free_mask(n: usize, intervals: &[(usize, usize)], margin: usize) -> Vec<bool> {
    let mut free = vec![true; n];
    for &(a, b) in intervals {
        let lo = a.saturating_sub(margin);
        let hi = (b + margin).min(n - 1);
        free[lo..=hi].iter_mut().for_each(|x| *x = false);
    }
    free
}
