//! Running a task program (or its plain playback) on an arm: the start pose
//! from inverse kinematics, the controller (Cartesian impedance, negative
//! joint-torque feedback, safety), the supervisor, and a horizon long
//! enough for every guarded approach and lift-off.

use super::playback::Playback;
use super::program_replay::ProgramReplay;
use super::replay_config::ReplayConfig;
use super::stall::{StallGuard, StallLimits};
use crate::control::{ArmController, CartesianImpedance, ImpedanceGains, Safety, SafetyLimits, TorqueFeedback};
use crate::error::{CoreError, Result};
use crate::model::{ArmModel, IkOptions, JointVector};
use crate::program::TaskProgram;
use crate::rollout::{run, Driver, Supervisor, Trace};
use nalgebra::Vector3;

/// What runs the program: the controller's parts that do not depend on the
/// program.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplaySetup {
    /// Torque feedback `B / B₀` per joint (1: off). Ignored on rigid joints.
    pub feedback_ratio: f64,
    /// Rotor inertia per joint, kg·m² (what the torque feedback scales).
    pub rotor_inertia: Vec<f64>,
    /// Safety limits.
    pub limits: SafetyLimits,
    /// Initial guess of the start pose's inverse kinematics (its elbow branch
    /// is kept); `None`: elbow up (`q = (…, 0.3, −1.6)`).
    pub start_guess: Option<JointVector>,
}

/// Segmented replay or the plain playback baseline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReplayMode {
    /// The task program's segmented replay.
    Program(ReplayConfig),
    /// Plain playback of the recorded path at this stiffness, N/m.
    Playback {
        /// N/m.
        stiffness: f64,
    },
}

/// The joint angles that put `arm`'s tip at `program`'s start pose.
pub fn start_pose(arm: &ArmModel, program: &TaskProgram, guess: Option<JointVector>) -> Result<JointVector> {
    let guess = guess.unwrap_or_else(|| super::prepare::rest_guess(arm));
    let target = Vector3::from(program.start_pose);
    let options = IkOptions {
        tolerance: 5e-3,
        ..IkOptions::default()
    };
    arm.inverse_kinematics(&target, &guess, options).map_err(|e| {
        CoreError::data(
            "start_pose",
            None,
            format!("the program's start pose is out of reach: {e}"),
        )
    })
}

/// The longest replay [`replay`] runs, ticks (one hour at 1 kHz): its trace
/// is allocated up front.
pub const MAX_REPLAY_TICKS: f64 = 3.6e6;

/// How many ticks of `dt` a replay of `program` may need.
pub fn horizon(program: &TaskProgram, cfg: &ReplayConfig, dt: f64) -> usize {
    horizon_ticks(program, cfg, dt).clamp(0.0, MAX_REPLAY_TICKS) as usize
}

fn horizon_ticks(program: &TaskProgram, cfg: &ReplayConfig, dt: f64) -> f64 {
    let segs = &program.segments;
    let duration = segs[segs.len() - 1].t_end - segs[0].t_start;
    let contacts = program.contact_segments().count() as f64;
    let per_contact = cfg.search_distance / cfg.approach_speed_min + cfg.lift_timeout + 2.0 * cfg.blend_time;
    ((duration + contacts * per_contact + 2.0) / dt).ceil()
}

/// [`horizon`], or an error when it exceeds [`MAX_REPLAY_TICKS`] (a search
/// distance, slow approach or lift timeout that would take hours).
fn checked_horizon(program: &TaskProgram, cfg: &ReplayConfig, dt: f64) -> Result<usize> {
    let ticks = horizon_ticks(program, cfg, dt);
    if ticks.is_finite() && ticks <= MAX_REPLAY_TICKS {
        Ok(ticks.max(0.0) as usize)
    } else {
        Err(CoreError::data(
            "horizon",
            None,
            format!(
                "the replay could take {:.3e} s, more than {:.0} s (search_distance / approach_speed_min, \
                 lift_timeout and blend_time per contact)",
                ticks * dt,
                MAX_REPLAY_TICKS * dt
            ),
        ))
    }
}

/// Replays `program` on `driver` (already at the start pose, see
/// [`start_pose`] and [`prepare`](super::prepare)) with the arm model `arm`;
/// returns the trace (truncated to the ticks run; `trace.end` says why it
/// ended: an arm that cannot follow ends it `unreachable: …`,
/// [`StallGuard`]).
pub fn replay<D: Driver>(
    driver: &mut D,
    arm: &ArmModel,
    program: &TaskProgram,
    setup: &ReplaySetup,
    mode: ReplayMode,
) -> Result<Trace> {
    let n = arm.n();
    if setup.rotor_inertia.len() != n {
        return Err(CoreError::shape(
            "rotor_inertia",
            format!("({n},)"),
            format!("({},)", setup.rotor_inertia.len()),
        ));
    }
    let ratio = setup.feedback_ratio;
    if !(ratio.is_finite() && ratio >= 1.0) {
        return Err(CoreError::data(
            "feedback_ratio",
            None,
            format!("must be finite and >= 1 (B/B0), got {ratio}"),
        ));
    }
    let feedback = if ratio == 1.0 || setup.rotor_inertia.iter().any(|b| *b <= 0.0) {
        TorqueFeedback::off(n)
    } else {
        let b0: Vec<f64> = setup.rotor_inertia.iter().map(|b| b / ratio).collect();
        TorqueFeedback::try_new(&setup.rotor_inertia, &b0)?
    };
    let safety = Safety::try_new(setup.limits, n)?;
    let gains = ImpedanceGains::isotropic(1000.0, 60.0)?;
    let mut controller = ArmController::try_new(CartesianImpedance::new(arm.clone(), gains), feedback, safety)?;
    let dt = driver.period();
    let f_on = match mode {
        ReplayMode::Program(cfg) => cfg.f_on.unwrap_or(program.analysis.f_on),
        ReplayMode::Playback { .. } => program.analysis.f_on,
    };
    let (mut supervisor, ticks): (Box<dyn Supervisor>, usize) = match mode {
        ReplayMode::Program(cfg) => {
            let supervisor = ProgramReplay::try_new(program.clone(), cfg)?;
            (Box::new(supervisor), checked_horizon(program, &cfg, dt)?)
        }
        ReplayMode::Playback { stiffness } => {
            let supervisor = Playback::try_new(program, stiffness)?;
            (
                Box::new(supervisor),
                checked_horizon(program, &ReplayConfig::default(), dt)?,
            )
        }
    };
    let mut trace = Trace::with_capacity(n, ticks);
    let mut guarded = StallGuard::new(supervisor.as_mut(), StallLimits::default(), f_on);
    run(driver, &mut controller, &mut guarded, &mut trace)?;
    trace.truncate();
    Ok(trace)
}
