//! Position inverse kinematics of the tool tip: damped least squares
//! (Levenberg–Marquardt) on `x(q) = x_d`, after Wampler (1986) and Buss,
//! *Introduction to inverse kinematics with Jacobian transpose, pseudoinverse
//! and damped least squares methods* (2004) § 5.
//!
//! Each iteration solves `(J Jᵀ + λ² I) y = x_d − x(q)`, `Δq = Jᵀ y`, with the
//! step length limited and `λ` adapted (shrunk on success, grown on failure),
//! so a target at the edge of the workspace or a singular start still
//! converges to the closest reachable point, and an unreachable target is
//! reported with its residual instead of returning a wrong pose. Directions
//! the arm cannot move in (y for a planar arm) are simply left unmatched and
//! show up in the residual.

use super::{ArmModel, JointVector};
use crate::error::{CoreError, Result};
use nalgebra::{Matrix3, Vector3};

/// Bounds of [`ArmModel::inverse_kinematics`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Accept when `|x(q) − x_d|` is at most this, m.
    pub tolerance: f64,
    /// Most iterations.
    pub max_iterations: usize,
    /// Largest joint step per iteration, rad.
    pub max_step: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            tolerance: 1e-6,
            max_iterations: 200,
            max_step: 0.2,
        }
    }
}

impl ArmModel {
    /// Joint angles that put the tool tip at `target` (m, world frame),
    /// starting from `guess` (which also picks the branch: elbow up or down).
    ///
    /// Fails with a [`CoreError::Data`] on a non-finite target or guess, and
    /// when the closest point found is farther than `options.tolerance` from
    /// `target` (out of reach, or a component the arm cannot move in): the
    /// message gives the residual.
    pub fn inverse_kinematics(
        &self,
        target: &Vector3<f64>,
        guess: &JointVector,
        options: IkOptions,
    ) -> Result<JointVector> {
        if let Some(i) = (0..3).find(|&i| !target[i].is_finite()) {
            return Err(CoreError::data("target", Some(i), "must be finite"));
        }
        let n = self.n();
        if let Some(i) = (0..n).find(|&i| !guess[i].is_finite()) {
            return Err(CoreError::data("guess", Some(i), "must be finite"));
        }
        let mut q = *guess;
        q.as_mut_slice()[n..].fill(0.0);
        let mut error = target - self.tip_position(&q);
        let mut lambda = 1e-2;
        for _ in 0..options.max_iterations {
            if error.norm() <= options.tolerance {
                return Ok(q);
            }
            let j = self.kinematics(&q).jacobian();
            if (j.transpose() * error).norm() <= 1e-15 * (1.0 + error.norm()) {
                break; // stationary: the rest of the error is out of reach
            }
            let jjt: Matrix3<f64> = j * j.transpose();
            let lhs = jjt + Matrix3::identity() * (lambda * lambda);
            let Some(y) = lhs.cholesky().map(|c| c.solve(&error)) else {
                lambda *= 10.0;
                continue;
            };
            let mut dq: JointVector = j.transpose() * y;
            let largest = dq.amax();
            if largest > options.max_step {
                dq *= options.max_step / largest;
            }
            let candidate = q + dq;
            let candidate_error = target - self.tip_position(&candidate);
            if candidate_error.norm() < error.norm() {
                (q, error) = (candidate, candidate_error);
                lambda = (lambda * 0.3).max(1e-12);
            } else {
                lambda = (lambda * 10.0).min(1e6);
            }
        }
        if error.norm() <= options.tolerance {
            return Ok(q);
        }
        Err(CoreError::data(
            "target",
            None,
            format!(
                "tool tip cannot reach ({:.4}, {:.4}, {:.4}) m: closest point is {:.3e} m away",
                target.x,
                target.y,
                target.z,
                error.norm()
            ),
        ))
    }
}
