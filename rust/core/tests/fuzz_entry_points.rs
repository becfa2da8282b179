//! Fuzz targets of the core's entry points (what the Python binding calls):
//! batched svd3, rolling WLS, impedance estimation, segmentation, the
//! analytic contact task, the closed-loop simulation, segmented replay and
//! the simulated teacher. Hostile arrays (NaN, inf, subnormal, huge,
//! mismatched lengths) and settings (zero, negative, NaN, huge counts) give
//! a value or a `CoreError`, never a panic.

#[path = "support/fuzz.rs"]
mod fuzz;

use fuzz::{count, hostile};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use segreplay::control::{ArmController, CartesianImpedance, ImpedanceGains, Safety, SafetyLimits, TorqueFeedback};
use segreplay::datasets::{try_contact_task, ContactTaskConfig, Plane};
use segreplay::estimation::impedance::{estimate_impedance, ImpedanceConfig, Model};
use segreplay::estimation::rolling_wls::rolling_wls;
use segreplay::linalg::svd3_batch;
use segreplay::model::{ArmModel, JointVector};
use segreplay::program::TaskProgram;
use segreplay::replay::{replay, start_pose, ReplayConfig, ReplayMode, ReplaySetup};
use segreplay::rollout::{run, ArraySetpoints, Trace};
use segreplay::segmentation::{analyze, segment, AnalysisSettings};
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};
use segreplay::sim::{Environment, MotorParams, Plant, PlantConfig, Surface};
use std::sync::OnceLock;

fn values(len: std::ops::Range<usize>) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(hostile(), len)
}

/// A demonstration-like recording: `n` samples, increasing `t` with a
/// hostile step, positions and forces of any values.
fn recording() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        0..80usize,
        prop::sample::select(vec![1e-3, 1e-9, 1.0, 1e6]),
        any::<bool>(),
    )
        .prop_flat_map(|(n, dt, jitter)| {
            let steps = prop::collection::vec(if jitter { 0.5..1.5f64 } else { 1.0..1.0000001f64 }, n);
            (steps, values(3 * n..3 * n + 1), values(3 * n..3 * n + 1)).prop_map(move |(s, p, f)| {
                let t: Vec<f64> = s
                    .iter()
                    .scan(0.0, |acc, x| {
                        *acc += x * dt;
                        Some(*acc)
                    })
                    .collect();
                (t, p, f)
            })
        })
}

#[test]
fn svd3() {
    let s = (values(0..40), 0..3usize);
    fuzz::fuzz(file!(), "svd3", 1000, 1.0, s, |(a, short)| {
        let n = a.len() / 9;
        let (mut u, mut sv, mut vt) = (vec![0.0; 9 * n], vec![0.0; 3 * n - short.min(3 * n)], vec![0.0; 9 * n]);
        let _ = svd3_batch(&a, &mut u, &mut sv, &mut vt);
        Ok(())
    });
}

#[test]
fn rolling_wls_any_input() {
    let s = (
        0..30usize,
        0..6usize,
        0..4usize,
        count(),
        values(0..200),
        any::<bool>(),
        values(0..7),
        0..3usize,
    );
    fuzz::fuzz(
        file!(),
        "rolling_wls",
        1000,
        1.0,
        s,
        |(n, k, m, window, pool, weighted, ridge, skew)| {
            let take = |len: usize| -> Vec<f64> {
                (0..len)
                    .map(|i| pool.get(i % pool.len().max(1)).copied().unwrap_or(1.0))
                    .collect()
            };
            // `skew` makes one array one value short: the lengths must be checked.
            let phi = take(n * k - (skew == 1 && n * k > 0) as usize);
            let y = take(n * m);
            let w = weighted.then(|| take(n - (skew == 2 && n > 0) as usize));
            let mut theta = vec![0.0; n * k * m];
            let _ = rolling_wls(&phi, &y, n, k, m, w.as_deref(), window, &ridge, &mut theta);
            Ok(())
        },
    );
}

fn impedance_config() -> impl Strategy<Value = ImpedanceConfig> {
    (
        prop_oneof![Just(0.3), Just(0.02), hostile()],
        prop::sample::select(vec![Model::K, Model::KB, Model::KBM]),
        prop_oneof![Just(0.0), hostile()],
        prop_oneof![Just(0.02), hostile()],
        count(),
        prop_oneof![Just(None), hostile().prop_map(Some)],
    )
        .prop_map(
            |(window, model, ridge, derivative_window, derivative_order, position_noise)| ImpedanceConfig {
                window,
                model,
                ridge,
                derivative_window,
                derivative_order,
                position_noise,
                ..ImpedanceConfig::default()
            },
        )
}

#[test]
fn impedance_estimate() {
    let s = (recording(), impedance_config(), prop::option::of(values(0..80)));
    fuzz::fuzz(file!(), "estimate_impedance", 500, 0.5, s, |((t, p, f), cfg, w)| {
        let _ = estimate_impedance(&t, &p, &f, w.as_deref(), &cfg);
        Ok(())
    });
}

/// The analytic wiping demonstration (a contact, 2 strokes at 250 Hz), flattened.
fn wipe() -> &'static (Vec<f64>, Vec<f64>, Vec<f64>) {
    static DEMO: OnceLock<(Vec<f64>, Vec<f64>, Vec<f64>)> = OnceLock::new();
    DEMO.get_or_init(|| {
        let cfg = ContactTaskConfig {
            strokes: 2,
            rate: 250.0,
            ..ContactTaskConfig::default()
        };
        let d = try_contact_task(&cfg).expect("the default contact task is valid");
        let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
        (d.t, flat(&d.p), flat(&d.f))
    })
}

fn segment_config() -> impl Strategy<Value = AnalysisSettings> {
    let opt = || prop_oneof![Just(None), hostile().prop_map(Some)];
    (
        impedance_config(),
        opt(),
        opt(),
        prop_oneof![Just(0.02), hostile()],
        prop_oneof![Just(0.1), hostile()],
        prop_oneof![Just(0.05), hostile()],
        prop_oneof![Just(4.0), hostile()],
        prop::option::of(prop::array::uniform3(hostile())),
        prop_oneof![Just(100.0), hostile()],
    )
        .prop_map(
            |(impedance, f_on, f_off, dwell, constrained_ratio, min_segment, onset_sigmas, force_bias, path_rate)| {
                AnalysisSettings {
                    impedance,
                    f_on,
                    f_off,
                    dwell,
                    constrained_ratio,
                    min_segment,
                    onset_sigmas,
                    force_bias,
                    path_rate,
                    ..AnalysisSettings::default()
                }
            },
        )
}

#[test]
fn segmentation() {
    let s = (
        prop_oneof![1 => Just(None), 1 => recording().prop_map(Some)],
        segment_config(),
        0..4usize,
    );
    fuzz::fuzz(file!(), "analyze", 100, 0.2, s, |(rec, cfg, cut)| {
        let (t, p, f) = match &rec {
            Some(r) => (&r.0[..], &r.1[..], &r.2[..]),
            None => {
                let (t, p, f) = wipe();
                let n = t.len() * (4 - cut) / 4;
                (&t[..n], &p[..3 * n], &f[..3 * n])
            }
        };
        let _ = analyze(t, p, f, &cfg);
        Ok(())
    });
}

fn plane() -> impl Strategy<Value = Plane> {
    (
        prop::array::uniform3(hostile()),
        prop::array::uniform3(hostile()),
        hostile(),
        hostile(),
        hostile(),
    )
        .prop_map(|(point, normal, stiffness, damping, friction)| Plane {
            point,
            normal,
            stiffness,
            damping,
            friction,
        })
}

#[test]
fn contact_task() {
    let planes = prop_oneof![
        Just(vec![Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0])]),
        Just(vec![
            Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0]),
            Plane::new([0.6, 0.0, 0.12], [-1.0, 0.0, 0.0])
        ]),
        prop::collection::vec(plane(), 0..4),
    ];
    let rate = prop_oneof![Just(250.0), Just(1e-6), hostile()];
    let s = (
        planes,
        rate,
        any::<u64>(),
        prop::array::uniform3(hostile()),
        prop::array::uniform2(hostile()),
        count(),
        count(),
        prop::array::uniform4(hostile()),
        any::<bool>(),
    );
    fuzz::fuzz(
        file!(),
        "contact_task",
        300,
        0.2,
        s,
        |(surfaces, rate, seed, noise, force_range, strokes, contacts, geo, slide)| {
            let cfg = ContactTaskConfig {
                surfaces,
                rate,
                seed,
                force_noise: noise[0].abs().min(1.0),
                position_noise: noise[1],
                force_bias: [noise[2]; 3],
                force_range,
                strokes,
                stroke_length: geo[0],
                stroke_time: geo[1],
                lateral_amplitude: Some(geo[2]),
                stick_velocity: 1e-3,
                approach_height: geo[3],
                contacts,
                slide_into_second: slide,
            };
            if let Ok(d) = try_contact_task(&cfg) {
                prop_assert_eq!(d.p.len(), d.t.len());
            }
            Ok(())
        },
    );
}

fn surface() -> impl Strategy<Value = Surface> {
    (
        prop::array::uniform3(hostile()),
        prop::array::uniform3(hostile()),
        hostile(),
        hostile(),
        hostile(),
    )
        .prop_map(|(p, n, stiffness, damping, friction)| Surface::Plane {
            point: Vector3::from(p),
            normal: Vector3::from(n),
            stiffness,
            damping,
            friction,
        })
}

fn motor() -> impl Strategy<Value = MotorParams> {
    (
        prop::array::uniform6(prop_oneof![Just(0.05), Just(10.0), hostile()]),
        any::<bool>(),
    )
        .prop_map(|(m, rigid)| MotorParams {
            rotor_inertia: m[0],
            stiffness: m[1].abs() * 1000.0,
            damping: m[2],
            viscous: m[3],
            coulomb: m[4],
            stiction: m[5],
            rigid,
        })
}

#[test]
fn closed_loop_simulation() {
    let s = (
        any::<bool>(),
        motor(),
        prop::collection::vec(surface(), 0..3),
        prop_oneof![Just(1e-3), hostile()],
        (count(), count(), count()),
        prop::array::uniform3(prop_oneof![Just(1000.0), hostile()]),
        0..12usize,
        prop::array::uniform3(hostile()),
        prop::array::uniform2(prop_oneof![Just(0.3), hostile()]),
    );
    fuzz::fuzz(
        file!(),
        "plant + rollout",
        60,
        0.2,
        s,
        |(spatial, motor, surfaces, dt, (link, mot, solver), stiffness, ticks, offset, q)| {
            let arm = if spatial {
                ArmModel::spatial3()
            } else {
                ArmModel::planar2()
            };
            let n = arm.n();
            let config = PlantConfig {
                motors: vec![motor; n],
                environment: Environment { surfaces },
                dt,
                // Huge substep counts are a stall, not a crash: bound them here.
                link_substeps: link.min(4),
                motor_substeps: mot.min(40),
                solver_substeps: solver.min(40),
                ..PlantConfig::new(n)
            };
            let q: Vec<f64> = (0..n).map(|i| if i + 2 >= n { q[i + 2 - n] } else { 0.0 }).collect();
            let result = (|| -> segreplay::Result<Trace> {
                let q0 = arm.joint_vector("q0", &q)?;
                let mut plant = Plant::new(arm.clone(), config)?;
                plant.reset(&q0, &JointVector::zeros())?;
                let gains =
                    ImpedanceGains::critically_damped_at(&arm, &arm.kinematics(&q0), Matrix3::identity(), stiffness)?;
                let impedance = CartesianImpedance::new(arm.clone(), gains);
                let mut ctrl = ArmController::try_new(
                    impedance,
                    TorqueFeedback::off(n),
                    Safety::try_new(SafetyLimits::unlimited(), n)?,
                )?;
                let tip = arm.tip_position(&q0);
                let pos: Vec<f64> = (0..ticks).flat_map(|_| (0..3).map(|a| tip[a] + offset[a])).collect();
                let mut setpoints = ArraySetpoints::try_new(&pos, None, None)?;
                let mut trace = Trace::with_capacity(n, ticks);
                run(&mut plant, &mut ctrl, &mut setpoints, &mut trace)?;
                Ok(trace)
            })();
            let _ = result;
            Ok(())
        },
    );
}

fn program() -> &'static TaskProgram {
    static PROGRAM: OnceLock<TaskProgram> = OnceLock::new();
    PROGRAM.get_or_init(|| {
        let cfg = ContactTaskConfig {
            surfaces: vec![Plane::new([0.45, 0.0, 0.0], [0.0, 0.0, 1.0])],
            lateral_amplitude: Some(0.0),
            strokes: 1,
            ..ContactTaskConfig::default()
        };
        let d = try_contact_task(&cfg).expect("valid");
        let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
        segment(&d.t, &flat(&d.p), &flat(&d.f), &AnalysisSettings::default()).expect("the wipe segments")
    })
}

#[test]
fn segmented_replay() {
    let s = (
        prop::collection::vec(surface(), 0..2),
        prop_oneof![Just(5.0), hostile()],
        prop_oneof![Just(None), prop_oneof![Just(2000.0), hostile()].prop_map(Some)],
        prop::array::uniform4(prop_oneof![Just(f64::NAN), hostile()]),
        prop::option::of(prop::array::uniform3(hostile())),
    );
    fuzz::fuzz(
        file!(),
        "replay",
        6,
        0.01,
        s,
        |(surfaces, ratio, playback, knobs, shift)| {
            let arm = ArmModel::planar2();
            let mut program = program().clone();
            if let Some(d) = shift {
                for seg in &mut program.segments {
                    seg.t_start += d[0];
                    seg.t_end += d[1];
                }
            }
            let mut rc = ReplayConfig::default();
            for (slot, v) in [
                &mut rc.search_distance,
                &mut rc.approach_speed_max,
                &mut rc.free_stiffness,
                &mut rc.lift_timeout,
            ]
            .into_iter()
            .zip(knobs)
            {
                if !v.is_nan() {
                    *slot = v;
                }
            }
            let mode = match playback {
                Some(stiffness) => ReplayMode::Playback { stiffness },
                None => ReplayMode::Program(rc),
            };
            let motor = MotorParams::default();
            let setup = ReplaySetup {
                feedback_ratio: ratio,
                rotor_inertia: vec![motor.rotor_inertia; 2],
                limits: SafetyLimits::unlimited(),
                start_guess: None,
            };
            let result = (|| -> segreplay::Result<Trace> {
                program.validate()?;
                let config = PlantConfig {
                    motors: vec![motor; 2],
                    environment: Environment { surfaces },
                    ..PlantConfig::new(2)
                };
                let mut plant = Plant::new(arm.clone(), config)?;
                let q0 = start_pose(&arm, &program, None)?;
                plant.reset(&q0, &JointVector::zeros())?;
                replay(&mut plant, &arm, &program, &setup, mode)
            })();
            let _ = result;
            Ok(())
        },
    );
}

#[test]
fn simulated_teacher() {
    let s = (
        prop::sample::select(Scenario::ALL.to_vec()),
        any::<u64>(),
        prop::option::of(prop::collection::vec(surface(), 0..3)),
        prop::array::uniform4(prop_oneof![3 => Just(0.0), 1 => hostile()]),
        prop_oneof![Just(1.0 / 3.0), hostile()],
    );
    fuzz::fuzz(
        file!(),
        "teacher",
        4,
        0.005,
        s,
        |(scenario, seed, surfaces, noise, inertia_ratio)| {
            let mut config = TeacherConfig::new(scenario, seed);
            if let Some(surfaces) = surfaces {
                config.environment = Environment { surfaces };
            }
            config.noise.force_std = noise[0];
            config.noise.position_std = noise[1];
            config.noise.angle_std = noise[2];
            config.noise.torque_std = noise[3];
            config.inertia_ratio = inertia_ratio;
            let _ = run_teacher(&config);
            Ok(())
        },
    );
}
