//! Decimation of paths and force profiles for the program (the executor
//! interpolates): every `step`-th sample, each the mean of the samples around
//! it (a box pre-filter against aliasing), always including both ends.

use crate::program::{ForceProfile, Path};

/// The sample indices kept from `a..=b` with a stride of `step`: `a`, `a +
/// step`, …, and `b`.
pub fn kept(a: usize, b: usize, step: usize) -> Vec<usize> {
    let step = step.max(1);
    let mut idx: Vec<usize> = (a..=b).step_by(step).collect();
    if idx.last() != Some(&b) {
        idx.push(b);
    }
    idx
}

/// Mean of `x[j]` over `j ∈ [i − step/2, i + step/2] ∩ [a, b]`.
fn box_mean<const D: usize>(x: &[[f64; D]], i: usize, a: usize, b: usize, step: usize) -> [f64; D] {
    let h = step / 2;
    let (lo, hi) = (i.saturating_sub(h).max(a), (i + h).min(b));
    let mut m = [0.0; D];
    for v in &x[lo..=hi] {
        for d in 0..D {
            m[d] += v[d];
        }
    }
    m.map(|s| s / (hi - lo + 1) as f64)
}

/// The positions `p[a..=b]` decimated with stride `step`.
pub fn decimate_path(t: &[f64], p: &[[f64; 3]], a: usize, b: usize, step: usize) -> Path {
    let idx = kept(a, b, step);
    Path {
        t: idx.iter().map(|&i| t[i]).collect(),
        p: idx.iter().map(|&i| box_mean(p, i, a, b, step)).collect(),
    }
}

/// The scalar forces `series[c][a..=b]` (one series per constrained
/// direction, the normal first) decimated with stride `step` (≥ 0 kept);
/// the profile's `force` is the first row.
pub fn decimate_force(t: &[f64], series: &[Vec<f64>], a: usize, b: usize, step: usize) -> ForceProfile {
    let idx = kept(a, b, step);
    let directions: Vec<Vec<f64>> = series
        .iter()
        .map(|force| {
            let col: Vec<[f64; 1]> = force.iter().map(|&x| [x]).collect();
            idx.iter().map(|&i| box_mean(&col, i, a, b, step)[0].max(0.0)).collect()
        })
        .collect();
    ForceProfile {
        t: idx.iter().map(|&i| t[i]).collect(),
        force: directions.first().cloned().unwrap_or_default(),
        directions,
    }
}

/// `path` with its components along the orthonormal `dirs` replaced by those
/// of `centre`: the motion along the constraint's free directions.
pub fn tangential(path: &Path, dirs: &[[f64; 3]], centre: &[f64; 3]) -> Path {
    let p = path
        .p
        .iter()
        .map(|q| {
            let mut out = *q;
            for d in dirs {
                let along: f64 = (0..3).map(|a| d[a] * (q[a] - centre[a])).sum();
                for a in 0..3 {
                    out[a] -= along * d[a];
                }
            }
            out
        })
        .collect();
    Path { t: path.t.clone(), p }
}
