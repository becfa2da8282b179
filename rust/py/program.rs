//! Bindings of `segreplay::program` (segmentation into a task program) and
//! of `segreplay::datasets::contact_task` (the analytic wiping demonstration).

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use segreplay::datasets::{try_contact_task, ContactTaskConfig, Plane};
use segreplay::segmentation::{analyze, Analysis, AnalysisSettings};

use crate::conv::ints::int_arg;
use crate::conv::{check_shape, data_error, demo_arrays, f64_array, flatten, flatten33, to_numpy, IntoPyResult};
use crate::file_formats::PyProgram;

fn analysis_dict<'py>(py: Python<'py>, a: Analysis, n: usize) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let constraints = PyList::empty(py);
    for c in &a.constraints {
        let d = PyDict::new(py);
        d.set_item("identified", c.identified)?;
        d.set_item("unidentified_reason", c.reason.clone())?;
        d.set_item("normal_std_err_deg", c.normal_se_deg)?;
        d.set_item("stiffness_interval", c.stiffness_interval.map(|x| x.to_vec()))?;
        constraints.append(d)?;
    }
    out.set_item("constraints", constraints)?;
    let surfaces = PyList::empty(py);
    for (fit, tol) in &a.contact_surfaces {
        let d = PyDict::new(py);
        d.set_item("normal", fit.normal.to_vec())?;
        d.set_item("normal_std_err_deg", fit.normal_se_deg)?;
        d.set_item("level", fit.level)?;
        d.set_item("band", fit.band)?;
        d.set_item("penetration", fit.penetration)?;
        d.set_item("tolerance", *tol)?;
        d.set_item("pinned", fit.pinned)?;
        d.set_item("sliding", fit.sliding)?;
        d.set_item("friction", fit.friction)?;
        surfaces.append(d)?;
    }
    out.set_item("contact_surfaces", surfaces)?;
    out.set_item("bias_source", a.free_space.source.as_str())?;
    out.set_item(
        "free_space_force",
        to_numpy(py, flatten(&a.free_space.baseline), &[n, 3])?,
    )?;
    out.set_item("bias_drift", a.free_space.drift.to_vec())?;
    out.set_item("contact", to_numpy(py, a.contact, &[n])?)?;
    out.set_item("raw_contact", to_numpy(py, a.raw_contact, &[n])?)?;
    out.set_item("force_magnitude", to_numpy(py, a.force_magnitude, &[n])?)?;
    out.set_item("singular_values", to_numpy(py, flatten(&a.singular_values), &[n, 3])?)?;
    out.set_item("n_constrained", to_numpy(py, a.n_constrained, &[n])?)?;
    out.set_item("K", to_numpy(py, flatten33(&a.estimate.k), &[n, 3, 3])?)?;
    out.set_item("identifiable", to_numpy(py, a.estimate.identifiable, &[n])?)?;
    Ok(out)
}

/// Segmentation with the settings as JSON (any subset of the fields):
/// `(program, analysis dict)`.
#[pyfunction]
fn segment<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    settings: &str,
) -> PyResult<(PyProgram, Bound<'py, PyDict>)> {
    let cfg = AnalysisSettings::from_json(settings).py(py)?;
    let (t, p, f) = demo_arrays(py, t, p, f)?;
    let n = t.shape[0];
    let (t_s, p_s, f_s): (&[f64], &[f64], &[f64]) = (&t.data, &p.data, &f.data);
    let (prog, analysis) = py.detach(|| analyze(t_s, p_s, f_s, &cfg)).py(py)?;
    Ok((PyProgram { inner: prog }, analysis_dict(py, analysis, n)?))
}

/// The default analysis settings, as JSON.
#[pyfunction]
fn analysis_settings_defaults() -> String {
    AnalysisSettings::default().to_json()
}

/// The analytic wiping demonstration: a dict of arrays and truth.
#[pyfunction]
#[pyo3(signature = (points, normals, stiffness, damping, friction, rate, seed, force_noise, position_noise, force_bias, force_range, strokes, stroke_length, stroke_time, lateral_amplitude, stick_velocity, approach_height, contacts, slide_into_second))]
#[allow(clippy::too_many_arguments)]
fn synthetic_contact_task<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    normals: &Bound<'py, PyAny>,
    stiffness: Vec<f64>,
    damping: Vec<f64>,
    friction: Vec<f64>,
    rate: f64,
    seed: &Bound<'py, PyAny>,
    force_noise: f64,
    position_noise: f64,
    force_bias: [f64; 3],
    force_range: [f64; 2],
    strokes: &Bound<'py, PyAny>,
    stroke_length: f64,
    stroke_time: f64,
    lateral_amplitude: Option<f64>,
    stick_velocity: f64,
    approach_height: f64,
    contacts: &Bound<'py, PyAny>,
    slide_into_second: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let seed: u64 = int_arg(py, seed, "seed")?;
    let strokes: usize = int_arg(py, strokes, "strokes")?;
    let contacts: usize = int_arg(py, contacts, "contacts")?;
    let pts = f64_array(py, points, "points")?;
    check_shape(py, &pts, "points", &[None, Some(3)], "(S,3)")?;
    let ns = pts.shape[0];
    let nrm = f64_array(py, normals, "normals")?;
    check_shape(py, &nrm, "normals", &[Some(ns), Some(3)], &format!("({ns},3)"))?;
    if !(1..=2).contains(&ns) || stiffness.len() != ns || damping.len() != ns || friction.len() != ns {
        return Err(data_error(
            py,
            format!("surfaces: expected 1 or 2 surfaces with one stiffness, damping and friction each, got {ns}"),
            "surfaces",
            None,
        ));
    }
    let surfaces = (0..ns)
        .map(|i| Plane {
            point: [pts.data[3 * i], pts.data[3 * i + 1], pts.data[3 * i + 2]],
            normal: [nrm.data[3 * i], nrm.data[3 * i + 1], nrm.data[3 * i + 2]],
            stiffness: stiffness[i],
            damping: damping[i],
            friction: friction[i],
        })
        .collect();
    let cfg = ContactTaskConfig {
        surfaces,
        rate,
        seed,
        force_noise,
        position_noise,
        force_bias,
        force_range,
        strokes,
        stroke_length,
        stroke_time,
        lateral_amplitude,
        stick_velocity,
        approach_height,
        contacts,
        slide_into_second,
    };
    let demo = py.detach(|| try_contact_task(&cfg)).py(py)?;
    let n = demo.t.len();
    let out = PyDict::new(py);
    out.set_item("t", to_numpy(py, demo.t, &[n])?)?;
    out.set_item("p", to_numpy(py, flatten(&demo.p), &[n, 3])?)?;
    out.set_item("f", to_numpy(py, flatten(&demo.f), &[n, 3])?)?;
    out.set_item("p_true", to_numpy(py, flatten(&demo.p_true), &[n, 3])?)?;
    out.set_item("f_true", to_numpy(py, flatten(&demo.f_true), &[n, 3])?)?;
    out.set_item("penetration", to_numpy(py, demo.penetration, &[n])?)?;
    let iv = PyList::empty(py);
    for [a, b] in demo.contact_intervals {
        iv.append(vec![a, b])?;
    }
    out.set_item("contact_intervals", iv)?;
    let ev = PyList::empty(py);
    for [a, b] in demo.edge_intervals {
        ev.append(vec![a, b])?;
    }
    out.set_item("edge_intervals", ev)?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(segment, m)?)?;
    m.add_function(wrap_pyfunction!(analysis_settings_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(synthetic_contact_task, m)?)
}
