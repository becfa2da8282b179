//! Determinism: two plants built from the same configuration and seed, fed
//! the same torques, produce bit-for-bit identical readings (flexible
//! joints, contact with the table, noisy sensors).

use nalgebra::Vector3;
use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{MotorParams, Plant, PlantConfig, PlantReadings, SensorConfig};

fn run() -> Vec<PlantReadings> {
    let arm = ArmModel::planar2();
    let motor = MotorParams {
        coulomb: 0.3,
        stiction: 0.5,
        viscous: 0.1,
        ..MotorParams::default()
    };
    let config = PlantConfig {
        motors: vec![motor; 2],
        sensors: SensorConfig {
            force_noise: 0.05,
            force_bias: Vector3::new(0.1, 0.0, -0.2),
            angle_noise: 2e-6,
            torque_noise: 0.01,
            seed: 7,
        },
        ..PlantConfig::new(2)
    };
    let mut plant = Plant::new(arm.clone(), config).unwrap();
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (0.3, -1.6); // 8 cm above the table; it falls onto it
    plant.reset(&q, &JointVector::zeros()).unwrap();
    let mut out = Vec::with_capacity(1500);
    for k in 0..1500 {
        let kin = arm.kinematics(&plant.readings().q);
        let push = Vector3::new(2.0 * (k as f64 * 0.01).sin(), 0.0, -5.0);
        let tau = arm.gravity_torques(&kin) + kin.jacobian().transpose() * push;
        plant.step(&tau).unwrap();
        out.push(*plant.readings());
    }
    out
}

#[test]
fn identical_runs_are_bit_for_bit_equal() {
    let (a, b) = (run(), run());
    assert!(a.iter().any(|r| r.penetration > 0.0), "the run touches the table");
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        let bits = |r: &PlantReadings| {
            let mut v: Vec<u64> = [r.q, r.qd, r.theta, r.theta_dot, r.tau_j]
                .iter()
                .flat_map(|j| j.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
                .collect();
            v.extend(
                [r.force, r.force_true, r.tip]
                    .iter()
                    .flat_map(|f| f.iter().map(|x| x.to_bits())),
            );
            v
        };
        assert_eq!(bits(x), bits(y), "step {k} differs");
    }
}

#[test]
fn plant_can_move_to_another_thread() {
    // The Python binding runs whole horizons with the GIL released.
    fn send<T: Send>() {}
    send::<Plant>();
}
