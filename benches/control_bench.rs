//! Criterion bench of one 1 kHz controller step for planar2 and spatial3:
//! Cartesian impedance (kinematics, Jacobian, gravity) + joint-torque
//! feedback (B₀ = B/5) + safety (limits and saturation). Budget: ≤ 1 µs, a
//! thousandth of the control period (`benches/RESULTS.md` keeps the
//! figures); `adaptive_step` adds the contact's online surface following
//! ([`NormalFollower`] and the gains turned onto its frame). Wired into
//! `kernels.rs` as `control_bench::bench_controller`.

use criterion::Criterion;
use nalgebra::Vector3;
use segreplay::control::{
    ArmController, ArmState, CartesianImpedance, ControlOutput, ImpedanceGains, Safety, SafetyLimits, Setpoint,
    TorqueFeedback,
};
use segreplay::model::{ArmModel, JointVector};
use segreplay::replay::{FollowSettings, NormalFollower};
use std::hint::black_box;

/// The controller of `arm` at a pose with the elbow bent (`q = (…, 0.3,
/// −1.6)`), moving, pressing 5 N, 5 mm from its set-point.
fn controller_at_work(arm: &ArmModel) -> (ArmController, ArmState, Setpoint) {
    let n = arm.n();
    let mut q = JointVector::from_element(0.3);
    q[n - 1] = -1.6;
    let mut qd = JointVector::from_element(0.2);
    qd[n - 1] = -0.1;
    let gains =
        ImpedanceGains::critically_damped_at(arm, &arm.kinematics(&q), nalgebra::Matrix3::identity(), [1000.0; 3])
            .expect("valid gains");
    let feedback = TorqueFeedback::try_new(&vec![0.3; n], &vec![0.06; n]).expect("valid inertias");
    let limits = SafetyLimits {
        torque: JointVector::from_element(40.0),
        force: 100.0,
        tip_speed: 2.0,
        joint_speed: 5.0,
    };
    let safety = Safety::try_new(limits, n).expect("valid limits");
    let ctrl =
        ArmController::try_new(CartesianImpedance::new(arm.clone(), gains), feedback, safety).expect("matching joints");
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
    (ctrl, state, setpoint)
}

/// One controller step (impedance + torque feedback + safety) per arm.
pub fn bench_controller(c: &mut Criterion) {
    let mut g = c.benchmark_group("control");
    for (name, arm) in [("planar2", ArmModel::planar2()), ("spatial3", ArmModel::spatial3())] {
        let (mut ctrl, state, setpoint) = controller_at_work(&arm);
        let mut out = ControlOutput::default();
        g.bench_function(format!("arm_controller_step/{name}"), |b| {
            b.iter(|| {
                ctrl.step(black_box(&state), black_box(&setpoint), &mut out);
                black_box(out.tau_motor)
            })
        });
        // The same step with the online surface following of a contact:
        // the normal estimate (friction along the sliding velocity removed),
        // the constraint frame turned onto it, the gains rebuilt in it.
        let settings = FollowSettings {
            max_angle: 20f64.to_radians(),
            time_constant: 0.03,
            min_speed: 0.05,
            min_force: 2.0,
        };
        let mut follower = NormalFollower::new(Vector3::z(), settings);
        let (mut adapt, _, _) = controller_at_work(&arm);
        let base = *adapt.impedance().gains();
        let mut sliding = state;
        sliding.force = Vector3::new(1.2, 0.0, -9.0);
        let velocity = Vector3::new(0.1, 0.0, 0.017);
        g.bench_function(format!("adaptive_step/{name}"), |b| {
            b.iter(|| {
                follower.update(1e-3, black_box(&sliding.force), black_box(&velocity));
                let frame = follower.rotation() * base.frame();
                let (k, d) = ((*base.stiffness()).into(), (*base.damping()).into());
                if let Ok(turned) = ImpedanceGains::try_new(frame, k, d) {
                    adapt.impedance_mut().set_gains(turned);
                }
                adapt.step(black_box(&sliding), black_box(&setpoint), &mut out);
                black_box(out.tau_motor)
            })
        });
    }
    g.finish();
}
