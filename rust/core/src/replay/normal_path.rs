//! Following a curved contact's normal along its path (the program's
//! `normal_path`): the replay turns the segment's constraint frame, the
//! directions it pushes along and its projectors by the rotation that
//! takes the segment's (mean) normal onto the program's normal where the
//! demonstrated path passes closest to the tool (near the current
//! demonstration time: [`place_time`]). A planar segment has no
//! `normal_path` and is replayed exactly as before. Allocation-free (a
//! binary search and at most `2·PLACE_SEARCH` projections per tick).

use crate::program::ContactData;
use nalgebra::{Rotation3, Vector3};

/// The program's unit normal at demonstration time `tau` in the contact
/// `c`: its `normal_path` interpolated linearly between samples and
/// renormalised (held at the first and last sample outside them), or its
/// fixed `normal` when it has none.
pub fn normal_at(c: &ContactData, tau: f64) -> Vector3<f64> {
    let fixed = Vector3::from(c.normal);
    let Some(np) = &c.normal_path else { return fixed };
    let (t, n) = (&np.t, &np.n);
    if t.len() < 2 {
        return n.first().map_or(fixed, |x| Vector3::from(*x));
    }
    let k = t.partition_point(|&x| x <= tau).clamp(1, t.len() - 1);
    let r = ((tau - t[k - 1]) / (t[k] - t[k - 1])).clamp(0.0, 1.0);
    let v = Vector3::from(n[k - 1]) * (1.0 - r) + Vector3::from(n[k]) * r;
    v.try_normalize(1e-12).unwrap_or(fixed)
}

/// Path samples searched either side of the demonstration time by
/// [`place_time`] (at the default 50 Hz path rate, ±0.5 s).
pub const PLACE_SEARCH: usize = 25;

/// The demonstration time at which the segment's path (`t`, `p`) passes
/// closest to the tool's place `tip`, among its pieces within
/// [`PLACE_SEARCH`] samples of demonstration time `tau` (the tip projected
/// onto each piece). A surface's normal is a function of the place on it:
/// looked up by the tool's place rather than by the clock, it is the
/// normal under the tool even where the tool lags or leads its set-point
/// along the path (a lag of 5 mm on a 15 cm cylinder is a 1.9° turn, and
/// a damped push along a normal off by θ takes `d·v·sin θ` from the
/// force). Allocation-free: at most `2·PLACE_SEARCH` projections.
pub fn place_time(t: &[f64], p: &[[f64; 3]], tau: f64, tip: &Vector3<f64>) -> f64 {
    if t.len() < 2 || t.len() != p.len() {
        return tau;
    }
    let k = t.partition_point(|&x| x <= tau).clamp(1, t.len() - 1) - 1;
    let (lo, hi) = (k.saturating_sub(PLACE_SEARCH), (k + PLACE_SEARCH).min(t.len() - 2));
    let mut best = (f64::INFINITY, tau);
    for j in lo..=hi {
        let (a, b) = (Vector3::from(p[j]), Vector3::from(p[j + 1]));
        let d = b - a;
        let len2 = d.norm_squared();
        let r = if len2 > 0.0 {
            ((tip - a).dot(&d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let dist2 = (tip - (a + d * r)).norm_squared();
        if dist2 < best.0 {
            best = (dist2, t[j] + r * (t[j + 1] - t[j]));
        }
    }
    best.1
}

/// The rotation that takes the segment's normal onto [`normal_at`] at
/// `tau` (the shortest one, about their cross product); `None` when the
/// segment has no `normal_path` (nothing to turn).
pub fn turn_at(c: &ContactData, tau: f64) -> Option<Rotation3<f64>> {
    c.normal_path.as_ref()?;
    let from = Vector3::from(c.normal);
    Some(Rotation3::rotation_between(&from, &normal_at(c, tau)).unwrap_or_else(Rotation3::identity))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::program::{ForceProfile, NormalPath, Path};

    fn contact(normal_path: Option<NormalPath>) -> ContactData {
        ContactData {
            normal: [0.0, 0.0, 1.0],
            constrained_directions: vec![[0.0, 0.0, 1.0]],
            stiffness_estimate: 2e4,
            direction_stiffness: vec![2e4],
            identified: true,
            unidentified_reason: None,
            normal_std_err_deg: None,
            stiffness_interval: None,
            force_profile: ForceProfile::default(),
            tangential_path: Path::default(),
            normal_path,
        }
    }

    #[test]
    fn interpolates_and_turns_the_normal() {
        let (s, c) = 20f64.to_radians().sin_cos();
        let c0 = contact(Some(NormalPath {
            t: vec![1.0, 2.0],
            n: vec![[-s, 0.0, c], [s, 0.0, c]],
        }));
        // Half-way the normal is the mean; before and after, the end samples.
        assert!((normal_at(&c0, 1.5) - Vector3::z()).norm() < 1e-15);
        assert!((normal_at(&c0, 0.0) - Vector3::new(-s, 0.0, c)).norm() < 1e-15);
        assert!((normal_at(&c0, 9.0) - Vector3::new(s, 0.0, c)).norm() < 1e-15);
        let r = turn_at(&c0, 2.0).unwrap();
        assert!((r * Vector3::z() - Vector3::new(s, 0.0, c)).norm() < 1e-14);
        // Looked up by place: the time at which a straight path passes the tip.
        let (tp, pp) = (
            vec![1.0, 2.0, 3.0],
            vec![[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.1, 0.1, 0.0]],
        );
        let at = |tip: [f64; 3], tau: f64| place_time(&tp, &pp, tau, &Vector3::from(tip));
        assert!((at([0.025, 0.0, 0.003], 2.5) - 1.25).abs() < 1e-12);
        assert!((at([0.1, 0.05, -0.01], 1.0) - 2.5).abs() < 1e-12);
        assert_eq!(at([-1.0, 0.0, 0.0], 2.0), 1.0);
        // Without a normal path: the fixed normal, no turn.
        let flat = contact(None);
        assert_eq!(normal_at(&flat, 1.5), Vector3::z());
        assert!(turn_at(&flat, 1.5).is_none());
    }
}
