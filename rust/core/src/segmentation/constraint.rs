//! The constraint a contact part states in the program: directions,
//! stiffness with its confidence interval, the normal's standard error, and
//! whether the data identify it — with the reason when they do not.
//!
//! Two estimates meet here. The stiffness fit ([`pooled`](super::pooled),
//! the poster's method made friction-aware) counts the constrained
//! directions and finds an edge's two normals. The surface fit
//! ([`surface`](super::surface): the sliding path and the friction-free
//! push) gives a single surface's normal on real recordings, where the
//! stiffness of a compliant tool with stroke-reversing friction does not.
//! The kinematics bound the count: a path that spans a plane leaves room
//! for one constrained direction only, a sliding one for two at most.
//!
//! A normal is *identified* when the data pin it within
//! `normal_tolerance_deg` at `significance_sigmas` standard errors:
//! - a sliding path that spans a plane pins it by itself;
//! - a straight stroke leaves its tilt about the stroke to the force; the
//!   friction-free push gives it, and the stiffness must confirm it
//!   (within the tolerance, or its own uncertainty) — real strokes carry
//!   sideways forces the velocity does not explain;
//! - a press is pinned by the stiffness's response to the push
//!   ([`pooled`](super::pooled)).
//!
//! Otherwise the normal is the best physically justified fallback — the
//! push with the friction along the sliding velocity removed, across the
//! stroke — and `identified: false` with a short reason.

use super::pooled::{FitErrors, Pooled};
use super::settings::AnalysisSettings;
use super::surface::SurfaceFit;
use super::vec::{angle_deg, dot, unit};
use super::windows::Constraint;

/// What the program says of one contact part's constraint.
#[derive(Clone, Debug, PartialEq)]
pub struct PartConstraint {
    /// Constrained directions, the normal first, unit (sign set later
    /// against the mean force).
    pub directions: Vec<[f64; 3]>,
    /// Stiffness along each, N/m.
    pub stiffness: Vec<f64>,
    /// 95 % confidence interval of the stiffness along the normal, N/m
    /// (`None` without a stiffness fit).
    pub stiffness_interval: Option<[f64; 2]>,
    /// Standard error of the normal's tilt, degrees.
    pub normal_se_deg: f64,
    /// The data identify the constraint (module docs).
    pub identified: bool,
    /// Why not, when not.
    pub reason: Option<String>,
    /// The count of directions is settled (see [`Pooled::conclusive`]).
    pub conclusive: bool,
    /// The surface fit of the part, if it had one.
    pub surface: Option<SurfaceFit>,
    /// The stiffness fit's error model, if it had one.
    pub errors: Option<FitErrors>,
}

/// Largest principal angle between the spans of two direction sets, degrees.
pub fn span_angle_deg(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    a.iter()
        .map(|d| {
            let inside = b.iter().map(|e| dot(d, e).powi(2)).sum::<f64>().sqrt().min(1.0);
            inside.acos().to_degrees()
        })
        .fold(0.0, f64::max)
}

/// The 95 % interval `k ± 1.96 se`, clipped at 0 (`None` if `se` is not finite).
pub fn interval(k: f64, se: f64) -> Option<[f64; 2]> {
    let half = 1.96 * se;
    (half.is_finite() && k.is_finite()).then(|| [(k - half).max(0.0), (k + half).max(0.0)])
}

/// The constraint of a part from its stiffness fit (`pooled`), its surface
/// fit (`surface`) and, without either, the windows' aggregate (module docs).
pub fn decide(
    pooled: Option<&Pooled>,
    surface: Option<&SurfaceFit>,
    aggregate: Option<Constraint>,
    windows_identified: bool,
    s: &AnalysisSettings,
) -> PartConstraint {
    let tol = s.normal_tolerance_deg;
    let sig = s.significance_sigmas;
    let count = pooled.map_or(1, |p| p.constraint.directions.len());
    let plane = surface.is_some_and(|f| f.sliding && f.pinned);
    // A part that slides has a free direction: three constrained ones (a
    // corner, whose span has no tilt to test) are a fit of held samples.
    let corner_ruled_out = count >= 3 && surface.is_some_and(|f| f.sliding);
    // An edge or a corner: the stiffness fit's directions, when they are
    // identified and pinned (a plane of sliding leaves room for one
    // constrained direction only; an unpinned second direction is friction
    // or a compliant tool's cross-coupling, not a second surface).
    let edge_se = |p: &Pooled| {
        let (e, dirs) = (&p.errors, &p.constraint.directions);
        dirs.iter()
            .map(|d| e.span_tilt_se(d, dirs))
            .fold(0.0, f64::max)
            .to_degrees()
    };
    if let Some(p) =
        pooled.filter(|p| count >= 2 && !plane && !corner_ruled_out && p.identified && sig * edge_se(p) <= tol)
    {
        let e = &p.errors;
        let se = edge_se(p);
        let n = p.constraint.directions[0];
        return PartConstraint {
            directions: p.constraint.directions.clone(),
            stiffness: p.constraint.stiffness.clone(),
            stiffness_interval: interval(p.constraint.stiffness[0], e.stiffness_se(&n)),
            normal_se_deg: se,
            identified: true,
            reason: None,
            conclusive: p.conclusive,
            surface: surface.cloned(),
            errors: pooled.map(|p| p.errors.clone()),
        };
    }
    let stiff_of = |n: &[f64; 3]| -> (Option<[f64; 2]>, f64) {
        match pooled {
            Some(p) => {
                let k = p.errors.stiffness(n).max(0.0);
                (interval(k, p.errors.stiffness_se(n)), k)
            }
            None => (None, 0.0),
        }
    };
    let conclusive = pooled.is_none_or(|p| p.conclusive) || plane;
    if let Some(f) = surface.filter(|f| f.sliding) {
        let n = f.normal;
        let (ci, k) = stiff_of(&n);
        let (identified, se, reason) = if f.pinned {
            let ok = sig * f.normal_se_deg <= tol;
            let why = "the sliding path's plane is too short or too curved to pin the normal";
            (ok, f.normal_se_deg, (!ok).then(|| why.to_string()))
        } else {
            // A straight stroke: the stiffness must confirm the force's tilt.
            let confirm = pooled
                .filter(|p| p.identified && p.constraint.directions.len() == 1)
                .map(|p| {
                    let d = unit(&p.constraint.directions[0]);
                    let a = angle_deg(&d, &n).min(angle_deg(&d.map(|x| -x), &n));
                    (a, p.errors.tilt_se(&d).to_degrees())
                });
            match confirm {
                Some((a, k_se)) if a <= tol && sig * k_se <= tol => (true, f.normal_se_deg.max(k_se), None),
                _ => (
                    false,
                    f.normal_se_deg.max(f.friction.atan().to_degrees()),
                    Some("sliding along one direction only: the tilt about it rests on the push alone".to_string()),
                ),
            }
        };
        return PartConstraint {
            directions: vec![n],
            stiffness: vec![k],
            stiffness_interval: ci,
            normal_se_deg: se,
            identified,
            reason,
            conclusive,
            surface: surface.cloned(),
            errors: pooled.map(|p| p.errors.clone()),
        };
    }
    // A press (no sliding): the stiffness fit's first direction.
    if let Some(p) = pooled {
        let n = p.constraint.directions[0];
        let (ci, k) = stiff_of(&n);
        let ok = p.identified && count == 1;
        return PartConstraint {
            directions: vec![n],
            stiffness: vec![k],
            stiffness_interval: ci,
            normal_se_deg: p.errors.tilt_se(&n).to_degrees(),
            identified: ok,
            reason: (!ok).then(|| "a press whose motion does not pin the normal: the push direction".to_string()),
            conclusive,
            surface: surface.cloned(),
            errors: pooled.map(|p| p.errors.clone()),
        };
    }
    // Too short for a fit: the windows' aggregate, or the push direction.
    match (aggregate, surface) {
        (Some(c), _) => PartConstraint {
            normal_se_deg: 90.0,
            stiffness_interval: None,
            directions: c.directions,
            stiffness: c.stiffness,
            identified: windows_identified,
            reason: (!windows_identified).then(|| "too short a contact for a fit: the windows' estimate".to_string()),
            conclusive: false,
            surface: None,
            errors: None,
        },
        (None, Some(f)) => PartConstraint {
            directions: vec![f.push],
            stiffness: vec![0.0],
            stiffness_interval: None,
            normal_se_deg: 90.0,
            identified: false,
            reason: Some("no stiffness could be fitted: the push direction".into()),
            conclusive: false,
            surface: None,
            errors: None,
        },
        (None, None) => PartConstraint {
            directions: vec![[0.0, 0.0, 1.0]],
            stiffness: vec![0.0],
            stiffness_interval: None,
            normal_se_deg: 90.0,
            identified: false,
            reason: Some("no usable samples: the normal is unknown".into()),
            conclusive: false,
            surface: None,
            errors: None,
        },
    }
}

/// Whether two neighbouring parts of one contact touch the same surfaces:
/// the set changes only where both counts are settled and differ, or where
/// both normals are identified and turn by more than `new_surface_deg`
/// *and* by more than `significance_sigmas` combined standard errors (a
/// curved part turns, but slowly).
pub fn same_surface(a: &PartConstraint, b: &PartConstraint, s: &AnalysisSettings) -> bool {
    if a.directions.len() != b.directions.len() {
        return !(a.conclusive && b.conclusive);
    }
    if !(a.identified && b.identified) {
        return true;
    }
    let angle = span_angle_deg(&a.directions, &b.directions);
    let se = a.normal_se_deg.hypot(b.normal_se_deg);
    !(angle > s.new_surface_deg && angle > s.significance_sigmas * se)
}
