//! What the plant step allocates: a counting global allocator over 1000
//! steps of `planar2` pressing on the table (after a warm-up). Our part
//! (contact law, motors, sensors, kinematics) allocates nothing; rapier's
//! pipeline step is measured and bounded, not zero (see the printout). The
//! default step (rapier's multibody-only step, `vendor/README.md`) allocates
//! nothing at all: planar2 and spatial3, flexible and rigid joints.

use nalgebra::Vector3;
use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{ContactState, MotorParams, MotorState, Plant, PlantConfig, Surface};
#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

#[test]
fn our_parts_allocate_nothing_and_the_step_is_measured() {
    // Contact law and motor alone: zero.
    let (surface, mut contact, mut rotor) = (Surface::table(), ContactState::default(), MotorState::default());
    let start = allocations();
    for k in 0..1000 {
        let x = Vector3::new(1e-4 * k as f64, 0.0, -5e-4);
        std::hint::black_box(contact.update(&surface, &x, &Vector3::new(0.1, 0.0, 0.0)));
        std::hint::black_box(rotor.advance(&MotorParams::default(), 1.0, 0.0, 0.0, 1e-4, 10));
    }
    assert_eq!(allocations(), start, "contact law and motor allocate");

    let arm = ArmModel::planar2();
    let mut plant = Plant::new(arm.clone(), PlantConfig::new(2)).unwrap();
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (0.3, -1.6);
    plant.reset(&q, &JointVector::zeros()).unwrap();
    let step = |plant: &mut Plant| {
        let k = arm.kinematics(&plant.readings().q);
        let tau = arm.gravity_torques(&k) + k.jacobian().transpose() * Vector3::new(0.0, 0.0, -5.0);
        plant.step(&tau).unwrap();
    };
    for _ in 0..200 {
        step(&mut plant);
    }
    let start = allocations();
    for _ in 0..1000 {
        step(&mut plant);
    }
    let per_step = (allocations() - start) as f64 / 1000.0;
    eprintln!("plant step: {per_step:.1} allocations per step (all inside rapier's pipeline)");
    assert!(per_step <= 64.0, "{per_step} allocations per step");
}

#[test]
fn the_default_step_allocates_nothing_end_to_end() {
    let rigid = MotorParams {
        rigid: true,
        ..MotorParams::default()
    };
    let cases = [
        ("planar2", ArmModel::planar2(), [0.3, -1.6, 0.0]),
        ("spatial3", ArmModel::spatial3(), [0.4, 0.3, -1.6]),
    ];
    for (name, arm, q0) in cases {
        for (joints, motor) in [("flexible", MotorParams::default()), ("rigid", rigid)] {
            let n = arm.n();
            let config = PlantConfig {
                motors: vec![motor; n],
                ..PlantConfig::new(n)
            };
            let mut plant = Plant::new(arm.clone(), config).unwrap();
            let q = JointVector::from_fn(|i, _| if i < n { q0[i] } else { 0.0 });
            plant.reset(&q, &JointVector::zeros()).unwrap();
            let (mut allocated, mut touched) = (0, false);
            for k in 0..1500 {
                let kin = arm.kinematics(&plant.readings().q);
                let tau = arm.gravity_torques(&kin) + kin.jacobian().transpose() * Vector3::new(0.0, 0.0, -5.0);
                let hand = Vector3::new((k as f64 * 0.01).sin(), 0.0, 0.0);
                let start = allocations();
                plant.step_with_external_force(&tau, &hand).unwrap();
                // The first two steps after a reset set rapier up (the pipeline
                // step, then its list of modified bodies).
                if k >= 2 {
                    allocated += allocations() - start;
                }
                touched |= plant.readings().penetration > 0.0;
            }
            assert!(touched, "{name} {joints}: no contact");
            assert_eq!(allocated, 0, "{name} {joints}: {allocated} allocations in 1498 steps");
        }
    }
}
