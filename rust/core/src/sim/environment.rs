//! What the tool can touch: compliant surfaces with a stiffness (N/m), a
//! damping (N·s/m) and a Coulomb friction coefficient that the contact law
//! ([`contact_law`](super::contact_law)) honours. The environment has no rapier
//! colliders: its force is ours, applied at the tool tip.
//!
//! These types are also the environment file format (DESIGN.md:
//! `{"surfaces": [{"shape": "plane", "point", "normal", "stiffness",
//! "damping", "friction"}]}`, or `"shape": "sphere"|"cylinder"` with
//! `center`, `axis` (cylinder), `radius` and `side: "outside"|"inside"`;
//! unknown fields refused): serde reads and writes
//! them, the JSON Schema is generated from them
//! ([`environment_format`](super::environment_format)). A new shape is one
//! new variant of [`Surface`] (with its fields' docs and serde attributes)
//! and its geometry in [`surface_geometry`](super::surface_geometry).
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

/// Which side of a curved surface is solid.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// The solid is inside the radius, the tool outside (a ball, a pipe's
    /// outer wall, a fender).
    #[default]
    Outside,
    /// The solid is outside the radius, the tool inside (a bowl, the inside
    /// of a pipe).
    Inside,
}

/// One compliant surface (`"shape"` says which; a plane when left out).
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
    /// A sphere of `radius` about `center`: with `side = outside` the tool
    /// penetrates it by `δ = max(0, R − |x − c|)` (a ball), with `inside`
    /// by `δ = max(0, |x − c| − R)` (a bowl); the normal is radial, into
    /// free space.
    Sphere {
        /// Centre, m, base frame.
        #[serde(with = "crate::format::vec3")]
        #[schemars(with = "[f64; 3]")]
        center: Vector3<f64>,
        /// Radius, m (> 0).
        #[schemars(extend("exclusiveMinimum" = 0.0))]
        radius: f64,
        /// Which side the tool is on (default `outside`).
        #[serde(default)]
        side: Side,
        /// Normal stiffness, N/m (> 0; default [`TABLE_STIFFNESS`]).
        #[serde(default = "table_stiffness")]
        #[schemars(extend("exclusiveMinimum" = 0.0))]
        stiffness: f64,
        /// Normal damping, N·s/m (≥ 0; default [`TABLE_DAMPING`]).
        #[serde(default = "table_damping")]
        #[schemars(range(min = 0.0))]
        damping: f64,
        /// Coulomb friction coefficient μ (≥ 0; default [`TABLE_FRICTION`]).
        #[serde(default = "table_friction")]
        #[schemars(range(min = 0.0))]
        friction: f64,
    },
    /// An infinite circular cylinder of `radius` about the line through
    /// `center` along unit `axis`: the distance is taken from the axis
    /// (`r = |(x − c) − a (a·(x − c))|`); `side = outside`: a rod or a pipe's
    /// outer wall (`δ = max(0, R − r)`), `inside`: the inside of a pipe
    /// (`δ = max(0, r − R)`); the normal is radial, into free space.
    Cylinder {
        /// A point on the axis, m, base frame.
        #[serde(with = "crate::format::vec3")]
        #[schemars(with = "[f64; 3]")]
        center: Vector3<f64>,
        /// Unit direction of the axis (within 1e-6 of unit length is
        /// normalised on reading; its sign does not matter).
        #[serde(with = "crate::format::vec3")]
        #[schemars(with = "[f64; 3]")]
        axis: Vector3<f64>,
        /// Radius, m (> 0).
        #[schemars(extend("exclusiveMinimum" = 0.0))]
        radius: f64,
        /// Which side the tool is on (default `outside`).
        #[serde(default)]
        side: Side,
        /// Normal stiffness, N/m (> 0; default [`TABLE_STIFFNESS`]).
        #[serde(default = "table_stiffness")]
        #[schemars(extend("exclusiveMinimum" = 0.0))]
        stiffness: f64,
        /// Normal damping, N·s/m (≥ 0; default [`TABLE_DAMPING`]).
        #[serde(default = "table_damping")]
        #[schemars(range(min = 0.0))]
        damping: f64,
        /// Coulomb friction coefficient μ (≥ 0; default [`TABLE_FRICTION`]).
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

    /// Checks finiteness, a unit normal or axis (within 1e-9), a positive
    /// radius and stiffness and non-negative damping and friction; `field`
    /// names it in errors (`surfaces[0].radius`).
    pub fn validate(&self, field: &str) -> Result<()> {
        let (position, direction, radius) = match self {
            Surface::Plane { point, normal, .. } => (("point", point), Some(("normal", normal)), None),
            Surface::Sphere { center, radius, .. } => (("center", center), None, Some(*radius)),
            Surface::Cylinder {
                center, axis, radius, ..
            } => (("center", center), Some(("axis", axis)), Some(*radius)),
        };
        if !position.1.iter().all(|v| v.is_finite()) {
            return Err(CoreError::data(
                format!("{field}.{}", position.0),
                None,
                "must be finite",
            ));
        }
        if let Some((name, d)) = direction {
            let norm = d.norm();
            if !norm.is_finite() || (norm - 1.0).abs() > 1e-9 {
                return Err(CoreError::data(
                    format!("{field}.{name}"),
                    None,
                    format!("must be a unit vector, got norm {norm}"),
                ));
            }
        }
        let contact = self.contact();
        let mut checks = vec![
            (
                "stiffness",
                contact.stiffness,
                contact.stiffness > 0.0,
                "must be finite and > 0 N/m",
            ),
            (
                "damping",
                contact.damping,
                contact.damping >= 0.0,
                "must be finite and ≥ 0 N·s/m",
            ),
            (
                "friction",
                contact.friction,
                contact.friction >= 0.0,
                "must be finite and ≥ 0",
            ),
        ];
        if let Some(r) = radius {
            checks.insert(0, ("radius", r, r > 0.0, "must be finite and > 0 m"));
        }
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
