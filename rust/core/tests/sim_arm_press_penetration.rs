//! The contact law holds on the simulated arm: `planar2` (rigid joints)
//! pushing 10 N down onto the default table (2e4 N/m) with
//! `τ = g(q) + Jᵀ f` settles at a penetration of F/K within 5 %, and the
//! force sensor reads the force on the table.

use nalgebra::Vector3;
use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{MotorParams, Plant, PlantConfig};

#[test]
fn pressing_ten_newtons_penetrates_f_over_k() {
    let arm = ArmModel::planar2();
    let config = PlantConfig {
        motors: vec![MotorParams::ideal(); 2],
        ..PlantConfig::new(2)
    };
    let mut plant = Plant::new(arm.clone(), config).unwrap();
    // Elbow-up inverse kinematics for the tip on the table at x = 0.45 m.
    let (l1, l2, x, z): (f64, f64, f64, f64) = (0.40, 0.35, 0.45, -0.30);
    let c2 = (x * x + z * z - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    let q2 = -c2.acos();
    let q1 = z.atan2(x) - (l2 * q2.sin()).atan2(l1 + l2 * q2.cos());
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (q1, q2);
    plant.reset(&q, &JointVector::zeros()).unwrap();
    assert!(plant.readings().tip.z.abs() < 1e-9, "the start pose touches the table");
    let f_push = Vector3::new(0.0, 0.0, -10.0); // the force the tool exerts on the table
    for _ in 0..2000 {
        let k = arm.kinematics(&plant.readings().q);
        let tau = arm.gravity_torques(&k) + k.jacobian().transpose() * f_push;
        plant.step(&tau).unwrap();
    }
    let r = plant.readings();
    let expected = 10.0 / 2e4;
    eprintln!(
        "penetration {:.4e} m (F/K = {expected:.1e} m, error {:.2} %), sensor force {:?} N, tip speed {:.1e} m/s",
        r.penetration,
        100.0 * (r.penetration / expected - 1.0),
        r.force_true.as_slice(),
        r.tip_velocity.norm()
    );
    assert!((r.penetration - expected).abs() <= 0.05 * expected);
    assert!((r.force_true - f_push).norm() <= 0.05 * 10.0);
    assert_eq!(r.force, r.force_true, "ideal sensors read the truth");
}
