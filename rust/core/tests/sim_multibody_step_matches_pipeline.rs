//! The links' multibody-only step (`Multibody::step_isolated`, the patch in
//! `vendor/`) is rapier's pipeline step bit for bit: two plants, one stepping
//! through `PhysicsWorld::step` every step, agree in every reading over
//! 10 000 steps — planar2 and spatial3, flexible and rigid joints, a fast
//! fall onto the table (joint speeds past the 4 rad/s where rapier's
//! implicit-Coriolis energy guard engages), pressing and sliding on it, and
//! an external force on the tool. The default plant takes the cheap step
//! (it allocates nothing from its third step on, the pipeline does); a rigid
//! joint with dry friction (a rapier joint constraint) falls back to the
//! pipeline.

use nalgebra::Vector3;
use segreplay::model::{ArmModel, JointVector};
use segreplay::sim::{MotorParams, Plant, PlantConfig, PlantReadings};
#[path = "support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

const STEPS: usize = 10_000;
/// Steps of the free fall before the arm is driven against the table.
const FALL: usize = 1500;
/// Steps not counted in the allocations: the first after a reset runs
/// rapier's pipeline, the second registers the links in the list of modified
/// bodies that the pipeline left empty (one allocation).
const WARM_UP: usize = 2;

fn bits(r: &PlantReadings) -> Vec<u64> {
    let joints = [r.q, r.qd, r.theta, r.theta_dot, r.tau_j];
    let vectors = [r.force, r.force_true, r.tip, r.tip_velocity];
    let mut v: Vec<u64> = joints.iter().flat_map(|j| j.iter().map(|x| x.to_bits())).collect();
    v.extend(vectors.iter().flat_map(|f| f.iter().map(|x| x.to_bits())));
    v.extend([r.t.to_bits(), r.penetration.to_bits()]);
    v
}

/// What a run showed: the fastest joint, the deepest penetration and the
/// allocations of each plant's steps after the warm-up.
struct Run {
    max_speed: f64,
    max_penetration: f64,
    allocations: [usize; 2],
}

/// Steps a plant on the default path and one on the pipeline side by side
/// from `q0` moving at `qd0`, comparing the readings bit for bit after every
/// step.
fn compare(arm: &ArmModel, motor: MotorParams, q0: &[f64], qd0: &[f64]) -> Run {
    let n = arm.n();
    let config = PlantConfig {
        motors: vec![motor; n],
        ..PlantConfig::new(n)
    };
    let mut plants = [
        Plant::new(arm.clone(), config.clone()).unwrap(),
        Plant::new(arm.clone(), config).unwrap(),
    ];
    plants[1].set_pipeline_step(true);
    let joints = |v: &[f64]| JointVector::from_fn(|i, _| v.get(i).copied().unwrap_or(0.0));
    let (q, qd) = (joints(q0), joints(qd0));
    let mut run = Run {
        max_speed: 0.0,
        max_penetration: 0.0,
        allocations: [0, 0],
    };
    for plant in &mut plants {
        plant.reset(&q, &qd).unwrap();
    }
    for k in 0..STEPS {
        let r = *plants[0].readings();
        let kin = arm.kinematics(&r.q);
        let s = k as f64 * 1e-3;
        // Free fall, then gravity compensation and a push down with a
        // sideways sweep (the tool slides), and a hand's force on the tool.
        let (tau, hand) = if k < FALL {
            (JointVector::zeros(), Vector3::zeros())
        } else {
            let push = Vector3::new(4.0 * (3.0 * s).sin(), 2.0 * (2.0 * s).cos(), -6.0);
            let hand = Vector3::new(1.5 * (5.0 * s).cos(), -(4.0 * s).sin(), -2.0 - (7.0 * s).sin());
            (arm.gravity_torques(&kin) + kin.jacobian().transpose() * push, hand)
        };
        for (i, plant) in plants.iter_mut().enumerate() {
            let before = allocations();
            plant.step_with_external_force(&tau, &hand).unwrap();
            if k >= WARM_UP {
                run.allocations[i] += allocations() - before;
            }
        }
        let (a, b) = (plants[0].readings(), plants[1].readings());
        assert_eq!(bits(a), bits(b), "step {k}: the two paths differ");
        run.max_speed = run.max_speed.max(a.qd.amax());
        run.max_penetration = run.max_penetration.max(a.penetration);
    }
    run
}

#[test]
fn the_multibody_step_is_the_pipeline_step_bit_for_bit() {
    let rigid = MotorParams {
        rigid: true,
        ..MotorParams::default()
    };
    // spatial3's turret spins while the arm falls (3-D gyroscopic and Coriolis terms).
    let cases = [
        ("planar2", ArmModel::planar2(), &[0.0, 0.0][..], &[0.0, 0.0][..]),
        (
            "spatial3",
            ArmModel::spatial3(),
            &[0.4, 0.0, 0.0][..],
            &[3.0, 0.0, 0.0][..],
        ),
    ];
    for (name, arm, q0, qd0) in &cases {
        for (joints, motor) in [("flexible", MotorParams::default()), ("rigid", rigid)] {
            let run = compare(arm, motor, q0, qd0);
            eprintln!(
                "{name} {joints}: identical over {STEPS} steps; fastest joint {:.2} rad/s, deepest \
                 penetration {:.2e} m; allocations after {WARM_UP} steps: {} vs the pipeline's {}",
                run.max_speed, run.max_penetration, run.allocations[0], run.allocations[1]
            );
            assert!(
                run.max_speed > 4.0,
                "{name} {joints}: the fall is too slow for the energy guard"
            );
            assert!(run.max_penetration > 1e-4, "{name} {joints}: no contact");
            assert_eq!(
                run.allocations[0], 0,
                "{name} {joints}: the default plant did not take the multibody step"
            );
            assert!(
                run.allocations[1] > 0,
                "{name} {joints}: the pipeline plant did not take the pipeline"
            );
        }
    }
}

#[test]
fn a_rigid_joint_with_dry_friction_steps_through_the_pipeline() {
    let arm = ArmModel::planar2();
    let motor = MotorParams {
        rigid: true,
        coulomb: 0.2,
        stiction: 0.2,
        ..MotorParams::default()
    };
    let run = compare(&arm, motor, &[0.0, 0.0], &[0.0, 0.0]);
    assert!(run.max_penetration > 1e-4, "no contact");
    // Both plants run the pipeline: the default one allocates like it.
    assert!(run.allocations[0] > STEPS, "{} allocations", run.allocations[0]);
}
