//! NumPy arrays out: row-major `Vec`s handed to NumPy without a copy, and
//! uninitialised NumPy outputs that a kernel writes in place.

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{Element, IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::mem::MaybeUninit;

/// A NumPy array of the given shape from row-major values.
pub fn to_numpy<'py, T: Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    let arr = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))?;
    Ok(arr.into_pyarray(py))
}

/// A new C-contiguous float64 NumPy array of `shape` whose values are not yet
/// initialised: the caller must write all of them ([`uninit_values`]) before
/// returning it to Python, and drop it otherwise. NumPy's allocator asks the
/// kernel for huge pages for large arrays and reuses freed blocks: the
/// outputs of a 300 000-matrix `svd3` in fresh zeroed `Vec`s cost ~15 ms of
/// page faults and memset, a third of the kernel's own time.
pub fn numpy_uninit<'py>(py: Python<'py>, shape: &[usize]) -> Bound<'py, PyArrayDyn<f64>> {
    // SAFETY: f64 is plain data, so the array is safe to drop uninitialised;
    // its values are only reached through `uninit_values` (`MaybeUninit`).
    unsafe { PyArrayDyn::<f64>::new(py, IxDyn(shape), false) }
}

/// The values of an array made by [`numpy_uninit`], in memory (= logical) order.
pub fn uninit_values<'a>(arr: &'a mut Bound<'_, PyArrayDyn<f64>>) -> &'a mut [MaybeUninit<f64>] {
    // SAFETY: `arr` is a fresh, aligned, C-contiguous array from
    // `numpy_uninit` holding `arr.len()` f64s, not yet visible to Python, and
    // borrowed exclusively here, so no other reference to its data exists
    // while the slice lives;
    // `MaybeUninit<f64>` has the layout of `f64` and may be uninitialised.
    unsafe { std::slice::from_raw_parts_mut(arr.data().cast::<MaybeUninit<f64>>(), arr.len()) }
}

/// Flattens rows of fixed-size arrays into one row-major `Vec`.
pub fn flatten<const R: usize>(rows: &[[f64; R]]) -> Vec<f64> {
    rows.iter().flat_map(|r| r.iter().copied()).collect()
}

/// Flattens rows of 3×3 matrices into one row-major `Vec`.
pub fn flatten33(rows: &[[[f64; 3]; 3]]) -> Vec<f64> {
    rows.iter().flat_map(|m| m.iter().flatten().copied()).collect()
}
