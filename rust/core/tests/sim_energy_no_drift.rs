//! The rapier arm conserves energy: a rigid, frictionless `planar2` released
//! from rest at q = (0.5, −0.8) rad keeps its total energy (the model's
//! `total_energy` on rapier's state) within 5 % of the peak kinetic energy
//! over 10 s at the 1 ms step (its slow O(h) loss stays inside that band).

use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{Environment, MotorParams, Plant, PlantConfig};

#[test]
fn energy_stays_within_five_percent_of_peak_kinetic() {
    check(4);
}

/// The faster setting: 3 rapier substeps per step (about 3.5 %).
#[test]
fn energy_with_three_solver_substeps() {
    check(3);
}

fn check(solver_substeps: usize) {
    let arm = ArmModel::planar2();
    let config = PlantConfig {
        motors: vec![MotorParams::ideal(); 2],
        environment: Environment::free_space(),
        solver_substeps,
        ..PlantConfig::new(2)
    };
    let mut plant = Plant::new(arm.clone(), config).unwrap();
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (0.5, -0.8);
    plant.reset(&q, &JointVector::zeros()).unwrap();
    let energy = |p: &Plant| {
        let r = p.readings();
        let k = arm.kinematics(&r.q);
        (arm.total_energy(&k, &r.qd), arm.kinetic_energy(&k, &r.qd))
    };
    let (e0, _) = energy(&plant);
    let (mut worst, mut peak_kinetic) = (0.0_f64, 0.0_f64);
    let (mut first_second, mut last_second) = (0.0, 0.0);
    for step in 0..10_000 {
        plant.step(&JointVector::zeros()).unwrap();
        let (e, t) = energy(&plant);
        worst = worst.max((e - e0).abs());
        peak_kinetic = peak_kinetic.max(t);
        if step < 1000 {
            first_second += (e - e0) / 1000.0;
        } else if step >= 9000 {
            last_second += (e - e0) / 1000.0;
        }
    }
    let (drift, bound) = (last_second - first_second, 0.05 * peak_kinetic);
    eprintln!(
        "{solver_substeps} substeps: peak kinetic {peak_kinetic:.4} J; max |E − E₀| {worst:.3e} J ({:.2} % of it); \
         mean deviation 1st s {first_second:.3e} J, 10th s {last_second:.3e} J",
        100.0 * worst / peak_kinetic
    );
    assert!(worst <= bound, "energy deviation {worst} J > 5 % of {peak_kinetic} J");
    // rapier's multibody integrator loses energy slowly, O(h): about 0.4 J
    // (2.4 % of the peak kinetic energy) over 10 s at 1 ms, half at 0.5 ms.
    assert!(drift.abs() <= bound, "secular drift {drift} J over 9 s");
}
