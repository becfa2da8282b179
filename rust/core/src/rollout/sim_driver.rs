//! The simulated plant as a [`Driver`]: the loop layer adapts
//! [`sim::Plant`](crate::sim::Plant) so that neither the simulator knows the
//! loop nor the loop knows rapier.

use super::driver::{Driver, GroundTruth, Measurement};
use crate::error::Result;
use crate::model::JointVector;
use crate::sim::Plant;

impl Driver for Plant {
    fn joints(&self) -> usize {
        self.arm().n()
    }

    fn period(&self) -> f64 {
        self.config().dt
    }

    fn measure(&self, out: &mut Measurement) {
        let r = self.readings();
        *out = Measurement {
            t: r.t,
            q: r.q,
            qd: r.qd,
            theta: r.theta,
            tau_j: r.tau_j,
            force: r.force,
        };
    }

    fn command(&mut self, tau_motor: &JointVector) -> Result<()> {
        self.step(tau_motor)
    }

    fn truth(&self) -> GroundTruth {
        let r = self.readings();
        GroundTruth {
            force: r.force_true,
            penetration: r.penetration,
            tip: r.tip,
        }
    }
}
