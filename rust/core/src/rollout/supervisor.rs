//! What runs above the controller each tick: a [`Supervisor`] reads the
//! [`Observation`], writes the [`Setpoint`], may switch gains (through
//! [`Command::controller`]) and may label the tick with a mode or segment
//! id; it returns whether the run goes on ([`Flow`]).
//!
//! [`ArraySetpoints`](super::ArraySetpoints) replays per-tick arrays; a task
//! program's replay (guarded approach, force control per segment, hysteresis
//! lift-off) is another supervisor: it keeps its segment index and a
//! [`Hysteresis`](crate::control::Hysteresis) in `self`, reads the measured
//! force in `obs.state.force` and swaps gains with
//! `cmd.controller.impedance_mut().set_gains(…)` when it switches.

use crate::control::{ArmController, ArmState, Setpoint};
use nalgebra::Vector3;

/// What a supervisor sees at one tick (all from measurements, none from a
/// simulator's ground truth).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observation {
    /// Time of the measurement, s.
    pub t: f64,
    /// Tick index, from 0.
    pub tick: usize,
    /// The measured state the controller will see.
    pub state: ArmState,
    /// The tool tip from the model's kinematics of the measured `q`, m.
    pub tip: Vector3<f64>,
    /// The tip velocity `J(q) q̇`, m/s.
    pub tip_velocity: Vector3<f64>,
}

/// What a supervisor sets for the tick. `setpoint` and `mode` keep the
/// previous tick's values unless overwritten.
pub struct Command<'a> {
    /// The Cartesian set-point for this tick.
    pub setpoint: Setpoint,
    /// A label recorded in the trace (a mode, a segment index).
    pub mode: u32,
    /// The controller, to switch gains (`impedance_mut().set_gains`) or read
    /// its state; its `step` is the loop's business.
    pub controller: &'a mut ArmController,
}

/// Whether the run goes on after this tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Apply the command and continue.
    Continue,
    /// End the run before this tick's command, with a reason for the trace
    /// (`"path end"`, `"exit force reached"`, …).
    Finish(&'static str),
}

/// The per-tick decision layer of a run (see the module docs). `tick` is
/// called once per control period and must not allocate.
pub trait Supervisor {
    /// Reads `obs`, writes `cmd`, and says whether to go on.
    fn tick(&mut self, obs: &Observation, cmd: &mut Command<'_>) -> Flow;
}
