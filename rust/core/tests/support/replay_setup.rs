//! Shared set-up of the `replay_*` tests: an analytic wiping demonstration
//! (`datasets::contact_task`, independent of the simulator) on a table at
//! z = 0, its program, and a replay of it on the planar2 plant against a
//! (possibly changed) table, scored on the plant's TRUE contact force.
//! Include with `#[path = "support/replay_setup.rs"] mod replay_setup;`.
#![allow(dead_code)]

use nalgebra::Vector3;
use segreplay::control::SafetyLimits;
use segreplay::datasets::{contact_task, ContactTaskConfig, Plane};
use segreplay::model::{ArmModel, JointVector};
use segreplay::program::TaskProgram;
use segreplay::replay::{replay, start_pose, ReplayConfig, ReplayMode, ReplaySetup};
use segreplay::rollout::Trace;
use segreplay::segmentation::{segment, AnalysisSettings};
use segreplay::sim::{Environment, MotorParams, Plant, PlantConfig, Surface};

/// The demonstrated table: z = 0, 2e4 N/m, 50 N·s/m, μ = 0.3.
pub fn demo_program(seed: u64) -> TaskProgram {
    let cfg = ContactTaskConfig {
        surfaces: vec![Plane::new([0.45, 0.0, 0.0], [0.0, 0.0, 1.0])],
        lateral_amplitude: Some(0.0), // planar2 cannot move in y
        seed,
        ..ContactTaskConfig::default()
    };
    let demo = contact_task(&cfg);
    let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
    segment(&demo.t, &flat(&demo.p), &flat(&demo.f), &AnalysisSettings::default()).unwrap()
}

/// A table through `(0.45, 0, dz)` tilted by `tilt_deg` about y, stiffness `k`.
pub fn table(dz: f64, k: f64, tilt_deg: f64) -> Environment {
    let a = tilt_deg.to_radians();
    Environment {
        surfaces: vec![Surface::Plane {
            point: Vector3::new(0.45, 0.0, dz),
            normal: Vector3::new(a.sin(), 0.0, a.cos()),
            stiffness: k,
            damping: 50.0,
            friction: 0.3,
        }],
    }
}

/// Replays `program` on planar2 (flexible joints, torque feedback B₀ = B/5)
/// against `env`.
pub fn run(program: &TaskProgram, env: &Environment, mode: ReplayMode) -> Trace {
    let arm = ArmModel::planar2();
    let q0 = start_pose(&arm, program, None).unwrap();
    run_from(&arm, &q0, program, env, mode)
}

/// [`run`] on `arm` (two joints, possibly placed) from the pose `q0`.
pub fn run_from(arm: &ArmModel, q0: &JointVector, program: &TaskProgram, env: &Environment, mode: ReplayMode) -> Trace {
    let motor = MotorParams::default();
    let config = PlantConfig {
        motors: vec![motor; 2],
        environment: env.clone(),
        ..PlantConfig::new(2)
    };
    let mut plant = Plant::new(arm.clone(), config).unwrap();
    plant.reset(q0, &JointVector::zeros()).unwrap();
    let setup = ReplaySetup {
        feedback_ratio: 5.0,
        rotor_inertia: vec![motor.rotor_inertia; 2],
        limits: SafetyLimits::unlimited(),
        start_guess: None,
    };
    replay(&mut plant, arm, program, &setup, mode).unwrap()
}

pub fn program_mode() -> ReplayMode {
    ReplayMode::Program(ReplayConfig::default())
}

pub fn playback_mode() -> ReplayMode {
    ReplayMode::Playback { stiffness: 2000.0 }
}

/// The scores of a replay, on the true force along `env`'s normal.
#[derive(Debug)]
pub struct Score {
    pub contact_rows: usize,
    pub losses: usize,
    pub force_rms_rel: f64,
    pub peak: f64,
}

/// Contact rows are those the supervisor labels as contact (phase 2).
/// Losses: after 100 ms from the first touch, each stretch of ≥ 5 ms with
/// the normal force below 0.5 N. Force error: RMS of the normal force minus
/// the demonstrated profile (aligned at the replay's contact onset) over
/// the contact rows, divided by the profile's mean.
pub fn score(program: &TaskProgram, env: &Environment, tr: &Trace) -> Score {
    let Surface::Plane { normal, .. } = env.surfaces[0] else {
        panic!("score: a plane environment")
    };
    let fnormal: Vec<f64> = (0..tr.len())
        .map(|i| -Trace::row3(&tr.force_true, i).dot(&normal))
        .collect();
    let rows: Vec<usize> = (0..tr.len()).filter(|&i| tr.mode[i] & 15 == 2).collect();
    let peak = fnormal.iter().copied().fold(0.0, f64::max);
    let (Some(&a), Some(&b)) = (rows.first(), rows.last()) else {
        return Score {
            contact_rows: 0,
            losses: 0,
            force_rms_rel: f64::NAN,
            peak,
        };
    };
    let seg = program.segments.iter().find(|s| s.contact.is_some()).unwrap();
    let prof = &seg.contact.as_ref().unwrap().force_profile;
    let touch = (a.saturating_sub(500)..=b)
        .find(|&i| tr.penetration[i] > 0.0)
        .unwrap_or(a);
    let (mut se, mut sum, mut losses, mut below) = (0.0, 0.0, 0, 0);
    for (i, &f) in fnormal.iter().enumerate().take(b + 1).skip(a) {
        let tau = seg.t_start + (tr.t[i] - tr.t[a]);
        let j = prof.t.partition_point(|&x| x <= tau).clamp(1, prof.t.len() - 1);
        let s = ((tau - prof.t[j - 1]) / (prof.t[j] - prof.t[j - 1])).clamp(0.0, 1.0);
        let fd = prof.force[j - 1] + s * (prof.force[j] - prof.force[j - 1]);
        se += (f - fd).powi(2);
        sum += fd;
        if i > touch + 100 {
            below = if f < 0.5 { below + 1 } else { 0 };
            if below == 5 {
                losses += 1;
            }
        }
    }
    let n = (b - a + 1) as f64;
    Score {
        contact_rows: b - a + 1,
        losses,
        force_rms_rel: (se / n).sqrt() / (sum / n),
        peak,
    }
}

/// The analytic wipe on a table through `(0.45, 0, z)` (2e4 N/m, no
/// sideways wobble) with `strokes` strokes of `length` m, `time` s each.
pub fn wipe_program(z: f64, strokes: usize, length: f64, time: f64) -> TaskProgram {
    let cfg = ContactTaskConfig {
        surfaces: vec![Plane::new([0.45, 0.0, z], [0.0, 0.0, 1.0])],
        lateral_amplitude: Some(0.0),
        strokes,
        stroke_length: length,
        stroke_time: time,
        ..ContactTaskConfig::default()
    };
    let demo = contact_task(&cfg);
    let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
    segment(&demo.t, &flat(&demo.p), &flat(&demo.f), &AnalysisSettings::default()).unwrap()
}
