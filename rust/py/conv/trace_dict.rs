//! A closed-loop run's [`Trace`](segreplay::rollout::Trace) as a dict of
//! NumPy arrays.

use pyo3::prelude::*;

use super::arrays_out::to_numpy;

/// A run's [`Trace`](segreplay::rollout::Trace) as a dict of NumPy arrays
/// (`q` is `(N, n)`, `tip` is `(N, 3)`, `mode` is uint32) plus `end` (str).
pub fn trace_dict<'py>(py: Python<'py>, tr: segreplay::rollout::Trace) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let (l, n) = (tr.len(), tr.joints());
    let out = pyo3::types::PyDict::new(py);
    out.set_item("end", tr.end.to_string())?;
    out.set_item("t", to_numpy(py, tr.t, &[l])?)?;
    for (name, v) in [
        ("q", tr.q),
        ("qd", tr.qd),
        ("theta", tr.theta),
        ("tau_j", tr.tau_j),
        ("tau_motor", tr.tau_motor),
    ] {
        out.set_item(name, to_numpy(py, v, &[l, n])?)?;
    }
    for (name, v) in [
        ("tip", tr.tip),
        ("tip_velocity", tr.tip_velocity),
        ("force", tr.force),
        ("force_true", tr.force_true),
        ("setpoint_position", tr.setpoint_position),
        ("setpoint_force", tr.setpoint_force),
    ] {
        out.set_item(name, to_numpy(py, v, &[l, 3])?)?;
    }
    out.set_item("penetration", to_numpy(py, tr.penetration, &[l])?)?;
    out.set_item("mode", to_numpy(py, tr.mode, &[l])?)?;
    Ok(out)
}
