//! The exact geometry of each [`Surface`] shape: the signed distance of a
//! point from it and the unit normal there (into free space), the closest
//! point on it, and a geodesic walk along it (how the simulated teacher
//! wipes across a curved part). Everything is analytic: a plane's distance
//! is `n·(x − p)`; a sphere's `±(|x − c| − R)`; a cylinder's the same with
//! the distance from the axis `|(x − c) − a (a·(x − c))|`, `+` outside and
//! `−` inside (a bowl, a pipe's inner wall).

use super::environment::{Side, Surface};
use nalgebra::{Rotation3, Unit, Vector3};

/// A surface's contact parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactParams {
    /// Normal stiffness, N/m.
    pub stiffness: f64,
    /// Normal damping, N·s/m.
    pub damping: f64,
    /// Coulomb friction coefficient μ.
    pub friction: f64,
}

/// The radial unit vector of `r` (the base z axis at the degenerate centre).
fn radial(r: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let len = r.norm();
    if len > 0.0 {
        (len, r / len)
    } else {
        (0.0, Vector3::z())
    }
}

impl Surface {
    /// Its stiffness, damping and friction.
    pub fn contact(&self) -> ContactParams {
        let (Surface::Plane {
            stiffness,
            damping,
            friction,
            ..
        }
        | Surface::Sphere {
            stiffness,
            damping,
            friction,
            ..
        }
        | Surface::Cylinder {
            stiffness,
            damping,
            friction,
            ..
        }) = *self;
        ContactParams {
            stiffness,
            damping,
            friction,
        }
    }

    /// Whether the normal turns along the surface (a sphere or a cylinder).
    pub fn curved(&self) -> bool {
        !matches!(self, Surface::Plane { .. })
    }

    /// The signed distance of `x` from the surface, m (> 0 in free space,
    /// < 0 inside the solid: minus the penetration), and the unit normal
    /// into free space at the closest point.
    pub fn distance_normal(&self, x: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let (r, radius, side) = match self {
            Surface::Plane { point, normal, .. } => return (normal.dot(&(x - point)), *normal),
            Surface::Sphere {
                center, radius, side, ..
            } => (x - center, *radius, *side),
            Surface::Cylinder {
                center,
                axis,
                radius,
                side,
                ..
            } => {
                let r = x - center;
                (r - axis * axis.dot(&r), *radius, *side)
            }
        };
        let (len, u) = radial(&r);
        match side {
            Side::Outside => (len - radius, u),
            Side::Inside => (radius - len, -u),
        }
    }

    /// The unit normal into free space at the point of the surface closest to `x`.
    pub fn normal_at(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.distance_normal(x).1
    }

    /// The point of the surface closest to `x`.
    pub fn project(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let (d, n) = self.distance_normal(x);
        x - n * d
    }

    /// The point reached from `start` (on the surface) by walking the arc
    /// length `s` along the geodesic that leaves it in the tangent direction
    /// `dir` (unit, tangent at `start`): a straight line on a plane, a great
    /// circle on a sphere, a helix on a cylinder (its axial part straight,
    /// its circumferential part turning by `s_c/R` about the axis).
    pub fn walk(&self, start: &Vector3<f64>, dir: &Vector3<f64>, s: f64) -> Vector3<f64> {
        match self {
            Surface::Plane { .. } => start + dir * s,
            Surface::Sphere { center, radius, .. } => {
                let n = (start - center).normalize();
                match Unit::try_new(n.cross(dir), 1e-12) {
                    Some(about) => center + Rotation3::from_axis_angle(&about, s / radius) * (start - center),
                    None => *start,
                }
            }
            Surface::Cylinder {
                center, axis, radius, ..
            } => {
                let along = axis.dot(dir);
                let r = start - center;
                let foot = center + axis * axis.dot(&r);
                let radial = r - axis * axis.dot(&r);
                let around = (dir - axis * along).norm();
                let turn = radial.normalize().cross(&(dir - axis * along)).dot(axis).signum();
                let unit_axis = Unit::new_unchecked(*axis);
                let rot = Rotation3::from_axis_angle(&unit_axis, turn * around * s / radius);
                foot + axis * (along * s) + rot * radial
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::environment::{TABLE_DAMPING, TABLE_FRICTION, TABLE_STIFFNESS};

    fn cylinder(side: Side) -> Surface {
        Surface::Cylinder {
            center: Vector3::new(0.4, 0.0, -0.15),
            axis: Vector3::y(),
            radius: 0.15,
            side,
            stiffness: TABLE_STIFFNESS,
            damping: TABLE_DAMPING,
            friction: TABLE_FRICTION,
        }
    }

    #[test]
    fn distances_and_normals_are_the_analytic_ones() {
        let c = cylinder(Side::Outside);
        // 2 mm into the top of the rod, 0.3 m along its axis: radial normal +z.
        let (d, n) = c.distance_normal(&Vector3::new(0.4, 0.3, -0.002));
        assert!((d + 0.002).abs() < 1e-15 && (n - Vector3::z()).norm() < 1e-15);
        // 30° round the rod: the normal is (sin 30°, 0, cos 30°).
        let (s, co) = 30f64.to_radians().sin_cos();
        let x = Vector3::new(0.4 + 0.16 * s, -1.0, -0.15 + 0.16 * co);
        let (d, n) = c.distance_normal(&x);
        assert!((d - 0.01).abs() < 1e-14 && (n - Vector3::new(s, 0.0, co)).norm() < 1e-14);
        // Inside the pipe the same point is 1 cm into the wall, normal towards the axis.
        let (d, n) = cylinder(Side::Inside).distance_normal(&x);
        assert!((d + 0.01).abs() < 1e-14 && (n + Vector3::new(s, 0.0, co)).norm() < 1e-14);
        let bowl = Surface::Sphere {
            center: Vector3::new(0.4, 0.0, 0.2),
            radius: 0.2,
            side: Side::Inside,
            stiffness: 1.0,
            damping: 0.0,
            friction: 0.0,
        };
        let (d, n) = bowl.distance_normal(&Vector3::new(0.4, 0.0, -0.001));
        assert!((d + 0.001).abs() < 1e-15 && (n - Vector3::z()).norm() < 1e-15);
        assert!((bowl.project(&Vector3::new(0.5, 0.0, 0.2)) - Vector3::new(0.6, 0.0, 0.2)).norm() < 1e-15);
    }

    #[test]
    fn walks_stay_on_the_surface_at_the_arc_length() {
        let c = cylinder(Side::Outside);
        let start = Vector3::new(0.4, 0.0, 0.0);
        // Along +x over the top: the angle turned is s/R.
        let end = c.walk(&start, &Vector3::x(), 0.1);
        let angle: f64 = 0.1 / 0.15;
        let want = Vector3::new(0.4 + 0.15 * angle.sin(), 0.0, -0.15 + 0.15 * angle.cos());
        assert!((end - want).norm() < 1e-14, "{end} vs {want}");
        // A helix: 45° to the axis, the axial and circumferential parts s/√2 each.
        let dir = Vector3::new(1.0, 1.0, 0.0).normalize();
        let end = c.walk(&start, &dir, 0.2);
        let (d, _) = c.distance_normal(&end);
        assert!(d.abs() < 1e-14 && (end.y - 0.2 / 2f64.sqrt()).abs() < 1e-14);
        let ball = Surface::Sphere {
            center: Vector3::zeros(),
            radius: 0.5,
            side: Side::Outside,
            stiffness: 1.0,
            damping: 0.0,
            friction: 0.0,
        };
        let end = ball.walk(
            &Vector3::new(0.0, 0.0, 0.5),
            &Vector3::x(),
            0.5 * std::f64::consts::FRAC_PI_2,
        );
        assert!((end - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-14);
    }
}
