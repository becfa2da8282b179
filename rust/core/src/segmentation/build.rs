//! Building the program's segments from the analysis: free and contact
//! segments, their exit conditions, and the refinement of a boundary
//! between two contact segments (a change of the constrained set).

use super::constraint::PartConstraint;
use super::normal_path::{normal_path, NormalPathSettings, SensorNoise};
use super::path::{decimate_force, decimate_path, tangential};
use super::vec::dot;
use super::windows::Constraint;
use crate::program::{ContactData, ExitCondition, Segment, SegmentKind};

/// What the boundary refinement needs of the recording.
pub struct RefineCtx<'a> {
    /// Positions, m.
    pub p: &'a [[f64; 3]],
    /// Forces with the free-space force removed, N.
    pub f: &'a [[f64; 3]],
    /// Estimation window, samples.
    pub window: usize,
}

/// The index of the direction of `of` least inside the span of `within`.
fn newest(of: &[[f64; 3]], within: &[[f64; 3]]) -> usize {
    let inside = |d: &[f64; 3]| within.iter().map(|e| dot(d, e).powi(2)).sum::<f64>();
    (0..of.len())
        .min_by(|&x, &y| inside(&of[x]).total_cmp(&inside(&of[y])))
        .unwrap_or(0)
}

/// The first sample of the second segment, refined where a surface is
/// added (more constrained directions after the boundary) or left. The
/// force along the surface's normal is no guide here — sliding towards a
/// wall drags friction along its normal before the wall is touched — but
/// the position is: from the segment that has the surface, its location
/// along the normal `n` is `median(p·n + F/k)` (F the force pushed along
/// −n, k its stiffness), and the contact begins (ends) where the
/// penetration `location − p·n` turns positive (non-positive). The estimate
/// `guess` (half-way between the runs of windows) is searched around by
/// one window, within `lo..=hi`.
pub fn refine_internal(
    r: &RefineCtx,
    (c0, w0): (&Constraint, &[usize]),
    (c1, w1): (&Constraint, &[usize]),
    guess: usize,
    lo: usize,
    hi: usize,
) -> usize {
    let (d0, d1) = (&c0.directions, &c1.directions);
    if d0.len() == d1.len() {
        return guess;
    }
    let adding = d1.len() > d0.len();
    let (con, keep, windows) = if adding { (c1, d0, w1) } else { (c0, d1, w0) };
    let j = newest(&con.directions, keep);
    let (mut n, k) = (con.directions[j], con.stiffness[j]);
    if k <= 0.0 {
        return guess;
    }
    let push = |i: usize, n: &[f64; 3]| -dot(&r.f[i], n);
    let mut pushes: Vec<f64> = windows.iter().map(|&i| push(i, &n)).collect();
    if super::detection::quantile(&mut pushes, 0.5) < 0.0 {
        n = n.map(|x| -x);
    }
    let along = |i: usize| dot(&r.p[i], &n);
    let mut loc: Vec<f64> = windows.iter().map(|&i| along(i) + push(i, &n) / k).collect();
    let location = super::detection::quantile(&mut loc, 0.5);
    let depth = |i: usize| location - along(i);
    let mut depths: Vec<f64> = windows.iter().map(|&i| depth(i)).collect();
    let half = 0.5 * super::detection::quantile(&mut depths, 0.5);
    if !(half.is_finite() && half > 0.0) {
        return guess;
    }
    let (s_lo, s_hi) = (guess.saturating_sub(r.window).max(lo), (guess + r.window).min(hi));
    if adding {
        let Some(mut i) = (s_lo..=s_hi).find(|&i| depth(i) > half) else {
            return guess;
        };
        while i > lo && depth(i - 1) > 0.0 {
            i -= 1;
        }
        i
    } else {
        let Some(mut i) = (s_lo..=s_hi).rev().find(|&i| depth(i) > half) else {
            return guess;
        };
        while i < hi && depth(i + 1) > 0.0 {
            i += 1;
        }
        (i + 1).min(hi)
    }
}

/// A free segment over samples `a..=b`.
pub fn free_segment(t: &[f64], p: &[[f64; 3]], a: usize, b: usize, step: usize) -> Segment {
    Segment {
        kind: SegmentKind::Free,
        t_start: t[a],
        t_end: t[b],
        path: decimate_path(t, p, a, b, step),
        exit: ExitCondition::PathEnd,
        contact: None,
    }
}

/// A contact segment over samples `a..=b` with its constraint; `f` the
/// force with the free-space force removed.
pub fn contact_segment(
    t: &[f64],
    p: &[[f64; 3]],
    f: &[[f64; 3]],
    (a, b): (usize, usize),
    con: &PartConstraint,
    step: usize,
    (curved_settings, noise): (&NormalPathSettings, SensorNoise),
) -> Segment {
    let len = (b - a + 1) as f64;
    let mean_f: [f64; 3] = std::array::from_fn(|j| f[a..=b].iter().map(|x| x[j]).sum::<f64>() / len);
    let centre: [f64; 3] = std::array::from_fn(|j| p[a..=b].iter().map(|x| x[j]).sum::<f64>() / len);
    let mut dirs = con.directions.clone();
    // Out of the surface: against the mean contact force.
    for d in dirs.iter_mut() {
        if dot(d, &mean_f) > 0.0 {
            *d = d.map(|x| -x);
        }
        let nd = dot(d, d).sqrt();
        *d = d.map(|x| x / nd);
    }
    let normal = dirs[0];
    // A single surface whose normal turns along the path (a curved part).
    let curved = (dirs.len() == 1)
        .then(|| normal_path(t, p, f, (a, b), &normal, step, (curved_settings, noise)))
        .flatten();
    // On a curved part the contact's stiffness is the still tool's (see
    // `CurvedContact`), when it was told.
    let (mut stiffness, mut stiffness_interval) = (con.stiffness.clone(), con.stiffness_interval);
    if let Some((k, ci)) = curved.as_ref().and_then(|c| c.stiffness) {
        stiffness[0] = k;
        stiffness_interval = Some(ci);
    }
    let normal_path = curved.map(|c| c.path);
    // The force pushed into each surface (along minus its direction).
    let series: Vec<Vec<f64>> = dirs.iter().map(|d| f.iter().map(|x| -dot(x, d)).collect()).collect();
    let path = decimate_path(t, p, a, b, step);
    let tangential_path = tangential(&path, &dirs, &centre);
    Segment {
        kind: SegmentKind::Contact,
        t_start: t[a],
        t_end: t[b],
        exit: ExitCondition::PathEnd,
        contact: Some(ContactData {
            normal,
            stiffness_estimate: stiffness[0],
            direction_stiffness: stiffness,
            constrained_directions: dirs,
            identified: con.identified,
            unidentified_reason: con.reason.clone(),
            normal_std_err_deg: Some(con.normal_se_deg.clamp(0.0, 90.0)),
            stiffness_interval,
            force_profile: decimate_force(t, &series, a, b, step),
            tangential_path,
            normal_path,
        }),
        path,
    }
}

/// Exit conditions: into a contact, a guarded move (force above `f_on`
/// against the next normal, or along a newly constrained direction); out of
/// a contact into free space, force below `f_off` for `dwell`; otherwise the
/// path's end.
pub fn set_exits(segments: &mut [Segment], f_on: f64, f_off: f64, dwell: f64) {
    for i in 0..segments.len().saturating_sub(1) {
        let (cur, next) = (&segments[i], &segments[i + 1]);
        segments[i].exit = match (&cur.contact, &next.contact) {
            (None, Some(nc)) => ExitCondition::ForceAbove {
                threshold: f_on,
                direction: nc.normal.map(|x| -x),
            },
            (Some(_), None) => ExitCondition::ForceBelow {
                threshold: f_off,
                dwell,
            },
            (Some(cc), Some(nc)) if nc.constrained_directions.len() > cc.constrained_directions.len() => {
                // The new direction: the one least in the span of the current ones.
                let new = nc
                    .constrained_directions
                    .iter()
                    .min_by(|x, y| {
                        let proj =
                            |d: &[f64; 3]| cc.constrained_directions.iter().map(|e| dot(d, e).powi(2)).sum::<f64>();
                        proj(x).total_cmp(&proj(y))
                    })
                    .copied()
                    .unwrap_or(nc.normal);
                ExitCondition::ForceAbove {
                    threshold: f_on,
                    direction: new.map(|x| -x),
                }
            }
            _ => ExitCondition::PathEnd,
        };
    }
}
