//! With `x_d` fixed and no feed-forward force, the closed loop's energy
//! `V = ½ q̇ᵀ M q̇ + ½ eᵀ K_d e` (kinetic plus the virtual spring; gravity is
//! compensated) never rises: `V̇ = −ẋᵀ D_d ẋ − q̇ᵀ D_q q̇ ≤ 0` (Ott 2008).
//!
//! Two checks on the rigid plant (the model's forward dynamics) from random
//! initial states, lightly damped anisotropic gains in a tilted frame:
//! - the control law itself: the controller evaluated at every RK4 stage
//!   (a continuous-time loop, 0.1 ms steps): `V` never rises by more than
//!   1e-12·V₀ per step (integration error);
//! - the 1 kHz sampled loop (zero-order hold, 10 RK4 substeps): the hold
//!   delays the damping force by up to one period, so `V` may rise by a hair
//!   at velocity reversals; allowed 1e-6·V₀ per sample (measured ≈ 4e-8).
//!
//! In both, the energy must also fall substantially (it is dissipated).

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use segreplay::control::{ArmState, CartesianImpedance, ImpedanceGains, ImpedanceOutput, Setpoint};
use segreplay::model::{ArmModel, JointVector};

const DT: f64 = 1e-3;
const SUBSTEPS: usize = 10;

struct Trace {
    worst_rise: f64,
    final_ratio: f64,
}

/// Runs 1 s; `continuous` evaluates the controller at every RK4 stage.
fn energy_trace(ctrl: &CartesianImpedance, q0: JointVector, qd0: JointVector, continuous: bool) -> Trace {
    let arm = ctrl.model();
    let target = arm.tip_position(&q0) + Vector3::new(0.02, 0.01, -0.015);
    let setpoint = Setpoint::at(target);
    let kmat = *ctrl.gains().stiffness_matrix();
    let energy = |q: &JointVector, qd: &JointVector| {
        let kin = arm.kinematics(q);
        let e = target - kin.tip();
        arm.kinetic_energy(&kin, qd) + 0.5 * e.dot(&(kmat * e))
    };
    let mut out = ImpedanceOutput::default();
    let mut torque = |q: &JointVector, qd: &JointVector| {
        ctrl.step(
            &ArmState {
                q: *q,
                qd: *qd,
                ..ArmState::default()
            },
            &setpoint,
            &mut out,
        );
        out.u
    };
    let (mut q, mut qd) = (q0, qd0);
    let v0 = energy(&q, &qd);
    let (mut prev, mut worst_rise) = (v0, f64::NEG_INFINITY);
    let h = DT / SUBSTEPS as f64;
    for _ in 0..1000 {
        let held = torque(&q, &qd);
        for _ in 0..SUBSTEPS {
            if continuous {
                let mut f = |q: &JointVector, qd: &JointVector| {
                    let u = torque(q, qd);
                    arm.forward_dynamics(&arm.kinematics(q), qd, &u).unwrap()
                };
                let a1 = f(&q, &qd);
                let (q2, v2) = (q + qd * (0.5 * h), qd + a1 * (0.5 * h));
                let a2 = f(&q2, &v2);
                let (q3, v3) = (q + v2 * (0.5 * h), qd + a2 * (0.5 * h));
                let a3 = f(&q3, &v3);
                let (q4, v4) = (q + v3 * h, qd + a3 * h);
                let a4 = f(&q4, &v4);
                q += (qd + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0);
                qd += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
                let v = energy(&q, &qd);
                worst_rise = worst_rise.max((v - prev) / v0);
                prev = v;
            } else {
                arm.rk4_step(&mut q, &mut qd, &held, h).unwrap();
            }
        }
        if !continuous {
            let v = energy(&q, &qd);
            worst_rise = worst_rise.max((v - prev) / v0);
            prev = v;
        }
    }
    Trace {
        worst_rise,
        final_ratio: prev / v0,
    }
}

fn controller(arm: &ArmModel, frame: Matrix3<f64>, k: [f64; 3], zeta: f64, joint_damping: f64) -> CartesianImpedance {
    let d = std::array::from_fn(|i| ImpedanceGains::damping_for_ratio(k[i], zeta, 1.0));
    let gains = ImpedanceGains::try_new(frame, k, d).unwrap();
    CartesianImpedance::new(arm.clone(), gains)
        .with_joint_damping(JointVector::from_element(joint_damping))
        .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]
    #[test]
    fn energy_never_rises(
        q in prop::array::uniform3(-0.6f64..0.6),
        qd in prop::array::uniform3(-1.5f64..1.5),
        k in prop::array::uniform3(200.0f64..3000.0),
        zeta in 0.05f64..1.0,
        tilt in prop::array::uniform3(-1.0f64..1.0),
        spatial in any::<bool>(),
    ) {
        let arm = if spatial { ArmModel::spatial3() } else { ArmModel::planar2() };
        let n = arm.n();
        let base = [0.3, 0.3, -1.6];
        let q0: Vec<f64> = (0..n).map(|i| base[3 - n + i] + q[i]).collect();
        let q0 = arm.joint_vector("q", &q0).unwrap();
        let qd0 = arm.joint_vector("qd", &qd[..n]).unwrap();
        let frame = *Rotation3::new(Vector3::from(tilt)).matrix();
        let ctrl = controller(&arm, frame, k, zeta, if spatial { 0.2 } else { 0.0 });
        let law = energy_trace(&ctrl, q0, qd0, true);
        prop_assert!(law.worst_rise <= 1e-12, "continuous loop: V rose by {:e} V0 in one step", law.worst_rise);
        prop_assert!(law.final_ratio < 0.5, "V fell only to {} V0", law.final_ratio);
        let sampled = energy_trace(&ctrl, q0, qd0, false);
        println!("n = {n}: worst rise {:.2e} V0 (continuous), {:.2e} V0 (1 kHz)", law.worst_rise, sampled.worst_rise);
        prop_assert!(sampled.worst_rise <= 1e-6, "1 kHz loop: V rose by {:e} V0 in one sample", sampled.worst_rise);
        prop_assert!(sampled.final_ratio < 0.5, "V fell only to {} V0", sampled.final_ratio);
    }
}

#[test]
fn report_planar2_energy_decay() {
    let arm = ArmModel::planar2();
    let q0 = arm.joint_vector("q", &[0.3, -1.6]).unwrap();
    let qd0 = arm.joint_vector("qd", &[1.0, -1.0]).unwrap();
    let ctrl = controller(&arm, Matrix3::identity(), [1000.0; 3], 0.1, 0.0);
    for continuous in [true, false] {
        let t = energy_trace(&ctrl, q0, qd0, continuous);
        println!(
            "planar2, k = 1000 N/m, ζ(1 kg) = 0.1, continuous = {continuous}: worst rise {:.3e} V0, V(1 s) = {:.3e} V0",
            t.worst_rise, t.final_ratio
        );
        assert!(t.worst_rise <= if continuous { 1e-12 } else { 1e-6 } && t.final_ratio < 0.5);
    }
}
