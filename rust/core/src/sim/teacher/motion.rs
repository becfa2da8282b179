//! Human motion primitives: minimum-jerk point-to-point moves (Flash &
//! Hogan 1985, the smoothest profile a person's reaching movement follows)
//! and wobble, a sum of a few slow sinusoids with seeded amplitudes,
//! frequencies and phases (the drift of a hand that is not a robot).

use crate::rng::Rng;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// A uniform sample in `[lo, hi)` from the seeded generator.
pub(crate) fn uniform(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * (1.0 - rng.uniform())
}

/// The minimum-jerk blend `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` of the normalised time
/// `τ = (t − t0)/(t1 − t0)` (clamped to `[0, 1]`) and its time derivative
/// `ds/dt`: 0 → 1 with zero velocity and acceleration at both ends.
pub(crate) fn min_jerk(t: f64, t0: f64, t1: f64) -> (f64, f64) {
    let span = t1 - t0;
    if span <= 0.0 {
        return (if t >= t1 { 1.0 } else { 0.0 }, 0.0);
    }
    let tau = ((t - t0) / span).clamp(0.0, 1.0);
    let (t2, t3) = (tau * tau, tau * tau * tau);
    let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
    let ds = 30.0 * t2 * (1.0 - 2.0 * tau + t2) / span;
    (s, ds)
}

/// A minimum-jerk move from `a` to `b` over `[t0, t1]`: position and velocity.
pub(crate) fn move_between(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    t: f64,
    t0: f64,
    t1: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let (s, ds) = min_jerk(t, t0, t1);
    let d = b - a;
    (a + d * s, d * ds)
}

/// A scalar blend from `a` to `b` over `[t0, t1]` (minimum-jerk): value and rate.
pub(crate) fn blend(a: f64, b: f64, t: f64, t0: f64, t1: f64) -> (f64, f64) {
    let (s, ds) = min_jerk(t, t0, t1);
    (a + (b - a) * s, (b - a) * ds)
}

/// Three sinusoids `Σ aᵢ sin(2π fᵢ t + φᵢ)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Sines {
    amplitude: [f64; 3],
    omega: [f64; 3],
    phase: [f64; 3],
}

impl Sines {
    /// Random amplitudes summing to `total` (so `|value| ≤ total`), frequencies
    /// uniform in `[f_lo, f_hi)` Hz, uniform phases.
    pub(crate) fn draw(rng: &mut Rng, total: f64, f_lo: f64, f_hi: f64) -> Sines {
        let weights = [uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0)];
        let sum: f64 = weights.iter().sum();
        let mut s = Sines::default();
        for (i, w) in weights.iter().enumerate() {
            s.amplitude[i] = total * w / sum;
            s.omega[i] = TAU * uniform(rng, f_lo, f_hi);
            s.phase[i] = TAU * uniform(rng, 0.0, 1.0);
        }
        s
    }

    /// Value and time derivative at `t`.
    pub(crate) fn eval(&self, t: f64) -> (f64, f64) {
        let (mut v, mut dv) = (0.0, 0.0);
        for i in 0..3 {
            let (s, c) = (self.omega[i] * t + self.phase[i]).sin_cos();
            v += self.amplitude[i] * s;
            dv += self.amplitude[i] * self.omega[i] * c;
        }
        (v, dv)
    }
}

/// A hand's positional wobble: independent [`Sines`] per base axis, faded in
/// over the first and out over the last `fade` seconds so the person starts
/// and ends at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Wobble {
    axes: [Sines; 3],
    end: f64,
    fade: f64,
}

impl Wobble {
    /// Amplitude up to `amplitude` m per axis, 0.3–1.8 Hz.
    pub(crate) fn draw(rng: &mut Rng, amplitude: f64, end: f64) -> Wobble {
        let axes = [
            Sines::draw(rng, amplitude, 0.3, 1.8),
            Sines::draw(rng, amplitude, 0.3, 1.8),
            Sines::draw(rng, amplitude, 0.3, 1.8),
        ];
        Wobble { axes, end, fade: 0.5 }
    }

    /// Offset and its velocity at `t`.
    pub(crate) fn eval(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (up, dup) = min_jerk(t, 0.0, self.fade);
        let (down, ddown) = min_jerk(t, self.end - self.fade, self.end);
        let (env, denv) = (up * (1.0 - down), dup * (1.0 - down) - up * ddown);
        let (mut x, mut v) = (Vector3::zeros(), Vector3::zeros());
        for (a, s) in self.axes.iter().enumerate() {
            let (w, dw) = s.eval(t);
            x[a] = env * w;
            v[a] = env * dw + denv * w;
        }
        (x, v)
    }
}
