//! The force of free space: what the sensor reads when the tool touches
//! nothing. It is not zero on real recordings — a bias, its drift (a strain
//! gauge warming up, a model-based estimate erring slowly), the weight of a
//! pen or a cable in another pose — and a contact is a departure from it,
//! not from zero.
//!
//! The model is measured, never assumed: inside every free part the force
//! is followed by a running local line (slower changes are free space; a
//! line, not a median, so that a ramp — the tool lifting away with a
//! pose-dependent force on it — is followed to the contact's edge), across a
//! contact it is interpolated linearly between the free parts on either
//! side, and before the first or after the last free part it is held. A
//! recording with no free part (one cut to the contact) gets no model at
//! all: nothing is removed that was not measured in free space.

use super::detection::{quantile, runs};
use super::settings::FreeSpaceModel;
pub use crate::program::BiasSource;

/// The free-space force along a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeSpaceForce {
    /// Per sample, N.
    pub baseline: Vec<[f64; 3]>,
    /// Where it came from.
    pub source: BiasSource,
    /// Its value in the first free part, N.
    pub bias: [f64; 3],
    /// How much it changed from the first free part to the last, N.
    pub drift: [f64; 3],
}

fn median3(f: &[[f64; 3]]) -> [f64; 3] {
    std::array::from_fn(|a| {
        let mut v: Vec<f64> = f.iter().map(|x| x[a]).collect();
        quantile(&mut v, 0.5)
    })
}

/// The least-squares line through `f[x0..=x1]` (against the index),
/// evaluated at `at`: a level that follows a ramp (the tool lifting away
/// with a pose-dependent force on it) without the lag of a median.
fn line_at(f: &[[f64; 3]], x0: usize, x1: usize, at: usize) -> [f64; 3] {
    let n = (x1 + 1 - x0) as f64;
    let tm = (x0 + x1) as f64 / 2.0;
    let stt: f64 = (x0..=x1).map(|i| (i as f64 - tm).powi(2)).sum();
    std::array::from_fn(|d| {
        let mean = f[x0..=x1].iter().map(|x| x[d]).sum::<f64>() / n;
        if stt <= 0.0 {
            return mean;
        }
        let slope = (x0..=x1).map(|i| (i as f64 - tm) * (f[i][d] - mean)).sum::<f64>() / stt;
        mean + slope * (at as f64 - tm)
    })
}

impl FreeSpaceForce {
    /// No free-space force (zero everywhere).
    pub fn none(n: usize) -> Self {
        FreeSpaceForce {
            baseline: vec![[0.0; 3]; n],
            source: BiasSource::None,
            bias: [0.0; 3],
            drift: [0.0; 3],
        }
    }

    /// A known constant bias.
    pub fn given(n: usize, bias: [f64; 3]) -> Self {
        FreeSpaceForce {
            baseline: vec![bias; n],
            source: BiasSource::Given,
            bias,
            drift: [0.0; 3],
        }
    }

    /// The model measured on the samples marked `free` (module docs):
    /// `window` samples of running local line inside a free part, the level
    /// next to a contact the line of `edge` samples at that edge. `None` without free samples.
    pub fn measure(f: &[[f64; 3]], free: &[bool], model: FreeSpaceModel, window: usize, edge: usize) -> Option<Self> {
        let n = f.len();
        let parts = runs(free);
        let first = *parts.first()?;
        if model == FreeSpaceModel::None {
            return Some(Self::none(n));
        }
        if model == FreeSpaceModel::Constant {
            let b = median3(&f[first.0..=first.1]);
            return Some(FreeSpaceForce {
                baseline: vec![b; n],
                source: BiasSource::FreeSpace,
                bias: b,
                drift: [0.0; 3],
            });
        }
        let mut base = vec![[0.0; 3]; n];
        let window = window.max(1);
        for &(a, e) in &parts {
            if e - a < window {
                let m = median3(&f[a..=e]);
                base[a..=e].iter_mut().for_each(|x| *x = m);
                continue;
            }
            // A running median on a stride of a quarter window, interpolated.
            let step = (window / 4).max(1);
            let centres: Vec<usize> = (a..=e).step_by(step).chain(std::iter::once(e)).collect();
            let levels: Vec<[f64; 3]> = centres
                .iter()
                .map(|&c| line_at(f, c.saturating_sub(window / 2).max(a), (c + window / 2).min(e), c))
                .collect();
            for k in 0..centres.len() - 1 {
                let (c0, c1) = (centres[k], centres[k + 1]);
                for (i, x) in base.iter_mut().enumerate().take(c1 + 1).skip(c0) {
                    let s = if c1 > c0 {
                        (i - c0) as f64 / (c1 - c0) as f64
                    } else {
                        0.0
                    };
                    *x = std::array::from_fn(|d| levels[k][d] + s * (levels[k + 1][d] - levels[k][d]));
                }
            }
        }
        let edge = edge.max(1);
        let end_level = |(a, e): (usize, usize)| line_at(f, (e + 1).saturating_sub(edge).max(a), e, e);
        let start_level = |(a, e): (usize, usize)| line_at(f, a, (a + edge - 1).min(e), a);
        for w in parts.windows(2) {
            let (l0, l1) = (end_level(w[0]), start_level(w[1]));
            let (e0, a1) = (w[0].1, w[1].0);
            for (i, x) in base.iter_mut().enumerate().take(a1).skip(e0 + 1) {
                let s = (i - e0) as f64 / (a1 - e0) as f64;
                *x = std::array::from_fn(|d| l0[d] + s * (l1[d] - l0[d]));
            }
        }
        let l_first = start_level(first);
        base[..first.0].iter_mut().for_each(|x| *x = l_first);
        let last = *parts.last()?;
        let l_last = end_level(last);
        base[last.1 + 1..].iter_mut().for_each(|x| *x = l_last);
        let bias = median3(&f[first.0..=first.1]);
        let end = median3(&f[last.0..=last.1]);
        Some(FreeSpaceForce {
            baseline: base,
            source: BiasSource::FreeSpace,
            bias,
            drift: std::array::from_fn(|d| end[d] - bias[d]),
        })
    }

    /// `f − baseline` per sample.
    pub fn residual(&self, f: &[[f64; 3]]) -> Vec<[f64; 3]> {
        f.iter()
            .zip(&self.baseline)
            .map(|(x, b)| [x[0] - b[0], x[1] - b[1], x[2] - b[2]])
            .collect()
    }
}
