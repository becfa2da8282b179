//! What the program and environment file formats share: reading JSON text
//! (errors that say where and what), turning a typed `serde` definition's
//! errors into [`CoreError`]s that name the field's path
//! (`segments[1].stifness_estimate: unknown field`), and generating a JSON
//! Schema (draft 2020-12) from the same definition.
//!
//! The formats themselves are defined once, as the typed structs they parse
//! into: [`crate::program::types`] (+ [`crate::program::format`]) and
//! [`crate::sim::environment`] (+ [`crate::sim::environment_format`]).

pub mod vec3;

use schemars::generate::SchemaSettings;
use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::error::{CoreError, Result};

/// Marks a nested error message that carries the path below the place
/// where it was raised (see [`nested`]); private to this module's pair.
const NESTED: char = '\u{1}';

/// Parses JSON text into a value. `what` names the document in errors
/// (`"program"`). NaN and ±Infinity are not JSON: the error says so.
pub fn parse_text(text: &str, what: &str) -> Result<Value> {
    serde_json::from_str(text).map_err(|e| {
        let at = line_offset(text, e.line(), e.column());
        let rest = at.map_or("", |i| &text[i..]);
        let constant = ["NaN", "Infinity", "-Infinity"]
            .into_iter()
            .find(|c| rest.starts_with(c));
        let reason = match constant {
            Some(c) => format!(
                "non-finite number {c} at line {} column {} (not allowed in a {what})",
                e.line(),
                e.column()
            ),
            None => format!("not valid JSON ({e})"),
        };
        CoreError::data(what, None, reason)
    })
}

/// The byte offset of 1-based `line`, `column` (serde_json's convention: the
/// column of the character at which parsing failed, 0 at a line's start).
fn line_offset(text: &str, line: usize, column: usize) -> Option<usize> {
    let start = if line <= 1 {
        0
    } else {
        text.match_indices('\n').nth(line - 2)?.0 + 1
    };
    let i = start + column.saturating_sub(1);
    text.is_char_boundary(i).then_some(i)
}

/// Deserializes `value` as `T`; an error names the path of the offending
/// field below `root` (`""`: the document itself) and says what is wrong in
/// one line.
pub fn from_value<T: DeserializeOwned>(value: Value, root: &str) -> Result<T> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let (path, reason) = split_nested(&path, &e.into_inner().to_string());
        let (field, reason) = name_field(&join(root, &path), &reason);
        CoreError::data(field, None, reason)
    })
}

/// Deserializes a part of a document inside a hand-written `Deserialize`
/// impl (a part that serde had to buffer, which loses the path below it):
/// the error carries the part's own path, which [`from_value`] joins on.
pub fn nested<T: DeserializeOwned, E: serde::de::Error>(value: Value) -> std::result::Result<T, E> {
    nested_at("", value)
}

/// [`nested`] for the member at `at` (`"[3]"`, `"normal"`) of the value
/// being read.
pub fn nested_at<T: DeserializeOwned, E: serde::de::Error>(at: &str, value: Value) -> std::result::Result<T, E> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let (path, reason) = split_nested(&path, &e.into_inner().to_string());
        E::custom(format!("{NESTED}{}{NESTED}{reason}", join(at, &path)))
    })
}

/// An error raised inside a hand-written `Deserialize` impl about the
/// member `key` of the object being read.
pub fn nested_field<E: serde::de::Error>(key: &str, reason: &str) -> E {
    E::custom(format!("{NESTED}{key}{NESTED}{reason}"))
}

/// `path` and `message`, with the path a nested error carries joined on.
fn split_nested(path: &str, message: &str) -> (String, String) {
    match message.strip_prefix(NESTED).and_then(|m| m.split_once(NESTED)) {
        Some((inner, reason)) => (join(path, inner), reason.to_string()),
        None => (path.to_string(), message.to_string()),
    }
}

/// `a.b`, `a[0]`; `"."` (serde_path_to_error's root) and `""` are empty.
fn join(a: &str, b: &str) -> String {
    let (a, b) = (if a == "." { "" } else { a }, if b == "." { "" } else { b });
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b.to_string(),
        (_, true) => a.to_string(),
        _ if b.starts_with('[') => format!("{a}{b}"),
        _ => format!("{a}.{b}"),
    }
}

/// serde names the field of a missing or unknown field in its message
/// (``unknown field `x`, expected one of `a`, `b` ``): move it into the path.
fn name_field(path: &str, reason: &str) -> (String, String) {
    let named = |prefix: &str| -> Option<(String, String)> {
        let rest = reason.strip_prefix(prefix)?.strip_prefix('`')?;
        let (name, tail) = rest.split_once('`')?;
        // serde_path_to_error has the key in the path already where serde
        // did not buffer the object.
        let last = path.rsplit(['.', '[']).next().unwrap_or("");
        let field = if last == name {
            path.to_string()
        } else {
            join(path, name)
        };
        Some((field, tail.to_string()))
    };
    if let Some((field, tail)) = named("unknown field ") {
        let expected: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
        let name = field.rsplit(['.', '[']).next().unwrap_or("");
        let hint = expected
            .iter()
            .find(|e| close(e, name))
            .map(|e| format!(" (did you mean {e}?)"));
        return (field, format!("unknown field{}", hint.unwrap_or_default()));
    }
    if let Some((field, _)) = named("missing field ") {
        return (field, "missing field".to_string());
    }
    let field = if path.is_empty() { "document" } else { path };
    (field.to_string(), reason.to_string())
}

/// Within two single-character edits (a typo).
fn close(a: &str, b: &str) -> bool {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()] <= 2
}

/// The JSON Schema (draft 2020-12) of `T`, as a JSON value.
pub fn schema_of<T: JsonSchema>() -> Value {
    SchemaSettings::draft2020_12()
        .into_generator()
        .into_root_schema_for::<T>()
        .to_value()
}

/// `value` as JSON text: objects indented by two spaces, arrays of numbers
/// on one line (a program's paths stay readable), a final newline.
pub fn to_text(value: &Value) -> String {
    let mut out = String::new();
    write_value(&mut out, value, 0);
    out.push('\n');
    out
}

fn write_value(out: &mut String, v: &Value, depth: usize) {
    let pad = |n: usize| "  ".repeat(n);
    match v {
        Value::Object(m) if !m.is_empty() => {
            out.push_str("{\n");
            for (i, (k, x)) in m.iter().enumerate() {
                out.push_str(&pad(depth + 1));
                out.push_str(&Value::String(k.clone()).to_string());
                out.push_str(": ");
                write_value(out, x, depth + 1);
                out.push_str(if i + 1 < m.len() { ",\n" } else { "\n" });
            }
            out.push_str(&pad(depth));
            out.push('}');
        }
        Value::Array(a) if a.iter().any(Value::is_object) => {
            out.push_str("[\n");
            for (i, x) in a.iter().enumerate() {
                out.push_str(&pad(depth + 1));
                write_value(out, x, depth + 1);
                out.push_str(if i + 1 < a.len() { ",\n" } else { "\n" });
            }
            out.push_str(&pad(depth));
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_join_and_name_fields() {
        assert_eq!(
            join("segments[1]", "force_profile.t[2]"),
            "segments[1].force_profile.t[2]"
        );
        assert_eq!(join("a", "[3]"), "a[3]");
        assert_eq!(join(".", "a"), "a");
        let (f, r) = name_field(
            "segments[1]",
            "unknown field `stifness_estimate`, expected one of `normal`, `stiffness_estimate`",
        );
        assert_eq!(f, "segments[1].stifness_estimate");
        assert_eq!(r, "unknown field (did you mean stiffness_estimate?)");
        assert_eq!(
            name_field("analysis", "missing field `f_on`"),
            ("analysis.f_on".into(), "missing field".into())
        );
    }

    #[test]
    fn non_finite_constants_are_named() {
        let e = parse_text("{\"a\": NaN}", "program").unwrap_err().to_string();
        assert!(e.starts_with("program: non-finite number NaN at line 1"), "{e}");
        let e = parse_text("{\"a\": 1", "program").unwrap_err().to_string();
        assert!(e.contains("not valid JSON"), "{e}");
    }

    #[test]
    fn text_keeps_numeric_arrays_on_one_line() {
        let v: Value = serde_json::json!({"a": [1.0, 2.5], "b": [{"c": 1}], "d": {}});
        assert_eq!(
            to_text(&v),
            "{\n  \"a\": [1.0,2.5],\n  \"b\": [\n    {\n      \"c\": 1\n    }\n  ],\n  \"d\": {}\n}\n"
        );
    }
}
