//! The plant runs faster than real time: `planar2` with flexible joints
//! pressing on the table, 1 ms steps. Prints the real-time factor; in
//! release builds it must be at least 20× (measured ≈ 39×, ~25 µs a step,
//! nearly all in rapier's pipeline step; the 100× target for
//! simulation + controller + teacher is the benches' business).

use nalgebra::Vector3;
use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{Plant, PlantConfig};
use std::time::Instant;

#[test]
fn plant_runs_faster_than_real_time() {
    let arm = ArmModel::planar2();
    let mut plant = Plant::new(arm.clone(), PlantConfig::new(2)).unwrap();
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (0.3, -1.6);
    plant.reset(&q, &JointVector::zeros()).unwrap();
    let steps = 3000;
    let start = Instant::now();
    for _ in 0..steps {
        let k = arm.kinematics(&plant.readings().q);
        let tau = arm.gravity_torques(&k) + k.jacobian().transpose() * Vector3::new(0.0, 0.0, -5.0);
        plant.step(&tau).unwrap();
    }
    let seconds = start.elapsed().as_secs_f64();
    let factor = steps as f64 * 1e-3 / seconds;
    eprintln!(
        "{:.2} µs per 1 ms step: {factor:.0}× real time",
        1e6 * seconds / steps as f64
    );
    assert!(plant.readings().penetration > 0.0);
    if !cfg!(debug_assertions) {
        assert!(factor >= 20.0, "{factor}× real time");
    }
}
