//! Executing a task program on an arm (DESIGN.md § Task program,
//! § Execution): the segmented replay ([`ProgramReplay`]: guarded approach,
//! force control along the constrained directions, hysteresis lift-off) and
//! the plain-playback baseline ([`Playback`]), both [`Supervisor`](crate::rollout::Supervisor)s
//! of the closed loop, and [`replay`] which sets a run up.

mod config;
mod frame;
mod interp;
mod plan;
mod playback;
mod run;
mod supervisor;
mod surface;

pub use config::ReplayConfig;
pub use frame::constraint_frame;
pub use playback::{Playback, PLAYBACK_COMPLETE};
pub use run::{horizon, replay, start_pose, ReplayMode, ReplaySetup, MAX_REPLAY_TICKS};
pub use supervisor::{ProgramReplay, COMPLETE, NO_CONTACT, NO_LIFT_OFF};
pub use surface::SurfaceTracker;
