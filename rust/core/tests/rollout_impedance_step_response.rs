//! Issue test 3: free-space Cartesian impedance step responses of the closed
//! loop (controller × rapier plant with flexible joints) are stable and
//! settle for k = 100 … 5000 N/m.
//!
//! Reference, independent of the simulator: with gravity compensated and
//! the joints far stiffer than the impedance (joint mode
//! `√(K_j/B) ≈ 316 rad/s` against `√(k/λ) ≤ 45 rad/s`), each Cartesian mode
//! is a second-order system `λᵢ ë + dᵢ ė + k e = 0` in which the rotor moves
//! with the link, so the apparent mass is `Λ = (J (M + B)⁻¹ Jᵀ)⁻¹` with the
//! reflected rotor inertia `B` on the joint diagonal. `D_d` is critical for
//! that `Λ` at the start pose in its principal frame; a critically damped
//! mode settles to 2 % in `5.834/ω` (`(1 + ωt) e^{−ωt} = 0.02`), so the
//! slowest one predicts `t_pred = 5.834 √(λ_max/k)`.
//!
//! Bounds, from what the reference leaves out: over a 5 mm step `Λ` changes
//! by < 1 %; the 1 kHz zero-order hold lags by `ωT/2 ≤ 0.03 rad`; the joint
//! spring–damper (`D_j = 10` N·m·s/rad) adds a lag of order `D_j/K_j = 2 ms`.
//! So: settled (|e| < 2 % of the step, for good) within `1.2 t_pred + 5 ms`,
//! overshoot below 3 % of the step, final error below 2 % of the step.

#[path = "support/rollout_setup.rs"]
mod rollout_setup;

use nalgebra::Vector3;
use rollout_setup::{apparent_inertia_inverse, controller, plant, principal_frame, q0};
use segreplay::control::ImpedanceGains;
use segreplay::model::ArmModel;
use segreplay::rollout::{run, ArraySetpoints, RunEnd, Trace};
use segreplay::sim::{Environment, MotorParams};

const STEP: f64 = 5e-3;

fn step_response(k: f64, dir: Vector3<f64>) -> (f64, f64, f64, f64) {
    let arm = ArmModel::planar2();
    let motor = MotorParams::default();
    let q0 = q0(&arm);
    let (frame, mass) = principal_frame(&apparent_inertia_inverse(&arm, &q0, motor.rotor_inertia));
    let damping = std::array::from_fn(|i| ImpedanceGains::damping_for_ratio(k, 1.0, mass[i]));
    let gains = ImpedanceGains::try_new(frame, [k; 3], damping).unwrap();
    let heaviest = mass.iter().copied().fold(0.0, f64::max);
    let predicted = 5.834 * (heaviest / k).sqrt();
    let mut ctrl = controller(gains, motor.rotor_inertia, 1.0);
    let mut plant = plant(motor, Environment::free_space());
    let x0 = arm.tip_position(&q0);
    let target = x0 + dir * STEP;
    let ticks = ((1.6 * predicted + 0.05) / 1e-3) as usize;
    let positions: Vec<f64> = (0..ticks).flat_map(|_| [target.x, target.y, target.z]).collect();
    let mut setpoints = ArraySetpoints::try_new(&positions, None, None).unwrap();
    let mut trace = Trace::with_capacity(2, ticks);
    let end = run(&mut plant, &mut ctrl, &mut setpoints, &mut trace).unwrap();
    assert_eq!(end, RunEnd::Horizon);
    let (mut settle, mut overshoot, mut final_error) = (0.0, 0.0f64, 0.0);
    for i in 0..trace.len() {
        // The true tip: the plant's own state, not the controller's estimate.
        let x = arm.tip_position(&arm.joint_vector("q", &trace.q[2 * i..2 * i + 2]).unwrap());
        let err = (x - target).norm();
        assert!(err.is_finite() && err < 10.0 * STEP, "unstable at k = {k}: error {err}");
        overshoot = overshoot.max((x - x0).dot(&dir) - STEP);
        if err > 0.02 * STEP {
            settle = trace.t[i];
        }
        final_error = err;
    }
    (settle, predicted, overshoot / STEP, final_error / STEP)
}

#[test]
fn planar2_closed_loop_steps_settle() {
    for k in [100.0, 500.0, 1000.0, 5000.0] {
        for (name, dir) in [("+x", Vector3::x()), ("-z", -Vector3::z())] {
            let (settle, predicted, overshoot, final_error) = step_response(k, dir);
            println!(
                "k = {k:>6} N/m, step {name}: settled after {:.1} ms (predicted {:.1} ms, ratio {:.3}), \
                 overshoot {:.2} %, final error {:.2} %",
                1e3 * settle,
                1e3 * predicted,
                settle / predicted,
                100.0 * overshoot,
                100.0 * final_error
            );
            assert!(
                settle <= 1.2 * predicted + 5e-3,
                "k = {k}, {name}: settled after {settle} s"
            );
            assert!(overshoot < 0.03, "k = {k}, {name}: overshoot {overshoot}");
            assert!(final_error < 0.02, "k = {k}, {name}: final error {final_error}");
        }
    }
}
