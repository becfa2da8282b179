//! What the executor precomputes per segment, once, before the run: the
//! constraint frame, the time the demonstrated push ends, and for a free
//! segment that leads into a contact the direction and speed of the guarded
//! approach.

use super::frame::constraint_frame;
use crate::program::{Segment, SegmentKind, TaskProgram};
use nalgebra::{Matrix3, Vector3};

/// The executor's view of one segment.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentPlan {
    /// Contact: the constraint frame (normal last); free: the identity.
    pub frame: Matrix3<f64>,
    /// How many of the frame's last columns are constrained (0 when free).
    pub constrained: usize,
    /// Contact: the normal; free before a contact: that contact's normal.
    pub normal: Vector3<f64>,
    /// Contact: demonstration time after which the push is over (the last
    /// profile sample at or above `f_on`; `t_end` when the next segment is
    /// another contact).
    pub release: f64,
    /// Free, followed by a contact: the unit direction of the guarded approach.
    pub approach: Option<Vector3<f64>>,
    /// The approach speed, m/s.
    pub approach_speed: f64,
    /// Largest demonstrated normal force of a contact, N.
    pub peak_force: f64,
    /// The contact's estimated stiffness along the normal, N/m (0 if free).
    pub stiffness: f64,
    /// Where the contact (free: the next one) was demonstrated to begin,
    /// a point of its expected surface, m (free, no contact next: the path's end).
    pub touch: Vector3<f64>,
}

/// The plans of all segments of `program` (validated), with contact
/// thresholds `f_on` and approach speeds clamped to `speed = [min, max]`.
pub fn plan(program: &TaskProgram, f_on: f64, speed: [f64; 2]) -> Vec<SegmentPlan> {
    let segs = &program.segments;
    (0..segs.len())
        .map(|i| {
            let s = &segs[i];
            let next_contact = segs.get(i + 1).filter(|n| n.kind == SegmentKind::Contact);
            match (&s.contact, next_contact) {
                (Some(c), _) => {
                    let (frame, constrained) = constraint_frame(&c.constrained_directions);
                    let next_is_contact = next_contact.is_some();
                    let prof = &c.force_profile;
                    let last_push = (0..prof.t.len()).rev().find(|&j| prof.force[j] >= f_on);
                    let release = match last_push {
                        _ if next_is_contact => s.t_end,
                        Some(j) => prof.t[j],
                        None => s.t_end,
                    };
                    SegmentPlan {
                        frame,
                        constrained,
                        normal: Vector3::from(c.normal),
                        release,
                        approach: None,
                        approach_speed: speed[0],
                        peak_force: prof.force.iter().copied().fold(0.0, f64::max),
                        stiffness: if c.identified { c.stiffness_estimate } else { 0.0 },
                        touch: Vector3::from(c.tangential_path.p[0]),
                    }
                }
                (None, next) => {
                    let normal = next
                        .and_then(|n| n.contact.as_ref())
                        .map(|c| Vector3::from(c.normal))
                        .unwrap_or_else(Vector3::z);
                    let (dir, v) = approach_of(s, &normal);
                    let touch = next
                        .and_then(|n| n.contact.as_ref())
                        .map_or(s.path.p[s.path.p.len() - 1], |c| c.tangential_path.p[0]);
                    SegmentPlan {
                        frame: Matrix3::identity(),
                        constrained: 0,
                        normal,
                        release: s.t_end,
                        approach: next.map(|_| dir),
                        approach_speed: v.clamp(speed[0], speed[1]),
                        peak_force: 0.0,
                        stiffness: 0.0,
                        touch: Vector3::from(touch),
                    }
                }
            }
        })
        .collect()
}

/// The direction and speed of the last 50 ms of a free segment's path; the
/// inward normal `−n` when the demonstration paused or came in sideways.
fn approach_of(s: &Segment, normal: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let (t, p) = (&s.path.t, &s.path.p);
    let last = t.len() - 1;
    let j = (0..last).rev().find(|&j| t[last] - t[j] >= 0.05).unwrap_or(0);
    let d = Vector3::from(p[last]) - Vector3::from(p[j]);
    let dt = t[last] - t[j];
    let inward = -normal;
    if dt <= 0.0 || d.norm() < 1e-4 {
        return (inward, 0.0);
    }
    let dir = d / d.norm();
    if dir.dot(&inward) < 0.5 {
        return (inward, d.dot(&inward).max(0.0) / dt);
    }
    (dir, d.norm() / dt)
}
