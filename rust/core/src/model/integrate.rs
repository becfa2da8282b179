//! A reference integrator of the rigid arm: one classical Runge–Kutta (RK4)
//! step of `q̈ = FD(q, q̇, τ)` with `τ` held over the step. It is what the
//! tests use as an independent plant for the controller, and a baseline a
//! simulator's link dynamics can be checked against.

use super::arm::ArmModel;
use super::JointVector;

impl ArmModel {
    /// Advances `(q, q̇)` by `dt` under constant joint torques `tau` with RK4
    /// (local error O(dt⁵)); `None`, leaving the state untouched, if the mass
    /// matrix is not positive definite along the step.
    pub fn rk4_step(&self, q: &mut JointVector, qd: &mut JointVector, tau: &JointVector, dt: f64) -> Option<()> {
        let accel = |q: &JointVector, qd: &JointVector| self.forward_dynamics(&self.kinematics(q), qd, tau);
        let a1 = accel(q, qd)?;
        let (q2, v2) = (*q + *qd * (0.5 * dt), *qd + a1 * (0.5 * dt));
        let a2 = accel(&q2, &v2)?;
        let (q3, v3) = (*q + v2 * (0.5 * dt), *qd + a2 * (0.5 * dt));
        let a3 = accel(&q3, &v3)?;
        let (q4, v4) = (*q + v3 * dt, *qd + a3 * dt);
        let a4 = accel(&q4, &v4)?;
        *q += (*qd + v2 * 2.0 + v3 * 2.0 + v4) * (dt / 6.0);
        *qd += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
        Some(())
    }
}
