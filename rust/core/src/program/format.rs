//! The program file: `{"format": "segreplay.program", "version": 1, …}` with
//! the fields of [`TaskProgram`]. Reading checks the format, reads older
//! shapes of the current version ([`upgrade`]), refuses unknown versions,
//! parses with the strict serde definition and validates; writing validates
//! first. [`schema`] is the JSON Schema generated from the same definition.

use schemars::JsonSchema;
use serde::Serialize;
use serde_json::{Map, Value};

use super::types::TaskProgram;
use crate::error::{CoreError, Result};
use crate::format::{from_value, parse_text, schema_of, to_text};

/// The `"format"` of a program file.
pub const FORMAT: &str = "segreplay.program";
/// The program version this build writes and reads.
pub const VERSION: u64 = 1;

/// The file's two marker fields (for the schema; [`read`] checks them first).
#[derive(Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(
    title = "segreplay task program",
    description = "A demonstration cut into free and contact segments (DESIGN.md § Task program)."
)]
struct ProgramFile<'a> {
    /// Always `"segreplay.program"`.
    #[schemars(with = "FormatName")]
    format: &'a str,
    /// The format version (this build: 1).
    #[schemars(with = "Version")]
    version: u64,
    #[serde(flatten)]
    program: &'a TaskProgram,
}

/// `"segreplay.program"`.
#[derive(JsonSchema)]
#[schemars(extend("const" = "segreplay.program"))]
#[allow(dead_code)] // a schema only
struct FormatName(String);

/// `1`.
#[derive(JsonSchema)]
#[schemars(extend("const" = 1))]
#[allow(dead_code)] // a schema only
struct Version(u64);

/// A program from JSON text (errors name the field: `segments[1].normal`).
pub fn from_json(text: &str) -> Result<TaskProgram> {
    read(parse_text(text, "program")?)
}

/// A program from a parsed JSON document.
pub fn read(doc: Value) -> Result<TaskProgram> {
    let Value::Object(mut obj) = doc else {
        return Err(CoreError::data(
            "program",
            None,
            format!("expected a JSON object, got {}", kind(&doc)),
        ));
    };
    match obj.shift_remove("format") {
        Some(Value::String(f)) if f == FORMAT => {}
        Some(other) => {
            return Err(CoreError::data(
                "format",
                None,
                format!("expected {FORMAT:?}, got {other}"),
            ));
        }
        None => {
            return Err(CoreError::data(
                "format",
                None,
                "missing field (not a segreplay program)",
            ))
        }
    }
    match obj.shift_remove("version") {
        Some(Value::Number(v)) if v.as_u64() == Some(VERSION) => upgrade(&mut obj),
        Some(other) => {
            return Err(CoreError::data(
                "version",
                None,
                format!("unsupported version {other} (this segreplay reads {VERSION})"),
            ));
        }
        None => return Err(CoreError::data("version", None, "missing field")),
    }
    let program: TaskProgram = from_value(Value::Object(obj), "")?;
    program.validate()?;
    Ok(program)
}

/// Reads the older shapes of version 1 as the current one:
/// - before per-direction force profiles (`force_profile` without
///   `directions`, 2026-12): every constrained direction is given the
///   normal's profile (exact for a surface; for an edge, what the executor
///   does for a direction without its own row).
fn upgrade(obj: &mut Map<String, Value>) {
    let Some(Value::Array(segments)) = obj.get_mut("segments") else {
        return;
    };
    for s in segments.iter_mut().filter(|s| s["kind"] == "contact") {
        let n = s["constrained_directions"].as_array().map_or(0, Vec::len);
        let Some(fp) = s.get_mut("force_profile").and_then(Value::as_object_mut) else {
            continue;
        };
        if !fp.contains_key("directions") {
            if let Some(force) = fp.get("force").cloned() {
                fp.insert("directions".into(), Value::Array(vec![force; n]));
            }
        }
    }
}

/// The program as its JSON document (validated first: a program that
/// breaks an invariant, or holds a NaN, is not written).
pub fn to_value(program: &TaskProgram) -> Result<Value> {
    program.validate()?;
    let file = ProgramFile {
        format: FORMAT,
        version: VERSION,
        program,
    };
    serde_json::to_value(file).map_err(|e| CoreError::data("program", None, e.to_string()))
}

/// The program as JSON text (objects indented, numeric arrays on one line;
/// floats exactly, in their shortest round-tripping form).
pub fn to_json(program: &TaskProgram) -> Result<String> {
    Ok(to_text(&to_value(program)?))
}

/// The JSON Schema (draft 2020-12) of a program file.
pub fn schema() -> Value {
    schema_of::<ProgramFile<'static>>()
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}
