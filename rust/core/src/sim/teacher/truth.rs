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
    /// A curved primary surface's unit normal (into free space) at the
    /// point closest to the true tip, per sample; `None` for a plane (its
    /// normal is the surface's).
    pub surface_normals: Option<Vec<[f64; 3]>>,
}

impl Truth {
    /// The primary surface (the first pressed one): its normal, a point on it,
    /// stiffness, damping and friction.
    pub fn primary(&self) -> &Surface {
        &self.surfaces[0].surface
    }

    /// The primary surface's normal: a plane's own; a curved one's mean
    /// over the samples in contact with it (normalised), as a program's
    /// contact segment gives it.
    pub fn mean_normal(&self) -> [f64; 3] {
        let primary = &self.surfaces[0];
        let (Some(normals), true) = (&self.surface_normals, primary.surface.curved()) else {
            let n = primary.surface.normal_at(&nalgebra::Vector3::zeros());
            return [n.x, n.y, n.z];
        };
        let mut sum = nalgebra::Vector3::zeros();
        for [a, b] in &primary.contact_intervals {
            let (i0, i1) = ((a / self.dt).round() as usize, (b / self.dt).round() as usize);
            for n in normals.iter().take(i1 + 1).skip(i0) {
                sum += nalgebra::Vector3::from(*n);
            }
        }
        let n = sum.try_normalize(0.0).unwrap_or_else(nalgebra::Vector3::z);
        [n.x, n.y, n.z]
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
