//! The mapping of [`CoreError`] onto the `segreplay.errors` exception tree:
//! every core error becomes a `DataError` (a `SegreplayError` and a
//! `ValueError`) with the field and the first bad index set.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;
use segreplay::CoreError;

static DATA_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// The Python exception for a core error: `segreplay.errors.DataError`
/// (a `SegreplayError` and a `ValueError`) with `field` and `index` set.
pub fn core_err(py: Python<'_>, e: CoreError) -> PyErr {
    let (field, index) = match &e {
        CoreError::Data { field, index, .. } => (field.clone(), *index),
        CoreError::Shape { field, .. } => (field.clone(), None),
        CoreError::Unreachable { .. } => ("program".to_string(), None),
    };
    data_error(py, e.to_string(), &field, index)
}

/// A `segreplay.errors.DataError(message, field=…, index=…)`.
pub fn data_error(py: Python<'_>, message: String, field: &str, index: Option<usize>) -> PyErr {
    match DATA_ERROR.import(py, "segreplay.errors", "DataError") {
        Ok(cls) => match cls.call1((message.clone(), field, index)) {
            Ok(inst) => PyErr::from_value(inst),
            Err(e) => e,
        },
        // Only if the package is broken: still a ValueError with the message.
        Err(_) => PyValueError::new_err(message),
    }
}

/// Extension: `result.map_err(|e| core_err(py, e))` as `result.py(py)`.
pub trait IntoPyResult<T> {
    /// Converts a core result into a Python result.
    fn py(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPyResult<T> for Result<T, CoreError> {
    fn py(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| core_err(py, e))
    }
}
