//! Negative joint-torque feedback with `B₀ = B/5` shrinks the effect of
//! motor-side Coulomb friction on a flexible-joint arm at least 3× (ideal:
//! `B/B₀ = 5`), and `B₀ = B` is exactly the identity `u → τ_m`.
//!
//! The plant (written here, unknown to the controller): planar2's links
//! (`M q̈ + C q̇ + g = τ_j`, the model's forward dynamics) driven through a
//! joint spring and damper by a motor of reflected inertia `B`:
//! `B θ̈ = τ_m − τ_j − τ_f(θ̇)`, `τ_j = K_j (θ − q) + D_j (θ̇ − q̇)` (measured by
//! the joint-torque sensor), Coulomb friction `τ_f = F_c sat(θ̇/v_ε)`
//! (regularised over `v_ε = 1e-3` rad/s so RK4 can integrate it).
//! The controller sees `q`, `q̇` (link encoders) and `τ_j`, at 1 kHz.
//!
//! The task: a slow move, `x_d` sliding 4 cm along x at 2 cm/s under a
//! 1000 N/m impedance. The friction's footprint is the tracking error over
//! the last second of the move, minus the same run without friction.

use nalgebra::Vector3;
use segreplay::control::{
    ArmController, ArmState, CartesianImpedance, ControlOutput, ImpedanceGains, Safety, SafetyLimits, Setpoint,
    TorqueFeedback,
};
use segreplay::model::{ArmModel, JointVector};

const B: f64 = 0.3; // kg·m², a 3e-5 kg·m² rotor behind a 100:1 gear
const K_J: f64 = 5000.0; // N·m/rad
/// N·m·s/rad: ζ ≈ 13 % of the motor-on-spring mode `√(K_j/B)`, a harmonic
/// drive's structural damping. Below ζ ≈ 7 % (4 N·m·s/rad) the link-side
/// impedance at these gains destabilises the joint mode when the torque
/// feedback is off (measured: a growing oscillation of the joint mode).
const D_J: f64 = 10.0;
const V_EPS: f64 = 1e-3;
const DT: f64 = 1e-3;
const SUBSTEPS: usize = 10;

#[derive(Clone, Copy)]
struct Flexible {
    q: JointVector,
    qd: JointVector,
    theta: JointVector,
    thetad: JointVector,
}

struct Plant {
    arm: ArmModel,
    coulomb: f64,
}

impl Plant {
    fn joint_torque(&self, s: &Flexible) -> JointVector {
        let mut t = (s.theta - s.q) * K_J + (s.thetad - s.qd) * D_J;
        t.as_mut_slice()[self.arm.n()..].fill(0.0);
        t
    }

    fn derivative(&self, s: &Flexible, tau_m: &JointVector) -> Flexible {
        let tau_j = self.joint_torque(s);
        let qdd = self
            .arm
            .forward_dynamics(&self.arm.kinematics(&s.q), &s.qd, &tau_j)
            .unwrap();
        let friction = s.thetad.map(|w| self.coulomb * (w / V_EPS).clamp(-1.0, 1.0));
        let mut thetadd = (tau_m - tau_j - friction) / B;
        thetadd.as_mut_slice()[self.arm.n()..].fill(0.0);
        Flexible {
            q: s.qd,
            qd: qdd,
            theta: s.thetad,
            thetad: thetadd,
        }
    }

    fn rk4(&self, s: &Flexible, tau_m: &JointVector, h: f64) -> Flexible {
        let add = |a: &Flexible, d: &Flexible, c: f64| Flexible {
            q: a.q + d.q * c,
            qd: a.qd + d.qd * c,
            theta: a.theta + d.theta * c,
            thetad: a.thetad + d.thetad * c,
        };
        let k1 = self.derivative(s, tau_m);
        let k2 = self.derivative(&add(s, &k1, 0.5 * h), tau_m);
        let k3 = self.derivative(&add(s, &k2, 0.5 * h), tau_m);
        let k4 = self.derivative(&add(s, &k3, h), tau_m);
        let mut out = add(s, &k1, h / 6.0);
        out = add(&out, &k2, h / 3.0);
        out = add(&out, &k3, h / 3.0);
        add(&out, &k4, h / 6.0)
    }
}

/// Mean tracking error |x − x_d| over the last second of the move, m.
fn slow_move_error(coulomb: f64, feedback: TorqueFeedback) -> f64 {
    let arm = ArmModel::planar2();
    let plant = Plant {
        arm: arm.clone(),
        coulomb,
    };
    let q0 = arm.joint_vector("q0", &[0.3, -1.6]).unwrap();
    // Start at rest with the springs pre-loaded by gravity.
    let g0 = arm.gravity_torques(&arm.kinematics(&q0));
    let mut s = Flexible {
        q: q0,
        qd: JointVector::zeros(),
        theta: q0 + g0 / K_J,
        thetad: JointVector::zeros(),
    };
    let k = arm.kinematics(&q0);
    let gains = ImpedanceGains::critically_damped_at(&arm, &k, nalgebra::Matrix3::identity(), [1000.0; 3]).unwrap();
    let impedance = CartesianImpedance::new(arm.clone(), gains);
    let safety = Safety::try_new(SafetyLimits::unlimited(), 2).unwrap();
    let mut ctrl = ArmController::try_new(impedance, feedback, safety).unwrap();
    let x0 = k.tip();
    let (speed, t_move, t_settle) = (0.02, 2.0, 0.3);
    let mut out = ControlOutput::default();
    let (mut sum, mut count) = (0.0, 0);
    let steps = ((t_settle + t_move) / DT) as usize;
    for i in 0..steps {
        let t = i as f64 * DT;
        let moving = t >= t_settle;
        let travelled = if moving { speed * (t - t_settle) } else { 0.0 };
        let setpoint = Setpoint {
            position: x0 + Vector3::x() * travelled,
            velocity: if moving { Vector3::x() * speed } else { Vector3::zeros() },
            force: Vector3::zeros(),
        };
        let state = ArmState {
            q: s.q,
            qd: s.qd,
            tau_j: plant.joint_torque(&s),
            force: Vector3::zeros(),
        };
        ctrl.step(&state, &setpoint, &mut out);
        assert!(out.stop.is_none() && !out.saturation.any());
        if t >= t_settle + t_move - 1.0 {
            sum += (out.impedance.position - setpoint.position).norm();
            count += 1;
        }
        for _ in 0..SUBSTEPS {
            s = plant.rk4(&s, &out.tau_motor, DT / SUBSTEPS as f64);
        }
        assert!(s.q.iter().all(|v| v.is_finite()) && (s.q - q0).norm() < 1.0, "unstable");
    }
    sum / count as f64
}

#[test]
fn torque_feedback_shrinks_friction_error() {
    let off = || TorqueFeedback::off(2);
    let on = || TorqueFeedback::try_new(&[B, B], &[B / 5.0, B / 5.0]).unwrap();
    let (base_off, base_on) = (slow_move_error(0.0, off()), slow_move_error(0.0, on()));
    let (fric_off, fric_on) = (slow_move_error(1.0, off()), slow_move_error(1.0, on()));
    let (effect_off, effect_on) = (fric_off - base_off, fric_on - base_on);
    println!("mean tracking error, last 1 s of a 2 cm/s move, k = 1000 N/m:");
    println!(
        "  no friction:        feedback off {:.4} mm, on {:.4} mm",
        base_off * 1e3,
        base_on * 1e3
    );
    println!(
        "  1 N·m Coulomb:      feedback off {:.4} mm, on {:.4} mm",
        fric_off * 1e3,
        fric_on * 1e3
    );
    println!(
        "  friction's effect:  off {:.4} mm, on {:.4} mm, ratio {:.2}",
        effect_off * 1e3,
        effect_on * 1e3,
        effect_off / effect_on
    );
    assert!(effect_off > 0.5e-3, "friction must matter without feedback");
    assert!(effect_off >= 3.0 * effect_on, "ratio {}", effect_off / effect_on);
}

#[test]
fn feedback_off_is_identity() {
    let fb = TorqueFeedback::try_new(&[0.3, 0.7, 1.1], &[0.3, 0.7, 1.1]).unwrap();
    let u = JointVector::from_column_slice(&[1.5, -2.25, 3.125, 0.0, 0.0, 0.0]);
    let tau_j = JointVector::from_column_slice(&[10.0, f64::NAN, -7.0, 0.0, 0.0, 0.0]);
    assert_eq!(fb.apply(&u, &tau_j), u);
    assert_eq!(TorqueFeedback::off(3).apply(&u, &tau_j), u);
    // B₀ = B/5: τ_m = 5u − 4τ_j.
    let fb = TorqueFeedback::try_new(&[1.0], &[0.2]).unwrap();
    let tau_j = JointVector::from_column_slice(&[0.5, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!((fb.apply(&u, &tau_j)[0] - (5.0 * 1.5 - 4.0 * 0.5)).abs() < 1e-15);
}

#[test]
fn feedback_validates() {
    assert!(TorqueFeedback::try_new(&[1.0], &[1.5]).is_err()); // B₀ > B
    assert!(TorqueFeedback::try_new(&[1.0], &[0.0]).is_err());
    assert!(TorqueFeedback::try_new(&[-1.0], &[-1.0]).is_err());
    assert!(TorqueFeedback::try_new(&[1.0, 1.0], &[0.5]).is_err());
    assert!(TorqueFeedback::try_new(&[], &[]).is_err());
    assert!(TorqueFeedback::try_new(&[f64::NAN], &[0.1]).is_err());
}
