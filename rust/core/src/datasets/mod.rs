//! Seeded synthetic recordings with analytic ground truth, for tests,
//! benchmarks and examples (the Python package exposes them in
//! `segreplay.datasets`).

pub mod contact_task;
pub mod task_config;
pub mod task_validate;
mod wipe_path;

pub use contact_task::{contact_task, try_contact_task, ContactTask};
pub use task_config::{ContactTaskConfig, Plane};
