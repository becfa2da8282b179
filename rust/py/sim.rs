//! Bindings of the closed loop: `sim_run` builds a plant (`segreplay::sim`)
//! and a controller (`segreplay::control`) from plain parameters, replays
//! per-tick set-point arrays through `segreplay::rollout::run` with the GIL
//! released, and returns the trace as NumPy arrays. The typed API is
//! `segreplay.sim` (dataclasses); this layer only converts.

use nalgebra::{Matrix3, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use segreplay::control::{ArmController, CartesianImpedance, ImpedanceGains, Safety, SafetyLimits, TorqueFeedback};
use segreplay::model::{ArmModel, JointVector};
use segreplay::rollout::{run, ArraySetpoints, Trace};
use segreplay::sim::{MotorParams, Plant, PlantConfig, SensorConfig};
use segreplay::{CoreError, Result};

use crate::conv::ints::int_arg;
use crate::conv::{arm_model, check_shape, f64_array, fixed, matrix, opt_f64_array, trace_dict, IntoPyResult};
use crate::file_formats::PyEnvironment;

/// Everything but the arrays, checked and ready to build from.
struct Spec {
    arm: ArmModel,
    config: PlantConfig,
    stiffness: [f64; 3],
    damping: Option<[f64; 3]>,
    frame: Matrix3<f64>,
    b0_ratio: f64,
    joint_damping: f64,
    limits: SafetyLimits,
    q0: JointVector,
    qd0: JointVector,
}

fn build(spec: &Spec) -> Result<(Plant, ArmController)> {
    let n = spec.arm.n();
    let mut plant = Plant::new(spec.arm.clone(), spec.config.clone())?;
    plant.reset(&spec.q0, &spec.qd0)?;
    let gains = match spec.damping {
        Some(d) => ImpedanceGains::try_new(spec.frame, spec.stiffness, d)?,
        None => {
            ImpedanceGains::critically_damped_at(&spec.arm, &spec.arm.kinematics(&spec.q0), spec.frame, spec.stiffness)?
        }
    };
    let r = spec.b0_ratio;
    if !(r.is_finite() && r > 0.0 && r <= 1.0) {
        return Err(CoreError::data(
            "b0_ratio",
            None,
            format!("must lie in (0, 1], got {r}"),
        ));
    }
    let feedback = if r == 1.0 {
        TorqueFeedback::off(n)
    } else {
        if let Some(i) = spec.config.motors.iter().position(|m| m.rigid) {
            let reason = "torque feedback needs flexible joints (b0_ratio = 1 with rigid joints)";
            return Err(CoreError::data("b0_ratio", Some(i), reason));
        }
        let b: Vec<f64> = spec.config.motors.iter().map(|m| m.rotor_inertia).collect();
        let b0: Vec<f64> = b.iter().map(|b| b * r).collect();
        TorqueFeedback::try_new(&b, &b0)?
    };
    let d = spec.joint_damping;
    if !(d.is_finite() && d >= 0.0) {
        return Err(CoreError::data(
            "joint_damping",
            None,
            format!("must be finite and >= 0, got {d}"),
        ));
    }
    let impedance =
        CartesianImpedance::new(spec.arm.clone(), gains).with_joint_damping(JointVector::from_element(d))?;
    let safety = Safety::try_new(spec.limits, n)?;
    Ok((plant, ArmController::try_new(impedance, feedback, safety)?))
}

/// Runs the closed loop over the set-point arrays; a dict of arrays.
///
/// `motors` is `(n, 6)`: rotor inertia, joint stiffness, joint damping,
/// viscous, Coulomb and breakaway friction per joint; `surfaces` is
/// `(m, 9)`: point (3), normal (3), stiffness, damping, friction; `limits`
/// is (torque, force, tip speed, joint speed); `sensors` is (force noise,
/// force bias (3), angle noise, torque noise).
#[pyfunction]
#[pyo3(signature = (arm, rigid, motors, env, stiffness, damping, frame, b0_ratio, joint_damping, limits,
                    position, velocity, force, q0, qd0, sensors, seed, dt, link_substeps, motor_substeps, solver_substeps))]
#[allow(clippy::too_many_arguments)]
fn sim_run<'py>(
    py: Python<'py>,
    arm: &str,
    rigid: bool,
    motors: &Bound<'py, PyAny>,
    env: PyRef<'py, PyEnvironment>,
    stiffness: &Bound<'py, PyAny>,
    damping: Option<&Bound<'py, PyAny>>,
    frame: &Bound<'py, PyAny>,
    b0_ratio: f64,
    joint_damping: f64,
    limits: &Bound<'py, PyAny>,
    position: &Bound<'py, PyAny>,
    velocity: Option<&Bound<'py, PyAny>>,
    force: Option<&Bound<'py, PyAny>>,
    q0: &Bound<'py, PyAny>,
    qd0: &Bound<'py, PyAny>,
    sensors: &Bound<'py, PyAny>,
    seed: &Bound<'py, PyAny>,
    dt: f64,
    link_substeps: &Bound<'py, PyAny>,
    motor_substeps: &Bound<'py, PyAny>,
    solver_substeps: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let seed: u64 = int_arg(py, seed, "seed")?;
    let link_substeps: usize = int_arg(py, link_substeps, "link_substeps")?;
    let motor_substeps: usize = int_arg(py, motor_substeps, "motor_substeps")?;
    let solver_substeps: usize = int_arg(py, solver_substeps, "solver_substeps")?;
    let model = arm_model(py, arm)?;
    let n = model.n();
    let m = matrix(py, motors, "motors", Some(n), 6)?;
    let motors: Vec<MotorParams> = m
        .data
        .chunks(6)
        .map(|r| MotorParams {
            rotor_inertia: r[0],
            stiffness: r[1],
            damping: r[2],
            viscous: r[3],
            coulomb: r[4],
            stiction: r[5],
            rigid,
        })
        .collect();
    let fr = matrix(py, frame, "frame", Some(3), 3)?;
    let [torque, force_limit, tip_speed, joint_speed] = fixed::<4>(py, limits, "limits")?;
    let [force_noise, bx, by, bz, angle_noise, torque_noise] = fixed::<6>(py, sensors, "sensors")?;
    let q0 = fixed_joints(py, &model, q0, "q0")?;
    let qd0 = fixed_joints(py, &model, qd0, "qd0")?;
    let spec = Spec {
        config: PlantConfig {
            motors,
            environment: env.inner.clone(),
            sensors: SensorConfig {
                force_noise,
                force_bias: Vector3::new(bx, by, bz),
                angle_noise,
                torque_noise,
                seed,
            },
            dt,
            link_substeps,
            motor_substeps,
            solver_substeps,
        },
        arm: model,
        stiffness: fixed::<3>(py, stiffness, "stiffness")?,
        damping: match damping {
            Some(d) if !d.is_none() => Some(fixed::<3>(py, d, "damping")?),
            _ => None,
        },
        frame: Matrix3::from_row_slice(&fr.data),
        b0_ratio,
        joint_damping,
        limits: SafetyLimits {
            torque: JointVector::from_element(torque),
            force: force_limit,
            tip_speed,
            joint_speed,
        },
        q0,
        qd0,
    };
    let pos = matrix(py, position, "position", None, 3)?;
    let ticks = pos.shape[0];
    let vel = opt_f64_array(py, velocity, "velocity")?;
    let frc = opt_f64_array(py, force, "force")?;
    let (p, v, f): (&[f64], Option<&[f64]>, Option<&[f64]>) = (
        &pos.data,
        vel.as_ref().map(|a| &*a.data),
        frc.as_ref().map(|a| &*a.data),
    );
    let trace = py
        .detach(|| -> Result<Trace> {
            let mut setpoints = ArraySetpoints::try_new(p, v, f)?;
            let (mut plant, mut ctrl) = build(&spec)?;
            let mut trace = Trace::with_capacity(n, ticks);
            run(&mut plant, &mut ctrl, &mut setpoints, &mut trace)?;
            trace.truncate();
            Ok(trace)
        })
        .py(py)?;
    trace_dict(py, trace)
}

fn fixed_joints(py: Python<'_>, arm: &ArmModel, obj: &Bound<'_, PyAny>, field: &str) -> PyResult<JointVector> {
    let a = f64_array(py, obj, field)?;
    check_shape(py, &a, field, &[Some(arm.n())], &format!("({},)", arm.n()))?;
    arm.joint_vector(field, &a.data).py(py)
}

/// The tool tip of the preset `arm` at joint angles `q` (base frame, m).
#[pyfunction]
fn sim_tip_position(py: Python<'_>, arm: &str, q: &Bound<'_, PyAny>) -> PyResult<[f64; 3]> {
    let model = arm_model(py, arm)?;
    let q = fixed_joints(py, &model, q, "q")?;
    Ok(model.tip_position(&q).into())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sim_run, m)?)?;
    m.add_function(wrap_pyfunction!(sim_tip_position, m)?)
}
