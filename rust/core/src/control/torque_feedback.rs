//! Negative joint-torque feedback on a flexible-joint robot (Albu-Schäffer
//! & Hirzinger 2001; Ott, Albu-Schäffer, Kugi & Hirzinger 2008, "On the
//! passivity-based impedance control of flexible joint robots", IEEE T-RO;
//! and the flexible-joint part of Ott 2008, *Cartesian Impedance Control of
//! Redundant and Flexible-Joint Robots*):
//!
//! ```text
//! τ_m = B B₀⁻¹ u + (I − B B₀⁻¹) τ_j
//! ```
//!
//! Motor side `B θ̈ + τ_j = τ_m − τ_f` then becomes `B₀ θ̈ + τ_j = u − B₀ B⁻¹ τ_f`:
//! the motor shows the apparent inertia `B₀` and its friction `τ_f` shrinks
//! by `B₀/B`. `B` (reflected rotor inertia) and `B₀` are diagonal;
//! `B₀ = B` switches the feedback off (`τ_m = u` exactly).

use crate::error::{CoreError, Result};
use crate::model::{JointVector, MAX_JOINTS};

/// Per-joint negative torque feedback with gain `B/B₀ ≥ 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TorqueFeedback {
    n: usize,
    ratio: JointVector,
}

impl TorqueFeedback {
    /// Feedback for rotor inertias `rotor_inertia` (`B`, kg·m², > 0) and the
    /// desired apparent inertias `desired_inertia` (`B₀`, `0 < B₀ ≤ B`), one
    /// per joint.
    pub fn try_new(rotor_inertia: &[f64], desired_inertia: &[f64]) -> Result<Self> {
        let n = rotor_inertia.len();
        if n == 0 || n > MAX_JOINTS || desired_inertia.len() != n {
            let (e, g) = (
                format!("two lists of 1 to {MAX_JOINTS} values of equal length"),
                format!("{n} and {}", desired_inertia.len()),
            );
            return Err(CoreError::shape("rotor_inertia, desired_inertia", e, g));
        }
        let mut ratio = JointVector::from_element(1.0);
        for (i, (&b, &b0)) in rotor_inertia.iter().zip(desired_inertia).enumerate() {
            if !(b.is_finite() && b > 0.0) {
                return Err(CoreError::data(
                    "rotor_inertia",
                    Some(i),
                    format!("must be finite and > 0, got {b}"),
                ));
            }
            if !(b0.is_finite() && b0 > 0.0 && b0 <= b) {
                return Err(CoreError::data(
                    "desired_inertia",
                    Some(i),
                    format!("must lie in (0, B = {b}], got {b0}"),
                ));
            }
            ratio[i] = b / b0;
        }
        Ok(TorqueFeedback { n, ratio })
    }

    /// No feedback on `n` joints: `τ_m = u`.
    pub fn off(n: usize) -> Self {
        TorqueFeedback {
            n: n.min(MAX_JOINTS),
            ratio: JointVector::from_element(1.0),
        }
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The per-joint gain `B/B₀` (1 = off).
    pub fn ratio(&self) -> &JointVector {
        &self.ratio
    }

    /// The motor torques `τ_m = (B/B₀) u + (1 − B/B₀) τ_j` for the desired
    /// torques `u` and the measured joint torques `τ_j`.
    #[inline]
    pub fn apply(&self, u: &JointVector, tau_j: &JointVector) -> JointVector {
        let mut tau_m = JointVector::zeros();
        for i in 0..self.n {
            let r = self.ratio[i];
            tau_m[i] = if r == 1.0 {
                u[i]
            } else {
                r * u[i] + (1.0 - r) * tau_j[i]
            };
        }
        tau_m
    }
}
