//! Safety: torque saturation clamps per joint and reports which; force,
//! tip-speed, joint-speed limits and non-finite measurements latch a stop
//! with its reason (first one wins, until reset); after a stop the
//! controller holds against gravity with joint damping; limits are validated.

use nalgebra::Vector3;
use segreplay::control::{
    ArmController, ArmState, CartesianImpedance, ControlOutput, ImpedanceGains, Safety, SafetyLimits, Setpoint,
    StopReason, TorqueFeedback,
};
use segreplay::model::{ArmModel, JointVector};

fn limits() -> SafetyLimits {
    SafetyLimits {
        torque: JointVector::from_element(10.0),
        force: 30.0,
        tip_speed: 1.0,
        joint_speed: 3.0,
    }
}

fn joints(v: &[f64]) -> JointVector {
    let mut j = JointVector::zeros();
    j.as_mut_slice()[..v.len()].copy_from_slice(v);
    j
}

#[test]
fn saturation_clamps_and_reports() {
    let s = Safety::try_new(limits(), 3).unwrap();
    let mut tau = joints(&[12.0, -3.0, -20.0, 99.0]); // index 3 is beyond n and ignored
    let sat = s.saturate(&mut tau);
    assert_eq!(tau.as_slice(), &[10.0, -3.0, -10.0, 99.0, 0.0, 0.0]);
    assert!(sat.any() && sat.joint(0) && !sat.joint(1) && sat.joint(2) && !sat.joint(3));
    assert_eq!((sat.count(), sat.mask()), (2, 0b101));
    let mut nan = joints(&[f64::NAN, 1.0, 0.0]);
    let sat = s.saturate(&mut nan);
    assert_eq!((nan[0], sat.mask()), (0.0, 0b1));
    let mut fine = joints(&[10.0, -10.0, 0.0]);
    assert!(!s.saturate(&mut fine).any(), "the bound itself is allowed");
}

#[test]
fn limits_latch_with_their_reason() {
    let mut s = Safety::try_new(limits(), 2).unwrap();
    let mut state = ArmState::default();
    assert_eq!(s.check(&state, 0.5), None);
    state.force = Vector3::new(0.0, 0.0, -31.0);
    let force_stop = s.check(&state, 0.5);
    assert_eq!(
        force_stop,
        Some(StopReason::ForceLimit {
            force: 31.0,
            limit: 30.0
        })
    );
    // Latched: the state recovers, the stop stays; a later violation does not replace it.
    state.force = Vector3::zeros();
    assert_eq!(s.check(&state, 0.5), force_stop);
    assert_eq!(s.check(&state, 5.0), force_stop);
    assert_eq!(s.stop(), force_stop);
    s.reset();
    assert_eq!(s.check(&state, 0.5), None);
    assert_eq!(
        s.check(&state, 1.5),
        Some(StopReason::TipSpeedLimit { speed: 1.5, limit: 1.0 })
    );
    s.reset();
    state.qd = joints(&[0.0, -3.5, 9.0]); // joint 2 is beyond n = 2
    assert_eq!(
        s.check(&state, 0.5),
        Some(StopReason::JointSpeedLimit {
            joint: 1,
            speed: 3.5,
            limit: 3.0
        })
    );
    s.reset();
    state.qd = JointVector::zeros();
    state.tau_j[0] = f64::NAN;
    assert_eq!(s.check(&state, 0.5), Some(StopReason::NonFiniteState));
    let texts = [
        StopReason::ForceLimit {
            force: 31.0,
            limit: 30.0,
        }
        .to_string(),
        StopReason::TipSpeedLimit { speed: 1.5, limit: 1.0 }.to_string(),
        StopReason::JointSpeedLimit {
            joint: 1,
            speed: 3.5,
            limit: 3.0,
        }
        .to_string(),
        StopReason::NonFiniteState.to_string(),
    ];
    assert_eq!(texts[0], "tip force 31.000 N exceeded the limit of 30 N");
    assert_eq!(texts[1], "tip speed 1.500 m/s exceeded the limit of 1 m/s");
    assert_eq!(texts[2], "joint 1 speed 3.500 rad/s exceeded the limit of 3 rad/s");
    assert!(texts[3].contains("not finite"));
}

#[test]
fn limits_are_validated() {
    let mut l = limits();
    l.torque[1] = 0.0;
    assert!(Safety::try_new(l, 2).is_err());
    assert!(Safety::try_new(l, 1).is_ok(), "joint 1 is beyond n = 1");
    for bad in [0.0, -1.0, f64::NAN] {
        assert!(Safety::try_new(SafetyLimits { force: bad, ..limits() }, 2).is_err());
        assert!(Safety::try_new(
            SafetyLimits {
                tip_speed: bad,
                ..limits()
            },
            2
        )
        .is_err());
        assert!(Safety::try_new(
            SafetyLimits {
                joint_speed: bad,
                ..limits()
            },
            2
        )
        .is_err());
    }
    assert!(Safety::try_new(SafetyLimits::unlimited(), 2).is_ok());
    assert!(Safety::try_new(limits(), 0).is_err() && Safety::try_new(limits(), 7).is_err());
}

#[test]
fn controller_holds_after_a_stop() {
    let arm = ArmModel::planar2();
    let gains = ImpedanceGains::isotropic(1000.0, 60.0).unwrap();
    let impedance = CartesianImpedance::new(arm.clone(), gains);
    let safety = Safety::try_new(
        SafetyLimits {
            torque: JointVector::from_element(40.0),
            ..limits()
        },
        2,
    )
    .unwrap();
    let mut ctrl = ArmController::try_new(impedance, TorqueFeedback::off(2), safety).unwrap();
    let q = joints(&[0.3, -1.6]);
    let x = arm.tip_position(&q);
    let mut out = ControlOutput::default();
    let mut state = ArmState {
        q,
        qd: joints(&[0.5, -0.5]),
        ..ArmState::default()
    };
    ctrl.step(&state, &Setpoint::at(x + Vector3::new(0.01, 0.0, 0.0)), &mut out);
    assert!(out.stop.is_none());
    let g = arm.gravity_torques(&arm.kinematics(&q));
    state.force = Vector3::new(0.0, 0.0, -50.0);
    ctrl.step(&state, &Setpoint::at(x + Vector3::new(0.01, 0.0, 0.0)), &mut out);
    assert_eq!(
        out.stop,
        Some(StopReason::ForceLimit {
            force: 50.0,
            limit: 30.0
        })
    );
    let hold = g - state.qd * 2.0; // DEFAULT_STOP_DAMPING
    assert!((out.tau_motor - hold).norm() < 1e-12, "{} vs {hold}", out.tau_motor);
    // Mismatched joint counts are refused.
    let impedance = CartesianImpedance::new(arm, ImpedanceGains::isotropic(1.0, 1.0).unwrap());
    let safety = Safety::try_new(limits(), 2).unwrap();
    assert!(ArmController::try_new(impedance, TorqueFeedback::off(3), safety).is_err());
}
