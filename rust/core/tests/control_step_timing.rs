//! How long one full controller step (impedance + torque feedback + safety)
//! takes for planar2 and spatial3; in optimised builds (`cargo test
//! --release`) it must stay within the 1 µs budget of the 1 kHz loop. The
//! criterion benchmark is `benches/control_bench.rs`.

use nalgebra::Vector3;
use segreplay::control::{
    ArmController, ArmState, CartesianImpedance, ControlOutput, ImpedanceGains, Safety, SafetyLimits, Setpoint,
    TorqueFeedback,
};
use segreplay::model::{ArmModel, JointVector};
use std::hint::black_box;
use std::time::Instant;

fn ns_per_step(arm: ArmModel) -> f64 {
    let n = arm.n();
    let gains = ImpedanceGains::isotropic(1000.0, 60.0).unwrap();
    let feedback = TorqueFeedback::try_new(&vec![0.3; n], &vec![0.06; n]).unwrap();
    let safety = Safety::try_new(
        SafetyLimits {
            force: 100.0,
            tip_speed: 2.0,
            joint_speed: 5.0,
            torque: JointVector::from_element(40.0),
        },
        n,
    )
    .unwrap();
    let mut ctrl = ArmController::try_new(CartesianImpedance::new(arm.clone(), gains), feedback, safety).unwrap();
    let mut state = ArmState {
        q: JointVector::from_element(0.3),
        qd: JointVector::from_element(0.1),
        ..ArmState::default()
    };
    state.q[n - 1] = -1.6;
    let setpoint = Setpoint::at(arm.tip_position(&state.q) + Vector3::new(0.005, 0.0, 0.0));
    let mut out = ControlOutput::default();
    let iters = if cfg!(debug_assertions) { 5_000 } else { 1_000_000 };
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        for i in 0..iters {
            state.q[0] = 0.3 + 1e-9 * (i & 7) as f64;
            ctrl.step(black_box(&state), black_box(&setpoint), &mut out);
            black_box(&out);
        }
        best = best.min(start.elapsed().as_nanos() as f64 / iters as f64);
    }
    best
}

#[test]
fn controller_step_within_budget() {
    for (name, arm) in [("planar2", ArmModel::planar2()), ("spatial3", ArmModel::spatial3())] {
        let ns = ns_per_step(arm);
        let build = if cfg!(debug_assertions) { "debug" } else { "release" };
        println!("{name}: {ns:.1} ns per controller step ({build} build, best of 5)");
        if !cfg!(debug_assertions) {
            assert!(ns <= 1000.0, "{name}: {ns} ns > 1 µs");
        }
    }
}
