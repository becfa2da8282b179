//! Bindings of `segreplay::linalg`: the batched 3×3 SVD.

use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::conv::{data_error, f64_array, shape_str, to_numpy, IntoPyResult};

type Svd3Out<'py> = (
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
);

/// SVD of every 3×3 matrix of a `(..., 3, 3)` float64 array, as
/// `numpy.linalg.svd` returns it: `(U, S, Vt)`. The GIL is released.
#[pyfunction]
fn svd3<'py>(py: Python<'py>, a: &Bound<'py, PyAny>) -> PyResult<Svd3Out<'py>> {
    let arr = f64_array(py, a, "a")?;
    let nd = arr.shape.len();
    if nd < 2 || arr.shape[nd - 1] != 3 || arr.shape[nd - 2] != 3 {
        let got = shape_str(&arr.shape);
        return Err(data_error(
            py,
            format!("a: expected (...,3,3) float64, got {got}"),
            "a",
            None,
        ));
    }
    let n = arr.data.len() / 9;
    let a: &[f64] = &arr.data; // a plain slice may cross into the GIL-free closure
    let (u, s, vt) = py
        .detach(|| {
            let (mut u, mut s, mut vt) = (vec![0.0; 9 * n], vec![0.0; 3 * n], vec![0.0; 9 * n]);
            segreplay::linalg::svd3_batch(a, &mut u, &mut s, &mut vt).map(|()| (u, s, vt))
        })
        .py(py)?;
    let lead = &arr.shape[..nd - 2];
    let mut s_shape = lead.to_vec();
    s_shape.push(3);
    Ok((
        to_numpy(py, u, &arr.shape)?,
        to_numpy(py, s, &s_shape)?,
        to_numpy(py, vt, &arr.shape)?,
    ))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(svd3, m)?)
}
