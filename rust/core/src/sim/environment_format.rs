//! The environment file: [`Environment`]'s serde form, read strictly
//! (unknown fields refused, each error naming its field, e.g.
//! `surfaces[0].stiffness`) and validated; [`schema`] is the JSON Schema
//! generated from the same definition.

use serde::{Deserialize, Deserializer};
use serde_json::Value;

use super::environment::{Environment, Surface};
use crate::error::{CoreError, Result};
use crate::format::{from_value, nested_at, parse_text, schema_of, to_text};
use crate::program::validate::UNIT_TOL;

/// An environment from JSON text.
pub fn from_json(text: &str) -> Result<Environment> {
    read(parse_text(text, "environment")?)
}

/// An environment from a parsed JSON document: normals and axes within
/// [`UNIT_TOL`] of unit length are normalised, then every surface is validated.
pub fn read(doc: Value) -> Result<Environment> {
    let mut env: Environment = from_value(doc, "")?;
    for (i, s) in env.surfaces.iter_mut().enumerate() {
        let (name, direction) = match s {
            Surface::Plane { normal, .. } => ("normal", normal),
            Surface::Cylinder { axis, .. } => ("axis", axis),
            Surface::Sphere { .. } => continue,
        };
        let norm = direction.norm();
        if !(norm.is_finite() && (norm - 1.0).abs() <= UNIT_TOL) {
            return Err(CoreError::data(
                format!("surfaces[{i}].{name}"),
                None,
                format!("must be a unit vector, has norm {norm}"),
            ));
        }
        *direction /= norm;
    }
    env.validate()?;
    Ok(env)
}

/// The environment as its JSON document (validated first).
pub fn to_value(env: &Environment) -> Result<Value> {
    env.validate()?;
    serde_json::to_value(env).map_err(|e| CoreError::data("environment", None, e.to_string()))
}

/// The environment as JSON text.
pub fn to_json(env: &Environment) -> Result<String> {
    Ok(to_text(&to_value(env)?))
}

/// The JSON Schema (draft 2020-12) of an environment file (a plane's
/// `"shape"` may be left out).
pub fn schema() -> Value {
    let mut s = schema_of::<Environment>();
    if let Some(variants) = s.pointer_mut("/$defs/Surface/oneOf").and_then(Value::as_array_mut) {
        for v in variants
            .iter_mut()
            .filter(|v| v["properties"]["shape"]["const"] == "plane")
        {
            if let Some(req) = v["required"].as_array_mut() {
                req.retain(|k| k != "shape");
            }
            v["properties"]["shape"]["default"] = "plane".into();
        }
    }
    s
}

/// Reads `surfaces` (serde's `deserialize_with`): a surface without
/// `"shape"` is a plane, as files written before shapes were named.
pub(crate) fn surfaces<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<Vec<Surface>, D::Error> {
    Vec::<Value>::deserialize(d)?
        .into_iter()
        .enumerate()
        .map(|(i, mut v)| {
            if let Some(o) = v.as_object_mut() {
                o.entry("shape").or_insert_with(|| "plane".into());
                // serde's internally tagged enums lose the path of a bad variant.
                if let Some(side) = o
                    .get("side")
                    .filter(|s| !matches!(s.as_str(), Some("outside" | "inside")))
                {
                    let reason = format!("expected \"outside\" or \"inside\", got {side}");
                    return Err(crate::format::nested_field(&format!("[{i}].side"), &reason));
                }
            }
            nested_at(&format!("[{i}]"), v)
        })
        .collect()
}
