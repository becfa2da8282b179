//! Bindings of `segreplay::estimation`: rolling WLS and impedance estimation.

use numpy::PyArrayDyn;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use segreplay::estimation::impedance::{estimate_impedance as core_estimate, ImpedanceConfig, Model};
use segreplay::estimation::rolling_wls::{
    rolling_wls_into, rolling_wls_theta_into, WlsConfig, WlsDiagnostics, RANK_RTOL,
};

use crate::conv::ints::int_arg;
use crate::conv::{
    check_shape, demo_arrays, f64_array, flatten, flatten33, numpy_uninit, opt_f64_array, to_numpy, uninit_values,
    IntoPyResult,
};

fn diagnostics_dict<'py>(py: Python<'py>, d: WlsDiagnostics, n: usize) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let as_i64 = |v: Vec<usize>| v.into_iter().map(|x| x as i64).collect::<Vec<i64>>();
    out.set_item("n_samples", to_numpy(py, as_i64(d.n_samples), &[n])?)?;
    out.set_item("rank", to_numpy(py, as_i64(d.rank), &[n])?)?;
    out.set_item("cond", to_numpy(py, d.cond, &[n])?)?;
    out.set_item("edge", to_numpy(py, d.edge, &[n])?)?;
    Ok(out)
}

/// θ (N,k,m) and, when asked for, the diagnostics.
type WlsResult<'py> = (Bound<'py, PyArrayDyn<f64>>, Option<Bound<'py, PyDict>>);

/// Rolling weighted least squares: `(theta (N,k,m), diagnostics dict or None)`;
/// `diagnostics=False` skips them (with a ridge, one factorisation per window
/// instead of two).
#[pyfunction]
#[pyo3(signature = (phi, y, window, weights, ridge, diagnostics=true))]
fn rolling_wls<'py>(
    py: Python<'py>,
    phi: &Bound<'py, PyAny>,
    y: &Bound<'py, PyAny>,
    window: &Bound<'py, PyAny>,
    weights: Option<&Bound<'py, PyAny>>,
    ridge: &Bound<'py, PyAny>,
    diagnostics: bool,
) -> PyResult<WlsResult<'py>> {
    let window: usize = int_arg(py, window, "window")?;
    let phi = f64_array(py, phi, "phi")?;
    check_shape(py, &phi, "phi", &[None, None], "(N,k)")?;
    let (n, k) = (phi.shape[0], phi.shape[1]);
    let y = f64_array(py, y, "y")?;
    check_shape(py, &y, "y", &[Some(n), None], &format!("(N,m) with N = {n}"))?;
    let m = y.shape[1];
    let w = opt_f64_array(py, weights, "weights")?;
    if let Some(w) = &w {
        check_shape(py, w, "weights", &[Some(n)], &format!("({n},)"))?;
    }
    let ridge = f64_array(py, ridge, "ridge")?;
    // Plain slices may cross into the GIL-free closure.
    let (phi_s, y_s, ridge_s): (&[f64], &[f64], &[f64]) = (&phi.data, &y.data, &ridge.data);
    let w_s: Option<&[f64]> = w.as_ref().map(|w| &*w.data);
    let cfg = WlsConfig {
        window,
        ridge: ridge_s.to_vec(),
        rank_rtol: RANK_RTOL,
    };
    let mut theta = numpy_uninit(py, &[n, k, m]);
    let out = uninit_values(&mut theta);
    if !diagnostics {
        py.detach(|| rolling_wls_theta_into(phi_s, y_s, n, k, m, w_s, &cfg, out))
            .py(py)?;
        // On Ok, `rolling_wls_theta_into` wrote every value of theta.
        return Ok((theta, None));
    }
    let diag = py
        .detach(|| rolling_wls_into(phi_s, y_s, n, k, m, w_s, &cfg, out))
        .py(py)?;
    // On Ok, `rolling_wls_into` wrote every value of theta.
    Ok((theta, Some(diagnostics_dict(py, diag, n)?)))
}

/// Impedance estimation over a sliding window: a dict of arrays.
#[pyfunction]
#[pyo3(signature = (t, p, f, weights, window, model, ridge, derivative_window, derivative_order, position_noise))]
#[allow(clippy::too_many_arguments)]
fn estimate_impedance<'py>(
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
    f: &Bound<'py, PyAny>,
    weights: Option<&Bound<'py, PyAny>>,
    window: f64,
    model: &str,
    ridge: f64,
    derivative_window: f64,
    derivative_order: &Bound<'py, PyAny>,
    position_noise: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let derivative_order: usize = int_arg(py, derivative_order, "derivative_order")?;
    let (t, p, f) = demo_arrays(py, t, p, f)?;
    let n = t.shape[0];
    let w = opt_f64_array(py, weights, "weights")?;
    let cfg = ImpedanceConfig {
        window,
        model: Model::parse(model).py(py)?,
        ridge,
        derivative_window,
        derivative_order,
        position_noise,
        ..ImpedanceConfig::default()
    };
    let (t_s, p_s, f_s): (&[f64], &[f64], &[f64]) = (&t.data, &p.data, &f.data);
    let w_s: Option<&[f64]> = w.as_ref().map(|w| &*w.data);
    let est = py.detach(|| core_estimate(t_s, p_s, f_s, w_s, &cfg)).py(py)?;
    let out = PyDict::new(py);
    out.set_item("c", to_numpy(py, flatten(&est.c), &[n, 3])?)?;
    out.set_item("K", to_numpy(py, flatten33(&est.k), &[n, 3, 3])?)?;
    out.set_item("B", to_numpy(py, flatten33(&est.b), &[n, 3, 3])?)?;
    out.set_item("M", to_numpy(py, flatten33(&est.m), &[n, 3, 3])?)?;
    out.set_item("window_samples", est.window_samples)?;
    out.set_item("identifiable", to_numpy(py, est.identifiable, &[n])?)?;
    out.set_item("cond", to_numpy(py, est.cond, &[n])?)?;
    out.set_item(
        "rank",
        to_numpy(py, est.rank.into_iter().map(|x| x as i64).collect::<Vec<i64>>(), &[n])?,
    )?;
    out.set_item("edge", to_numpy(py, est.edge, &[n])?)?;
    out.set_item("excitation", to_numpy(py, flatten(&est.excitation.rms), &[n, 3])?)?;
    out.set_item(
        "excitation_directions",
        to_numpy(py, flatten33(&est.excitation.directions), &[n, 3, 3])?,
    )?;
    out.set_item("noise_std", to_numpy(py, est.noise_std.to_vec(), &[3])?)?;
    out.set_item("excited", to_numpy(py, flatten(&est.excited), &[est.excited.len(), 3])?)?;
    out.set_item(
        "unexcited",
        to_numpy(py, flatten(&est.unexcited), &[est.unexcited.len(), 3])?,
    )?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rolling_wls, m)?)?;
    m.add_function(wrap_pyfunction!(estimate_impedance, m)?)
}
