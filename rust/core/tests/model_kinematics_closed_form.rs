//! Forward kinematics equals the closed-form two-link formulas
//! `x = l₁c₁ + l₂c₁₂`, `z = h + l₁s₁ + l₂s₁₂` (planar2) and their yawed
//! version (spatial3), to 1e-15 m, with link frames and the documented signs.

use nalgebra::Vector3;
use proptest::prelude::*;
use segreplay::model::{ArmModel, JointVector};

const L1: f64 = 0.40;
const L2: f64 = 0.35;
const H: f64 = 0.30;

fn planar_tip(q1: f64, q2: f64) -> (f64, f64) {
    (
        L1 * q1.cos() + L2 * (q1 + q2).cos(),
        H + L1 * q1.sin() + L2 * (q1 + q2).sin(),
    )
}

#[test]
fn zero_pose_and_signs() {
    let arm = ArmModel::planar2();
    let tip = arm.tip_position(&JointVector::zeros());
    assert!((tip - Vector3::new(0.75, 0.0, 0.30)).norm() < 1e-15, "{tip}");
    // Positive q1 raises the tip, positive q2 bends the forearm up.
    let up = arm.tip_position(&JointVector::from_column_slice(&[0.1, 0.0, 0.0, 0.0, 0.0, 0.0]));
    assert!(up.z > 0.30 && up.x < 0.75);
    let bent = arm.tip_position(&JointVector::from_column_slice(&[0.0, 0.1, 0.0, 0.0, 0.0, 0.0]));
    assert!(bent.z > 0.30);
    // spatial3: positive yaw swings the arm from +x towards +y.
    let s = ArmModel::spatial3();
    let yawed = s.tip_position(&JointVector::from_column_slice(&[0.1, 0.0, 0.0, 0.0, 0.0, 0.0]));
    assert!(yawed.y > 0.0);
}

proptest! {
    #[test]
    fn planar2_tip_and_frames(q1 in -3.2f64..3.2, q2 in -3.2f64..3.2) {
        let arm = ArmModel::planar2();
        let mut q = JointVector::zeros();
        q[0] = q1;
        q[1] = q2;
        let k = arm.kinematics(&q);
        let (x, z) = planar_tip(q1, q2);
        prop_assert!((k.tip() - Vector3::new(x, 0.0, z)).norm() < 1e-15);
        // Shoulder on the base z axis, elbow at l₁ (c₁, s₁) from it.
        prop_assert!((k.origin(0) - Vector3::new(0.0, 0.0, H)).norm() < 1e-15);
        let elbow = Vector3::new(L1 * q1.cos(), 0.0, H + L1 * q1.sin());
        prop_assert!((k.origin(1) - elbow).norm() < 1e-15);
        // Link frames: x along the link, y axis unchanged (rotations about y).
        let x2 = k.rotation(1).column(0).into_owned();
        prop_assert!((x2 - Vector3::new((q1 + q2).cos(), 0.0, (q1 + q2).sin())).norm() < 1e-15);
        prop_assert!((k.rotation(1).column(1) - Vector3::y()).norm() < 1e-15);
        prop_assert!((k.link_pose(1).translation.vector - elbow).norm() < 1e-15);
    }

    #[test]
    fn spatial3_tip(q0 in -3.2f64..3.2, q1 in -3.2f64..3.2, q2 in -3.2f64..3.2) {
        let arm = ArmModel::spatial3();
        let mut q = JointVector::zeros();
        q[0] = q0;
        q[1] = q1;
        q[2] = q2;
        let (r, z) = planar_tip(q1, q2);
        let expected = Vector3::new(r * q0.cos(), r * q0.sin(), z);
        prop_assert!((arm.tip_position(&q) - expected).norm() < 1e-15);
    }
}
