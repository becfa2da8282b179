//! Making a replay ready before anything moves: the placement (given, or
//! [`auto_placement`]), the whole-path reachability check at it
//! ([`check_reachable`]: a program the arm cannot follow is refused here,
//! nothing has run) and the start pose, with the arm mounted so that its
//! world is the program's frame.

use super::path_points::path_points;
use super::placement::{auto_placement, Place, Placement};
use super::reachability::check_reachable;
use super::workspace::Workspace;
use crate::error::Result;
use crate::model::{ArmModel, JointVector};
use crate::program::TaskProgram;

/// A replay made ready by [`prepare`].
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedRun {
    /// The arm mounted at the placement: its world frame is the program's.
    pub arm: ArmModel,
    /// The placement used.
    pub placement: Placement,
    /// The start pose, rad (the tip at the program's start pose).
    pub start: JointVector,
}

/// Places `program` on `arm` (unplaced; `label` names it in errors) and
/// checks its whole path inside `ws` (with each approach's
/// `search_distance`, m; `None` for a playback, which does not search),
/// from `guess` (`None`: the elbow-up rest pose).
pub fn prepare(
    arm: &ArmModel,
    label: &str,
    program: &TaskProgram,
    place: Place,
    search_distance: Option<f64>,
    ws: &Workspace,
    guess: Option<JointVector>,
) -> Result<PreparedRun> {
    program.validate()?;
    ws.validate()?;
    let guess = guess.unwrap_or_else(|| rest_guess(arm));
    let points = path_points(program, search_distance);
    let placement = match place {
        Place::Fixed(p) => p,
        Place::Auto => auto_placement(arm, ws, &points, &guess)?,
    };
    placement.validate(arm, label)?;
    let start = check_reachable(arm, label, &placement, ws, &points, &guess)?;
    Ok(PreparedRun {
        arm: placement.place_arm(arm)?,
        placement,
        start,
    })
}

/// The elbow-up rest pose of `arm` as a joint vector.
pub(super) fn rest_guess(arm: &ArmModel) -> JointVector {
    let mut g = JointVector::zeros();
    for (i, q) in ArmModel::rest_pose(arm.n()).into_iter().enumerate() {
        g[i] = q;
    }
    g
}
