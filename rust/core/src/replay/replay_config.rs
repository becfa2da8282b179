//! Settings of a program replay. The defaults suit a table-wiping task on
//! the `planar2`/`spatial3` arms at 1 kHz; thresholds left `None` come from
//! the program's analysis (the demonstration's own force scale).

use crate::error::{CoreError, Result};

/// How a task program is executed (see [`ProgramReplay`](super::ProgramReplay)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReplayConfig {
    /// Stiffness in free space and along the surface's free directions
    /// during lift-off, N/m (position control; critically damped with the
    /// arm's task inertia).
    pub free_stiffness: f64,
    /// Stiffness along the surface (the free directions of a contact), N/m.
    pub tangential_stiffness: f64,
    /// Stiffness along the constrained directions, N/m (0: pure force
    /// control, so the force does not depend on where the surface is).
    pub constrained_stiffness: f64,
    /// Damping along the constrained directions, N·s/m; `None` damps the
    /// contact mode (the arm's apparent mass along the normal on the
    /// program's estimated stiffness) to `contact_damping_ratio`.
    pub constrained_damping: Option<f64>,
    /// Damping ratio of the contact mode when `constrained_damping` is `None`.
    pub contact_damping_ratio: f64,
    /// Integral gain of the force loop along the constrained directions,
    /// 1/s (0: feed-forward only).
    pub force_integral_gain: f64,
    /// The guarded approach continues at the demonstrated touch-down speed
    /// clamped to `[min, max]`, m/s.
    pub approach_speed_min: f64,
    /// See `approach_speed_min`.
    pub approach_speed_max: f64,
    /// How far past the demonstrated touch-down the approach searches, m.
    pub search_distance: f64,
    /// Lift-off speed along the normal, m/s.
    pub lift_speed: f64,
    /// Longest lift-off before the run stops, s.
    pub lift_timeout: f64,
    /// Time to blend from where a segment starts to its demonstrated path, s.
    pub blend_time: f64,
    /// Contact-on threshold, N (`None`: the program's `f_on`).
    pub f_on: Option<f64>,
    /// Contact-off threshold, N (`None`: the program's `f_off`).
    pub f_off: Option<f64>,
    /// Minimum dwell of the contact switch, s (`None`: the program's).
    pub dwell: Option<f64>,
    /// Largest angle the followed contact normal may turn away from the
    /// program's, degrees (0: the program's normal, no following).
    pub follow_max_angle: f64,
    /// Time constant of the followed normal's filter, s.
    pub follow_time_constant: f64,
    /// Sliding speed below which the followed normal is held, m/s (full
    /// weight from twice this speed).
    pub follow_min_speed: f64,
    /// Push (friction removed) below which the followed normal is held, N.
    pub follow_min_force: f64,
    /// Within this distance of the expected surface (along the normal) the
    /// approach into a contact slows down, m (0: no slow-down).
    pub approach_slow_distance: f64,
    /// The approach's largest speed into the surface there, m/s (clamped
    /// to `[approach_speed_min, approach_speed_max]`).
    pub approach_slow_speed: f64,
}

impl Default for ReplayConfig {
    fn default() -> Self {
        ReplayConfig {
            free_stiffness: 2000.0,
            tangential_stiffness: 2000.0,
            constrained_stiffness: 0.0,
            constrained_damping: None,
            contact_damping_ratio: 0.7,
            force_integral_gain: 10.0,
            approach_speed_min: 0.02,
            approach_speed_max: 0.1,
            search_distance: 0.05,
            lift_speed: 0.05,
            lift_timeout: 1.0,
            blend_time: 0.5,
            f_on: None,
            f_off: None,
            dwell: None,
            follow_max_angle: 20.0,
            follow_time_constant: 0.03,
            follow_min_speed: 0.05,
            follow_min_force: 2.0,
            approach_slow_distance: 0.03,
            approach_slow_speed: 0.02,
        }
    }
}

impl ReplayConfig {
    /// Checks every field (finite, signs, `min ≤ max`, `f_off < f_on`).
    pub fn validate(&self) -> Result<()> {
        let nonneg = [
            ("free_stiffness", self.free_stiffness),
            ("tangential_stiffness", self.tangential_stiffness),
            ("constrained_stiffness", self.constrained_stiffness),
            ("constrained_damping", self.constrained_damping.unwrap_or(0.0)),
            ("contact_damping_ratio", self.contact_damping_ratio),
            ("force_integral_gain", self.force_integral_gain),
            ("blend_time", self.blend_time),
            ("follow_time_constant", self.follow_time_constant),
            ("follow_min_speed", self.follow_min_speed),
            ("follow_min_force", self.follow_min_force),
            ("approach_slow_distance", self.approach_slow_distance),
        ];
        let positive = [
            ("approach_speed_min", self.approach_speed_min),
            ("approach_speed_max", self.approach_speed_max),
            ("search_distance", self.search_distance),
            ("lift_speed", self.lift_speed),
            ("lift_timeout", self.lift_timeout),
            ("approach_slow_speed", self.approach_slow_speed),
        ];
        for (name, v) in nonneg {
            if !(v.is_finite() && v >= 0.0) {
                return Err(CoreError::data(name, None, format!("must be finite and >= 0, got {v}")));
            }
        }
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::data(name, None, format!("must be finite and > 0, got {v}")));
            }
        }
        if !(self.follow_max_angle.is_finite() && (0.0..=60.0).contains(&self.follow_max_angle)) {
            return Err(CoreError::data(
                "follow_max_angle",
                None,
                format!("must lie in [0, 60] degrees, got {}", self.follow_max_angle),
            ));
        }
        if self.approach_speed_min > self.approach_speed_max {
            return Err(CoreError::data(
                "approach_speed_min",
                None,
                format!("must be <= approach_speed_max = {}", self.approach_speed_max),
            ));
        }
        for (name, v) in [("f_on", self.f_on), ("f_off", self.f_off), ("dwell", self.dwell)] {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(CoreError::data(name, None, format!("must be finite and >= 0, got {v}")));
                }
            }
        }
        Ok(())
    }
}
