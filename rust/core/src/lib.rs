//! # segreplay (core)
//!
//! Programming robot contact tasks by demonstration, without Python
//! (DESIGN.md): a demonstration's impedance is estimated, its constraints
//! found, it is cut into a task program and the program replayed under
//! Cartesian impedance control on a simulated arm. The Python package
//! `segreplay` is a thin binding over this crate; a real-time loop in Rust
//! can use it directly. The subsystems, bottom up:
//!
//! - [`linalg`]: batched 3×3 SVD on SIMD lanes;
//! - [`estimation`]: Savitzky–Golay derivatives, rolling weighted least
//!   squares, window excitation, the impedance estimate;
//! - [`model`]: the arm's kinematics, Jacobian, dynamics, inverse kinematics
//!   and presets (below both the controller and the simulator);
//! - [`control`]: the 1 kHz controller (Cartesian impedance, joint-torque
//!   feedback, contact hysteresis, safety), never depending on a simulator;
//! - [`sim`]: the simulated plant (rapier links, motors, contact law,
//!   sensors) and the simulated teacher;
//! - [`rollout`]: the closed loop of a controller × a plant over a horizon;
//! - [`program`]: the task program (types, file format, validation) and the
//!   segmentation that makes it;
//! - [`replay`]: executing a program (segmented replay, playback baseline);
//! - [`datasets`]: seeded synthetic recordings with analytic ground truth;
//! - [`format`]: what the program and environment file formats share (JSON
//!   reading, field paths in errors, JSON Schema);
//! - [`rng`]: the one seeded random-number source;
//! - [`error`]: the one error type, [`CoreError`].
//!
//! Conventions (SI units, base frame z up, `f` is the force the tool exerts
//! on the environment) are those of `DESIGN.md`.
#![warn(missing_docs)]

pub mod control;
pub mod datasets;
pub mod error;
pub mod estimation;
pub mod format;
pub mod io;
pub mod linalg;
pub mod model;
pub mod program;
pub mod replay;
pub mod rng;
pub mod rollout;
pub mod segmentation;
pub mod sim;
mod uninit;

pub use error::{CoreError, Result};
