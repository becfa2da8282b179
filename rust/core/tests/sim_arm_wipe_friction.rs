//! Friction holds on the simulated arm: `planar2` (rigid joints) pressing
//! 10 N into the default table while a velocity loop drags its tip along +x
//! feels a tangential force of μ F_n within 5 %, and the sensor's force on
//! the table points along the sliding (the table is dragged forwards).

use nalgebra::Vector3;
use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{MotorParams, Plant, PlantConfig};

#[test]
fn sliding_tip_feels_mu_times_normal_force() {
    let arm = ArmModel::planar2();
    let config = PlantConfig {
        motors: vec![MotorParams::ideal(); 2],
        ..PlantConfig::new(2)
    };
    let mut plant = Plant::new(arm.clone(), config).unwrap();
    let (l1, l2, x, z): (f64, f64, f64, f64) = (0.40, 0.35, 0.40, -0.30);
    let q2 = -((x * x + z * z - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).acos();
    let q1 = z.atan2(x) - (l2 * q2.sin()).atan2(l1 + l2 * q2.cos());
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (q1, q2);
    plant.reset(&q, &JointVector::zeros()).unwrap();
    let (mut worst, mut samples) = (0.0_f64, 0);
    for step in 0..1500 {
        let r = *plant.readings();
        let k = arm.kinematics(&r.q);
        // Push 10 N down; a velocity loop drives the tip along +x at 5 cm/s.
        let f = Vector3::new(200.0 * (0.05 - r.tip_velocity.x), 0.0, -10.0);
        plant
            .step(&(arm.gravity_torques(&k) + k.jacobian().transpose() * f))
            .unwrap();
        let r = plant.readings();
        if step >= 500 {
            let (f_t, f_n) = (r.force_true.x, -r.force_true.z);
            assert!(f_t > 0.0, "the tool drags the table along +x");
            worst = worst.max((f_t / (0.3 * f_n) - 1.0).abs());
            samples += 1;
        }
    }
    let r = plant.readings();
    eprintln!(
        "sliding at {:.4} m/s: F_n {:.3} N, F_t {:.4} N, worst |F_t/(μF_n) − 1| over {samples} steps {worst:.2e}",
        r.tip_velocity.x, -r.force_true.z, r.force_true.x
    );
    assert!(r.tip_velocity.x > 0.02, "the tip slides"); // 0.05 less the loop's droop
    assert!(worst <= 0.05);
}
