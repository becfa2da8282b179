//! Binding of `segreplay::replay`: a task program replayed on a simulated
//! arm in an environment (both as the core parsed them), the whole run in
//! Rust with the GIL released; the trace comes back as NumPy arrays.

use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use segreplay::control::SafetyLimits;
use segreplay::model::JointVector;
use segreplay::replay::{prepare, replay, Place, Placement, ReplayConfig, ReplayMode, ReplaySetup, Workspace};
use segreplay::rollout::RunEnd;
use segreplay::sim::{MotorParams, Plant, PlantConfig, SensorConfig};

use crate::conv::ints::int_arg;
use crate::conv::{arm_model, data_error, to_numpy, IntoPyResult};
use crate::file_formats::{PyEnvironment, PyProgram};

fn config_from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<ReplayConfig> {
    let mut c = ReplayConfig::default();
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let bad = |_| {
            data_error(
                py,
                format!("config.{key}: expected a number"),
                &format!("config.{key}"),
                None,
            )
        };
        let x = || -> PyResult<f64> { v.extract::<f64>().map_err(bad) };
        let opt = || -> PyResult<Option<f64>> {
            if v.is_none() {
                Ok(None)
            } else {
                Ok(Some(v.extract::<f64>().map_err(bad)?))
            }
        };
        match key.as_str() {
            "free_stiffness" => c.free_stiffness = x()?,
            "tangential_stiffness" => c.tangential_stiffness = x()?,
            "constrained_stiffness" => c.constrained_stiffness = x()?,
            "constrained_damping" => c.constrained_damping = opt()?,
            "contact_damping_ratio" => c.contact_damping_ratio = x()?,
            "force_integral_gain" => c.force_integral_gain = x()?,
            "approach_speed_min" => c.approach_speed_min = x()?,
            "approach_speed_max" => c.approach_speed_max = x()?,
            "search_distance" => c.search_distance = x()?,
            "lift_speed" => c.lift_speed = x()?,
            "lift_timeout" => c.lift_timeout = x()?,
            "blend_time" => c.blend_time = x()?,
            "f_on" => c.f_on = opt()?,
            "f_off" => c.f_off = opt()?,
            "dwell" => c.dwell = opt()?,
            "follow_max_angle" => c.follow_max_angle = x()?,
            "follow_time_constant" => c.follow_time_constant = x()?,
            "follow_min_speed" => c.follow_min_speed = x()?,
            "follow_min_force" => c.follow_min_force = x()?,
            "approach_slow_distance" => c.approach_slow_distance = x()?,
            "approach_slow_speed" => c.approach_slow_speed = x()?,
            other => {
                return Err(data_error(
                    py,
                    format!("config: unknown setting {other:?}"),
                    "config",
                    None,
                ));
            }
        }
    }
    c.validate().py(py)?;
    Ok(c)
}

/// Replays `program` on `arm` in `env` placed by `place` (`None`: the
/// automatic placement; `(x, y, z, yaw)` in m and rad); returns the trace
/// as a dict of arrays plus `end` (why it ended), `completed` and `place`
/// (the placement used, `(x, y, z, yaw)`).
#[pyfunction]
#[pyo3(signature = (program, arm, env, rigid, feedback_ratio, force_noise, angle_noise, torque_noise, seed, playback_stiffness, config, place=None))]
#[allow(clippy::too_many_arguments)]
fn replay_program<'py>(
    py: Python<'py>,
    program: PyRef<'py, PyProgram>,
    arm: &str,
    env: PyRef<'py, PyEnvironment>,
    rigid: bool,
    feedback_ratio: f64,
    force_noise: f64,
    angle_noise: f64,
    torque_noise: f64,
    seed: &Bound<'py, PyAny>,
    playback_stiffness: Option<f64>,
    config: &Bound<'py, PyDict>,
    place: Option<[f64; 4]>,
) -> PyResult<Bound<'py, PyDict>> {
    let seed: u64 = int_arg(py, seed, "seed")?;
    let program = program.inner.clone();
    let environment = env.inner.clone();
    let model = arm_model(py, arm)?;
    let n = model.n();
    let motor = MotorParams {
        rigid,
        ..MotorParams::default()
    };
    let plant_config = PlantConfig {
        motors: vec![motor; n],
        environment,
        sensors: SensorConfig {
            force_noise,
            angle_noise,
            torque_noise,
            seed,
            ..SensorConfig::default()
        },
        ..PlantConfig::new(n)
    };
    let mode = match playback_stiffness {
        Some(stiffness) => ReplayMode::Playback { stiffness },
        None => ReplayMode::Program(config_from_dict(py, config)?),
    };
    let setup = ReplaySetup {
        feedback_ratio,
        rotor_inertia: vec![motor.rotor_inertia; n],
        limits: SafetyLimits {
            torque: JointVector::from_element(60.0),
            force: 200.0,
            tip_speed: 2.0,
            joint_speed: 12.0,
        },
        start_guess: None,
    };
    let place = match place {
        None => Place::Auto,
        Some([x, y, z, yaw]) => Place::Fixed(Placement {
            offset: Vector3::new(x, y, z),
            yaw,
        }),
    };
    let search = match mode {
        ReplayMode::Program(cfg) => Some(cfg.search_distance),
        ReplayMode::Playback { .. } => None,
    };
    let (trace, placement) = py
        .detach(|| {
            let ready = prepare(
                &model,
                arm,
                &program,
                place,
                search,
                &Workspace::default(),
                setup.start_guess,
            )?;
            let mut plant = Plant::new(ready.arm.clone(), plant_config)?;
            plant.reset(&ready.start, &JointVector::zeros())?;
            let trace = replay(&mut plant, &ready.arm, &program, &setup, mode)?;
            Ok::<_, segreplay::CoreError>((trace, ready.placement))
        })
        .py(py)?;
    let len = trace.len();
    let out = PyDict::new(py);
    out.set_item("t", to_numpy(py, trace.t, &[len])?)?;
    for (key, v, cols) in [
        ("q", trace.q, n),
        ("qd", trace.qd, n),
        ("tau_j", trace.tau_j, n),
        ("tau_motor", trace.tau_motor, n),
        ("tip", trace.tip, 3),
        ("force", trace.force, 3),
        ("force_true", trace.force_true, 3),
        ("setpoint_position", trace.setpoint_position, 3),
        ("setpoint_force", trace.setpoint_force, 3),
    ] {
        out.set_item(key, to_numpy(py, v, &[len, cols])?)?;
    }
    out.set_item("penetration", to_numpy(py, trace.penetration, &[len])?)?;
    out.set_item("mode", to_numpy(py, trace.mode, &[len])?)?;
    let completed = matches!(trace.end, RunEnd::Finished(why) if why == segreplay::replay::COMPLETE || why == segreplay::replay::PLAYBACK_COMPLETE);
    let end = match trace.end {
        RunEnd::Finished(why) => why.to_string(),
        other => other.to_string(),
    };
    out.set_item("end", end)?;
    out.set_item("completed", completed)?;
    let o = placement.offset;
    out.set_item("place", (o.x, o.y, o.z, placement.yaw))?;
    Ok(out)
}

/// Registers the replay functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(replay_program, m)?)?;
    Ok(())
}
