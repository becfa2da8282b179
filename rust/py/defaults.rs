//! The core's defaults, read-only for Python (`_core.defaults()`): the
//! default table's contact parameters, the default motor and the arm
//! presets. Each value is defined once in the core; Python and the CLI's
//! help read them from here.

use pyo3::prelude::*;
use pyo3::types::PyDict;
use segreplay::model::presets::{PRESETS, REST_ELBOW_UP};
use segreplay::model::ArmModel;
use segreplay::sim::environment::{TABLE_DAMPING, TABLE_FRICTION, TABLE_STIFFNESS};
use segreplay::sim::MotorParams;

/// `{"table": {stiffness, damping, friction}, "motor": {rotor_inertia,
/// stiffness, damping, viscous, coulomb, stiction}, "arms": {name: {joints,
/// rest_pose}}, "rest_elbow_up": [q_shoulder, q_elbow]}` (SI units).
#[pyfunction]
fn defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let table = PyDict::new(py);
    table.set_item("stiffness", TABLE_STIFFNESS)?;
    table.set_item("damping", TABLE_DAMPING)?;
    table.set_item("friction", TABLE_FRICTION)?;
    let m = MotorParams::default();
    let motor = PyDict::new(py);
    motor.set_item("rotor_inertia", m.rotor_inertia)?;
    motor.set_item("stiffness", m.stiffness)?;
    motor.set_item("damping", m.damping)?;
    motor.set_item("viscous", m.viscous)?;
    motor.set_item("coulomb", m.coulomb)?;
    motor.set_item("stiction", m.stiction)?;
    let arms = PyDict::new(py);
    for name in PRESETS {
        let n = ArmModel::preset(name).map_err(|e| crate::conv::core_err(py, e))?.n();
        let arm = PyDict::new(py);
        arm.set_item("joints", n)?;
        arm.set_item("rest_pose", ArmModel::rest_pose(n))?;
        arms.set_item(name, arm)?;
    }
    let out = PyDict::new(py);
    out.set_item("table", table)?;
    out.set_item("motor", motor)?;
    out.set_item("arms", arms)?;
    out.set_item("rest_elbow_up", REST_ELBOW_UP.to_vec())?;
    Ok(out)
}

/// Registers `defaults`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(defaults, m)?)
}
