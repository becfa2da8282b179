//! What a [`Plant`](super::Plant) reports after each step: the sensors'
//! readings (with their noise) and, for tests and ground truth, the true
//! tip state and contact force.

use crate::model::JointVector;
use nalgebra::Vector3;

/// What the plant's sensors read after a step (plus the truth, for tests).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantReadings {
    /// Simulated time, s.
    pub t: f64,
    /// Link encoders `q` (with `angle_noise`), rad.
    pub q: JointVector,
    /// Link velocities `q̇` (true), rad/s.
    pub qd: JointVector,
    /// Motor encoders `θ` (with `angle_noise`), rad.
    pub theta: JointVector,
    /// Motor velocities `θ̇` (true), rad/s.
    pub theta_dot: JointVector,
    /// Joint-torque sensors `τ_j` (with `torque_noise`), N·m.
    pub tau_j: JointVector,
    /// Tool tip position (true, base frame), m.
    pub tip: Vector3<f64>,
    /// Tool tip velocity (true), m/s.
    pub tip_velocity: Vector3<f64>,
    /// Force sensor: the force the tool exerts on the environment, with
    /// noise and bias (base frame), N.
    pub force: Vector3<f64>,
    /// The true force the tool exerts on the environment, N.
    pub force_true: Vector3<f64>,
    /// Largest penetration into any surface, m (0 when not touching).
    pub penetration: f64,
}
