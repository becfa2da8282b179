//! Inverse kinematics returns joint angles whose forward kinematics is the
//! target (checked by the independent FK), keeps the branch of the guess,
//! and reports unreachable targets instead of returning a wrong pose.

use segreplay::model::{ArmModel, IkOptions, JointVector};

fn jv(arm: &ArmModel, q: &[f64]) -> JointVector {
    arm.joint_vector("q", q).unwrap()
}

#[test]
fn planar2_round_trips_many_poses_and_keeps_the_elbow_branch() {
    let arm = ArmModel::planar2();
    for i in 0..50 {
        let a = i as f64 * 0.37;
        let q_true = jv(&arm, &[0.8 * a.sin(), -0.3 - 1.5 * (0.5 + 0.5 * (1.3 * a).cos())]);
        let target = arm.tip_position(&q_true);
        let guess = jv(&arm, &[0.2, -1.0]);
        let q = arm.inverse_kinematics(&target, &guess, IkOptions::default()).unwrap();
        assert!((arm.tip_position(&q) - target).norm() <= 1e-6);
        // Same elbow branch (q2 < 0) as the guess, hence the same solution.
        assert!(q[1] < 0.0);
        assert!((q - q_true).amax() < 1e-5, "pose {i}: {q:?} vs {q_true:?}");
    }
}

#[test]
fn spatial3_reaches_targets_off_the_plane() {
    let arm = ArmModel::spatial3();
    let q_true = jv(&arm, &[0.6, 0.3, -1.1]);
    let target = arm.tip_position(&q_true);
    let q = arm
        .inverse_kinematics(&target, &jv(&arm, &[0.0, 0.2, -1.0]), IkOptions::default())
        .unwrap();
    assert!((arm.tip_position(&q) - target).norm() <= 1e-6);
}

#[test]
fn unreachable_targets_are_refused_with_the_residual() {
    let arm = ArmModel::planar2();
    let guess = jv(&arm, &[0.2, -1.0]);
    // Beyond the 0.75 m reach.
    let far = nalgebra::Vector3::new(2.0, 0.0, 0.3);
    let err = arm.inverse_kinematics(&far, &guess, IkOptions::default()).unwrap_err();
    assert!(err.to_string().contains("cannot reach"), "{err}");
    // Out of the arm's plane: y cannot be matched.
    let off = nalgebra::Vector3::new(0.4, 0.05, 0.2);
    assert!(arm.inverse_kinematics(&off, &guess, IkOptions::default()).is_err());
    // A looser tolerance accepts a tiny out-of-plane component (sensor noise).
    let noisy = nalgebra::Vector3::new(0.4, 2e-6, 0.2);
    let loose = IkOptions {
        tolerance: 1e-4,
        ..IkOptions::default()
    };
    let q = arm.inverse_kinematics(&noisy, &guess, loose).unwrap();
    assert!((arm.tip_position(&q) - noisy).norm() < 1e-5);
    let nan = nalgebra::Vector3::new(f64::NAN, 0.0, 0.2);
    assert!(arm.inverse_kinematics(&nan, &guess, IkOptions::default()).is_err());
}
