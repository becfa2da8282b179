//! Bindings of `segreplay::sim::teacher`: the simulated demonstration.

use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig, TeacherRun, Truth};
use segreplay::sim::{environment_format, Environment, Surface};

use crate::conv::ints::int_arg;
use crate::conv::{flatten, to_numpy, IntoPyResult};

/// One plane as `(point, normal, stiffness, damping, friction)`.
type PlaneArgs = ([f64; 3], [f64; 3], f64, f64, f64);

/// One surface as its environment-JSON dict (the core's own serde form).
fn surface_dict<'py>(py: Python<'py>, s: &Surface) -> PyResult<Bound<'py, PyDict>> {
    let env = Environment { surfaces: vec![*s] };
    let text = environment_format::to_json(&env).py(py)?;
    let doc = py.import("json")?.call_method1("loads", (text,))?;
    Ok(doc.get_item("surfaces")?.get_item(0)?.cast_into::<PyDict>()?)
}

fn intervals(v: &[[f64; 2]]) -> Vec<Vec<f64>> {
    v.iter().map(|i| i.to_vec()).collect()
}

fn truth_dict<'py>(py: Python<'py>, truth: &Truth, config: &TeacherConfig) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let s = truth.scenario;
    d.set_item("source", "segreplay.simulate_demonstration")?;
    d.set_item("scenario", s.name())?;
    d.set_item("seed", truth.seed)?;
    d.set_item("arm", s.arm_name())?;
    d.set_item("rate", 1.0 / truth.dt)?;
    d.set_item("contact_intervals", intervals(&truth.contact_intervals))?;
    let primary = surface_dict(py, truth.primary())?;
    // A curved surface: its mean normal over the contact and its centre.
    d.set_item("surface_normal", truth.mean_normal().to_vec())?;
    let point = primary.get_item("point").or_else(|_| primary.get_item("center"))?;
    d.set_item("surface_point", point)?;
    if let Some(normals) = &truth.surface_normals {
        d.set_item(
            "surface_normals",
            normals.iter().map(|n| n.to_vec()).collect::<Vec<_>>(),
        )?;
    }
    for key in ["stiffness", "damping", "friction"] {
        d.set_item(key, primary.get_item(key)?)?;
    }
    let surfaces = PyList::empty(py);
    let mut constrained = Vec::new();
    for st in &truth.surfaces {
        let sd = surface_dict(py, &st.surface)?;
        sd.set_item("pressed", st.pressed)?;
        sd.set_item("contact_intervals", intervals(&st.contact_intervals))?;
        if st.pressed {
            let n = st.surface.normal_at(&nalgebra::Vector3::zeros());
            constrained.push(if st.surface.curved() {
                truth.mean_normal().to_vec()
            } else {
                n.as_slice().to_vec()
            });
        }
        surfaces.append(sd)?;
    }
    d.set_item("surfaces", surfaces)?;
    d.set_item("constrained_directions", constrained)?;
    let phases = PyList::empty(py);
    for p in &truth.phases {
        let pd = PyDict::new(py);
        pd.set_item("name", p.name)?;
        pd.set_item("t_start", p.t_start)?;
        pd.set_item("t_end", p.t_end)?;
        phases.append(pd)?;
    }
    d.set_item("phases", phases)?;
    let noise = PyDict::new(py);
    let n = &config.noise;
    noise.set_item("force_std", n.force_std)?;
    noise.set_item("position_std", n.position_std)?;
    noise.set_item("force_bias", n.force_bias.as_slice().to_vec())?;
    noise.set_item("angle_std", n.angle_std)?;
    noise.set_item("torque_std", n.torque_std)?;
    d.set_item("noise", noise)?;
    d.set_item("inertia_ratio", config.inertia_ratio)?;
    Ok(d)
}

fn run_dict<'py>(py: Python<'py>, run: TeacherRun, config: &TeacherConfig) -> PyResult<Bound<'py, PyDict>> {
    let (n, j, s) = (run.t.len(), run.n_joints, run.n_surfaces);
    let out = PyDict::new(py);
    out.set_item("truth", truth_dict(py, &run.truth, config)?)?;
    out.set_item("t", to_numpy(py, run.t, &[n])?)?;
    out.set_item("p", to_numpy(py, flatten(&run.p), &[n, 3])?)?;
    out.set_item("f", to_numpy(py, flatten(&run.f), &[n, 3])?)?;
    out.set_item("q", to_numpy(py, run.q, &[n, j])?)?;
    out.set_item("tau", to_numpy(py, run.tau, &[n, j])?)?;
    out.set_item("force_true", to_numpy(py, flatten(&run.force_true), &[n, 3])?)?;
    out.set_item("hand_force", to_numpy(py, flatten(&run.hand_force), &[n, 3])?)?;
    out.set_item("normal_force", to_numpy(py, run.normal_force, &[n, s])?)?;
    out.set_item("penetration", to_numpy(py, run.penetration, &[n, s])?)?;
    Ok(out)
}

/// The surfaces of `scenario` as a list of env-JSON surface dicts.
#[pyfunction]
fn teacher_surfaces<'py>(py: Python<'py>, scenario: &str) -> PyResult<Bound<'py, PyList>> {
    let sc = Scenario::parse(scenario).py(py)?;
    let out = PyList::empty(py);
    for s in &sc.environment().surfaces {
        out.append(surface_dict(py, s)?)?;
    }
    Ok(out)
}

/// Runs the simulated teacher: a dict of arrays and `truth`.
#[pyfunction]
#[pyo3(signature = (scenario, seed, surfaces, force_std, position_std, force_bias, angle_std, torque_std, inertia_ratio))]
#[allow(clippy::too_many_arguments)]
fn simulate_teacher<'py>(
    py: Python<'py>,
    scenario: &str,
    seed: &Bound<'py, PyAny>,
    surfaces: Option<Vec<PlaneArgs>>,
    force_std: f64,
    position_std: f64,
    force_bias: [f64; 3],
    angle_std: f64,
    torque_std: f64,
    inertia_ratio: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let seed: u64 = int_arg(py, seed, "seed")?;
    let mut config = TeacherConfig::new(Scenario::parse(scenario).py(py)?, seed);
    if let Some(list) = surfaces {
        let surfaces = list
            .into_iter()
            .map(|(point, normal, stiffness, damping, friction)| Surface::Plane {
                point: Vector3::from(point),
                normal: Vector3::from(normal),
                stiffness,
                damping,
                friction,
            })
            .collect();
        config.environment = Environment { surfaces };
    }
    config.noise.force_std = force_std;
    config.noise.position_std = position_std;
    config.noise.force_bias = Vector3::from(force_bias);
    config.noise.angle_std = angle_std;
    config.noise.torque_std = torque_std;
    config.inertia_ratio = inertia_ratio;
    let run = py.detach(|| run_teacher(&config)).py(py)?;
    run_dict(py, run, &config)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(teacher_surfaces, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_teacher, m)?)
}
