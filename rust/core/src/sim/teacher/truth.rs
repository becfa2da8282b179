//! The ground truth a simulated demonstration carries: when the tool
//! touched (per surface and in all), what it touched and how stiff, damped
//! and slippery that was, and the person's phases.

use super::plan::Phase;
use super::scenario::Scenario;
use crate::sim::Surface;

/// One surface of the scene and when the tool was in it.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceTruth {
    /// The surface (placement, stiffness, damping, friction).
    pub surface: Surface,
    /// Whether the person pressed into it on purpose.
    pub pressed: bool,
    /// `[first, last]` sample times (s, inclusive) of each run of samples
    /// with penetration > 0 into this surface.
    pub contact_intervals: Vec<[f64; 2]>,
}

/// The ground truth of one demonstration.
#[derive(Clone, Debug, PartialEq)]
pub struct Truth {
    /// The scene.
    pub scenario: Scenario,
    /// The seed.
    pub seed: u64,
    /// Sample period, s.
    pub dt: f64,
    /// `[first, last]` sample times (s, inclusive) of each run of samples
    /// with penetration > 0 into any surface: one per contact.
    pub contact_intervals: Vec<[f64; 2]>,
    /// Every surface of the scene, the pressed ones first.
    pub surfaces: Vec<SurfaceTruth>,
    /// The person's phases.
    pub phases: Vec<Phase>,
}

impl Truth {
    /// The primary surface (the first pressed one): its normal, a point on it,
    /// stiffness, damping and friction.
    pub fn primary(&self) -> &Surface {
        &self.surfaces[0].surface
    }

    /// The phase called `name` (the first one).
    pub fn phase(&self, name: &str) -> Option<&Phase> {
        self.phases.iter().find(|p| p.name == name)
    }
}

/// The `[first, last]` times of each run of `true` in `flags` (sample `i` at `t[i]`).
pub(crate) fn intervals(t: &[f64], flags: impl Iterator<Item = bool>) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut open: Option<usize> = None;
    let mut last = 0;
    for (i, on) in flags.enumerate() {
        match (on, open) {
            (true, None) => open = Some(i),
            (false, Some(s)) => {
                out.push([t[s], t[i - 1]]);
                open = None;
            }
            _ => {}
        }
        last = i;
    }
    if let Some(s) = open {
        out.push([t[s], t[last]]);
    }
    out
}
