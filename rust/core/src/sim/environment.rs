//! What the tool can touch: compliant surfaces with a stiffness (N/m), a
//! damping (N·s/m) and a Coulomb friction coefficient that the contact law
//! ([`contact`](super::contact)) honours. The environment has no rapier
//! colliders: its force is ours, applied at the tool tip.

use crate::error::{CoreError, Result};
use nalgebra::Vector3;

/// One compliant surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// The half-space behind the plane through `point` with unit `normal`
    /// (pointing into free space); the tool penetrates it by
    /// `δ = max(0, −n·(x_tip − point))`.
    Plane {
        /// A point on the plane (base frame, m).
        point: Vector3<f64>,
        /// Unit normal pointing out of the surface, into free space.
        normal: Vector3<f64>,
        /// Normal stiffness, N/m (> 0).
        stiffness: f64,
        /// Normal damping, N·s/m (≥ 0).
        damping: f64,
        /// Coulomb friction coefficient μ (≥ 0), static = kinetic.
        friction: f64,
    },
}

impl Surface {
    /// The default table: the bench plane `z = 0`, 2e4 N/m, 50 N·s/m, μ = 0.3.
    pub fn table() -> Surface {
        Surface::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
            stiffness: 2e4,
            damping: 50.0,
            friction: 0.3,
        }
    }

    /// Checks finiteness, a unit normal (within 1e-9), a positive stiffness
    /// and non-negative damping and friction; `field` names it in errors.
    pub fn validate(&self, field: &str) -> Result<()> {
        let Surface::Plane {
            point,
            normal,
            stiffness,
            damping,
            friction,
        } = self;
        if !point.iter().all(|v| v.is_finite()) {
            return Err(CoreError::data(format!("{field}.point"), None, "must be finite"));
        }
        let norm = normal.norm();
        if !norm.is_finite() || (norm - 1.0).abs() > 1e-9 {
            return Err(CoreError::data(
                format!("{field}.normal"),
                None,
                format!("must be a unit vector, got norm {norm}"),
            ));
        }
        let checks = [
            ("stiffness", *stiffness, *stiffness > 0.0, "must be finite and > 0 N/m"),
            ("damping", *damping, *damping >= 0.0, "must be finite and ≥ 0 N·s/m"),
            ("friction", *friction, *friction >= 0.0, "must be finite and ≥ 0"),
        ];
        for (name, value, ok, reason) in checks {
            if !value.is_finite() || !ok {
                return Err(CoreError::data(
                    format!("{field}.{name}"),
                    None,
                    format!("{reason}, got {value}"),
                ));
            }
        }
        Ok(())
    }
}

/// The surfaces the tool can touch (none: free space).
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    /// The surfaces; their forces add up.
    pub surfaces: Vec<Surface>,
}

impl Default for Environment {
    /// The default table ([`Surface::table`]).
    fn default() -> Self {
        Environment {
            surfaces: vec![Surface::table()],
        }
    }
}

impl Environment {
    /// Free space: no surfaces.
    pub fn free_space() -> Environment {
        Environment { surfaces: Vec::new() }
    }

    /// Checks every surface (`surfaces[i]` in errors).
    pub fn validate(&self) -> Result<()> {
        for (i, s) in self.surfaces.iter().enumerate() {
            s.validate(&format!("surfaces[{i}]"))?;
        }
        Ok(())
    }
}
