//! Cartesian impedance control with gravity compensation
//! (Hogan 1985; in the torque-controlled form of Albu-Schäffer & Ott, e.g.
//! Ott 2008, *Cartesian Impedance Control of Redundant and Flexible-Joint
//! Robots*):
//!
//! ```text
//! F = K_d (x_d − x) + D_d (ẋ_d − ẋ) + F_ff,   u = Jᵀ F + g(q) − D_q q̇
//! ```
//!
//! with `x`, `ẋ = J q̇` from the model's kinematics. With `x_d` fixed and
//! `F_ff = 0`, `V = ½ q̇ᵀ M q̇ + ½ eᵀ K_d e` decreases as
//! `V̇ = −ẋᵀ D_d ẋ − q̇ᵀ D_q q̇ ≤ 0` (`Ṁ − 2C` skew): the closed loop is passive.
//! The optional joint damping `D_q` (diagonal) damps what the Cartesian terms
//! cannot see: motion in the Jacobian's null space and near singularities.

use super::gains::ImpedanceGains;
use super::{ArmState, Setpoint};
use crate::error::{CoreError, Result};
use crate::model::{ArmModel, JointVector};
use nalgebra::Vector3;

/// What one impedance step computed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImpedanceOutput {
    /// The desired joint torques `u = Jᵀ F + g(q) − D_q q̇`, N·m.
    pub u: JointVector,
    /// The gravity torques `g(q)` included in `u`, N·m.
    pub gravity: JointVector,
    /// The commanded Cartesian force `F` (on the environment), N.
    pub force: Vector3<f64>,
    /// The tip position `x`, m.
    pub position: Vector3<f64>,
    /// The tip velocity `ẋ`, m/s.
    pub velocity: Vector3<f64>,
}

/// A Cartesian impedance controller for one arm.
#[derive(Clone, Debug, PartialEq)]
pub struct CartesianImpedance {
    model: ArmModel,
    gains: ImpedanceGains,
    joint_damping: JointVector,
}

impl CartesianImpedance {
    /// A controller for `model` with `gains` and no joint damping.
    pub fn new(model: ArmModel, gains: ImpedanceGains) -> Self {
        CartesianImpedance {
            model,
            gains,
            joint_damping: JointVector::zeros(),
        }
    }

    /// Adds the diagonal joint damping `D_q` (N·m·s/rad, finite, ≥ 0).
    pub fn with_joint_damping(mut self, damping: JointVector) -> Result<Self> {
        if let Some(i) = damping.iter().position(|d| !(d.is_finite() && *d >= 0.0)) {
            return Err(CoreError::data("joint_damping", Some(i), "must be finite and >= 0"));
        }
        self.joint_damping = damping;
        Ok(self)
    }

    /// Replaces the gains (a mode switch); allocation-free.
    pub fn set_gains(&mut self, gains: ImpedanceGains) {
        self.gains = gains;
    }

    /// The current gains.
    pub fn gains(&self) -> &ImpedanceGains {
        &self.gains
    }

    /// The arm model the controller uses.
    pub fn model(&self) -> &ArmModel {
        &self.model
    }

    /// The joint damping `D_q`.
    pub fn joint_damping(&self) -> &JointVector {
        &self.joint_damping
    }

    /// One control step: writes `u`, `F`, `x`, `ẋ` and `g(q)` into `out`.
    pub fn step(&self, state: &ArmState, setpoint: &Setpoint, out: &mut ImpedanceOutput) {
        let k = self.model.kinematics(&state.q);
        let j = k.jacobian();
        let x = k.tip();
        let xd = j * state.qd;
        let f = self.gains.stiffness_matrix() * (setpoint.position - x)
            + self.gains.damping_matrix() * (setpoint.velocity - xd)
            + setpoint.force;
        let g = self.model.gravity_torques(&k);
        out.u = j.tr_mul(&f) + g - self.joint_damping.component_mul(&state.qd);
        out.u.as_mut_slice()[self.model.n()..].fill(0.0);
        out.gravity = g;
        out.force = f;
        out.position = x;
        out.velocity = xd;
    }
}
