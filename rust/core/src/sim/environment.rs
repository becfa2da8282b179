//! What the tool can touch: compliant surfaces with a stiffness (N/m), a
//! damping (N·s/m) and a Coulomb friction coefficient that the contact law
//! ([`contact_law`](super::contact_law)) honours. The environment has no rapier
//! colliders: its force is ours, applied at the tool tip.
//!
//! These types are also the environment file format (DESIGN.md:
//! `{"surfaces": [{"shape": "plane", "point", "normal", "stiffness",
//! "damping", "friction"}]}`, unknown fields refused): serde reads and writes
//! them, the JSON Schema is generated from them
//! ([`environment_format`](super::environment_format)). A new shape is one
//! new variant of [`Surface`] (with its fields' docs and serde attributes).
//!
//! The default table's contact parameters are defined here, once
//! ([`TABLE_STIFFNESS`], [`TABLE_DAMPING`], [`TABLE_FRICTION`]).

use crate::error::{CoreError, Result};
use nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The default table's normal stiffness, N/m (a stiff bench top under a
/// wiping pad).
pub const TABLE_STIFFNESS: f64 = 2e4;
/// The default table's normal damping, N·s/m.
pub const TABLE_DAMPING: f64 = 50.0;
/// The default table's Coulomb friction coefficient μ.
pub const TABLE_FRICTION: f64 = 0.3;

fn table_stiffness() -> f64 {
    TABLE_STIFFNESS
}
fn table_damping() -> f64 {
    TABLE_DAMPING
}
fn table_friction() -> f64 {
    TABLE_FRICTION
}

/// One compliant surface (`"shape"` says which).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "shape", rename_all = "lowercase", deny_unknown_fields)]
pub enum Surface {
    /// The half-space behind the plane through `point` with unit `normal`
    /// (pointing into free space); the tool penetrates it by
    /// `δ = max(0, −n·(x_tip − point))`.
    Plane {
        /// A point on the plane, m, base frame (the program's frame in a
        /// replay environment).
        #[serde(with = "crate::format::vec3")]
        #[schemars(with = "[f64; 3]")]
        point: Vector3<f64>,
        /// Unit normal pointing out of the surface, into free space (a file's
        /// normal within 1e-6 of unit length is normalised on reading).
        #[serde(with = "crate::format::vec3")]
        #[schemars(with = "[f64; 3]")]
        normal: Vector3<f64>,
        /// Normal stiffness, N/m (> 0; default [`TABLE_STIFFNESS`]).
        #[serde(default = "table_stiffness")]
        #[schemars(extend("exclusiveMinimum" = 0.0))]
        stiffness: f64,
        /// Normal damping, N·s/m (≥ 0; default [`TABLE_DAMPING`]).
        #[serde(default = "table_damping")]
        #[schemars(range(min = 0.0))]
        damping: f64,
        /// Coulomb friction coefficient μ (≥ 0; default [`TABLE_FRICTION`]),
        /// static = kinetic.
        #[serde(default = "table_friction")]
        #[schemars(range(min = 0.0))]
        friction: f64,
    },
}

impl Surface {
    /// The default table: the bench plane `z = 0` with [`TABLE_STIFFNESS`],
    /// [`TABLE_DAMPING`] and [`TABLE_FRICTION`].
    pub fn table() -> Surface {
        Surface::Plane {
            point: Vector3::zeros(),
            normal: Vector3::z(),
            stiffness: TABLE_STIFFNESS,
            damping: TABLE_DAMPING,
            friction: TABLE_FRICTION,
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(
    title = "segreplay environment",
    description = "The compliant surfaces of a simulated scene or a replay (DESIGN.md § Files)."
)]
pub struct Environment {
    /// The surfaces; their forces add up (an empty list: free space). A
    /// surface without `"shape"` is a plane.
    #[serde(deserialize_with = "super::environment_format::surfaces")]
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
