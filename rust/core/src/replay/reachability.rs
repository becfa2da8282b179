//! Whether the arm can follow a program's whole path at a placement, before
//! anything runs: inverse kinematics along every point of the path
//! ([`path_points`](super::path_points)), each warm-started from the last
//! (the posture the controller would carry along, from the elbow-up start),
//! and at every point the [`Workspace`] margin ≥ 1. The first point that
//! fails is refused in one line ([`CoreError::Unreachable`]): its time and
//! position in the program's frame, and what the arm reaches instead.

use super::path_points::PathPoint;
use super::placement::Placement;
use super::workspace::{Limiting, Workspace};
use crate::error::{CoreError, Result};
use crate::model::{ArmModel, IkOptions, JointVector};
use nalgebra::Vector3;

/// Inverse kinematics along the path: accept within this, m.
const IK_TOLERANCE: f64 = 1e-3;
/// A planar arm follows a point within this distance of its plane (its
/// projection onto the plane), m: what the planar arm's position control
/// leaves out of its plane (a tremor, a wobble of the hand); the start
/// pose's old tolerance.
pub const OFF_PLANE_TOLERANCE: f64 = 5e-3;

/// Why a point is out of the well-conditioned workspace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Failure {
    /// Inverse kinematics found no pose within [`IK_TOLERANCE`].
    NoPose,
    /// A pose, but outside the workspace (margin < 1).
    Outside(Limiting),
}

/// The result of walking a path: the worst margin met and, if a point
/// failed, which and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walk {
    /// The smallest [`Workspace::margin`] over the points walked (−∞ when a
    /// pose was not found).
    pub margin: f64,
    /// The first point that failed and why.
    pub failure: Option<(usize, Failure)>,
    /// The pose at the first point (the start pose), when found.
    pub start: Option<JointVector>,
}

/// Walks `arm` (already placed: its world is the program's frame) along
/// `points`, warm-starting each inverse kinematics from the last pose (the
/// first from `guess`). Stops at the first failure, or as soon as the margin
/// falls below `floor` (a search that need not know more).
pub fn walk(arm: &ArmModel, ws: &Workspace, points: &[PathPoint], guess: &JointVector, floor: f64) -> Walk {
    let options = IkOptions {
        tolerance: IK_TOLERANCE,
        ..IkOptions::default()
    };
    let mut q = *guess;
    let mut out = Walk {
        margin: f64::INFINITY,
        failure: None,
        start: None,
    };
    let plane = planar_plane(arm);
    for (i, pt) in points.iter().enumerate() {
        let target = match plane {
            Some((origin, axis)) => {
                let off = (pt.p - origin).dot(&axis);
                if off.abs() > OFF_PLANE_TOLERANCE {
                    out.margin = f64::NEG_INFINITY;
                    out.failure = Some((i, Failure::NoPose));
                    return out;
                }
                pt.p - axis * off
            }
            None => pt.p,
        };
        let Ok(next) = arm.inverse_kinematics(&target, &q, options) else {
            out.margin = f64::NEG_INFINITY;
            out.failure = Some((i, Failure::NoPose));
            return out;
        };
        q = next;
        if i == 0 {
            out.start = Some(q);
        }
        let (m, why) = ws.margin(arm, &q);
        out.margin = out.margin.min(m);
        if m < 1.0 && out.failure.is_none() {
            out.failure = Some((i, Failure::Outside(why)));
            return out;
        }
        if out.margin < floor {
            return out;
        }
    }
    out
}

/// The plane a planar arm moves in (a point, the unit joint axis), `None`
/// for an arm whose joints turn about different axes.
fn planar_plane(arm: &ArmModel) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let kin = arm.kinematics(&JointVector::zeros());
    let axis = kin.axis(0);
    let planar = (0..arm.n()).all(|i| kin.axis(i).cross(&axis).norm() < 1e-9);
    planar.then(|| (kin.origin(0), axis.normalize()))
}

/// The range of distances from the shoulder (the second-to-last joint, the
/// first of the pitch pair) to the tip that the last joint allows inside
/// `ws`, m: the well-conditioned reach.
pub fn reach_band(arm: &ArmModel, ws: &Workspace) -> (f64, f64) {
    let n = arm.n();
    let last = n - 1;
    let limits = arm.joint_limits();
    let lo = limits.lower[last].max(-std::f64::consts::PI) + ws.joint_margin;
    let hi = limits.upper[last].min(std::f64::consts::PI) - ws.joint_margin;
    let shoulder = n.saturating_sub(2);
    let (mut near, mut far) = (f64::INFINITY, 0.0f64);
    const STEPS: usize = 3600;
    for k in 0..=STEPS {
        let mut q = JointVector::zeros();
        q[last] = lo + (hi - lo) * k as f64 / STEPS as f64;
        let kin = arm.kinematics(&q);
        let j = kin.jacobian();
        let pair = nalgebra::Matrix3x2::from_columns(&[j.column(shoulder), j.column(last)]);
        let sigma = pair.singular_values().min();
        if sigma >= ws.min_singular_value {
            let d = (kin.tip() - kin.origin(shoulder)).norm();
            (near, far) = (near.min(d), far.max(d));
        }
    }
    (near, far)
}

/// Checks that `arm` (unplaced, in its own base frame), placed by
/// `placement`, follows `points` (program frame) inside `ws`; returns the
/// start pose. `label` names the arm in the refusal.
pub fn check_reachable(
    arm: &ArmModel,
    label: &str,
    placement: &Placement,
    ws: &Workspace,
    points: &[PathPoint],
    guess: &JointVector,
) -> Result<JointVector> {
    let placed = placement.place_arm(arm)?;
    let w = walk(&placed, ws, points, guess, f64::NEG_INFINITY);
    match (w.failure, w.start) {
        (None, Some(q)) => Ok(q),
        (Some((i, why)), _) => Err(refusal(&placed, label, ws, &points[i], why)),
        (None, None) => Err(CoreError::data("program", None, "has no path to check")),
    }
}

/// The one-line refusal of `pt` (see [`CoreError::Unreachable`]).
fn refusal(placed: &ArmModel, label: &str, ws: &Workspace, pt: &PathPoint, why: Failure) -> CoreError {
    let n = placed.n();
    let kin = placed.kinematics(&JointVector::zeros());
    let shoulder = kin.origin(n.saturating_sub(2));
    let axis = kin.axis(n - 1);
    let planar = (0..n).all(|i| kin.axis(i).cross(&axis).norm() < 1e-9);
    let (near, far) = reach_band(placed, ws);
    let off_plane = (pt.p - shoulder).dot(&axis);
    let d = (pt.p - shoulder - if planar { axis * off_plane } else { Vector3::zeros() }).norm();
    let at = |v: &Vector3<f64>| format!("({:.3}, {:.3}, {:.3}) m", v.x, v.y, v.z);
    let reason = if planar && off_plane.abs() > OFF_PLANE_TOLERANCE {
        if axis.x.abs() < 1e-9 && axis.z.abs() < 1e-9 {
            format!("{label} reaches only the plane y = {:.3} m", shoulder.y)
        } else {
            format!(
                "{label} reaches only the plane through {} normal to its joint axes",
                at(&shoulder)
            )
        }
    } else if d < near || d > far || why == Failure::NoPose {
        format!(
            "{label} reaches {near:.2}–{far:.2} m from its shoulder at {}",
            at(&shoulder)
        )
    } else {
        match why {
            Failure::Outside(Limiting::JointLimit { joint, .. }) => format!(
                "{label} reaches it only within {:.0}° of joint {}'s limit",
                ws.joint_margin.to_degrees(),
                joint + 1
            ),
            _ if !planar => {
                let base = kin.origin(0);
                format!(
                    "{label} reaches no closer than {:.2} m to its yaw axis at (x, y) = ({:.3}, {:.3}) m",
                    ws.min_singular_value, base.x, base.y
                )
            }
            _ => format!(
                "{label} reaches {near:.2}–{far:.2} m from its shoulder at {}",
                at(&shoulder)
            ),
        }
    };
    CoreError::Unreachable {
        t: pt.t,
        point: [pt.p.x, pt.p.y, pt.p.z],
        reason,
    }
}
