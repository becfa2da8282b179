//! The rapier multibody arm integrates the same dynamics as the model: a
//! rigid, frictionless `planar2` released from rest at q = (0.5, −0.8) rad
//! follows the model's own RK4 (0.1 ms) within 2e-2 rad over 1 s at the
//! 1 ms step, and halving the step shrinks the error at least 1.8×; for
//! `spatial3` (yaw + two pitch joints, the turret spinning at 2 rad/s) the
//! error is within 5e-2 rad and converges at first order too.

use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{Environment, MotorParams, Plant, PlantConfig};

fn q0() -> JointVector {
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (0.5, -0.8);
    q
}

/// `spatial3` from (0.4, 0.5, −0.8) rad with the turret spinning at 2 rad/s.
fn spatial_start() -> (JointVector, JointVector) {
    let (mut q, mut qd) = (JointVector::zeros(), JointVector::zeros());
    (q[0], q[1], q[2], qd[0]) = (0.4, 0.5, -0.8, 2.0);
    (q, qd)
}

/// The reference trajectory sampled every millisecond.
fn reference(arm: &ArmModel, start: (JointVector, JointVector)) -> Vec<JointVector> {
    let ((mut q, mut qd), tau) = (start, JointVector::zeros());
    let mut out = vec![q];
    for _ in 0..1000 {
        for _ in 0..10 {
            arm.rk4_step(&mut q, &mut qd, &tau, 1e-4).expect("mass matrix SPD");
        }
        out.push(q);
    }
    out
}

/// The largest joint-angle error over 1 s with rapier stepping `dt`.
fn max_error(arm: &ArmModel, start: (JointVector, JointVector), dt: f64, reference: &[JointVector]) -> f64 {
    max_error_with(arm, start, dt, 4, reference)
}

/// [`max_error`] with `solver_substeps` of rapier per step.
fn max_error_with(
    arm: &ArmModel,
    start: (JointVector, JointVector),
    dt: f64,
    solver_substeps: usize,
    reference: &[JointVector],
) -> f64 {
    let n = arm.n();
    let config = PlantConfig {
        motors: vec![MotorParams::ideal(); n],
        environment: Environment::free_space(),
        dt,
        solver_substeps,
        ..PlantConfig::new(n)
    };
    let mut plant = Plant::new(arm.clone(), config).unwrap();
    plant.reset(&start.0, &start.1).unwrap();
    let per_ms = (1e-3 / dt).round() as usize;
    let mut worst = 0.0_f64;
    for q_ref in reference.iter().skip(1) {
        for _ in 0..per_ms {
            plant.step(&JointVector::zeros()).unwrap();
        }
        let q = plant.readings().q;
        worst = (0..n).fold(worst, |w, i| w.max((q[i] - q_ref[i]).abs()));
    }
    worst
}

#[test]
fn rigid_release_matches_rk4_and_converges() {
    let arm = ArmModel::planar2();
    let start = (q0(), JointVector::zeros());
    let reference = reference(&arm, start);
    let e1 = max_error(&arm, start, 1e-3, &reference);
    let e2 = max_error(&arm, start, 5e-4, &reference);
    eprintln!(
        "max |q − q_rk4| over 1 s: {e1:.3e} rad at 1 ms, {e2:.3e} rad at 0.5 ms, ratio {:.2}",
        e1 / e2
    );
    assert!(e1 <= 2e-2, "error {e1} rad at 1 ms");
    assert!(e1 / e2 >= 1.8, "halving the step shrank the error only {:.2}×", e1 / e2);
}

/// The faster setting (3 rapier substeps instead of 4) still meets the
/// planar2 bound and converges at first order.
#[test]
fn rigid_release_with_three_solver_substeps() {
    let arm = ArmModel::planar2();
    let start = (q0(), JointVector::zeros());
    let reference = reference(&arm, start);
    let e1 = max_error_with(&arm, start, 1e-3, 3, &reference);
    let e2 = max_error_with(&arm, start, 5e-4, 3, &reference);
    eprintln!(
        "3 substeps: {e1:.3e} rad at 1 ms, {e2:.3e} rad at 0.5 ms, ratio {:.2}",
        e1 / e2
    );
    assert!(e1 <= 2e-2, "error {e1} rad at 1 ms");
    assert!(e1 / e2 >= 1.8, "halving the step shrank the error only {:.2}×", e1 / e2);
}

#[test]
fn spatial3_release_matches_rk4() {
    let arm = ArmModel::spatial3();
    let reference = reference(&arm, spatial_start());
    let e = max_error(&arm, spatial_start(), 1e-3, &reference);
    let e2 = max_error(&arm, spatial_start(), 5e-4, &reference);
    eprintln!(
        "spatial3: max |q − q_rk4| over 1 s: {e:.3e} rad at 1 ms, {e2:.3e} at 0.5 ms, ratio {:.2}",
        e / e2
    );
    // The spinning turret makes this motion faster than planar2's: the
    // first-order error is larger (4.4e-2 rad) but halves with the step.
    assert!(e <= 5e-2 && e / e2 >= 1.8, "error {e} rad at 1 ms, ratio {}", e / e2);
}
