//! Python ↔ core conversion of task programs and environments: the JSON
//! forms of DESIGN.md as Python dicts (what `TaskProgram.to_dict()` and
//! `Environment.to_dict()` produce). A missing key or a wrong type becomes a
//! `DataError` naming the key's path; the core's `validate()` checks the
//! values.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use segreplay::program::{
    AnalysisParams, ContactData, ExitCondition, ForceProfile, Path, Segment, SegmentKind, Source, TaskProgram,
};
use segreplay::sim::{Environment, Surface};

use super::data_error;

fn item<'py>(py: Python<'py>, d: &Bound<'py, PyAny>, key: &str, field: &str) -> PyResult<Bound<'py, PyAny>> {
    let missing = || {
        data_error(
            py,
            format!("{field}: missing key {key:?}"),
            &format!("{field}.{key}"),
            None,
        )
    };
    let dict = d
        .cast::<PyDict>()
        .map_err(|_| data_error(py, format!("{field}: expected an object"), field, None))?;
    dict.get_item(key)?.ok_or_else(missing)
}

fn get<'py, T: FromPyObjectOwned<'py>>(py: Python<'py>, d: &Bound<'py, PyAny>, key: &str, field: &str) -> PyResult<T> {
    let v = item(py, d, key, field)?;
    v.extract::<T>().map_err(|_| {
        let got = v.get_type().name().map(|n| n.to_string()).unwrap_or_default();
        data_error(
            py,
            format!("{field}.{key}: wrong type ({got})"),
            &format!("{field}.{key}"),
            None,
        )
    })
}

fn path(py: Python<'_>, d: &Bound<'_, PyAny>, field: &str) -> PyResult<Path> {
    Ok(Path {
        t: get(py, d, "t", field)?,
        p: get(py, d, "p", field)?,
    })
}

fn exit(py: Python<'_>, d: &Bound<'_, PyAny>, field: &str) -> PyResult<ExitCondition> {
    let kind: String = get(py, d, "type", field)?;
    Ok(match kind.as_str() {
        "force_above" => ExitCondition::ForceAbove {
            threshold: get(py, d, "threshold", field)?,
            direction: get(py, d, "direction", field)?,
        },
        "force_below" => ExitCondition::ForceBelow {
            threshold: get(py, d, "threshold", field)?,
            dwell: get(py, d, "dwell", field)?,
        },
        "path_end" => ExitCondition::PathEnd,
        "time" => ExitCondition::Time {
            duration: get(py, d, "duration", field)?,
        },
        other => {
            let msg = format!("{field}.type: unknown exit {other:?}");
            return Err(data_error(py, msg, &format!("{field}.type"), None));
        }
    })
}

fn segment(py: Python<'_>, d: &Bound<'_, PyAny>, field: &str) -> PyResult<Segment> {
    let kind: String = get(py, d, "kind", field)?;
    let kind = match kind.as_str() {
        "free" => SegmentKind::Free,
        "contact" => SegmentKind::Contact,
        other => {
            let msg = format!("{field}.kind: expected \"free\" or \"contact\", got {other:?}");
            return Err(data_error(py, msg, &format!("{field}.kind"), None));
        }
    };
    let contact = match kind {
        SegmentKind::Free => None,
        SegmentKind::Contact => {
            let fp = item(py, d, "force_profile", field)?;
            let fp_field = format!("{field}.force_profile");
            Some(ContactData {
                normal: get(py, d, "normal", field)?,
                constrained_directions: get(py, d, "constrained_directions", field)?,
                stiffness_estimate: get(py, d, "stiffness_estimate", field)?,
                direction_stiffness: get(py, d, "direction_stiffness", field)?,
                identified: get(py, d, "identified", field)?,
                force_profile: ForceProfile {
                    t: get(py, &fp, "t", &fp_field)?,
                    force: get(py, &fp, "force", &fp_field)?,
                    directions: get(py, &fp, "directions", &fp_field)?,
                },
                tangential_path: path(
                    py,
                    &item(py, d, "tangential_path", field)?,
                    &format!("{field}.tangential_path"),
                )?,
            })
        }
    };
    Ok(Segment {
        kind,
        t_start: get(py, d, "t_start", field)?,
        t_end: get(py, d, "t_end", field)?,
        path: path(py, &item(py, d, "path", field)?, &format!("{field}.path"))?,
        exit: exit(py, &item(py, d, "exit", field)?, &format!("{field}.exit"))?,
        contact,
    })
}

/// A task program from its dict (JSON) form.
pub fn program_from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<TaskProgram> {
    let field = "program";
    let a = item(py, d, "analysis", field)?;
    let af = "program.analysis";
    let analysis = AnalysisParams {
        f_on: get(py, &a, "f_on", af)?,
        f_off: get(py, &a, "f_off", af)?,
        dwell: get(py, &a, "dwell", af)?,
        window: get(py, &a, "window", af)?,
        model: get(py, &a, "model", af)?,
        constrained_ratio: get(py, &a, "constrained_ratio", af)?,
        min_segment: get(py, &a, "min_segment", af)?,
        onset_sigmas: get(py, &a, "onset_sigmas", af)?,
        force_bias: get(py, &a, "force_bias", af)?,
        force_noise: get(py, &a, "force_noise", af)?,
        sample_rate: get(py, &a, "sample_rate", af)?,
        path_rate: get(py, &a, "path_rate", af)?,
    };
    let s = item(py, d, "source", field)?;
    let source = Source {
        sha256: get(py, &s, "sha256", "program.source")?,
        path: get(py, &s, "path", "program.source")?,
    };
    let list = item(py, d, "segments", field)?;
    let mut segments = Vec::new();
    for (i, seg) in list.try_iter()?.enumerate() {
        segments.push(segment(py, &seg?, &format!("program.segments[{i}]"))?);
    }
    Ok(TaskProgram {
        segments,
        analysis,
        source,
        start_pose: get(py, d, "start_pose", field)?,
    })
}

/// An environment from its dict (JSON) form `{"surfaces": [{"shape": "plane", …}]}`.
pub fn environment_from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Environment> {
    let list = item(py, d, "surfaces", "env")?;
    let mut surfaces = Vec::new();
    for (i, s) in list.try_iter()?.enumerate() {
        let (s, field) = (s?, format!("env.surfaces[{i}]"));
        let shape: String = get(py, &s, "shape", &field)?;
        if shape != "plane" {
            let msg = format!("{field}.shape: only \"plane\" is supported, got {shape:?}");
            return Err(data_error(py, msg, &format!("{field}.shape"), None));
        }
        let point: [f64; 3] = get(py, &s, "point", &field)?;
        let normal: [f64; 3] = get(py, &s, "normal", &field)?;
        let length = normal.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(length.is_finite() && length > 0.0) {
            let msg = format!("{field}.normal: must be a finite non-zero vector");
            return Err(data_error(py, msg, &format!("{field}.normal"), None));
        }
        surfaces.push(Surface::Plane {
            point: point.into(),
            normal: normal.map(|x| x / length).into(),
            stiffness: get(py, &s, "stiffness", &field)?,
            damping: get(py, &s, "damping", &field)?,
            friction: get(py, &s, "friction", &field)?,
        });
    }
    Ok(Environment { surfaces })
}
