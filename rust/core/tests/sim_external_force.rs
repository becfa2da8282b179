//! An external force on the tool (a hand) acts like the contact force: a
//! static push `F` on the gravity-compensated arm resting on the table is
//! passed on to the table (`f ≈ F` on the environment, penetration `F/K`);
//! a zero external force is `step` bit for bit; a non-finite one is refused.

use nalgebra::Vector3;
use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{Plant, PlantConfig};
use segreplay::CoreError;

fn plant() -> (ArmModel, Plant) {
    let arm = ArmModel::planar2();
    let mut plant = Plant::new(arm.clone(), PlantConfig::new(2)).unwrap();
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (0.3, -1.6); // tip at (0.476, 0, 0.081)
    plant.reset(&q, &JointVector::zeros()).unwrap();
    (arm, plant)
}

#[test]
fn a_hand_push_reaches_the_table() {
    let (arm, mut plant) = plant();
    let push = Vector3::new(1.0, 0.0, -8.0); // on the tool: down, and 1 N along x (below μF)
    for _ in 0..3000 {
        let r = *plant.readings();
        let g = arm.gravity_torques(&arm.kinematics(&r.q));
        // The person also damps the tool so that it settles.
        plant
            .step_with_external_force(&g, &(push - r.tip_velocity * 30.0))
            .unwrap();
    }
    let r = plant.readings();
    eprintln!(
        "force on the table {:?}, penetration {:.3e} m",
        r.force_true, r.penetration
    );
    assert!((r.force_true - push).norm() < 0.05 * push.norm());
    assert!((r.penetration / (8.0 / 2e4) - 1.0).abs() < 0.05);
}

#[test]
fn zero_external_force_is_step_and_bad_forces_are_refused() {
    let (arm, mut a) = plant();
    let (_, mut b) = plant();
    for _ in 0..200 {
        let g = arm.gravity_torques(&arm.kinematics(&a.readings().q));
        a.step(&g).unwrap();
        b.step_with_external_force(&g, &Vector3::zeros()).unwrap();
    }
    assert_eq!(a.readings(), b.readings());
    let before = *b.readings();
    let err = b
        .step_with_external_force(&JointVector::zeros(), &Vector3::new(0.0, f64::NAN, 0.0))
        .unwrap_err();
    assert!(matches!(err, CoreError::Data { ref field, index: Some(1), .. } if field == "f_tip"));
    assert_eq!(b.readings(), &before);
}
