//! The free swing conserves energy: planar2 and spatial3 released from rest
//! (planar2 at q = (0.5, −0.8) rad, the release), integrated with RK4
//! at 0.1 ms for 10 s without torques, keep `T + V` within 1e-6 of the peak
//! kinetic energy (relative drift).

use segreplay::model::{ArmModel, JointVector};

fn swing(arm: &ArmModel, q0: &[f64], qd0: &[f64]) -> (f64, f64) {
    let (mut q, mut qd) = (JointVector::zeros(), JointVector::zeros());
    q.as_mut_slice()[..q0.len()].copy_from_slice(q0);
    qd.as_mut_slice()[..qd0.len()].copy_from_slice(qd0);
    let energy = |q: &JointVector, qd: &JointVector| arm.total_energy(&arm.kinematics(q), qd);
    let e0 = energy(&q, &qd);
    let (mut drift, mut peak_kinetic) = (0.0f64, 0.0f64);
    for _ in 0..100_000 {
        arm.rk4_step(&mut q, &mut qd, &JointVector::zeros(), 1e-4)
            .expect("M positive definite");
        drift = drift.max((energy(&q, &qd) - e0).abs());
        peak_kinetic = peak_kinetic.max(arm.kinetic_energy(&arm.kinematics(&q), &qd));
    }
    (drift, peak_kinetic)
}

#[test]
fn planar2_free_swing() {
    let (drift, peak) = swing(&ArmModel::planar2(), &[0.5, -0.8], &[]);
    println!(
        "planar2: max |E − E0| = {drift:.3e} J, peak kinetic {peak:.3} J, relative {:.3e}",
        drift / peak
    );
    assert!(peak > 1.0, "the arm swings");
    assert!(drift / peak < 1e-6);
}

#[test]
fn spatial3_free_swing_with_yaw() {
    let (drift, peak) = swing(&ArmModel::spatial3(), &[0.0, 0.5, -0.8], &[2.0, 0.0, 0.0]);
    println!(
        "spatial3: max |E − E0| = {drift:.3e} J, peak kinetic {peak:.3} J, relative {:.3e}",
        drift / peak
    );
    assert!(drift / peak < 1e-6);
}
