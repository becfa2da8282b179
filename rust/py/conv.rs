//! All conversions between Python and the core: NumPy arrays in (checked
//! for dtype and shape, made contiguous), NumPy arrays out, and the mapping
//! of [`CoreError`] onto the `segreplay.errors` exception tree; integer
//! arguments in [`ints`]. (Programs and environments cross as the core's own
//! objects: [`crate::format`].)

pub mod ints;

use numpy::ndarray::{ArrayD, IxDyn};
use std::mem::MaybeUninit;

use numpy::{Element, IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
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

/// Flattens rows of fixed-size arrays into one row-major `Vec`.
pub fn flatten<const R: usize>(rows: &[[f64; R]]) -> Vec<f64> {
    rows.iter().flat_map(|r| r.iter().copied()).collect()
}

/// Flattens rows of 3×3 matrices into one row-major `Vec`.
pub fn flatten33(rows: &[[[f64; 3]; 3]]) -> Vec<f64> {
    rows.iter().flat_map(|m| m.iter().flatten().copied()).collect()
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

/// The arm preset named `name` (`segreplay::model::presets::PRESETS`).
pub fn arm_model(py: Python<'_>, name: &str) -> PyResult<segreplay::model::ArmModel> {
    segreplay::model::ArmModel::preset(name).map_err(|e| core_err(py, e))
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
