//! Bindings of `segreplay::linalg`: the batched 3×3 SVD.

use numpy::PyArrayDyn;
use pyo3::prelude::*;

use segreplay::linalg::{svd3_batch_into, Svd3Config};

use crate::conv::{data_error, f64_array, numpy_uninit, shape_str, uninit_values, IntoPyResult};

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
    let a: &[f64] = &arr.data; // a plain slice may cross into the GIL-free closure
    let lead = &arr.shape[..nd - 2];
    let mut s_shape = lead.to_vec();
    s_shape.push(3);
    let (mut u, mut s, mut vt) = (
        numpy_uninit(py, &arr.shape),
        numpy_uninit(py, &s_shape),
        numpy_uninit(py, &arr.shape),
    );
    {
        let (u_out, s_out, vt_out) = (uninit_values(&mut u), uninit_values(&mut s), uninit_values(&mut vt));
        py.detach(|| svd3_batch_into(a, u_out, s_out, vt_out, &Svd3Config::default()))
            .py(py)?;
    }
    // On Ok, `svd3_batch_into` wrote every value of the three arrays.
    Ok((u, s, vt))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(svd3, m)?)
}
