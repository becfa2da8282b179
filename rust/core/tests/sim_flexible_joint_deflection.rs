//! The flexible joint: the torque sensor reads the joint spring,
//! `τ_j = K_j (θ − q) + D_j (θ̇ − q̇)`, at every step, and `planar2` held by
//! constant motor torques `g(q₀)` settles at `q₀` with the springs deflected
//! by `θ − q = g(q₀)/K_j`.

use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{Environment, MotorParams, Plant, PlantConfig};

#[test]
fn gravity_load_settles_at_the_spring_deflection() {
    let arm = ArmModel::planar2();
    let motor = MotorParams {
        viscous: 1.5,
        ..MotorParams::default()
    };
    let config = PlantConfig {
        motors: vec![motor; 2],
        environment: Environment::free_space(),
        ..PlantConfig::new(2)
    };
    let mut plant = Plant::new(arm.clone(), config).unwrap();
    let mut q0 = JointVector::zeros();
    // Both links below the horizontal: there ∂g/∂q is positive definite, so
    // the equilibrium under constant torques is stable (above it, it is not).
    (q0[0], q0[1]) = (-0.2, -0.6);
    plant.reset(&q0, &JointVector::zeros()).unwrap();
    // Start with relaxed springs (θ = q): the arm sags, then recovers.
    plant.set_motor_state(&q0, &JointVector::zeros()).unwrap();
    let g = arm.gravity_torques(&arm.kinematics(&q0));
    let mut worst_identity = 0.0_f64;
    for _ in 0..8000 {
        plant.step(&g).unwrap();
        let r = plant.readings();
        for i in 0..2 {
            let spring = motor.stiffness * (r.theta[i] - r.q[i]) + motor.damping * (r.theta_dot[i] - r.qd[i]);
            worst_identity = worst_identity.max((r.tau_j[i] - spring).abs());
        }
    }
    let r = plant.readings();
    eprintln!(
        "sensor identity error {worst_identity:.1e} N·m; g(q₀) = {:?} N·m",
        &g.as_slice()[..2]
    );
    for i in 0..2 {
        let (deflection, expected) = (r.theta[i] - r.q[i], g[i] / motor.stiffness);
        eprintln!(
            "joint {i}: q − q₀ = {:.2e} rad, q̇ = {:.1e} rad/s, θ − q = {deflection:.5e} rad (g/K_j = {expected:.5e}), τ_j = {:.4} N·m",
            r.q[i] - q0[i],
            r.qd[i],
            r.tau_j[i]
        );
        assert!((deflection - expected).abs() <= 0.01 * expected.abs());
        assert!((r.q[i] - q0[i]).abs() < 1e-4 && r.qd[i].abs() < 1e-4);
        assert!((r.tau_j[i] - g[i]).abs() <= 0.01 * g[i].abs());
    }
    assert!(worst_identity < 1e-9);
}
