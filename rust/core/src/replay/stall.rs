//! A replay that cannot go on because the arm cannot follow: a
//! [`Supervisor`] around the program's (or the playback's) that ends the run
//! with an `unreachable: …` reason when
//!
//! - the tip stays more than [`StallLimits::distance`] from its set-point
//!   for [`StallLimits::duration`] while it feels less than the contact
//!   threshold (nothing holds it back: the arm cannot get there);
//! - the position Jacobian's smallest singular value falls below
//!   [`StallLimits::singular_value`] (a singularity);
//! - a joint reaches its limit.
//!
//! The reachability check keeps a placed program's path well inside the
//! workspace, so these end only runs that left it (a surface far from
//! where it was demonstrated, a program run without the check). Nothing
//! here allocates per tick.

use super::workspace::smallest_singular_value;
use crate::rollout::{Command, Flow, Observation, Supervisor};

/// The tip could not follow its set-point in free space.
pub const STALLED: &str = "unreachable: the tip stalled far from its set-point";
/// The arm reached a singularity.
pub const SINGULAR: &str = "unreachable: the arm reached a singularity";
/// A joint reached its limit.
pub const JOINT_LIMIT: &str = "unreachable: a joint reached its limit";

/// When [`StallGuard`] ends a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StallLimits {
    /// Distance of the tip from its set-point that counts as stalled, m.
    /// Default 0.03.
    pub distance: f64,
    /// How long the tip must stay stalled, s. Default 0.2.
    pub duration: f64,
    /// Smallest singular value of the position Jacobian below which the arm
    /// is at a singularity, m/rad. Default 0.03 (a third of the placement's
    /// bound, `Workspace::min_singular_value`).
    pub singular_value: f64,
}

impl Default for StallLimits {
    fn default() -> Self {
        StallLimits {
            distance: 0.03,
            duration: 0.2,
            singular_value: 0.03,
        }
    }
}

/// Wraps a supervisor (see the module docs).
pub struct StallGuard<'a> {
    inner: &'a mut dyn Supervisor,
    limits: StallLimits,
    /// Below this measured force the tip is free, N (the contact threshold).
    free_force: f64,
    stalled_for: f64,
    last_t: Option<f64>,
}

impl<'a> StallGuard<'a> {
    /// `inner` guarded by `limits`; a tip feeling less than `free_force` (N)
    /// is free.
    pub fn new(inner: &'a mut dyn Supervisor, limits: StallLimits, free_force: f64) -> Self {
        StallGuard {
            inner,
            limits,
            free_force,
            stalled_for: 0.0,
            last_t: None,
        }
    }
}

impl Supervisor for StallGuard<'_> {
    fn tick(&mut self, obs: &Observation, cmd: &mut Command<'_>) -> Flow {
        let flow = self.inner.tick(obs, cmd);
        if flow != Flow::Continue {
            return flow;
        }
        let dt = self.last_t.map_or(0.0, |l| (obs.t - l).max(0.0));
        self.last_t = Some(obs.t);
        let model = cmd.controller.impedance().model();
        let q = &obs.state.q;
        if model.joint_limits().clearance(q, model.n()).0 <= 0.0 {
            return Flow::Finish(JOINT_LIMIT);
        }
        if smallest_singular_value(model, q) < self.limits.singular_value {
            return Flow::Finish(SINGULAR);
        }
        let far = (cmd.setpoint.position - obs.tip).norm() > self.limits.distance;
        let free = obs.state.force.norm() < self.free_force;
        self.stalled_for = if far && free { self.stalled_for + dt } else { 0.0 };
        if self.stalled_for >= self.limits.duration {
            return Flow::Finish(STALLED);
        }
        Flow::Continue
    }
}
