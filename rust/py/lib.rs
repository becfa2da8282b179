//! `segreplay._core`: the thin pyo3 layer over the `segreplay` core crate.
//!
//! One file per part of the core: [`linalg`] (svd3), [`estimation`]
//! (rolling WLS, impedance), [`program`] (segmentation into a task program,
//! and the synthetic contact task it is tested on), [`replay`] (a program
//! on the simulated arm), [`teacher`] (the simulated demonstration), [`sim`]
//! (the closed loop over set-point arrays, the tip position), [`file_formats`]
//! (the program and environment files and their JSON Schemas) and
//! [`defaults`] (the core's defaults, read-only).
//! Every array and error conversion lives in [`conv`]. Each entry point
//! checks its input there, releases the GIL for the numerics and returns
//! NumPy arrays. The public, typed API is the Python package `segreplay`,
//! which wraps these.

mod conv;
mod defaults;
mod estimation;
mod file_formats;
mod io;
mod linalg;
mod program;
mod replay;
mod sim;
mod teacher;

use pyo3::prelude::*;

/// The compiled core of segreplay (private: use the `segreplay` package).
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    linalg::register(m)?;
    estimation::register(m)?;
    io::register(m)?;
    program::register(m)?;
    replay::register(m)?;
    teacher::register(m)?;
    sim::register(m)?;
    file_formats::register(m)?;
    defaults::register(m)?;
    Ok(())
}
