//! Mass properties of one rigid link: mass, centre of mass and the 3×3
//! rotational inertia about the centre of mass, all in the link's frame.

use crate::error::{CoreError, Result};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Mass properties of a rigid body in its own (link) frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody {
    /// Mass, kg (finite, > 0).
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in link-frame axes, kg·m²
    /// (symmetric positive semi-definite, principal moments obeying the
    /// triangle inequality `I₁ + I₂ ≥ I₃` as every physical body does).
    pub inertia: Matrix3<f64>,
}

impl RigidBody {
    /// A solid cylinder of `mass`, `length` and `radius` lying along the link's
    /// x axis from the link origin: centre of mass at `(length/2, 0, 0)`,
    /// `Iₓₓ = m r²/2`, `I_yy = I_zz = m (3r² + L²)/12`.
    pub fn cylinder_x(mass: f64, length: f64, radius: f64) -> Self {
        let axial = 0.5 * mass * radius * radius;
        let transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
        RigidBody {
            mass,
            com: Vector3::new(0.5 * length, 0.0, 0.0),
            inertia: Matrix3::from_diagonal(&Vector3::new(axial, transverse, transverse)),
        }
    }

    /// A solid cylinder of `mass`, `height` and `radius` standing on the link
    /// origin along the link's z axis.
    pub fn cylinder_z(mass: f64, height: f64, radius: f64) -> Self {
        let axial = 0.5 * mass * radius * radius;
        let transverse = mass * (3.0 * radius * radius + height * height) / 12.0;
        RigidBody {
            mass,
            com: Vector3::new(0.0, 0.0, 0.5 * height),
            inertia: Matrix3::from_diagonal(&Vector3::new(transverse, transverse, axial)),
        }
    }

    /// A point mass at `at` (a small tool); zero inertia about itself.
    pub fn point(mass: f64, at: Vector3<f64>) -> Self {
        RigidBody {
            mass,
            com: at,
            inertia: Matrix3::zeros(),
        }
    }

    /// The two bodies rigidly joined: masses add, the centre of mass is the
    /// mass-weighted mean, inertias are moved to it by the parallel-axis
    /// theorem `I + m (|d|² 1 − d dᵀ)`.
    pub fn combined(&self, other: &RigidBody) -> RigidBody {
        let mass = self.mass + other.mass;
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |b: &RigidBody| {
            let d = b.com - com;
            b.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        RigidBody {
            mass,
            com,
            inertia: shift(self) + shift(other),
        }
    }

    /// Checks the mass properties; `field` prefixes the error's field name
    /// (`"links[1].body"` gives `"links[1].body.mass"`).
    pub fn validate(&self, field: &str) -> Result<()> {
        if !(self.mass.is_finite() && self.mass > 0.0) {
            let reason = format!("must be finite and > 0 kg, got {}", self.mass);
            return Err(CoreError::data(format!("{field}.mass"), None, reason));
        }
        if !self.com.iter().all(|v| v.is_finite()) {
            let reason = format!("must be finite, got {:?}", self.com.as_slice());
            return Err(CoreError::data(format!("{field}.com"), None, reason));
        }
        let inertia_err = |reason: String| Err(CoreError::data(format!("{field}.inertia"), None, reason));
        let i = &self.inertia;
        if !i.iter().all(|v| v.is_finite()) {
            return inertia_err("must be finite".into());
        }
        let scale = i.abs().max().max(f64::MIN_POSITIVE);
        let tol = 1e-12 * scale;
        if (i - i.transpose()).abs().max() > tol {
            return inertia_err(format!("must be symmetric, got {:?}", i.as_slice()));
        }
        let moments = SymmetricEigen::new(*i).eigenvalues;
        if moments.min() < -tol {
            return inertia_err(format!(
                "must be positive semi-definite, principal moments {:?}",
                moments.as_slice()
            ));
        }
        let (sum, max) = (moments.sum(), moments.max());
        if sum - max < max - tol {
            return inertia_err(format!(
                "principal moments {:?} violate the triangle inequality I1 + I2 >= I3",
                moments.as_slice()
            ));
        }
        Ok(())
    }
}
