//! A segment in the program file: one JSON object holding the segment's own
//! fields ([`SegmentHead`]) and, for a contact segment, those of
//! [`ContactData`] beside them. serde's `flatten` cannot refuse unknown
//! fields, so the object is split here: each part is read by its own derived
//! (strict) definition, and the schema is the two parts' generated schemas
//! joined (`oneOf` free / contact, no other properties in either).

use std::borrow::Cow;

use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Deserializer};
use serde_json::{Map, Value};

use super::types::{ContactData, ExitCondition, Path, Segment, SegmentKind};
use crate::format::{nested, nested_field};

/// The fields every segment has (documented on [`Segment`]).
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct SegmentHead {
    /// `"free"` or `"contact"`.
    kind: SegmentKind,
    /// Start time in the demonstration, s (contact: the force onset).
    t_start: f64,
    /// End time, s (contact: the release); `t_end > t_start`.
    t_end: f64,
    /// The demonstrated path (decimated to `analysis.path_rate`).
    path: Path,
    /// When to leave the segment.
    exit: ExitCondition,
}

impl SegmentHead {
    /// Its field names (checked against the derived schema by a test).
    const FIELDS: [&'static str; 5] = ["kind", "t_start", "t_end", "path", "exit"];
}

impl<'de> Deserialize<'de> for Segment {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut head = Map::deserialize(d)?;
        let keys: Vec<String> = head
            .keys()
            .filter(|k| !SegmentHead::FIELDS.contains(&k.as_str()))
            .cloned()
            .collect();
        let mut rest = Map::new();
        for k in keys {
            if let Some(v) = head.shift_remove(&k) {
                rest.insert(k, v);
            }
        }
        let h: SegmentHead = nested(Value::Object(head))?;
        let contact = match h.kind {
            SegmentKind::Free => match rest.keys().next() {
                Some(k) => return Err(nested_field(k, "unknown field (a free segment has no constraint data)")),
                None => None,
            },
            SegmentKind::Contact => Some(nested::<ContactData, _>(Value::Object(rest))?),
        };
        Ok(Segment {
            kind: h.kind,
            t_start: h.t_start,
            t_end: h.t_end,
            path: h.path,
            exit: h.exit,
            contact,
        })
    }
}

impl JsonSchema for Segment {
    fn schema_name() -> Cow<'static, str> {
        "Segment".into()
    }

    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        let head = SegmentHead::json_schema(generator).to_value();
        let contact = ContactData::json_schema(generator).to_value();
        let variant = |kind: &str, extra: Option<&Value>| -> Value {
            let mut v = head.clone();
            v["properties"]["kind"] = serde_json::json!({"type": "string", "const": kind});
            if let Some(extra) = extra {
                if let (Some(props), Some(more)) = (v["properties"].as_object_mut(), extra["properties"].as_object()) {
                    props.extend(more.iter().map(|(k, x)| (k.clone(), x.clone())));
                }
                if let (Some(req), Some(more)) = (v["required"].as_array_mut(), extra["required"].as_array()) {
                    req.extend(more.iter().cloned());
                }
            }
            v
        };
        let mut free = variant("free", None);
        free["description"] = "A free segment: position control along the demonstrated path.".into();
        let mut touch = variant("contact", Some(&contact));
        touch["description"] = "A contact segment: force control along the constrained directions.".into();
        json_schema!({
            "description": "One segment of the program, in time order.",
            "oneOf": [free, touch]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_fields_are_the_derived_ones() {
        let s = crate::format::schema_of::<SegmentHead>();
        let props: Vec<&str> = s["properties"]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        let mut want = SegmentHead::FIELDS.to_vec();
        let mut got = props.clone();
        want.sort_unstable();
        got.sort_unstable();
        assert_eq!(got, want);
    }
}
