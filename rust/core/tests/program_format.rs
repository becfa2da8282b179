//! The program file format: written and read back exactly; unknown fields
//! (at any depth), missing fields and out-of-range values refused in one
//! line naming the field's path; older shapes of version 1 read; unknown
//! versions refused; the generated schema closes every object.
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::{ContactTaskConfig, Plane};
use segreplay::program::{format, TaskProgram};
use segreplay::segmentation::AnalysisSettings;
use segreplay::CoreError;
use serde_json::Value;

fn program(cfg: ContactTaskConfig) -> TaskProgram {
    run(&cfg, &AnalysisSettings::default()).1
}

fn table() -> TaskProgram {
    program(ContactTaskConfig {
        strokes: 2,
        ..Default::default()
    })
}

fn error_of(doc: &Value) -> (String, String) {
    match format::read(doc.clone()) {
        Err(e @ CoreError::Data { .. }) => {
            let CoreError::Data { ref field, .. } = e else {
                unreachable!()
            };
            (field.clone(), e.to_string())
        }
        other => panic!("expected a data error, got {other:?}"),
    }
}

#[test]
fn round_trips_exactly() {
    for p in [
        table(),
        program(ContactTaskConfig {
            surfaces: vec![
                Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0]),
                Plane::new([0.6, 0.0, 0.12], [-1.0, 0.0, 0.0]),
            ],
            ..Default::default()
        }),
    ] {
        let text = format::to_json(&p).unwrap();
        let back = format::from_json(&text).unwrap();
        assert_eq!(back, p);
        assert_eq!(format::to_json(&back).unwrap(), text);
        let doc: Value = serde_json::from_str(&text).unwrap();
        let keys: Vec<&str> = doc.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            ["format", "version", "start_pose", "source", "analysis", "segments"]
        );
        let seg: Vec<&str> = doc["segments"][1]
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        assert_eq!(
            seg,
            [
                "kind",
                "t_start",
                "t_end",
                "path",
                "exit",
                "normal",
                "constrained_directions",
                "stiffness_estimate",
                "direction_stiffness",
                "identified",
                "normal_std_err_deg",
                "stiffness_interval",
                "force_profile",
                "tangential_path"
            ]
        );
    }
}

#[test]
fn bad_files_are_refused_naming_the_field() {
    let good: Value = serde_json::from_str(&format::to_json(&table()).unwrap()).unwrap();
    type Edit = fn(&mut Value);
    let cases: Vec<(Edit, &str, &str)> = vec![
        (
            |d| {
                let s = d["segments"][1].as_object_mut().unwrap();
                let k = s.shift_remove("stiffness_estimate").unwrap();
                s.insert("stifness_estimate".into(), k);
            },
            "segments[1].stifness_estimate",
            "segments[1].stifness_estimate: unknown field (did you mean stiffness_estimate?)",
        ),
        (
            |d| {
                d["segments"][1]
                    .as_object_mut()
                    .unwrap()
                    .shift_remove("stiffness_estimate");
            },
            "segments[1].stiffness_estimate",
            "segments[1].stiffness_estimate: missing field",
        ),
        (
            |d| d["segments"][1]["force_profile"]["extra"] = 1.into(),
            "segments[1].force_profile.extra",
            "unknown field",
        ),
        (
            |d| d["segments"][1]["tangential_path"]["t"][2] = "x".into(),
            "segments[1].tangential_path.t[2]",
            "invalid type",
        ),
        (
            |d| d["segments"][0]["exit"]["x"] = 1.into(),
            "segments[0].exit.x",
            "unknown field",
        ),
        (
            |d| d["segments"][0]["normal"] = serde_json::json!([0, 0, 1]),
            "segments[0].normal",
            "free segment",
        ),
        (
            |d| d["analysis"]["wndow"] = 0.3.into(),
            "analysis.wndow",
            "did you mean window?",
        ),
        (|d| d["source"]["sha"] = Value::Null, "source.sha", "unknown field"),
        (|d| d["extra"] = Value::Null, "extra", "unknown field"),
        (
            |d| d["segments"][1]["stiffness_estimate"] = (-3.0).into(),
            "segments[1].stiffness_estimate",
            ">= 0",
        ),
        (
            |d| d["segments"][1]["normal"] = serde_json::json!([0.0, 0.0, 2.0]),
            "segments[1].normal",
            "unit vector",
        ),
        (
            |d| d["segments"][1]["t_end"] = 0.0.into(),
            "segments[1].t_end",
            "must be > t_start",
        ),
        (
            |d| d["segments"][1]["kind"] = "sliding".into(),
            "segments[1].kind",
            "unknown variant",
        ),
        (
            |d| d["analysis"]["model"] = "KX".into(),
            "analysis.model",
            "expected one of K, KB, KBM",
        ),
        (|d| d["version"] = 2.into(), "version", "unsupported version 2"),
        (|d| d["version"] = true.into(), "version", "unsupported version true"),
        (|d| d["format"] = "other".into(), "format", "expected"),
        (
            |d| d["segments"] = serde_json::json!([]),
            "segments",
            "at least one segment",
        ),
    ];
    for (edit, field, text) in cases {
        let mut doc = good.clone();
        edit(&mut doc);
        let (f, msg) = error_of(&doc);
        assert_eq!(f, field, "{msg}");
        assert!(msg.contains(text), "{field}: {msg}");
        assert!(!msg.contains('\n'), "{msg}");
    }
}

#[test]
fn a_profile_without_directions_is_read_as_before() {
    // Programs of version 1 written before per-direction force profiles.
    let p = table();
    let mut doc: Value = serde_json::from_str(&format::to_json(&p).unwrap()).unwrap();
    for s in doc["segments"].as_array_mut().unwrap() {
        if let Some(fp) = s.get_mut("force_profile").and_then(Value::as_object_mut) {
            fp.shift_remove("directions");
        }
    }
    assert_eq!(format::read(doc).unwrap(), p);
}

#[test]
fn json_errors_say_where() {
    let e = format::from_json("{\"format\": \"segreplay.program\", \"x\": NaN}").unwrap_err();
    assert!(
        e.to_string().contains("non-finite number NaN at line 1 column 38"),
        "{e}"
    );
    let e = format::from_json("[1, 2]").unwrap_err();
    assert_eq!(e.to_string(), "program: expected a JSON object, got an array");
}

fn objects<'a>(v: &'a Value, at: String, out: &mut Vec<(String, &'a Value)>) {
    match v {
        Value::Object(m) => {
            if m.get("type") == Some(&Value::from("object")) || m.contains_key("properties") {
                out.push((at.clone(), v));
            }
            for (k, x) in m {
                objects(x, format!("{at}/{k}"), out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                objects(x, format!("{at}/{i}"), out);
            }
        }
        _ => {}
    }
}

#[test]
fn the_schema_closes_every_object() {
    for schema in [format::schema(), segreplay::sim::environment_format::schema()] {
        assert_eq!(schema["$schema"], "https://json-schema.org/draft/2020-12/schema");
        let mut found = Vec::new();
        objects(&schema, String::new(), &mut found);
        assert!(found.len() >= 2);
        for (at, o) in found {
            if o.get("properties").is_some() {
                assert_eq!(o["additionalProperties"], Value::Bool(false), "{at}");
            }
        }
    }
}

#[test]
fn environment_files_are_read_strictly() {
    use segreplay::sim::environment_format as env;
    let ok = env::from_json(r#"{"surfaces": [{"point": [0, 0, 0.02], "normal": [0, 0, 1.0000001]}]}"#).unwrap();
    assert_eq!(ok.surfaces.len(), 1);
    let segreplay::sim::Surface::Plane { normal, stiffness, .. } = ok.surfaces[0] else {
        panic!("a plane")
    };
    assert_eq!(
        (normal.norm(), stiffness),
        (1.0, segreplay::sim::environment::TABLE_STIFFNESS)
    );
    assert_eq!(env::from_json(&env::to_json(&ok).unwrap()).unwrap(), ok);
    for (text, field, what) in [
        (
            r#"{"surfaces": [{"shape": "plane", "point": [0,0,0], "normal": [0,0,1], "stifness": 1}]}"#,
            "surfaces[0].stifness",
            "did you mean stiffness?",
        ),
        (
            r#"{"surfaces": [{"shape": "box"}]}"#,
            "surfaces[0].shape",
            "unknown variant",
        ),
        (
            r#"{"surfaces": [{"point": [0,0,0]}]}"#,
            "surfaces[0].normal",
            "missing field",
        ),
        (
            r#"{"surfaces": [{"point": [0,0,0], "normal": [0,0,2]}]}"#,
            "surfaces[0].normal",
            "unit vector",
        ),
        (
            r#"{"surfaces": [{"point": [0,0,0], "normal": [0,0,1], "stiffness": -1}]}"#,
            "surfaces[0].stiffness",
            "> 0",
        ),
        (r#"{"surfaces": 3}"#, "surfaces", "invalid type"),
        (r#"{"planes": []}"#, "planes", "unknown field"),
        (r#"{}"#, "surfaces", "missing field"),
    ] {
        match env::from_json(text) {
            Err(CoreError::Data { field: f, reason, .. }) => {
                assert_eq!(f, field, "{text}: {reason}");
                assert!(reason.contains(what), "{text}: {reason}");
            }
            other => panic!("{text}: {other:?}"),
        }
    }
}
