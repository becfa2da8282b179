//! Criterion bench of the closed loop (`cargo bench -p segreplay --bench rollout`):
//! simulation + controller ticks per second for planar2 pressing 10 N on the
//! default table (2e4 N/m) with flexible joints (the default motors) and with
//! rigid joints, at 1 ms per tick. Real-time factor = ticks/s ÷ 1000.
//! One iteration = reset + 1000 ticks of `rollout::run` (approach, touch,
//! press: the arm starts 1 mm above the table). The `_pipeline` variants step
//! the links through rapier's whole pipeline every tick
//! (`Plant::set_pipeline_step(true)`: bit-identical results), for the
//! multibody-only step's gain in the same run.
//!
//! `plant/…` steps the bare plant (flexible joints, the same press with
//! gravity compensation and `Jᵀ f` for torques: the cheapest controller,
//! what `benches/sim_compare.py` sets against MuJoCo); `teacher/…` runs the
//! whole default demonstration (`run_teacher`, wipe, seed 0: plant, gravity
//! compensation with torque feedback, the simulated person) beside the bare
//! plant stepping as many ticks, so that their ratio is the teacher's own
//! cost (`benches/RESULTS.md`).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector3;
use segreplay::control::{ArmController, CartesianImpedance, ImpedanceGains, Safety, SafetyLimits, TorqueFeedback};
use segreplay::model::{ArmModel, JointVector};
use segreplay::rollout::{run, ArraySetpoints, Trace};
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};
use segreplay::sim::{MotorParams, Plant, PlantConfig};
use std::hint::black_box;

const TICKS: usize = 1000;

fn bench_rollout(c: &mut Criterion) {
    let arm = ArmModel::planar2();
    // Elbow up with the tip 1 mm above the table at x ≈ 0.47 m.
    let q0 = arm.joint_vector("q0", &[0.10881, -1.47134]).expect("two joints");
    let tip = arm.tip_position(&q0);
    let positions: Vec<f64> = (0..TICKS).flat_map(|_| [tip.x, tip.y, tip.z]).collect();
    let forces: Vec<f64> = (0..TICKS).flat_map(|_| [0.0, 0.0, -10.0]).collect();
    let gains = ImpedanceGains::try_new(nalgebra::Matrix3::identity(), [1000.0, 1000.0, 0.0], [60.0, 0.0, 240.0])
        .expect("valid gains");
    let mut g = c.benchmark_group("rollout");
    g.throughput(Throughput::Elements(TICKS as u64));
    for (name, motor, pipeline) in [
        ("planar2_press_flexible", MotorParams::default(), false),
        ("planar2_press_rigid", MotorParams::ideal(), false),
        ("planar2_press_flexible_pipeline", MotorParams::default(), true),
        ("planar2_press_rigid_pipeline", MotorParams::ideal(), true),
    ] {
        let config = PlantConfig {
            motors: vec![motor; 2],
            ..PlantConfig::new(2)
        };
        let mut plant = Plant::new(arm.clone(), config).expect("valid plant");
        plant.set_pipeline_step(pipeline);
        let safety = Safety::try_new(SafetyLimits::unlimited(), 2).expect("valid limits");
        let impedance = CartesianImpedance::new(arm.clone(), gains);
        let mut ctrl = ArmController::try_new(impedance, TorqueFeedback::off(2), safety).expect("2 joints");
        let mut trace = Trace::with_capacity(2, TICKS);
        let mut once = || {
            plant.reset(&q0, &JointVector::zeros()).expect("finite state");
            let mut sp = ArraySetpoints::try_new(&positions, None, Some(&forces)).expect("valid arrays");
            run(&mut plant, &mut ctrl, &mut sp, &mut trace).expect("runs");
            Trace::row3(&trace.force_true, TICKS - 1)
        };
        // The press reaches the table (checked once, before the timing: a
        // filtered-out bench never runs its closure).
        let f: Vector3<f64> = once();
        assert!(f.z < -5.0, "{name}: the tip presses on the table ({f:?})");
        g.bench_function(name, |b| b.iter(|| black_box(once())));
    }
    g.finish();
}

/// `steps` ticks of the bare plant pressing 5 N on the table from the
/// teacher's start pose (gravity compensation + `Jᵀ f`); returns the last
/// penetration (> 0: it pressed).
fn bare_plant(plant: &mut Plant, arm: &ArmModel, steps: usize) -> f64 {
    let q0 = arm.joint_vector("q0", &[0.3, -1.6]).expect("two joints");
    plant.reset(&q0, &JointVector::zeros()).expect("finite state");
    for _ in 0..steps {
        let k = arm.kinematics(&plant.readings().q);
        let tau = arm.gravity_torques(&k) + k.jacobian().transpose() * Vector3::new(0.0, 0.0, -5.0);
        plant.step(&tau).expect("finite torques");
    }
    plant.readings().penetration
}

fn bench_plant(c: &mut Criterion) {
    let arm = ArmModel::planar2();
    let mut plant = Plant::new(arm.clone(), PlantConfig::new(2)).expect("valid plant");
    assert!(
        bare_plant(&mut plant, &arm, 3000) > 0.0,
        "the bare plant presses on the table"
    );
    let mut g = c.benchmark_group("plant");
    g.throughput(Throughput::Elements(3000));
    g.bench_function("planar2_press_flexible_bare", |b| {
        b.iter(|| black_box(bare_plant(&mut plant, &arm, 3000)))
    });
    g.finish();
}

fn bench_teacher(c: &mut Criterion) {
    let config = TeacherConfig::new(Scenario::Wipe, 0);
    let steps = run_teacher(&config).expect("the default demonstration").t.len() - 1;
    let arm = Scenario::Wipe.arm();
    let mut plant = Plant::new(arm.clone(), PlantConfig::new(2)).expect("valid plant");
    let mut g = c.benchmark_group("teacher");
    g.sample_size(10);
    g.throughput(Throughput::Elements(steps as u64));
    g.bench_function("wipe_seed0", |b| {
        b.iter(|| black_box(run_teacher(&config).expect("runs").t.len()))
    });
    g.bench_function("bare_plant_same_ticks", |b| {
        b.iter(|| black_box(bare_plant(&mut plant, &arm, steps)))
    });
    g.finish();
}

criterion_group!(benches, bench_rollout, bench_plant, bench_teacher);
criterion_main!(benches);
