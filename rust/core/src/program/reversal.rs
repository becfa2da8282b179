//! Stroke reversals: windows in which the tool's sliding motion turns back.
//!
//! There the friction force flips sign over a tiny displacement and the
//! fitted `K` picks up a large spurious stiffness along the stroke — on a
//! soft surface as large as the true one, so it would read as a second
//! constrained direction (an "edge" at every reversal). Such windows are
//! left out of the classification and the aggregation; the windows on
//! either side carry the segment.

/// Tool velocity by central differences over ±`half` samples, m/s.
pub fn velocity(p: &[[f64; 3]], dt: f64, half: usize) -> Vec<[f64; 3]> {
    let n = p.len();
    let h = half.max(1);
    (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(h), (i + h).min(n - 1));
            let span = (hi - lo).max(1) as f64 * dt;
            std::array::from_fn(|a| (p[hi][a] - p[lo][a]) / span)
        })
        .collect()
}

/// Whether the window of sample `i` (`[i − w/2, i − w/2 + w)`) contains a
/// reversal of the sliding motion: some sample's tangential velocity
/// (perpendicular to the contact's mean force direction `u`), faster than
/// `v_min`, points against the window's mean tangential velocity. Stroke
/// ends qualify, and so does sideways jitter while the stroke is slow.
pub fn is_reversal(v: &[[f64; 3]], i: usize, w: usize, u: &[f64; 3], v_min: f64) -> bool {
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let lo = i.saturating_sub(w / 2);
    let hi = (lo + w).min(v.len());
    let tangential = |x: &[f64; 3]| -> [f64; 3] {
        let along = dot(x, u);
        std::array::from_fn(|a| x[a] - along * u[a])
    };
    let mut mean = [0.0; 3];
    for x in &v[lo..hi] {
        let t = tangential(x);
        for a in 0..3 {
            mean[a] += t[a];
        }
    }
    let norm = dot(&mean, &mean).sqrt();
    if norm == 0.0 {
        return false;
    }
    let m = mean.map(|x| x / norm);
    v[lo..hi].iter().any(|x| {
        let t = tangential(x);
        dot(&t, &t).sqrt() > v_min && dot(&t, &m) < 0.0
    })
}
