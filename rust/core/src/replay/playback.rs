//! The baseline a segmented replay is judged against: plain playback of the
//! recorded path (every segment's demonstrated path, contact included) under
//! stiff position control, with no force control and no switching.

use super::interp::path_at;
use crate::control::{ImpedanceGains, Setpoint};
use crate::error::{CoreError, Result};
use crate::program::TaskProgram;
use crate::rollout::{Command, Flow, Observation, Supervisor};
use nalgebra::{Matrix3, Vector3};

/// The playback ended at the recording's end.
pub const PLAYBACK_COMPLETE: &str = "playback complete";

/// Plays the concatenated demonstrated path back at `stiffness` (see the module docs).
#[derive(Clone, Debug)]
pub struct Playback {
    spans: Vec<(f64, u32)>,
    t: Vec<f64>,
    p: Vec<[f64; 3]>,
    stiffness: f64,
    hint: usize,
}

impl Playback {
    /// The playback of `program`'s paths at `stiffness` N/m (critically damped).
    pub fn try_new(program: &TaskProgram, stiffness: f64) -> Result<Self> {
        program.validate()?;
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(CoreError::data(
                "stiffness",
                None,
                format!("must be finite and > 0, got {stiffness}"),
            ));
        }
        let (mut t, mut p) = (Vec::new(), Vec::new());
        for s in &program.segments {
            for (ti, pi) in s.path.t.iter().zip(&s.path.p) {
                if t.last().is_none_or(|l| ti > l) {
                    t.push(*ti);
                    p.push(*pi);
                }
            }
        }
        // Label each tick like the segmented replay: `segment << 4 | 2` in
        // the demonstrated contacts, `segment << 4` elsewhere.
        let spans = (program.segments.iter().enumerate())
            .map(|(i, s)| (s.t_end, ((i as u32) << 4) | if s.contact.is_some() { 2 } else { 0 }))
            .collect();
        Ok(Playback {
            spans,
            t,
            p,
            stiffness,
            hint: 0,
        })
    }
}

impl Supervisor for Playback {
    fn tick(&mut self, obs: &Observation, cmd: &mut Command<'_>) -> Flow {
        if obs.tick == 0 {
            let model = cmd.controller.impedance().model();
            let k = model.kinematics(&obs.state.q);
            let gains = ImpedanceGains::critically_damped_at(model, &k, Matrix3::identity(), [self.stiffness; 3])
                .or_else(|_| ImpedanceGains::isotropic(self.stiffness, 2.0 * self.stiffness.sqrt()));
            if let Ok(g) = gains {
                cmd.controller.impedance_mut().set_gains(g);
            }
        }
        let x = self.t[0] + obs.t;
        if x > self.t[self.t.len() - 1] + 0.2 {
            return Flow::Finish(PLAYBACK_COMPLETE);
        }
        let (position, velocity) = path_at(&self.t, &self.p, x, &mut self.hint);
        cmd.setpoint = Setpoint {
            position,
            velocity,
            force: Vector3::zeros(),
        };
        cmd.mode = self.spans.iter().find(|(end, _)| x <= *end).map_or(0, |s| s.1);
        Flow::Continue
    }
}
