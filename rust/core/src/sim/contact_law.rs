//! The compliant contact law between the tool tip (a point) and one
//! [`Surface`], with its stick–slip friction state.
//!
//! Normal: penetration `δ = max(0, −d(x))` with `d` the surface's exact
//! signed distance and `n` its normal at the closest point
//! ([`surface_geometry`](super::surface_geometry): a plane's `n·(x − p)`, a
//! sphere's or cylinder's radial one), rate `δ̇ = −n·ẋ`, and a
//! Kelvin–Voigt force on the tool that never pulls,
//! `F_n = max(0, K δ + D δ̇)` along `n` (Hunt & Crossley 1975 discuss why the
//! clipping is needed). A static press with normal force `F` therefore sits
//! at `δ = F/K` exactly.
//!
//! Tangential: Coulomb friction with stiction as a "bristle" (an elasto-
//! plastic anchor, cf. Dahl 1968; Dupont et al. 2002): while in contact the
//! tip is tied to an anchor on the surface by a tangential spring–damper of
//! the same stiffness `K` and damping `D` as the normal direction. The
//! trial force `F_t = −K s − D ẋ_t` (`s`: the tip's tangential offset from
//! the anchor) is applied as long as `|F_t| ≤ μ F_n` (sticking); beyond,
//! the contact slips: `|F_t| = μ F_n` along the trial direction (opposing
//! the sliding velocity in steady sliding) and the anchor is dragged along
//! so that the spring alone carries `μ F_n`. Leaving the surface resets the
//! anchor. Not smoothed: a tip pushed tangentially by less than `μ F_n`
//! stays put (up to the bristle's elastic `|F_t|/K`).

use super::environment::Surface;
use super::surface_geometry::ContactParams;
use nalgebra::Vector3;

/// The force of one contact at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// Force the surface exerts on the tool (base frame, N); the force the
    /// tool exerts on the environment is its negative.
    pub on_tool: Vector3<f64>,
    /// Normal force magnitude `F_n ≥ 0`, N.
    pub normal: f64,
    /// Penetration `δ ≥ 0`, m.
    pub penetration: f64,
    /// Whether the tangential force is at the Coulomb limit (slipping).
    pub slipping: bool,
}

/// The stick–slip state of the tip against one surface.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactState {
    anchor: Vector3<f64>,
    touching: bool,
}

impl ContactState {
    /// Forgets the anchor (the next touch starts sticking where it lands).
    pub fn reset(&mut self) {
        *self = ContactState::default();
    }

    /// The contact force for the tip at `x` moving at `v` (base frame), and
    /// the state update (anchor drag when slipping). Call once per step.
    pub fn update(&mut self, surface: &Surface, x: &Vector3<f64>, v: &Vector3<f64>) -> ContactForce {
        let (distance, n) = surface.distance_normal(x);
        let depth = -distance;
        if depth <= 0.0 {
            self.touching = false;
            return ContactForce::default();
        }
        let ContactParams {
            stiffness: k,
            damping: d,
            friction: mu,
        } = surface.contact();
        // The tip's projection on the surface; a new touch anchors there.
        let foot = x + n * depth;
        if !self.touching {
            self.anchor = foot;
            self.touching = true;
        }
        let f_n = (k * depth - d * n.dot(v)).max(0.0);
        let offset = foot - self.anchor;
        let offset_t = offset - n * n.dot(&offset);
        let v_t = v - n * n.dot(v);
        let trial = -offset_t * k - v_t * d;
        let limit = mu * f_n;
        let trial_norm = trial.norm();
        let (f_t, slipping) = if trial_norm <= limit {
            (trial, false)
        } else {
            let f_t = trial * (limit / trial_norm);
            // Drag the anchor so that the spring alone carries the limit.
            self.anchor = foot + f_t / k;
            (f_t, true)
        };
        ContactForce {
            on_tool: n * f_n + f_t,
            normal: f_n,
            penetration: depth,
            slipping,
        }
    }
}
