//! The arm's well-conditioned workspace, the measure placement and
//! reachability use: a pose `q` is inside when the smallest singular value
//! of the tip's position Jacobian is at least
//! [`Workspace::min_singular_value`] (a joint rate of 1 rad/s moves the tip
//! at least that fast in every direction it can move in — for `spatial3`
//! this also keeps the tip away from the yaw axis) and every joint is at
//! least [`Workspace::joint_margin`] from its limit.
//!
//! [`Workspace::margin`] is the normalised worst of the two, ≥ 1 inside:
//! `min(σ_min / min_singular_value, clearance / joint_margin)`.

use crate::error::{CoreError, Result};
use crate::model::{ArmModel, JointVector};
use nalgebra::{Matrix3, SymmetricEigen};

/// Bounds of the well-conditioned workspace (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Workspace {
    /// Smallest singular value of the position Jacobian, m/rad. Default
    /// 0.10: on the presets, elbow bent between about 35° and 150°, tip at
    /// least 0.10 m from `spatial3`'s yaw axis.
    pub min_singular_value: f64,
    /// Least distance of every joint from its limit, rad. Default 5°.
    pub joint_margin: f64,
}

impl Default for Workspace {
    fn default() -> Self {
        Workspace {
            min_singular_value: 0.10,
            joint_margin: 5f64.to_radians(),
        }
    }
}

/// What limits a pose's margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limiting {
    /// The Jacobian's smallest singular value, m/rad.
    Conditioning(f64),
    /// Joint `joint`'s distance from its limit, rad.
    JointLimit {
        /// Joint index, from 0.
        joint: usize,
        /// Distance from the limit, rad.
        clearance: f64,
    },
}

impl Workspace {
    /// Checks both bounds are finite and positive.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("min_singular_value", self.min_singular_value),
            ("joint_margin", self.joint_margin),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::data(name, None, format!("must be finite and > 0, got {v}")));
            }
        }
        Ok(())
    }

    /// The margin of pose `q` (≥ 1 inside) and what limits it.
    pub fn margin(&self, arm: &ArmModel, q: &JointVector) -> (f64, Limiting) {
        let sigma = smallest_singular_value(arm, q);
        let (clearance, joint) = arm.joint_limits().clearance(q, arm.n());
        let by_sigma = sigma / self.min_singular_value;
        let by_joint = clearance / self.joint_margin;
        if by_joint < by_sigma {
            (by_joint, Limiting::JointLimit { joint, clearance })
        } else {
            (by_sigma, Limiting::Conditioning(sigma))
        }
    }
}

/// The smallest of the `min(n, 3)` singular values of the 3 × n position
/// Jacobian at `q`, m/rad (no allocation).
pub fn smallest_singular_value(arm: &ArmModel, q: &JointVector) -> f64 {
    let j = arm.kinematics(q).jacobian();
    let jjt: Matrix3<f64> = j * j.transpose();
    let mut eig = SymmetricEigen::new(jjt).eigenvalues;
    eig.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
    let rank = arm.n().min(3);
    eig[rank - 1].max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The textbook two-link result (Siciliano et al. 2009, § 3.3):
    /// `σ₁ σ₂ = l₁ l₂ |sin q₂|`, `σ₁² + σ₂² = ‖J‖²_F`.
    #[test]
    fn planar_singular_values_match_the_two_link_formula() {
        let arm = ArmModel::planar2();
        for q2 in [-2.5f64, -1.6, -0.6, -0.1, 0.0, 0.4] {
            let mut q = JointVector::zeros();
            q[0] = 0.3;
            q[1] = q2;
            let (l1, l2) = (0.40, 0.35);
            let trace = l1 * l1 + 2.0 * l2 * l2 + 2.0 * l1 * l2 * q2.cos();
            let det = l1 * l2 * q2.sin().abs();
            let small = ((trace - (trace * trace - 4.0 * det * det).max(0.0).sqrt()) / 2.0).sqrt();
            // (σ near 0 is the square root of a rounding error: 1e-7.)
            assert!((smallest_singular_value(&arm, &q) - small).abs() < 1e-7, "q2 = {q2}");
        }
    }

    /// With the tip on the yaw axis the yaw joint cannot move it: σ = 0 on
    /// `spatial3`, while the same pitch joints are well conditioned on
    /// `planar2`; off the axis the yaw column's length is the distance r.
    #[test]
    fn the_yaw_axis_is_singular_for_spatial3() {
        let (planar, spatial) = (ArmModel::planar2(), ArmModel::spatial3());
        // Elbow at −90°, shoulder so that 0.40 cos q₁ + 0.35 sin q₁ = 0.
        for (r_wanted, yaw) in [(0.0, 0.0), (0.05, 0.7)] {
            let q1 = std::f64::consts::PI - (0.40f64 / 0.35).atan() - r_wanted / 0.53;
            let mut qs = JointVector::zeros();
            (qs[0], qs[1], qs[2]) = (yaw, q1, -std::f64::consts::FRAC_PI_2);
            let tip = spatial.tip_position(&qs);
            let r = tip.x.hypot(tip.y);
            assert!((smallest_singular_value(&spatial, &qs) - r).abs() < 1e-9);
            let mut qp = JointVector::zeros();
            (qp[0], qp[1]) = (q1, -std::f64::consts::FRAC_PI_2);
            assert!(smallest_singular_value(&planar, &qp) > 0.2);
        }
        let ws = Workspace::default();
        assert!(ws.margin(&planar, &JointVector::zeros()).0 < 1e-6);
    }
}
