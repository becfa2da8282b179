//! Where a program runs on the arm: the rigid transform that puts the
//! program's frame, and the environment given in it, into the arm's base
//! frame, `x_arm = R_z(yaw) x_program + offset` ([`Placement`]). A replay
//! mounts the arm at the inverse pose in the program's frame
//! ([`Placement::place_arm`]), so that the controller, the simulated
//! contact, the trace and the metrics all stay in the program's frame and
//! compare directly with the demonstration.
//!
//! [`auto_placement`]: the identity when the program's whole path (free and
//! contact parts, with each approach's search) is inside the arm's
//! well-conditioned [`Workspace`] there; otherwise the translation (no yaw:
//! the presets are symmetric about their base's z axis) that maximises the
//! path's worst [`Workspace::margin`], searched on a grid of
//! [`AUTO_GRID`] steps that puts the middle of the path's bounding box in
//! the arm's X–Z half-plane; among the placements within
//! [`AUTO_TOLERANCE`] of that best margin, the one nearest the identity.
//! Deterministic: a fixed grid, in a fixed order.

use super::path_points::{thin, PathPoint};
use super::reachability::{reach_band, walk};
use super::workspace::Workspace;
use crate::error::{CoreError, Result};
use crate::model::{ArmModel, JointVector};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Grid step of the automatic placement's search, m.
pub const AUTO_GRID: f64 = 0.05;
/// Placements whose margin is within this fraction of the best are equally
/// good; the one nearest the identity is taken.
pub const AUTO_TOLERANCE: f64 = 0.05;
/// Spacing of the sparse path the search walks, m.
const SEARCH_SPACING: f64 = 0.01;

/// The program's frame in the arm's base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// Where the program's origin lies in the arm's base frame, m.
    pub offset: Vector3<f64>,
    /// Rotation of the program's frame about the arm's z axis, rad
    /// (`spatial3` only: a planar arm moves in its X–Z plane).
    pub yaw: f64,
}

/// How a replay is placed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Place {
    /// [`auto_placement`].
    Auto,
    /// This placement.
    Fixed(Placement),
}

impl Placement {
    /// The program's frame is the arm's base frame.
    pub fn identity() -> Self {
        Placement {
            offset: Vector3::zeros(),
            yaw: 0.0,
        }
    }

    /// A program point in the arm's base frame, m.
    pub fn to_arm(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation() * p + self.offset
    }

    /// An arm-frame point in the program's frame, m.
    pub fn to_program(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation().inverse() * (p - self.offset)
    }

    fn rotation(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.yaw)
    }

    /// The arm's base pose in the program's frame (the inverse transform).
    pub fn base_in_program(&self) -> Isometry3<f64> {
        let inv = self.rotation().inverse();
        Isometry3::from_parts(Translation3::from(-(inv * self.offset)), inv)
    }

    /// Checks the placement is finite and that `arm` can take it: a yaw on
    /// an arm whose joints all turn about one axis (`planar2`) is refused.
    pub fn validate(&self, arm: &ArmModel, label: &str) -> Result<()> {
        if let Some(i) = (0..3).find(|&i| !self.offset[i].is_finite()) {
            return Err(CoreError::data("place", Some(i), "must be finite"));
        }
        if !self.yaw.is_finite() {
            return Err(CoreError::data("place", Some(3), "the yaw must be finite"));
        }
        if self.yaw != 0.0 && is_planar(arm) {
            return Err(CoreError::data(
                "place",
                None,
                format!("a yaw needs an arm with a yaw joint (spatial3): {label} moves in its X-Z plane only"),
            ));
        }
        Ok(())
    }

    /// `arm` mounted at [`base_in_program`](Self::base_in_program) (after its
    /// own base pose): its world frame is the program's.
    pub fn place_arm(&self, arm: &ArmModel) -> Result<ArmModel> {
        arm.clone().with_base(self.base_in_program() * arm.base())
    }
}

impl std::fmt::Display for Placement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let o = &self.offset;
        write!(
            f,
            "({:.3}, {:.3}, {:.3}) m, yaw {:.1}°",
            o.x,
            o.y,
            o.z,
            self.yaw.to_degrees()
        )
    }
}

/// Whether every joint of `arm` turns about one axis (a planar arm).
pub fn is_planar(arm: &ArmModel) -> bool {
    let kin = arm.kinematics(&JointVector::zeros());
    let a = kin.axis(0);
    (0..arm.n()).all(|i| kin.axis(i).cross(&a).norm() < 1e-9)
}

/// The automatic placement of `points` (program frame) on `arm` (unplaced)
/// inside `ws`, starting from `guess` (see the module docs). When no
/// placement keeps the path inside, the one with the best margin (the
/// reachability check then says where it fails).
pub fn auto_placement(arm: &ArmModel, ws: &Workspace, points: &[PathPoint], guess: &JointVector) -> Result<Placement> {
    let margin_at = |pl: &Placement, pts: &[PathPoint], floor: f64| -> Result<f64> {
        Ok(walk(&pl.place_arm(arm)?, ws, pts, guess, floor).margin)
    };
    let identity = Placement::identity();
    if margin_at(&identity, points, 1.0)? >= 1.0 {
        return Ok(identity);
    }
    let sparse = thin(points, SEARCH_SPACING);
    let kin = arm.kinematics(&JointVector::zeros());
    let n = arm.n();
    let shoulder = kin.origin(n.saturating_sub(2));
    let (near, far) = reach_band(arm, ws);
    let (lo, hi) = bounds(&sparse);
    let middle = (lo + hi) / 2.0;
    // A planar arm reaches one plane y = const: the path's middle goes there.
    let planar = is_planar(arm);
    let steps = (far / AUTO_GRID).ceil() as i64;
    let mut scored: Vec<(f64, f64, Placement)> = Vec::new();
    for ix in -steps..=steps {
        for iz in -steps..=steps {
            let target = shoulder + Vector3::new(ix as f64, 0.0, iz as f64) * AUTO_GRID;
            let mut offset = target - middle;
            if planar {
                offset.y = shoulder.y - middle.y;
            }
            let pl = Placement { offset, yaw: 0.0 };
            // Cheap test first: every point within the reach band.
            let inside = sparse.iter().all(|pt| {
                let d = (pt.p + offset - shoulder).norm();
                d >= near && d <= far
            });
            if !inside {
                continue;
            }
            let m = margin_at(&pl, &sparse, f64::NEG_INFINITY)?;
            if m > 0.0 {
                scored.push((m, offset.norm(), pl));
            }
        }
    }
    let best = scored.iter().map(|s| s.0).fold(f64::NEG_INFINITY, f64::max);
    if !best.is_finite() {
        return Ok(identity);
    }
    let mut good: Vec<&(f64, f64, Placement)> =
        scored.iter().filter(|s| s.0 >= best * (1.0 - AUTO_TOLERANCE)).collect();
    good.sort_by(|a, b| a.1.total_cmp(&b.1));
    // The nearest that also passes on every point (the sparse path may skip one).
    for s in &good {
        if margin_at(&s.2, points, 1.0)? >= 1.0 {
            return Ok(s.2);
        }
    }
    let mut all: Vec<&(f64, f64, Placement)> = scored.iter().collect();
    all.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.total_cmp(&b.1)));
    for s in all.iter().filter(|s| s.0 >= 1.0) {
        if margin_at(&s.2, points, 1.0)? >= 1.0 {
            return Ok(s.2);
        }
    }
    Ok(all.first().map_or(identity, |s| s.2))
}

/// The corners of the bounding box of `points`.
fn bounds(points: &[PathPoint]) -> (Vector3<f64>, Vector3<f64>) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for pt in points {
        lo = lo.inf(&pt.p);
        hi = hi.sup(&pt.p);
    }
    (lo, hi)
}
