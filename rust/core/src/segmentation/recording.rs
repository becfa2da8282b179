//! The demonstration as every step of the segmentation reads it: rows of
//! positions and forces, smoothed positions and velocities, and the noise
//! levels of both streams measured on the recording itself.

use super::detection::quantile;
use super::settings::AnalysisSettings;
use super::vec::norm;
use crate::error::Result;
use crate::estimation::savgol::SavGol;

/// A recording prepared for the segmentation.
pub struct Recording<'a> {
    /// Times, s (uniform).
    pub t: &'a [f64],
    /// Sampling period, s.
    pub dt: f64,
    /// Positions as recorded, m.
    pub p: Vec<[f64; 3]>,
    /// Positions smoothed by the estimator's Savitzky–Golay filter, m.
    pub ps: Vec<[f64; 3]>,
    /// Velocities from the same filter, m/s.
    pub v: Vec<[f64; 3]>,
    /// Forces as given, N.
    pub f: Vec<[f64; 3]>,
    /// White force noise σ per axis (median of the three), N, from the first
    /// differences (held samples skipped); 0 for a noiseless force.
    pub force_noise: f64,
    /// Position noise σ per base axis, m (the impedance estimator's).
    pub position_noise: [f64; 3],
    /// Savitzky–Golay window, samples (the correlation length of the
    /// smoothed signals).
    pub smoothing: usize,
}

/// Rows of a row-major (N,3) slice.
pub fn rows(x: &[f64]) -> Vec<[f64; 3]> {
    x.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

/// The white-noise σ of `f` per axis, median over the axes: the MAD of the
/// first differences (a zero difference is a sensor holding its value, not a
/// noise-free step, and is skipped), divided by `0.6745 √2`.
pub fn white_noise(f: &[[f64; 3]], use_sample: impl Fn(usize) -> bool) -> f64 {
    let mut axes: Vec<f64> = (0..3)
        .map(|a| {
            let mut d: Vec<f64> = (1..f.len())
                .filter(|&i| use_sample(i) && use_sample(i - 1))
                .map(|i| (f[i][a] - f[i - 1][a]).abs())
                .filter(|&x| x > 0.0)
                .collect();
            quantile(&mut d, 0.5) / 0.6745 / 2f64.sqrt()
        })
        .filter(|x| x.is_finite())
        .collect();
    let s = quantile(&mut axes, 0.5);
    if s.is_finite() {
        s
    } else {
        0.0
    }
}

impl<'a> Recording<'a> {
    /// Prepares `(t, p, f)` (row-major, checked by the impedance estimate)
    /// with the estimate's sampling period and position noise.
    pub fn new(
        t: &'a [f64],
        p: &[f64],
        f: &[f64],
        dt: f64,
        position_noise: [f64; 3],
        s: &AnalysisSettings,
    ) -> Result<Self> {
        let n = t.len();
        let order = s.impedance.derivative_order;
        let half = ((s.impedance.derivative_window / dt / 2.0).round() as usize).max(order / 2 + 1);
        let sg = SavGol::new(half, order)?;
        let ps = rows(&sg.apply(p, n, 3, 0, dt)?);
        let v = rows(&sg.apply(p, n, 3, 1, dt)?);
        let f = rows(f);
        let force_noise = white_noise(&f, |_| true);
        Ok(Recording {
            t,
            dt,
            p: rows(p),
            ps,
            v,
            f,
            force_noise,
            position_noise,
            smoothing: 2 * half + 1,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the recording is empty.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Samples in `secs` seconds (at least `min`; a duration longer than
    /// the recording is the recording).
    pub fn samples(&self, secs: f64, min: usize) -> usize {
        ((secs / self.dt).round() as usize).min(self.len()).max(min)
    }

    /// The position noise σ along the unit direction `d`, m.
    pub fn position_noise_along(&self, d: &[f64; 3]) -> f64 {
        norm(&std::array::from_fn(|a| d[a] * self.position_noise[a]))
    }
}
