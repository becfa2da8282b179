//! Following the surface a contact actually meets (issue 11, the poster's
//! online direction): a causal estimate of the contact normal, updated every
//! tick of the 1 kHz loop from what the tool measures.
//!
//! The tool slides at the measured tip velocity `v`; Coulomb friction acts
//! along `v̂` (on the environment: `+μ N v̂`) and the surface pushes back
//! along its normal, so the measured force on the environment is
//! `f = −N n + μ N v̂`. Removing the component along the sliding direction
//! leaves `f − (f·v̂) v̂ = −N n` whatever the friction: the normal is the
//! direction of the push that remains, and it is orthogonal to the motion
//! the surface allows. While the tool is (nearly) still, the static friction
//! is unknown and the estimate is held; slow sliding counts less, since the
//! direction of slow motion is dominated by the velocity along the normal
//! of a compliant contact as its force changes. The measurement is low-passed with a
//! time constant and the estimate is kept within a stated angle of the
//! program's normal. Allocation-free; a few dozen flops per tick.

use nalgebra::{Matrix3, Vector3};

/// How the contact normal is followed (the [`ReplayConfig`](super::ReplayConfig)
/// fields `follow_*`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowSettings {
    /// Largest angle between the followed normal and the program's, rad.
    pub max_angle: f64,
    /// Time constant of the normal's low-pass filter, s (0: no following).
    pub time_constant: f64,
    /// Sliding speed below which the estimate is held, m/s; the update's
    /// weight ramps up linearly to full at twice this speed (slow motion's
    /// direction is dominated by the normal velocity of a compliant contact).
    pub min_speed: f64,
    /// Push (after the friction is removed) below which the estimate is held, N.
    pub min_force: f64,
}

/// The online normal estimate of one contact (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalFollower {
    nominal: Vector3<f64>,
    estimate: Vector3<f64>,
    settings: FollowSettings,
}

impl NormalFollower {
    /// A follower starting at the program's unit `nominal` normal.
    pub fn new(nominal: Vector3<f64>, settings: FollowSettings) -> Self {
        NormalFollower {
            nominal,
            estimate: nominal,
            settings,
        }
    }

    /// The current estimate (outward unit normal).
    pub fn normal(&self) -> Vector3<f64> {
        self.estimate
    }

    /// Adds one tick: `force` on the environment (N) and the tip `velocity`
    /// (m/s) after `dt` seconds; returns the updated normal.
    pub fn update(&mut self, dt: f64, force: &Vector3<f64>, velocity: &Vector3<f64>) -> Vector3<f64> {
        let s = &self.settings;
        let speed = velocity.norm();
        if !(s.time_constant > 0.0 && dt > 0.0 && speed >= s.min_speed && speed.is_finite()) {
            return self.estimate;
        }
        let slide = velocity / speed;
        let push = force - slide * force.dot(&slide);
        let magnitude = push.norm();
        if !(magnitude >= s.min_force && magnitude.is_finite()) {
            return self.estimate;
        }
        let measured = -push / magnitude;
        if measured.dot(&self.estimate) <= 0.0 {
            return self.estimate; // pulling away: not a push on this surface
        }
        let ramp = ((speed - s.min_speed) / s.min_speed.max(1e-9)).min(1.0);
        let a = (dt / s.time_constant * ramp).min(1.0);
        let blended = self.estimate + (measured - self.estimate) * a;
        if let Some(n) = blended.try_normalize(1e-12) {
            self.estimate = bounded(&n, &self.nominal, s.max_angle);
        }
        self.estimate
    }

    /// The rotation taking the program's normal to the estimate (the least
    /// rotation, about their common perpendicular), to turn the program's
    /// constraint frame onto the surface met.
    pub fn rotation(&self) -> Matrix3<f64> {
        rotation_between(&self.nominal, &self.estimate)
    }
}

/// `n` turned back towards the unit `nominal` so that their angle is at most `max_angle`.
fn bounded(n: &Vector3<f64>, nominal: &Vector3<f64>, max_angle: f64) -> Vector3<f64> {
    let c = n.dot(nominal);
    if c >= max_angle.cos() {
        return *n;
    }
    match (n - nominal * c).try_normalize(1e-12) {
        Some(u) => nominal * max_angle.cos() + u * max_angle.sin(),
        None => *nominal,
    }
}

/// The least rotation taking the unit `a` to the unit `b` (Rodrigues; `a·b > −1`).
fn rotation_between(a: &Vector3<f64>, b: &Vector3<f64>) -> Matrix3<f64> {
    let v = a.cross(b);
    let c = a.dot(b);
    if c <= -1.0 + 1e-9 {
        return Matrix3::identity();
    }
    let vx = v.cross_matrix();
    Matrix3::identity() + vx + vx * vx / (1.0 + c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(max_deg: f64) -> FollowSettings {
        FollowSettings {
            max_angle: max_deg.to_radians(),
            time_constant: 0.1,
            min_speed: 0.05,
            min_force: 2.0,
        }
    }

    /// Sliding back and forth on a plane tilted by `tilt` about y with
    /// friction `mu`: the force on the environment is `−N n ± μ N t`.
    fn slide(f: &mut NormalFollower, tilt: f64, mu: f64, ticks: usize) {
        let n = Vector3::new(tilt.sin(), 0.0, tilt.cos());
        let t = Vector3::new(tilt.cos(), 0.0, -tilt.sin());
        for k in 0..ticks {
            let v = t * 0.3 * (k as f64 * 1e-3 * 3.0).sin();
            let dir = v.try_normalize(1e-12).unwrap_or_else(Vector3::zeros);
            let force = -n * 10.0 + dir * (mu * 10.0);
            f.update(1e-3, &force, &v);
        }
    }

    #[test]
    fn finds_the_normal_of_a_tilted_plane_whatever_the_friction() {
        for mu in [0.0, 0.3, 0.8] {
            for tilt in [-10f64, 10.0] {
                let mut f = NormalFollower::new(Vector3::z(), settings(20.0));
                slide(&mut f, tilt.to_radians(), mu, 3000);
                let angle = f.normal().dot(&Vector3::z()).acos().to_degrees();
                assert!((angle - tilt.abs()).abs() < 1e-6, "mu {mu} tilt {tilt}: {angle}");
                assert!(f.normal().x * tilt > 0.0);
                let r = f.rotation();
                assert!((r * Vector3::z() - f.normal()).norm() < 1e-12);
                assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn stays_within_its_bound_and_holds_when_still() {
        let mut f = NormalFollower::new(Vector3::z(), settings(15.0));
        slide(&mut f, 30f64.to_radians(), 0.3, 3000);
        let angle = f.normal().dot(&Vector3::z()).acos().to_degrees();
        assert!((angle - 15.0).abs() < 1e-9, "{angle}");
        // Still (static friction unknown): the estimate is held.
        let mut g = NormalFollower::new(Vector3::z(), settings(15.0));
        g.update(1e-3, &Vector3::new(3.0, 0.0, -10.0), &Vector3::new(1e-3, 0.0, 0.0));
        assert_eq!(g.normal(), Vector3::z());
    }
}
