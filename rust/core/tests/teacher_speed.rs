//! How fast the teacher runs: the whole default demonstration (plant,
//! gravity compensation with torque feedback, the person) against the bare
//! plant stepping the same number of 1 ms steps in contact, side by side.
//! Prints both real-time factors; in release builds the teacher must keep
//! at least 80 % of the bare plant's speed (the plant's rapier step is
//! nearly all of the cost; the 100× target is the plant's).

use nalgebra::Vector3;
use segreplay::model::JointVector;
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};
use segreplay::sim::{Plant, PlantConfig};
use std::time::Instant;

#[test]
fn teacher_costs_little_beyond_the_plant() {
    let config = TeacherConfig::new(Scenario::Wipe, 0);
    let (mut teacher, mut plant) = (f64::INFINITY, f64::INFINITY);
    let mut steps = 0;
    for _ in 0..2 {
        let start = Instant::now();
        let run = run_teacher(&config).unwrap();
        teacher = teacher.min(start.elapsed().as_secs_f64());
        steps = run.t.len() - 1;
        let arm = Scenario::Wipe.arm();
        let mut bare = Plant::new(arm.clone(), PlantConfig::new(2)).unwrap();
        let mut q = JointVector::zeros();
        (q[0], q[1]) = (0.3, -1.6);
        bare.reset(&q, &JointVector::zeros()).unwrap();
        let start = Instant::now();
        for _ in 0..steps {
            let k = arm.kinematics(&bare.readings().q);
            let tau = arm.gravity_torques(&k) + k.jacobian().transpose() * Vector3::new(0.0, 0.0, -5.0);
            bare.step(&tau).unwrap();
        }
        plant = plant.min(start.elapsed().as_secs_f64());
    }
    let real = steps as f64 * 1e-3;
    eprintln!(
        "{steps} steps: teacher {:.0}× real time ({:.1} µs/step), bare plant {:.0}× ({:.1} µs/step)",
        real / teacher,
        1e6 * teacher / steps as f64,
        real / plant,
        1e6 * plant / steps as f64
    );
    if !cfg!(debug_assertions) {
        assert!(teacher <= plant / 0.8, "teacher {teacher} s, plant {plant} s");
    }
}
