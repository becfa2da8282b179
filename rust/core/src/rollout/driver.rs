//! The plant as the loop sees it: a [`Driver`] takes motor torques and
//! reports sensor readings once per control period. The simulator
//! ([`sim::Plant`](crate::sim::Plant), see [`sim_driver`](super::sim_driver))
//! is one driver; a real robot's fieldbus driver is another. Neither the
//! controller nor the [`Supervisor`](super::Supervisor) knows which.

use crate::error::Result;
use crate::model::JointVector;
use nalgebra::Vector3;

/// What the sensors read at one tick (a real robot has all of these).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    /// Time of the reading, s.
    pub t: f64,
    /// Link-side joint angles (link encoders), rad.
    pub q: JointVector,
    /// Joint velocities, rad/s.
    pub qd: JointVector,
    /// Motor angles (motor encoders, link-side units), rad; `q` on a rigid joint.
    pub theta: JointVector,
    /// Joint-torque sensors `τ_j`, N·m.
    pub tau_j: JointVector,
    /// Force sensor: the force the tool exerts on the environment, base
    /// frame, N (zero without a sensor).
    pub force: Vector3<f64>,
}

/// What only a simulation knows (NaN on a real robot).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundTruth {
    /// The true force the tool exerts on the environment, N.
    pub force: Vector3<f64>,
    /// Largest penetration into any surface, m (0 when not touching).
    pub penetration: f64,
    /// The true tool-tip position, m.
    pub tip: Vector3<f64>,
}

impl GroundTruth {
    /// Unknown truth (a real robot): every value NaN.
    pub fn unknown() -> GroundTruth {
        GroundTruth {
            force: Vector3::repeat(f64::NAN),
            penetration: f64::NAN,
            tip: Vector3::repeat(f64::NAN),
        }
    }
}

/// A plant the closed loop can drive at a fixed period: simulated or real.
///
/// The loop calls [`measure`](Self::measure), computes the command and calls
/// [`command`](Self::command), which applies it for one period (a simulator
/// integrates it; a real driver sends it and waits for the next cycle). Both
/// must not allocate if the loop is to stay allocation-free.
pub trait Driver {
    /// Number of joints.
    fn joints(&self) -> usize;

    /// The control period, s.
    fn period(&self) -> f64;

    /// The latest readings.
    fn measure(&self, out: &mut Measurement);

    /// Applies the motor torques `tau_motor` (N·m) for one period.
    fn command(&mut self, tau_motor: &JointVector) -> Result<()>;

    /// What a simulation knows beyond the sensors ([`GroundTruth::unknown`]
    /// by default).
    fn truth(&self) -> GroundTruth {
        GroundTruth::unknown()
    }
}
