//! Bindings of the file formats: `Program` and `Environment` hold the core's
//! parsed, validated [`TaskProgram`] and [`Environment`]; they are made from
//! and turned back into JSON text only by the core (`segreplay::program::format`,
//! `segreplay::sim::environment_format`), so the Python views never parse or
//! check a file themselves. The JSON Schemas come from the same definitions.

use pyo3::prelude::*;
use segreplay::format::{schema_of, to_text};
use segreplay::program::{format as program_format, Source, TaskProgram};
use segreplay::segmentation::AnalysisSettings;
use segreplay::sim::{environment_format, Environment};

use crate::conv::IntoPyResult;

/// A task program as the core parsed and validated it.
#[pyclass(name = "Program", module = "segreplay._core", frozen)]
pub struct PyProgram {
    /// The program.
    pub inner: TaskProgram,
}

#[pymethods]
impl PyProgram {
    /// Parses and validates program JSON text (`DataError` naming the field).
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<Self> {
        let inner = program_format::from_json(text).py(py)?;
        Ok(PyProgram { inner })
    }

    /// The program's JSON text (objects indented, numeric arrays on one line).
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        program_format::to_json(&self.inner).py(py)
    }

    /// The same program with its `source` replaced.
    #[pyo3(signature = (sha256, path))]
    fn with_source(&self, sha256: Option<String>, path: Option<String>) -> Self {
        let mut inner = self.inner.clone();
        inner.source = Source { sha256, path };
        PyProgram { inner }
    }
}

/// An environment as the core parsed and validated it.
#[pyclass(name = "Environment", module = "segreplay._core", frozen)]
pub struct PyEnvironment {
    /// The environment.
    pub inner: Environment,
}

#[pymethods]
impl PyEnvironment {
    /// Parses and validates environment JSON text (`DataError` naming the field).
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<Self> {
        let inner = environment_format::from_json(text).py(py)?;
        Ok(PyEnvironment { inner })
    }

    /// The environment's JSON text.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        environment_format::to_json(&self.inner).py(py)
    }
}

/// The JSON Schema (draft 2020-12) of a program file, as JSON text.
#[pyfunction]
fn program_schema() -> String {
    to_text(&program_format::schema())
}

/// The JSON Schema (draft 2020-12) of an environment file, as JSON text.
#[pyfunction]
fn environment_schema() -> String {
    to_text(&environment_format::schema())
}

/// The JSON Schema (draft 2020-12) of the analysis settings (`--config`), as JSON text.
#[pyfunction]
fn settings_schema() -> String {
    to_text(&schema_of::<AnalysisSettings>())
}

/// Registers the format classes and functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyProgram>()?;
    m.add_class::<PyEnvironment>()?;
    m.add("PROGRAM_FORMAT", program_format::FORMAT)?;
    m.add("PROGRAM_VERSION", program_format::VERSION)?;
    m.add_function(wrap_pyfunction!(program_schema, m)?)?;
    m.add_function(wrap_pyfunction!(environment_schema, m)?)?;
    m.add_function(wrap_pyfunction!(settings_schema, m)?)
}
