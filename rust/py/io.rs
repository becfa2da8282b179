//! Bindings of `segreplay::io`: a numeric table from the bytes of a CSV file.

use numpy::PyArrayDyn;
use pyo3::prelude::*;
use segreplay::io::{parse_csv_table, Delimiter, Dialect};

use crate::conv::{to_numpy, IntoPyResult};

/// A table as Python sees it: `(header, values (rows, cols), delimiter, decimal_comma)`.
type PyTable<'py> = (Vec<String>, Bound<'py, PyArrayDyn<f64>>, &'static str, bool);

/// `(header, values (rows, cols) float64, delimiter, decimal_comma)` of the
/// table in `data` (the bytes of a file); `delimiter` `None` detects it.
#[pyfunction]
#[pyo3(signature = (data, delimiter=None))]
fn read_csv_table<'py>(py: Python<'py>, data: &[u8], delimiter: Option<&str>) -> PyResult<PyTable<'py>> {
    let delimiter = delimiter.map(Delimiter::parse).transpose().py(py)?;
    let table = py.detach(|| parse_csv_table(data, delimiter)).py(py)?;
    let (rows, cols) = (table.rows, table.cols());
    let values = to_numpy(py, table.values, &[rows, cols])?;
    Ok((
        table.header,
        values,
        table.dialect.delimiter.as_str(),
        table.dialect.decimal_comma,
    ))
}

/// `(delimiter, decimal_comma)`: the dialect [`read_csv_table`] reads `data` with.
#[pyfunction]
#[pyo3(signature = (data, delimiter=None))]
fn csv_dialect(py: Python<'_>, data: &[u8], delimiter: Option<&str>) -> PyResult<(&'static str, bool)> {
    let delimiter = delimiter.map(Delimiter::parse).transpose().py(py)?;
    let body = data.strip_prefix(b"\xef\xbb\xbf").unwrap_or(data);
    let d = Dialect::detect(body, delimiter);
    Ok((d.delimiter.as_str(), d.decimal_comma))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_csv_table, m)?)?;
    m.add_function(wrap_pyfunction!(csv_dialect, m)?)
}
