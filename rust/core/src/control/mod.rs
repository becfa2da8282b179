//! The 1 kHz controller: Cartesian impedance with gravity compensation,
//! negative joint-torque feedback, a contact hysteresis switch and safety
//! limits (DESIGN.md § Execution). It depends on the [`model`](crate::model)
//! only, never on a simulator: on a real robot the plant is a driver. Every
//! `step` writes into caller-owned values and allocates nothing.
//!
//! Signs: `force` values are forces the tool tip exerts **on the
//! environment** (DESIGN.md), so pressing down on a table is `F_z < 0` and the
//! impedance force `F = K_d (x_d − x) + …` with `x_d` below the surface
//! presses into it.

mod cartesian_impedance;
mod controller;
mod gains;
mod hysteresis;
mod safety;
mod torque_feedback;

pub use cartesian_impedance::{CartesianImpedance, ImpedanceOutput};
pub use controller::{ArmController, ControlOutput, DEFAULT_STOP_DAMPING};
pub use gains::ImpedanceGains;
pub use hysteresis::{ContactMode, Hysteresis};
pub use safety::{Safety, SafetyLimits, Saturation, StopReason};
pub use torque_feedback::TorqueFeedback;

use crate::model::JointVector;
use nalgebra::Vector3;

/// What the controller measures each tick (entries of the joint vectors at
/// index ≥ n are ignored).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArmState {
    /// Link-side joint angles (link encoders), rad.
    pub q: JointVector,
    /// Joint velocities, rad/s.
    pub qd: JointVector,
    /// Measured joint torques τⱼ (joint-torque sensors), N·m; only the
    /// torque feedback reads them.
    pub tau_j: JointVector,
    /// Measured tip force on the environment (force/torque sensor), base
    /// frame, N; zero without a sensor. Only the safety force limit reads it.
    pub force: Vector3<f64>,
}

/// The Cartesian set-point of one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Setpoint {
    /// Desired tip position `x_d`, base frame, m.
    pub position: Vector3<f64>,
    /// Desired tip velocity `ẋ_d`, m/s.
    pub velocity: Vector3<f64>,
    /// Feed-forward force `F_ff` the tip should exert on the environment, N
    /// (`(0, 0, −10)` presses 10 N into a table).
    pub force: Vector3<f64>,
}

impl Setpoint {
    /// Hold still at `position` with no feed-forward force.
    pub fn at(position: Vector3<f64>) -> Self {
        Setpoint {
            position,
            ..Setpoint::default()
        }
    }
}
