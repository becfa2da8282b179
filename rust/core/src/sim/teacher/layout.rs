//! Where the person works, worked out from the scene's geometry (so a moved
//! or tilted surface given by the user is still found): the start of the
//! wipe on the pressed surfaces, the wiping direction tangent to all of
//! them, and the combined normal the tool approaches and leaves along.

use super::scenario::Scenario;
use crate::error::{CoreError, Result};
use crate::model::{presets::SHOULDER_HEIGHT, ArmModel, JointVector};
use crate::sim::Surface;
use nalgebra::{Matrix3, Vector3};

/// Reach of the tip from the shoulder that the person keeps to, m
/// (the arm's full reach is 0.75 m; its elbow folds below 0.1 m).
const REACH: (f64, f64) = (0.15, 0.71);

/// The geometry of one demonstration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Layout {
    /// The resting posture and its tip.
    pub rest_q: JointVector,
    pub rest: Vector3<f64>,
    /// The start of the wipe, on every pressed surface.
    pub start: Vector3<f64>,
    /// Unit wiping direction, tangent to every pressed surface.
    pub wipe: Vector3<f64>,
    /// Pressed surfaces' unit normals (`count` of them) and an orthonormal
    /// basis of their span.
    pub normals: [Vector3<f64>; 2],
    pub basis: [Vector3<f64>; 2],
    pub count: usize,
    /// Unit combined normal `Σ nₛ / |Σ nₛ|`, along which the tool approaches.
    pub approach: Vector3<f64>,
    /// The pressed surface when it is curved (the wipe follows its geodesic
    /// and the push its normal under the tool); `None` for planes.
    pub curved: Option<Surface>,
}

/// Gram–Schmidt of `vectors` (unit results; fails on a dependent one).
fn orthonormal(vectors: &[Vector3<f64>]) -> Option<Vec<Vector3<f64>>> {
    let mut out: Vec<Vector3<f64>> = Vec::with_capacity(vectors.len());
    for v in vectors {
        let mut r = *v;
        for b in &out {
            r -= b * b.dot(&r);
        }
        let norm = r.norm();
        if norm < 0.2 {
            return None;
        }
        out.push(r / norm);
    }
    Some(out)
}

impl Layout {
    /// The layout of `scenario` against `surfaces` for `arm`.
    pub(crate) fn new(scenario: Scenario, arm: &ArmModel, surfaces: &[Surface]) -> Result<Layout> {
        let count = scenario.pressed_surfaces();
        if surfaces.len() < count {
            return Err(CoreError::data(
                "surfaces",
                None,
                format!(
                    "the {} scenario presses into {count} surface(s), got {}",
                    scenario.name(),
                    surfaces.len()
                ),
            ));
        }
        // Constraints on the start: on each pressed plane, and in the arm's plane.
        // A curved surface stands in for its tangent plane at the point
        // closest to the work point.
        let w = scenario.work_point();
        let tangent_plane = |s: &Surface| match s {
            Surface::Plane { point, normal, .. } => (*point, *normal),
            _ => (s.project(&w), s.normal_at(&w)),
        };
        let mut planes: Vec<(Vector3<f64>, Vector3<f64>)> = surfaces[..count].iter().map(tangent_plane).collect();
        if scenario.planar() {
            planes.push((Vector3::zeros(), Vector3::y()));
        }
        let normals_all: Vec<Vector3<f64>> = planes.iter().map(|p| p.1).collect();
        let field = if count == 1 {
            "surfaces[0].normal"
        } else {
            "surfaces[1].normal"
        };
        let independent = orthonormal(&normals_all).ok_or_else(|| {
            CoreError::data(
                field,
                None,
                "the pressed surfaces (and the planar arm's X–Z plane) must not be parallel",
            )
        })?;
        // Nearest point to the work point on the intersection of the planes:
        // x = w + Σ λⱼ nⱼ with G λ = (nⱼ·(pⱼ − w)), G the Gram matrix.
        let m = planes.len();
        let mut gram = Matrix3::identity();
        let mut rhs = Vector3::zeros();
        for (i, (pi, ni)) in planes.iter().enumerate() {
            rhs[i] = ni.dot(&(pi - w));
            for (j, (_, nj)) in planes.iter().enumerate() {
                gram[(i, j)] = ni.dot(nj);
            }
        }
        let lambda = gram.try_inverse().map(|g| g * rhs).unwrap_or_default();
        let start = w + (0..m).fold(Vector3::zeros(), |acc, i| acc + planes[i].1 * lambda[i]);
        // The wiping direction: the hint with every constraint normal removed.
        let mut wipe = scenario.wipe_hint();
        for b in &independent {
            wipe -= b * b.dot(&wipe);
        }
        if wipe.norm() < 0.2 {
            wipe = Vector3::y().cross(&independent[0]);
            for b in &independent {
                wipe -= b * b.dot(&wipe);
            }
        }
        let wipe = wipe.normalize();
        let mut normals = [Vector3::zeros(); 2];
        let mut basis = [Vector3::zeros(); 2];
        for s in 0..count {
            normals[s] = planes[s].1;
            basis[s] = independent[s];
        }
        let sum: Vector3<f64> = normals.iter().sum();
        let approach = sum.normalize();
        let rest_q = scenario.rest_q();
        let rest = arm.tip_position(&rest_q);
        let curved = surfaces[..count].iter().copied().find(Surface::curved);
        if let Some(s) = curved {
            let off = s.distance_normal(&start).0;
            if count > 1 || off.abs() > 1e-9 {
                return Err(CoreError::data(
                    "surfaces[0]",
                    None,
                    format!(
                        "the {} scenario cannot wipe this curved surface ({off:.3} m off its start): \
                         one curved surface, symmetric about the planar arm's X–Z plane",
                        scenario.name()
                    ),
                ));
            }
        }
        Ok(Layout {
            rest_q,
            rest,
            start,
            wipe,
            normals,
            basis,
            count,
            approach,
            curved,
        })
    }

    /// Where the wipe is after the arc length `s` along the surface.
    pub(crate) fn along(&self, s: f64) -> Vector3<f64> {
        match &self.curved {
            Some(c) => c.walk(&self.start, &self.wipe, s),
            None => self.start + self.wipe * s,
        }
    }

    /// The wipe's unit tangent after the arc length `s` (a central
    /// difference of the exact geodesic on a curved surface).
    pub(crate) fn tangent(&self, s: f64) -> Vector3<f64> {
        const H: f64 = 1e-6;
        match &self.curved {
            Some(_) => ((self.along(s + H) - self.along(s - H)) / (2.0 * H)).normalize(),
            None => self.wipe,
        }
    }

    /// The direction the tool leaves the surface along after the arc length `s`.
    pub(crate) fn leave(&self, s: f64) -> Vector3<f64> {
        match &self.curved {
            Some(c) => c.normal_at(&self.along(s)),
            None => self.approach,
        }
    }

    /// The pressed surfaces' normals under the tool at `tip` and the tip's
    /// heights above them, m (planes: the layout's normals and `n·(tip − start)`).
    pub(crate) fn pressed_at(&self, tip: &Vector3<f64>) -> ([Vector3<f64>; 2], [f64; 2]) {
        let mut gaps = [0.0; 2];
        if let Some(c) = &self.curved {
            let (d, n) = c.distance_normal(tip);
            return ([n, Vector3::zeros()], [d, 0.0]);
        }
        for (g, n) in gaps.iter_mut().zip(&self.normals[..self.count]) {
            *g = n.dot(&(tip - self.start));
        }
        (self.normals, gaps)
    }

    /// Checks that `point` is within the arm's comfortable reach.
    pub(crate) fn check_reach(&self, point: &Vector3<f64>, what: &str) -> Result<()> {
        let r = (point - Vector3::new(0.0, 0.0, SHOULDER_HEIGHT)).norm();
        if (REACH.0..=REACH.1).contains(&r) {
            return Ok(());
        }
        Err(CoreError::data(
            "surfaces",
            None,
            format!(
                "the {what} at ({:.3}, {:.3}, {:.3}) m is {r:.3} m from the shoulder, outside the arm's reach \
                 ({} – {} m): move the surface",
                point.x, point.y, point.z, REACH.0, REACH.1
            ),
        ))
    }
}
