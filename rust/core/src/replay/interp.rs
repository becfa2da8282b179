//! Linear interpolation of the program's sampled paths and force profiles
//! (stored at ≤ 100 Hz, replayed at 1 kHz). Times outside the samples clamp
//! to the ends. A monotone cursor makes the per-tick lookup O(1) amortised
//! and allocation-free.

use nalgebra::Vector3;

/// Where time `x` falls in the increasing `t`: the interval `[t[i], t[i+1]]`
/// and the fraction `s ∈ [0, 1]` along it. `hint` is the interval of the
/// previous lookup (updated).
pub fn locate(t: &[f64], x: f64, hint: &mut usize) -> (usize, f64) {
    let n = t.len();
    if n < 2 || x <= t[0] {
        *hint = 0;
        return (0, 0.0);
    }
    if x >= t[n - 1] {
        *hint = n - 2;
        return (n - 2, 1.0);
    }
    let mut i = (*hint).min(n - 2);
    if t[i] > x {
        // Time went back: search from the start.
        i = t.partition_point(|&v| v <= x).saturating_sub(1).min(n - 2);
    }
    while t[i + 1] < x {
        i += 1;
    }
    *hint = i;
    (i, (x - t[i]) / (t[i + 1] - t[i]))
}

/// The position at `x` on the sampled path `(t, p)`, and its velocity (the
/// slope of the interval; zero outside the samples).
pub fn path_at(t: &[f64], p: &[[f64; 3]], x: f64, hint: &mut usize) -> (Vector3<f64>, Vector3<f64>) {
    if p.len() == 1 {
        return (Vector3::from(p[0]), Vector3::zeros());
    }
    let (i, s) = locate(t, x, hint);
    let (a, b) = (Vector3::from(p[i]), Vector3::from(p[i + 1]));
    let inside = x > t[0] && x < t[t.len() - 1];
    let v = if inside {
        (b - a) / (t[i + 1] - t[i])
    } else {
        Vector3::zeros()
    };
    (a + (b - a) * s, v)
}

/// The value at `x` of the sampled scalar profile `(t, y)`.
pub fn scalar_at(t: &[f64], y: &[f64], x: f64, hint: &mut usize) -> f64 {
    if y.len() == 1 {
        return y[0];
    }
    let (i, s) = locate(t, x, hint);
    y[i] + (y[i + 1] - y[i]) * s
}

/// The minimum-jerk blend `10s³ − 15s⁴ + 6s⁵` of `s = elapsed / duration`
/// clamped to `[0, 1]`, and its time derivative.
pub fn min_jerk(elapsed: f64, duration: f64) -> (f64, f64) {
    if duration <= 0.0 || elapsed >= duration {
        return (1.0, 0.0);
    }
    let s = (elapsed / duration).max(0.0);
    let value = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    let rate = 30.0 * s * s * (1.0 - s) * (1.0 - s) / duration;
    (value, rate)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_and_interpolate() {
        let t = [0.0, 1.0, 2.0, 4.0];
        let y = [0.0, 10.0, 20.0, 0.0];
        let mut h = 0;
        assert_eq!(scalar_at(&t, &y, -1.0, &mut h), 0.0);
        assert_eq!(scalar_at(&t, &y, 0.5, &mut h), 5.0);
        assert_eq!(scalar_at(&t, &y, 3.0, &mut h), 10.0);
        assert_eq!(scalar_at(&t, &y, 1.5, &mut h), 15.0); // back in time
        assert_eq!(scalar_at(&t, &y, 9.0, &mut h), 0.0);
        let p = [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]];
        let (x, v) = path_at(&t[..2], &p, 0.25, &mut h);
        assert!((x - Vector3::new(0.25, 0.5, 0.75)).norm() < 1e-15);
        assert!((v - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-15);
        let (m, r) = min_jerk(0.5, 1.0);
        assert!((m - 0.5).abs() < 1e-15 && (r - 1.875).abs() < 1e-12);
        assert_eq!(min_jerk(2.0, 1.0), (1.0, 0.0));
    }
}
