//! The range each joint may move in, rad: what a real arm's mechanical
//! stops allow. The model carries them so that the executor can keep a
//! margin from them (DESIGN.md § Execution; `replay::Workspace`) and stop a
//! run that reaches one; the simulator itself does not stop a joint there.

use super::{JointVector, MAX_JOINTS};
use crate::error::{CoreError, Result};

/// Lower and upper limit per joint, rad (`lower[i] < upper[i]`; ±∞: none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lowest angle per joint, rad.
    pub lower: JointVector,
    /// Highest angle per joint, rad.
    pub upper: JointVector,
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits::unlimited()
    }
}

impl JointLimits {
    /// No limit on any joint.
    pub fn unlimited() -> Self {
        JointLimits {
            lower: JointVector::from_element(f64::NEG_INFINITY),
            upper: JointVector::from_element(f64::INFINITY),
        }
    }

    /// Limits `±limit[i]` (degrees) on the first joints, none on the others.
    pub fn symmetric_deg(limit: &[f64]) -> Self {
        let mut l = JointLimits::unlimited();
        for (i, d) in limit.iter().enumerate().take(MAX_JOINTS) {
            l.lower[i] = -d.to_radians();
            l.upper[i] = d.to_radians();
        }
        l
    }

    /// Checks `lower < upper` (no NaN) on the first `n` joints.
    pub fn validate(&self, n: usize) -> Result<()> {
        for i in 0..n {
            let (lo, hi) = (self.lower[i], self.upper[i]);
            if lo.partial_cmp(&hi) != Some(std::cmp::Ordering::Less) {
                return Err(CoreError::data(
                    "joint_limits",
                    Some(i),
                    format!("expected lower < upper, got [{lo}, {hi}]"),
                ));
            }
        }
        Ok(())
    }

    /// The smallest distance of `q` to a limit over the first `n` joints,
    /// rad (negative beyond a limit), and the joint it belongs to.
    pub fn clearance(&self, q: &JointVector, n: usize) -> (f64, usize) {
        let mut worst = (f64::INFINITY, 0);
        for i in 0..n {
            let d = (q[i] - self.lower[i]).min(self.upper[i] - q[i]);
            if d < worst.0 || d.is_nan() {
                worst = (d, i);
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearance_is_the_nearest_limit() {
        let l = JointLimits::symmetric_deg(&[170.0, 150.0]);
        let mut q = JointVector::zeros();
        q[1] = 140f64.to_radians();
        let (d, i) = l.clearance(&q, 2);
        assert_eq!(i, 1);
        assert!((d - 10f64.to_radians()).abs() < 1e-12);
        assert!(l.validate(2).is_ok());
        let bad = JointLimits {
            lower: JointVector::from_element(3.0),
            ..l
        };
        assert!(bad.validate(2).is_err());
    }
}
