//! An arm named by a string (`"planar2"`, `"spatial3"`) as the core's model.

use pyo3::prelude::*;

use super::errors::core_err;

/// The arm preset named `name` (`segreplay::model::presets::PRESETS`).
pub fn arm_model(py: Python<'_>, name: &str) -> PyResult<segreplay::model::ArmModel> {
    segreplay::model::ArmModel::preset(name).map_err(|e| core_err(py, e))
}
