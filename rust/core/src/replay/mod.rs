//! Executing a task program on an arm (DESIGN.md § Task program,
//! § Execution): the segmented replay ([`ProgramReplay`]: guarded approach,
//! force control along the constrained directions, hysteresis lift-off) and
//! the plain-playback baseline ([`Playback`]), both [`Supervisor`](crate::rollout::Supervisor)s
//! of the closed loop, and [`replay`] which sets a run up; [`prepare`]
//! places the program on the arm ([`Placement`], [`auto_placement`]) and
//! refuses a path the arm cannot follow ([`check_reachable`]) before
//! anything runs, and [`StallGuard`] ends a run the arm cannot follow.

mod execute;
mod frame;
mod interp;
mod normal_follower;
pub mod normal_path;
mod path_points;
mod placement;
mod playback;
mod prepare;
mod program_replay;
mod reachability;
mod replay_config;
mod segment_plan;
mod stall;
mod surface_tracker;
mod workspace;

pub use execute::{horizon, replay, start_pose, ReplayMode, ReplaySetup, MAX_REPLAY_TICKS};
pub use frame::constraint_frame;
pub use normal_follower::{FollowSettings, NormalFollower};
pub use path_points::{path_points, PathPoint};
pub use placement::{auto_placement, is_planar, Place, Placement, AUTO_GRID, AUTO_TOLERANCE};
pub use playback::{Playback, PLAYBACK_COMPLETE};
pub use prepare::{prepare, PreparedRun};
pub use program_replay::{ProgramReplay, COMPLETE, NO_CONTACT, NO_LIFT_OFF};
pub use reachability::{check_reachable, reach_band, walk, Failure, Walk};
pub use replay_config::ReplayConfig;
pub use stall::{StallGuard, StallLimits, JOINT_LIMIT, SINGULAR, STALLED};
pub use surface_tracker::SurfaceTracker;
pub use workspace::{smallest_singular_value, Limiting, Workspace};
