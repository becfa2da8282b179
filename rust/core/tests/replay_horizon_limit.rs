//! Regression: a replay setting that makes the horizon hours long (found by
//! the replay fuzz target: `lift_timeout = 1e300`) is an error naming the
//! horizon, not a `capacity overflow` panic in the trace's allocation.

#[path = "support/replay_setup.rs"]
mod replay_setup;

use replay_setup::{demo_program, table};
use segreplay::control::SafetyLimits;
use segreplay::model::{ArmModel, JointVector};
use segreplay::replay::{horizon, replay, start_pose, ReplayConfig, ReplayMode, ReplaySetup, MAX_REPLAY_TICKS};
use segreplay::sim::{MotorParams, Plant, PlantConfig};
use segreplay::CoreError;

#[test]
fn an_hours_long_horizon_is_refused() {
    let program = demo_program(0);
    let arm = ArmModel::planar2();
    let motor = MotorParams::default();
    let config = PlantConfig {
        motors: vec![motor; 2],
        environment: table(0.0, 2e4, 0.0),
        ..PlantConfig::new(2)
    };
    let setup = ReplaySetup {
        feedback_ratio: 5.0,
        rotor_inertia: vec![motor.rotor_inertia; 2],
        limits: SafetyLimits::unlimited(),
        start_guess: None,
    };
    for (lift_timeout, search_distance) in [(1e300, 0.05), (1.0, 1e9), (f64::MAX, f64::MAX)] {
        let cfg = ReplayConfig {
            lift_timeout,
            search_distance,
            ..ReplayConfig::default()
        };
        assert_eq!(horizon(&program, &cfg, 1e-3) as f64, MAX_REPLAY_TICKS);
        let mut plant = Plant::new(arm.clone(), config.clone()).unwrap();
        let q0 = start_pose(&arm, &program, None).unwrap();
        plant.reset(&q0, &JointVector::zeros()).unwrap();
        match replay(&mut plant, &arm, &program, &setup, ReplayMode::Program(cfg)) {
            Err(CoreError::Data { field, reason, .. }) => {
                assert_eq!(field, "horizon");
                assert!(reason.contains("more than 3600 s"), "{reason}");
            }
            other => panic!("expected the horizon refused, got {:?}", other.map(|t| t.len())),
        }
    }
    // The defaults are well inside the limit.
    assert!((horizon(&program, &ReplayConfig::default(), 1e-3) as f64) < 1e5);
}
