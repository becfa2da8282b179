//! One 1 kHz step of the whole controller: Cartesian impedance → joint-torque
//! feedback → safety (DESIGN.md § Execution):
//!
//! 1. `u = Jᵀ F + g(q) − D_q q̇` ([`CartesianImpedance`]);
//! 2. the limits are checked on the measurement and `|ẋ|`; once a stop is
//!    latched, `u` becomes the holding torque `g(q) − D_stop q̇` (gravity
//!    compensation with joint damping: the arm neither falls nor keeps
//!    moving while the run's owner ends the run);
//! 3. `τ_m = B B₀⁻¹ u + (I − B B₀⁻¹) τ_j` ([`TorqueFeedback`]);
//! 4. `τ_m` is saturated per joint ([`Safety::saturate`]).

use super::cartesian_impedance::{CartesianImpedance, ImpedanceOutput};
use super::safety::{Safety, Saturation, StopReason};
use super::torque_feedback::TorqueFeedback;
use super::{ArmState, Setpoint};
use crate::error::{CoreError, Result};
use crate::model::JointVector;

/// What one controller step produced.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControlOutput {
    /// The motor torque command `τ_m` after saturation, N·m.
    pub tau_motor: JointVector,
    /// The impedance step's results (`u` is the holding torque after a stop).
    pub impedance: ImpedanceOutput,
    /// Which joints the saturation clamped this step.
    pub saturation: Saturation,
    /// The latched stop, if any.
    pub stop: Option<StopReason>,
}

/// Impedance, torque feedback and safety for one arm.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmController {
    impedance: CartesianImpedance,
    feedback: TorqueFeedback,
    safety: Safety,
    stop_damping: JointVector,
}

/// Joint damping of the holding torque after a stop, N·m·s/rad.
pub const DEFAULT_STOP_DAMPING: f64 = 2.0;

impl ArmController {
    /// Combines the parts; they must be sized for the same number of joints.
    pub fn try_new(impedance: CartesianImpedance, feedback: TorqueFeedback, safety: Safety) -> Result<Self> {
        let n = impedance.model().n();
        if feedback.n() != n {
            return Err(CoreError::shape(
                "feedback",
                format!("{n} joints"),
                format!("{} joints", feedback.n()),
            ));
        }
        let stop_damping = JointVector::from_element(DEFAULT_STOP_DAMPING);
        Ok(ArmController {
            impedance,
            feedback,
            safety,
            stop_damping,
        })
    }

    /// Sets the joint damping of the holding torque after a stop (finite, ≥ 0).
    pub fn with_stop_damping(mut self, damping: JointVector) -> Result<Self> {
        if let Some(i) = damping.iter().position(|d| !(d.is_finite() && *d >= 0.0)) {
            return Err(CoreError::data("stop_damping", Some(i), "must be finite and >= 0"));
        }
        self.stop_damping = damping;
        Ok(self)
    }

    /// One control step; allocation-free.
    pub fn step(&mut self, state: &ArmState, setpoint: &Setpoint, out: &mut ControlOutput) {
        self.impedance.step(state, setpoint, &mut out.impedance);
        let stop = self.safety.check(state, out.impedance.velocity.norm());
        if stop.is_some() {
            let imp = &mut out.impedance;
            imp.u = imp.gravity - self.stop_damping.component_mul(&state.qd);
            imp.u.as_mut_slice()[self.impedance.model().n()..].fill(0.0);
        }
        out.tau_motor = self.feedback.apply(&out.impedance.u, &state.tau_j);
        out.saturation = self.safety.saturate(&mut out.tau_motor);
        out.stop = stop;
    }

    /// The impedance part (gains, model).
    pub fn impedance(&self) -> &CartesianImpedance {
        &self.impedance
    }

    /// The impedance part, to switch gains between segments.
    pub fn impedance_mut(&mut self) -> &mut CartesianImpedance {
        &mut self.impedance
    }

    /// The torque feedback.
    pub fn feedback(&self) -> &TorqueFeedback {
        &self.feedback
    }

    /// The safety limits and latch.
    pub fn safety(&self) -> &Safety {
        &self.safety
    }

    /// The safety part, to acknowledge (reset) a stop.
    pub fn safety_mut(&mut self) -> &mut Safety {
        &mut self.safety
    }
}
