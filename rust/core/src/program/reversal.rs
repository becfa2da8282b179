//! Stroke reversals: windows in which the tool's sliding motion turns back
//! (or starts, or stops).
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

/// Whether the window of sample `i` (`[i − w/2, i − w/2 + w)`) slides
/// unsteadily: its tangential velocity (perpendicular to the contact's mean
/// force direction `u`) exceeds `v_min` somewhere but drops below a fifth
/// of its peak elsewhere — a stroke reversal, a start or a stop. While the
/// sliding is slow, friction turns with every micro-motion of the tool,
/// including those along the constraint, and reads as stiffness there.
/// Windows without sliding (pressing only) are steady.
pub fn is_reversal(v: &[[f64; 3]], i: usize, w: usize, u: &[f64; 3], v_min: f64) -> bool {
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let lo = i.saturating_sub(w / 2);
    let hi = (lo + w).min(v.len());
    let (mut fast, mut slow) = (0.0f64, f64::INFINITY);
    for x in &v[lo..hi] {
        let along = dot(x, u);
        let t: [f64; 3] = std::array::from_fn(|a| x[a] - along * u[a]);
        let speed = dot(&t, &t).sqrt();
        fast = fast.max(speed);
        slow = slow.min(speed);
    }
    fast > v_min && slow < 0.2 * fast
}
