//! # segreplay (core)
//!
//! Programming robot contact tasks by demonstration, without Python: the
//! numerics (batched 3×3 SVD, rolling weighted least squares, impedance
//! estimation). The Python package `segreplay` is a thin binding over this
//! crate; a real-time loop in Rust can use it directly.
//!
//! Conventions (SI units, base frame z up, `f` is the force the tool exerts
//! on the environment) are those of `DESIGN.md`.
#![warn(missing_docs)]

pub mod control;
pub mod datasets;
pub mod error;
pub mod estimation;
pub mod format;
pub mod linalg;
pub mod model;
pub mod program;
pub mod replay;
pub mod rng;
pub mod rollout;
pub mod sim;
mod uninit;

pub use error::{CoreError, Result};
