//! Free-space impedance step responses of 5 mm are stable and settle to 2 %
//! for k = 100, 500, 1000, 5000 N/m with critically damped `D_d`, on a rigid
//! plant integrated independently of the controller (the model's forward
//! dynamics, RK4, 10 substeps per 1 ms control period, zero-order hold).
//!
//! The settling bound: `D_d` is critical for the arm's apparent mass
//! `Λ = (J M⁻¹ Jᵀ)⁻¹` at the start pose, in `Λ`'s principal frame, so every
//! actuated mode is a critically damped second-order system
//! `λᵢ ë + dᵢ ė + k e = 0`, whose 2 % settling time is `5.834/ωᵢ`
//! (`(1 + ωt) e^{−ωt} = 0.02`), `ωᵢ = √(k/λᵢ)`. The slowest (heaviest) mode
//! sets `t_pred = 5.834 √(λ_max/k)`. Over 5 mm `Λ` changes by < 1 % and the
//! 1 kHz hold adds a phase lag `ωT/2 < 0.05 rad`, so the measured time must
//! lie within `1.15 t_pred + 2 ms`; the overshoot must stay below 2 %.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use segreplay::control::{ArmState, CartesianImpedance, ImpedanceGains, ImpedanceOutput, Setpoint};
use segreplay::model::{ArmModel, JointVector};

const STEP: f64 = 5e-3;
const SUBSTEPS: usize = 10;
const DT: f64 = 1e-3;

struct Response {
    settle: f64,
    predicted: f64,
    overshoot: f64,
    final_error: f64,
}

/// `Λ`'s principal frame (a rotation) and its largest finite apparent mass.
fn principal_frame(arm: &ArmModel, q: &JointVector) -> (Matrix3<f64>, f64) {
    let lambda_inv = arm.task_inertia_inverse(&arm.kinematics(q)).unwrap();
    let eig = SymmetricEigen::new(lambda_inv);
    let mut frame = eig.eigenvectors;
    if frame.determinant() < 0.0 {
        frame.column_mut(2).neg_mut();
    }
    let norm = lambda_inv.norm();
    let heaviest = eig
        .eigenvalues
        .iter()
        .filter(|&&mu| mu > 1e-9 * norm)
        .map(|mu| 1.0 / mu)
        .fold(0.0, f64::max);
    (frame, heaviest)
}

fn step_response(arm: &ArmModel, q0: JointVector, k: f64, dir: Vector3<f64>) -> Response {
    let (frame, heaviest) = principal_frame(arm, &q0);
    let gains = ImpedanceGains::critically_damped_at(arm, &arm.kinematics(&q0), frame, [k; 3]).unwrap();
    let ctrl = CartesianImpedance::new(arm.clone(), gains);
    let x0 = arm.tip_position(&q0);
    let target = x0 + dir * STEP;
    let setpoint = Setpoint::at(target);
    let predicted = 5.834 * (heaviest / k).sqrt();
    let horizon = 1.6 * predicted + 0.05; // past the bound, to see it stay settled
    let (mut q, mut qd) = (q0, JointVector::zeros());
    let mut out = ImpedanceOutput::default();
    let (mut settle, mut overshoot, mut final_error) = (0.0, 0.0f64, 0.0);
    let steps = (horizon / DT) as usize;
    for i in 0..steps {
        let state = ArmState {
            q,
            qd,
            ..ArmState::default()
        };
        ctrl.step(&state, &setpoint, &mut out);
        for _ in 0..SUBSTEPS {
            arm.rk4_step(&mut q, &mut qd, &out.u, DT / SUBSTEPS as f64).unwrap();
        }
        let x = arm.tip_position(&q);
        let err = (x - target).norm();
        assert!(err.is_finite() && err < 10.0 * STEP, "unstable at k = {k}: error {err}");
        overshoot = overshoot.max((x - x0).dot(&dir) - STEP);
        if err > 0.02 * STEP {
            settle = (i + 1) as f64 * DT;
        }
        final_error = err;
    }
    Response {
        settle,
        predicted,
        overshoot: overshoot / STEP,
        final_error,
    }
}

fn check(arm: &ArmModel, q0: &[f64], dirs: &[(&str, Vector3<f64>)]) {
    let q0 = arm.joint_vector("q0", q0).unwrap();
    for k in [100.0, 500.0, 1000.0, 5000.0] {
        for (name, dir) in dirs {
            let r = step_response(arm, q0, k, *dir);
            println!(
                "n={} k={k:>6} step {name}: settle {:.4} s (predicted {:.4} s, ratio {:.3}), overshoot {:.2e}, final error {:.1e} m",
                arm.n(), r.settle, r.predicted, r.settle / r.predicted, r.overshoot, r.final_error
            );
            assert!(
                r.settle <= 1.15 * r.predicted + 2e-3,
                "k = {k}, {name}: settled after {} s",
                r.settle
            );
            assert!(r.overshoot < 0.02, "k = {k}, {name}: overshoot {}", r.overshoot);
            assert!(r.final_error < 0.02 * STEP);
        }
    }
}

#[test]
fn planar2_steps_settle() {
    // Elbow up, tip at (0.476, 0, 0.081): above a table at z = 0.
    check(
        &ArmModel::planar2(),
        &[0.3, -1.6],
        &[("+x", Vector3::x()), ("-z", -Vector3::z())],
    );
}

#[test]
fn spatial3_steps_settle() {
    let dirs = [("+x", Vector3::x()), ("+y", Vector3::y()), ("-z", -Vector3::z())];
    check(&ArmModel::spatial3(), &[0.4, 0.3, -1.6], &dirs);
}
