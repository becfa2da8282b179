//! The points a replay of a task program visits, in the program's frame and
//! time: the start pose, every sample of every segment's path (free and
//! contact), and for each guarded approach the point `search_distance` past
//! the demonstrated touch-down along the approach direction (where the
//! search for a surface that is not where it was demonstrated ends).

use super::segment_plan::plan;
use crate::program::TaskProgram;
use nalgebra::Vector3;

/// One point of the path: demonstration time, s, and position, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    /// Demonstration time, s.
    pub t: f64,
    /// Tool-tip position, m, program frame.
    pub p: Vector3<f64>,
}

/// The points of `program` (validated) in the order a replay visits them;
/// with `search_distance` (m) the end of every guarded approach's search too
/// (`None`: a playback, which does not search).
pub fn path_points(program: &TaskProgram, search_distance: Option<f64>) -> Vec<PathPoint> {
    let segs = &program.segments;
    let plans = plan(program, program.analysis.f_on, [0.0, f64::INFINITY]);
    let mut out = Vec::with_capacity(1 + segs.iter().map(|s| s.path.t.len() + 1).sum::<usize>());
    out.push(PathPoint {
        t: segs[0].t_start,
        p: Vector3::from(program.start_pose),
    });
    for (i, (s, p)) in segs.iter().zip(&plans).enumerate() {
        let path = s.path.t.iter().zip(&s.path.p);
        out.extend(path.map(|(t, x)| PathPoint {
            t: *t,
            p: Vector3::from(*x),
        }));
        let Some(d) = search_distance else { continue };
        if let (Some(dir), Some(last)) = (p.approach, s.path.p.last()) {
            out.push(PathPoint {
                t: s.t_end,
                p: Vector3::from(*last) + dir * d,
            });
        }
        if i == 0 && s.contact.is_some() {
            // A program that starts in contact searches along −n from its start.
            out.push(PathPoint {
                t: s.t_start,
                p: Vector3::from(program.start_pose) - p.normal * d,
            });
        }
    }
    out
}

/// Every point of `points` that lies at least `spacing` (m) of travel after
/// the previous one kept, plus the first and the last (a sparse path for the
/// placement search; the reachability check walks all points).
pub fn thin(points: &[PathPoint], spacing: f64) -> Vec<PathPoint> {
    let mut out: Vec<PathPoint> = Vec::new();
    for (i, pt) in points.iter().enumerate() {
        let keep = match out.last() {
            None => true,
            Some(last) => (pt.p - last.p).norm() >= spacing || i + 1 == points.len(),
        };
        if keep {
            out.push(*pt);
        }
    }
    out
}
