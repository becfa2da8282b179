//! Executing a task program on an arm (DESIGN.md § Task program,
//! § Execution): the segmented replay ([`ProgramReplay`]: guarded approach,
//! force control along the constrained directions, hysteresis lift-off) and
//! the plain-playback baseline ([`Playback`]), both [`Supervisor`](crate::rollout::Supervisor)s
//! of the closed loop, and [`replay`] which sets a run up.

mod execute;
mod frame;
mod interp;
mod normal_follower;
mod playback;
mod program_replay;
mod replay_config;
mod segment_plan;
mod surface_tracker;

pub use execute::{horizon, replay, start_pose, ReplayMode, ReplaySetup, MAX_REPLAY_TICKS};
pub use frame::constraint_frame;
pub use normal_follower::{FollowSettings, NormalFollower};
pub use playback::{Playback, PLAYBACK_COMPLETE};
pub use program_replay::{ProgramReplay, COMPLETE, NO_CONTACT, NO_LIFT_OFF};
pub use replay_config::ReplayConfig;
pub use surface_tracker::SurfaceTracker;
