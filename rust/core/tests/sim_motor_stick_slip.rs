//! Karnopp stick–slip on the rotor: against a link held still, a motor
//! torque below the breakaway torque τ_s leaves the rotor stuck (no creep),
//! one above it turns the rotor until the spring balances the net torque
//! τ_m − τ_c, where it sticks again. On the rigid arm, rapier's dry joint
//! friction holds gravity up to a slow creep (about 4e-3 rad/s: its
//! friction constraint is regularised), bounded here.

use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{Environment, MotorParams, MotorState, Plant, PlantConfig};

const P: MotorParams = MotorParams {
    rotor_inertia: 0.05,
    stiffness: 5000.0,
    damping: 10.0,
    viscous: 0.0,
    coulomb: 0.8,
    stiction: 1.0,
    rigid: false,
};

fn hold(tau_m: f64) -> (MotorState, f64) {
    let mut rotor = MotorState::default();
    let mut tau_j = 0.0;
    for _ in 0..2000 {
        tau_j = rotor.advance(&P, tau_m, 0.0, 0.0, 1e-4, 10);
    }
    (rotor, tau_j)
}

#[test]
fn below_breakaway_sticks_above_it_slips_then_sticks() {
    let (stuck, tau_j) = hold(0.95);
    eprintln!("τ_m = 0.95 N·m: θ = {:.1e} rad, τ_j = {tau_j:.2e} N·m", stuck.theta);
    assert_eq!((stuck.theta, stuck.theta_dot), (0.0, 0.0));
    let (moved, _) = hold(3.0);
    let tau_j = moved.joint_torque(&P, 0.0, 0.0);
    eprintln!(
        "τ_m = 3 N·m: θ = {:.4e} rad, θ̇ = {:.1e}, τ_j = {tau_j:.4} N·m",
        moved.theta, moved.theta_dot
    );
    // Stuck again where |τ_m − τ_j| ≤ τ_s, i.e. τ_j within [2, 4] N·m.
    assert!(moved.theta_dot == 0.0 && (2.0..=4.0).contains(&tau_j), "τ_j = {tau_j}");
}

#[test]
fn rigid_joint_dry_friction_holds_the_arm() {
    let arm = ArmModel::planar2();
    let motor = MotorParams {
        coulomb: 20.0,
        stiction: 20.0,
        ..MotorParams::ideal()
    };
    let config = PlantConfig {
        motors: vec![motor; 2],
        environment: Environment::free_space(),
        ..PlantConfig::new(2)
    };
    let mut plant = Plant::new(arm, config).unwrap();
    let mut q = JointVector::zeros();
    (q[0], q[1]) = (0.5, -0.8);
    plant.reset(&q, &JointVector::zeros()).unwrap();
    for _ in 0..500 {
        plant.step(&JointVector::zeros()).unwrap();
    }
    let (sag, q_half) = ((plant.readings().q - q).abs().max(), plant.readings().q);
    for _ in 0..500 {
        plant.step(&JointVector::zeros()).unwrap();
    }
    let creep = (plant.readings().q - q_half).abs().max();
    eprintln!("20 N·m dry friction against ≤ 13 N·m of gravity: sag {sag:.2e} rad in 0.5 s, creep {creep:.2e} rad in the next 0.5 s");
    assert!(sag < 1e-2 && creep < 1e-2);
}
