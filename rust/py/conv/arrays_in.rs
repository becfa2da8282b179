//! NumPy arrays in: float64 arguments checked for dtype and shape (a
//! `DataError` naming the field and what was received), borrowed when
//! C-contiguous and copied in logical order otherwise.

use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

use super::errors::data_error;

/// A float64 array argument as a row-major slice with its shape: C-contiguous
/// inputs are borrowed from NumPy (no copy), others copied in logical order.
pub struct F64Array<'py> {
    /// The values, row-major.
    pub data: ArrayData<'py>,
    /// The shape.
    pub shape: Vec<usize>,
}

/// The storage of an [`F64Array`].
pub enum ArrayData<'py> {
    /// Borrowed from a C-contiguous NumPy array (kept alive and read-only).
    Borrowed(PyReadonlyArrayDyn<'py, f64>),
    /// Copied from a strided array.
    Owned(Vec<f64>),
}

impl std::ops::Deref for ArrayData<'_> {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        match self {
            // A Borrowed array was checked C-contiguous, so as_slice succeeds.
            ArrayData::Borrowed(a) => a.as_slice().unwrap_or(&[]),
            ArrayData::Owned(v) => v,
        }
    }
}

/// Extracts `obj` as a float64 array named `field`, or raises a `DataError`
/// that names the field and what was received.
pub fn f64_array<'py>(py: Python<'py>, obj: &Bound<'py, PyAny>, field: &str) -> PyResult<F64Array<'py>> {
    let arr: PyReadonlyArrayDyn<'py, f64> = match obj.extract() {
        Ok(a) => a,
        Err(_) => {
            let got = match obj.getattr("dtype") {
                Ok(dt) => format!(
                    "an array of dtype {}",
                    dt.str().map(|s| s.to_string()).unwrap_or_default()
                ),
                Err(_) => obj.get_type().name().map(|s| s.to_string()).unwrap_or_default(),
            };
            return Err(data_error(
                py,
                format!("{field}: expected a float64 array, got {got}"),
                field,
                None,
            ));
        }
    };
    let shape = arr.shape().to_vec();
    // `as_slice` is memory order, which is the logical order only when C-contiguous.
    let data = if arr.is_c_contiguous() && arr.as_slice().is_ok() {
        ArrayData::Borrowed(arr)
    } else {
        ArrayData::Owned(arr.as_array().iter().copied().collect())
    };
    Ok(F64Array { data, shape })
}

/// `(3,)`, `(4,3,3)`: a shape as NumPy prints it.
pub fn shape_str(shape: &[usize]) -> String {
    let inner: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    if inner.len() == 1 {
        format!("({},)", inner[0])
    } else {
        format!("({})", inner.join(","))
    }
}

/// Checks that `a` has `ndim` dimensions and the given trailing sizes
/// (`None` = any), naming the expected form `expected` in the error.
pub fn check_shape(py: Python<'_>, a: &F64Array, field: &str, dims: &[Option<usize>], expected: &str) -> PyResult<()> {
    let ok = a.shape.len() == dims.len() && a.shape.iter().zip(dims).all(|(s, d)| d.is_none_or(|d| d == *s));
    if ok {
        Ok(())
    } else {
        Err(data_error(
            py,
            format!("{field}: expected {expected} float64, got {}", shape_str(&a.shape)),
            field,
            None,
        ))
    }
}

/// An optional float64 argument: `None` stays `None`.
pub fn opt_f64_array<'py>(
    py: Python<'py>,
    obj: Option<&Bound<'py, PyAny>>,
    field: &str,
) -> PyResult<Option<F64Array<'py>>> {
    match obj {
        None => Ok(None),
        Some(o) if o.is_none() => Ok(None),
        Some(o) => f64_array(py, o, field).map(Some),
    }
}

/// A float64 argument of exactly `N` values (any shape with `N` elements
/// is refused unless it is `(N,)`), e.g. a 3-vector.
pub fn fixed<const N: usize>(py: Python<'_>, obj: &Bound<'_, PyAny>, field: &str) -> PyResult<[f64; N]> {
    let a = f64_array(py, obj, field)?;
    check_shape(py, &a, field, &[Some(N)], &format!("({N},)"))?;
    let mut out = [0.0; N];
    out.copy_from_slice(&a.data);
    Ok(out)
}

/// A `(rows, cols)` float64 argument: checks the shape (`rows = None`: any).
pub fn matrix<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    field: &str,
    rows: Option<usize>,
    cols: usize,
) -> PyResult<F64Array<'py>> {
    let a = f64_array(py, obj, field)?;
    let expected = match rows {
        Some(r) => format!("({r},{cols})"),
        None => format!("(N,{cols})"),
    };
    check_shape(py, &a, field, &[rows, Some(cols)], &expected)?;
    Ok(a)
}

/// A demonstration's `t (N,)`, `p (N,3)` and `f (N,3)` float64 arguments,
/// shape-checked against each other.
pub fn demo_arrays<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
) -> PyResult<(F64Array<'py>, F64Array<'py>, F64Array<'py>)> {
    let t = f64_array(py, t, "t")?;
    check_shape(py, &t, "t", &[None], "(N,)")?;
    let n = t.shape[0];
    let p = f64_array(py, p, "p")?;
    check_shape(py, &p, "p", &[Some(n), Some(3)], &format!("({n},3)"))?;
    let f = f64_array(py, f, "f")?;
    check_shape(py, &f, "f", &[Some(n), Some(3)], &format!("({n},3)"))?;
    Ok((t, p, f))
}
