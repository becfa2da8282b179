//! A [`Supervisor`] that replays per-tick set-point arrays: row `i` of
//! `position`, `velocity` and `force` (each `(N, 3)`, row-major) is tick
//! `i`'s set-point; the run finishes after the last row. Gains stay as the
//! controller was built (a fixed-impedance playback, the baseline a
//! segmented program is compared with).

use super::supervisor::{Command, Flow, Observation, Supervisor};
use crate::control::Setpoint;
use crate::error::{check_finite, CoreError, Result};
use nalgebra::Vector3;

/// Per-tick set-points from borrowed `(N, 3)` arrays.
#[derive(Clone, Copy, Debug)]
pub struct ArraySetpoints<'a> {
    position: &'a [f64],
    velocity: Option<&'a [f64]>,
    force: Option<&'a [f64]>,
    mode: u32,
}

/// Why an [`ArraySetpoints`] run ends.
pub const SETPOINTS_EXHAUSTED: &str = "set-points exhausted";

fn rows(field: &str, values: &[f64], n: Option<usize>) -> Result<usize> {
    if values.len() % 3 != 0 || n.is_some_and(|n| values.len() != 3 * n) {
        let expected = n.map_or("(N,3)".to_string(), |n| format!("({n},3)"));
        return Err(CoreError::shape(field, expected, format!("{} values", values.len())));
    }
    check_finite(field, values, 3)?;
    Ok(values.len() / 3)
}

impl<'a> ArraySetpoints<'a> {
    /// Set-points from `position` (required) and optional `velocity` and
    /// feed-forward `force` (zero when `None`), all `(N, 3)` row-major with
    /// the same `N ≥ 1` and finite; `mode` labels every tick in the trace.
    pub fn try_new(position: &'a [f64], velocity: Option<&'a [f64]>, force: Option<&'a [f64]>) -> Result<Self> {
        let n = rows("position", position, None)?;
        if n == 0 {
            return Err(CoreError::shape("position", "(N,3) with N >= 1", "(0,3)"));
        }
        if let Some(v) = velocity {
            rows("velocity", v, Some(n))?;
        }
        if let Some(f) = force {
            rows("force", f, Some(n))?;
        }
        Ok(ArraySetpoints {
            position,
            velocity,
            force,
            mode: 0,
        })
    }

    /// Labels every tick with `mode` in the trace.
    pub fn with_mode(mut self, mode: u32) -> Self {
        self.mode = mode;
        self
    }

    /// Number of ticks `N`.
    pub fn len(&self) -> usize {
        self.position.len() / 3
    }

    /// Always false (`N ≥ 1` is checked on construction).
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Tick `i`'s set-point (`None` past the end).
    pub fn setpoint(&self, i: usize) -> Option<Setpoint> {
        let row = |a: &[f64]| Vector3::new(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
        (i < self.len()).then(|| Setpoint {
            position: row(self.position),
            velocity: self.velocity.map_or_else(Vector3::zeros, row),
            force: self.force.map_or_else(Vector3::zeros, row),
        })
    }
}

impl Supervisor for ArraySetpoints<'_> {
    fn tick(&mut self, obs: &Observation, cmd: &mut Command<'_>) -> Flow {
        match self.setpoint(obs.tick) {
            Some(s) => {
                cmd.setpoint = s;
                cmd.mode = self.mode;
                Flow::Continue
            }
            None => Flow::Finish(SETPOINTS_EXHAUSTED),
        }
    }
}
