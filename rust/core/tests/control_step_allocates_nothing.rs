//! The 1 kHz path allocates nothing: a counting global allocator sees zero
//! allocations over 1000 steps of the full controller (impedance, torque
//! feedback, safety, including a latched stop), the hysteresis switch and
//! the model's kinematics, dynamics and RK4 step, for planar2 and spatial3.

use nalgebra::Vector3;
use segreplay::control::{
    ArmController, ArmState, CartesianImpedance, ControlOutput, Hysteresis, ImpedanceGains, Safety, SafetyLimits,
    Setpoint, TorqueFeedback,
};
use segreplay::model::{ArmModel, JointVector};
#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

#[test]
fn control_and_model_steps_do_not_allocate() {
    let start = allocations();
    std::hint::black_box(vec![1u8; 16]);
    assert_eq!(allocations(), start + 1, "the counter sees allocations");
    for arm in [ArmModel::planar2(), ArmModel::spatial3()] {
        let n = arm.n();
        let gains = ImpedanceGains::isotropic(1000.0, 60.0).unwrap();
        let impedance = CartesianImpedance::new(arm.clone(), gains)
            .with_joint_damping(JointVector::from_element(0.1))
            .unwrap();
        let feedback = TorqueFeedback::try_new(&vec![0.3; n], &vec![0.06; n]).unwrap();
        let limits = SafetyLimits {
            force: 1e3,
            tip_speed: 1.0,
            ..SafetyLimits::unlimited()
        };
        let mut ctrl = ArmController::try_new(impedance, feedback, Safety::try_new(limits, n).unwrap()).unwrap();
        let mut hysteresis = Hysteresis::try_new(5.0, 2.0, 0.02).unwrap();
        let mut q = JointVector::from_element(0.2);
        let mut qd = JointVector::zeros();
        let x0 = arm.tip_position(&q);
        let other_gains = ImpedanceGains::isotropic(200.0, 30.0).unwrap();
        let mut out = ControlOutput::default();
        let before = allocations();
        for i in 0..1000 {
            let t = i as f64 * 1e-3;
            let setpoint = Setpoint {
                position: x0 + Vector3::new(0.01 * t, 0.0, -0.01 * t),
                ..Setpoint::default()
            };
            // The force ramps through the hysteresis band and, in the last
            // 100 steps, past the force limit: a latched stop.
            let force = Vector3::new(0.0, 0.0, if i >= 900 { -2e3 } else { -8.0 * t });
            let state = ArmState {
                q,
                qd,
                tau_j: out.impedance.u,
                force,
            };
            if hysteresis.update(1e-3, -state.force.z).is_some() {
                ctrl.impedance_mut().set_gains(other_gains);
            }
            ctrl.step(&state, &setpoint, &mut out);
            let k = arm.kinematics(&q);
            std::hint::black_box((
                k.jacobian_dot_qdot(&qd),
                arm.mass_matrix(&k),
                arm.coriolis_matrix(&k, &qd),
                arm.total_energy(&k, &qd),
            ));
            arm.rk4_step(&mut q, &mut qd, &out.impedance.u, 1e-3).unwrap();
        }
        let count = allocations() - before;
        assert!(out.stop.is_some(), "the stop path ran too");
        assert_eq!(count, 0, "{count} allocations in 1000 steps of n = {n}");
    }
}
