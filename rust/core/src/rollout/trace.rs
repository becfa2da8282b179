//! The record of a run: one row per tick, preallocated for the horizon so
//! that [`run`](super::run) never allocates. Arrays are flat and row-major
//! (`q` is `(len, n)`, `tip` is `(len, 3)`), ready to become NumPy arrays.
//!
//! Row `i` holds the measurement at `t[i]`, what the controller commanded
//! from it (held over `[t[i], t[i] + dt)`) and the ground truth at `t[i]`.

use super::driver::{GroundTruth, Measurement};
use crate::control::{ControlOutput, Setpoint};
use nalgebra::Vector3;

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunEnd {
    /// Every tick of the trace's capacity ran.
    Horizon,
    /// The supervisor finished the run with this reason.
    Finished(&'static str),
    /// The controller's safety latched a stop (the stopping tick is the
    /// trace's last row; its command is the holding torque).
    Safety(crate::control::StopReason),
}

impl std::fmt::Display for RunEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunEnd::Horizon => write!(f, "horizon reached"),
            RunEnd::Finished(why) => write!(f, "finished: {why}"),
            RunEnd::Safety(stop) => write!(f, "safety stop: {stop}"),
        }
    }
}

/// Row-major per-tick arrays of one run (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    n: usize,
    capacity: usize,
    len: usize,
    /// Time, s: `(len,)`.
    pub t: Vec<f64>,
    /// Link angles (measured), rad: `(len, n)`.
    pub q: Vec<f64>,
    /// Joint velocities (measured), rad/s: `(len, n)`.
    pub qd: Vec<f64>,
    /// Motor angles (measured), rad: `(len, n)`.
    pub theta: Vec<f64>,
    /// Joint torques (measured), N·m: `(len, n)`.
    pub tau_j: Vec<f64>,
    /// Motor torque commands, N·m: `(len, n)`.
    pub tau_motor: Vec<f64>,
    /// Tool tip from the measured `q`, m: `(len, 3)`.
    pub tip: Vec<f64>,
    /// Tool-tip velocity `J q̇`, m/s: `(len, 3)`.
    pub tip_velocity: Vec<f64>,
    /// Measured force on the environment, N: `(len, 3)`.
    pub force: Vec<f64>,
    /// True force on the environment (NaN on a real robot), N: `(len, 3)`.
    pub force_true: Vec<f64>,
    /// True penetration (NaN on a real robot), m: `(len,)`.
    pub penetration: Vec<f64>,
    /// Set-point position, m: `(len, 3)`.
    pub setpoint_position: Vec<f64>,
    /// Set-point feed-forward force, N: `(len, 3)`.
    pub setpoint_force: Vec<f64>,
    /// The supervisor's mode / segment label: `(len,)`.
    pub mode: Vec<u32>,
    /// Why the run ended (`Horizon` until a run has ended otherwise).
    pub end: RunEnd,
}

impl Trace {
    /// An empty trace for `n` joints with room for `ticks` rows.
    pub fn with_capacity(n: usize, ticks: usize) -> Trace {
        let (j, v) = (vec![0.0; ticks * n], vec![0.0; ticks * 3]);
        Trace {
            n,
            capacity: ticks,
            len: 0,
            t: vec![0.0; ticks],
            q: j.clone(),
            qd: j.clone(),
            theta: j.clone(),
            tau_j: j.clone(),
            tau_motor: j,
            tip: v.clone(),
            tip_velocity: v.clone(),
            force: v.clone(),
            force_true: v.clone(),
            penetration: vec![0.0; ticks],
            setpoint_position: v.clone(),
            setpoint_force: v,
            mode: vec![0; ticks],
            end: RunEnd::Horizon,
        }
    }

    /// Number of joints per row.
    pub fn joints(&self) -> usize {
        self.n
    }

    /// Rows recorded.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no row is recorded.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Rows the trace has room for (the run's horizon).
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Forgets the rows (keeps the storage).
    pub fn clear(&mut self) {
        self.len = 0;
        self.end = RunEnd::Horizon;
    }

    /// Drops the unused rows (after a run that ended early).
    pub fn truncate(&mut self) {
        let (l, n) = (self.len, self.n);
        for v in [
            &mut self.q,
            &mut self.qd,
            &mut self.theta,
            &mut self.tau_j,
            &mut self.tau_motor,
        ] {
            v.truncate(l * n);
        }
        for v in [
            &mut self.tip,
            &mut self.tip_velocity,
            &mut self.force,
            &mut self.force_true,
            &mut self.setpoint_position,
            &mut self.setpoint_force,
        ] {
            v.truncate(l * 3);
        }
        self.t.truncate(l);
        self.penetration.truncate(l);
        self.mode.truncate(l);
        self.capacity = l;
    }

    /// Row `i` of a `(len, 3)` array as a vector.
    pub fn row3(values: &[f64], i: usize) -> Vector3<f64> {
        Vector3::new(values[3 * i], values[3 * i + 1], values[3 * i + 2])
    }

    /// Appends one row; `false` (and nothing written) when full.
    pub(crate) fn push(&mut self, row: &Row<'_>) -> bool {
        let (i, n) = (self.len, self.n);
        if i >= self.capacity {
            return false;
        }
        let m = row.measurement;
        self.t[i] = m.t;
        let joint = |dst: &mut Vec<f64>, src: &crate::model::JointVector| {
            dst[i * n..(i + 1) * n].copy_from_slice(&src.as_slice()[..n]);
        };
        joint(&mut self.q, &m.q);
        joint(&mut self.qd, &m.qd);
        joint(&mut self.theta, &m.theta);
        joint(&mut self.tau_j, &m.tau_j);
        joint(&mut self.tau_motor, &row.output.tau_motor);
        let vec = |dst: &mut Vec<f64>, src: &Vector3<f64>| dst[3 * i..3 * i + 3].copy_from_slice(src.as_slice());
        vec(&mut self.tip, &row.output.impedance.position);
        vec(&mut self.tip_velocity, &row.output.impedance.velocity);
        vec(&mut self.force, &m.force);
        vec(&mut self.force_true, &row.truth.force);
        vec(&mut self.setpoint_position, &row.setpoint.position);
        vec(&mut self.setpoint_force, &row.setpoint.force);
        self.penetration[i] = row.truth.penetration;
        self.mode[i] = row.mode;
        self.len += 1;
        true
    }
}

/// One tick's values, as [`Trace::push`] records them.
pub(crate) struct Row<'a> {
    pub measurement: &'a Measurement,
    pub truth: &'a GroundTruth,
    pub output: &'a ControlOutput,
    pub setpoint: &'a Setpoint,
    pub mode: u32,
}
