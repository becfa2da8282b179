//! The teacher's run: the person guides the back-drivable arm through the
//! plan at 1 kHz and the sensors record it.
//!
//! Each tick the motors deliver the gravity torques `u = g(q)` of the
//! measured link angles, through negative joint-torque feedback
//! `τ_m = B B₀⁻¹ u + (I − B B₀⁻¹) τ_j` that hides the rotor inertia and
//! friction behind `B₀ = inertia_ratio · B` (the execution side's law,
//! DESIGN.md; `inertia_ratio = 1` switches it off), and the hand's force
//! ([`hand`](super::hand)) acts on the tool. The demonstration records, per
//! sample `tᵢ = i dt` (before the step out of it): the tip position plus
//! white noise of `position_std`, the force sensor (noise `force_std` and
//! bias), the link encoders and the joint-torque sensors.

use super::layout::Layout;
use super::plan::Plan;
use super::teacher_config::TeacherConfig;
use super::truth::{intervals, SurfaceTruth, Truth};
use crate::error::Result;
use crate::model::JointVector;
use crate::rng::Rng;
use crate::sim::{Plant, PlantConfig, SensorConfig};

/// A simulated demonstration: the recorded arrays (row-major, one row per
/// sample), the true forces behind them and the [`Truth`].
#[derive(Clone, Debug, PartialEq)]
pub struct TeacherRun {
    /// Sample times `i · 1 ms`, s.
    pub t: Vec<f64>,
    /// Recorded tip positions (true plus noise), m.
    pub p: Vec<[f64; 3]>,
    /// Recorded force on the environment (noise, bias), N.
    pub f: Vec<[f64; 3]>,
    /// Joints per row of `q` and `tau`.
    pub n_joints: usize,
    /// Link encoder angles, rad (N × n).
    pub q: Vec<f64>,
    /// Joint-torque sensor readings, N·m (N × n).
    pub tau: Vec<f64>,
    /// True force on the environment, N.
    pub force_true: Vec<[f64; 3]>,
    /// The hand's force on the tool, N.
    pub hand_force: Vec<[f64; 3]>,
    /// Surfaces per row of `normal_force` and `penetration`.
    pub n_surfaces: usize,
    /// True normal force per surface, N (N × S).
    pub normal_force: Vec<f64>,
    /// Penetration per surface, m (N × S).
    pub penetration: Vec<f64>,
    /// The ground truth.
    pub truth: Truth,
}

/// Runs the teacher (see the module docs); fails with a [`CoreError::Data`]
/// naming the field for invalid parameters or a scene the person cannot reach.
pub fn run_teacher(config: &TeacherConfig) -> Result<TeacherRun> {
    config.validate()?;
    let arm = config.scenario.arm();
    let (n, surfaces) = (arm.n(), &config.environment.surfaces);
    config.environment.validate()?;
    let layout = Layout::new(config.scenario, &arm, surfaces)?;
    let mut seeds = Rng::new(config.seed);
    let mut next_seed = || seeds.uniform().to_bits();
    let (plan_seed, sensor_seed, position_seed) = (next_seed(), next_seed(), next_seed());
    let plan = Plan::draw(layout, &mut Rng::new(plan_seed), config.hand.push_damping);
    for (point, what) in plan
        .waypoints()
        .iter()
        .zip(["wipe start", "wipe's far end", "hover point", "lift point"])
    {
        layout.check_reach(point, what)?;
    }
    let sensors = SensorConfig {
        force_noise: config.noise.force_std,
        force_bias: config.noise.force_bias,
        angle_noise: config.noise.angle_std,
        torque_noise: config.noise.torque_std,
        seed: sensor_seed,
    };
    let plant_config = PlantConfig {
        motors: config.motors.clone(),
        environment: config.environment.clone(),
        sensors,
        ..PlantConfig::new(n)
    };
    let dt = plant_config.dt;
    let mut plant = Plant::new(arm.clone(), plant_config)?;
    plant.reset(&layout.rest_q, &JointVector::zeros())?;
    let mut gain = JointVector::zeros(); // B/B₀ − 1 per flexible joint
    for (g, m) in gain.iter_mut().zip(&config.motors) {
        *g = if m.rigid { 0.0 } else { 1.0 / config.inertia_ratio - 1.0 };
    }
    let samples = (plan.duration() / dt).round() as usize + 1;
    let s_count = surfaces.len();
    let mut run = TeacherRun {
        t: Vec::with_capacity(samples),
        p: Vec::with_capacity(samples),
        f: Vec::with_capacity(samples),
        n_joints: n,
        q: Vec::with_capacity(samples * n),
        tau: Vec::with_capacity(samples * n),
        force_true: Vec::with_capacity(samples),
        hand_force: Vec::with_capacity(samples),
        n_surfaces: s_count,
        normal_force: Vec::with_capacity(samples * s_count),
        penetration: Vec::with_capacity(samples * s_count),
        truth: Truth {
            scenario: config.scenario,
            seed: config.seed,
            dt,
            contact_intervals: Vec::new(),
            surfaces: Vec::new(),
            phases: plan.phases().to_vec(),
            surface_normals: layout.curved.map(|_| Vec::with_capacity(samples)),
        },
    };
    let mut position_noise = Rng::new(position_seed);
    let pressed = layout.count;
    for i in 0..samples {
        let t = i as f64 * dt;
        let r = *plant.readings();
        let target = plan.sample(t);
        let (normals, gaps) = layout.pressed_at(&r.tip);
        // On a curved surface the push follows the normal under the tool.
        let basis = if layout.curved.is_some() { normals } else { layout.basis };
        let f_hand = config.hand.force(
            &target,
            &normals[..pressed],
            &basis[..pressed],
            &gaps[..pressed],
            &r.tip,
            &r.tip_velocity,
        );
        let sigma = config.noise.position_std;
        let p = r.tip.map(|x| x + position_noise.scaled(sigma));
        run.t.push(t);
        run.p.push([p.x, p.y, p.z]);
        run.f.push([r.force.x, r.force.y, r.force.z]);
        run.q.extend_from_slice(&r.q.as_slice()[..n]);
        run.tau.extend_from_slice(&r.tau_j.as_slice()[..n]);
        run.force_true.push([r.force_true.x, r.force_true.y, r.force_true.z]);
        run.hand_force.push([f_hand.x, f_hand.y, f_hand.z]);
        if let (Some(c), Some(normals)) = (&layout.curved, &mut run.truth.surface_normals) {
            let n = c.normal_at(&r.tip);
            normals.push([n.x, n.y, n.z]);
        }
        for s in 0..s_count {
            let c = plant.contact_force(s).unwrap_or_default();
            run.normal_force.push(c.normal);
            run.penetration.push(c.penetration);
        }
        if i + 1 == samples {
            break;
        }
        let u = arm.gravity_torques(&arm.kinematics(&r.q));
        let tau_m = u + (u - r.tau_j).component_mul(&gain);
        plant.step_with_external_force(&tau_m, &f_hand)?;
    }
    let pen = &run.penetration;
    run.truth.contact_intervals = intervals(
        &run.t,
        (0..samples).map(|i| (0..s_count).any(|s| pen[i * s_count + s] > 0.0)),
    );
    run.truth.surfaces = (0..s_count)
        .map(|s| SurfaceTruth {
            surface: surfaces[s],
            pressed: s < pressed,
            contact_intervals: intervals(&run.t, (0..samples).map(|i| pen[i * s_count + s] > 0.0)),
        })
        .collect();
    Ok(run)
}
