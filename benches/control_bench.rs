//! Criterion bench of one 1 kHz controller step for planar2: Cartesian
//! impedance (kinematics, Jacobian, gravity) + joint-torque feedback
//! (B₀ = B/5) + safety (limits and saturation). Budget: ≤ 1 µs. Wired into
//! `kernels.rs` as `control_bench::bench_controller`.

use criterion::Criterion;
use nalgebra::Vector3;
use segreplay::control::{
    ArmController, ArmState, CartesianImpedance, ControlOutput, ImpedanceGains, Safety, SafetyLimits, Setpoint,
    TorqueFeedback,
};
use segreplay::model::{ArmModel, JointVector};
use std::hint::black_box;

/// One controller step (impedance + torque feedback + safety), planar2.
pub fn bench_controller(c: &mut Criterion) {
    let arm = ArmModel::planar2();
    let q = arm.joint_vector("q", &[0.3, -1.6]).expect("two joints");
    let qd = arm.joint_vector("qd", &[0.2, -0.1]).expect("two joints");
    let gains =
        ImpedanceGains::critically_damped_at(&arm, &arm.kinematics(&q), nalgebra::Matrix3::identity(), [1000.0; 3])
            .expect("valid gains");
    let feedback = TorqueFeedback::try_new(&[0.3, 0.3], &[0.06, 0.06]).expect("valid inertias");
    let limits = SafetyLimits {
        torque: JointVector::from_element(40.0),
        force: 100.0,
        tip_speed: 2.0,
        joint_speed: 5.0,
    };
    let safety = Safety::try_new(limits, 2).expect("valid limits");
    let mut ctrl =
        ArmController::try_new(CartesianImpedance::new(arm.clone(), gains), feedback, safety).expect("2 joints");
    let state = ArmState {
        q,
        qd,
        tau_j: arm.gravity_torques(&arm.kinematics(&q)),
        force: Vector3::new(0.0, 0.0, -5.0),
    };
    let setpoint = Setpoint {
        position: arm.tip_position(&q) + Vector3::new(0.005, 0.0, -0.002),
        ..Setpoint::default()
    };
    let mut out = ControlOutput::default();
    let mut g = c.benchmark_group("control");
    g.bench_function("arm_controller_step/planar2", |b| {
        b.iter(|| {
            ctrl.step(black_box(&state), black_box(&setpoint), &mut out);
            black_box(out.tau_motor)
        })
    });
    g.finish();
}
