//! `#[serde(with = "crate::format::vec3")]`: a `nalgebra::Vector3<f64>` as
//! the JSON array `[x, y, z]` (pair it with `#[schemars(with = "[f64; 3]")]`).

use nalgebra::Vector3;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Writes `[x, y, z]`.
pub fn serialize<S: Serializer>(v: &Vector3<f64>, s: S) -> Result<S::Ok, S::Error> {
    [v.x, v.y, v.z].serialize(s)
}

/// Reads `[x, y, z]`.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vector3<f64>, D::Error> {
    <[f64; 3]>::deserialize(d).map(Vector3::from)
}
