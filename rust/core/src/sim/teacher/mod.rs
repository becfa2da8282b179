//! The simulated teacher — the embedded default demonstration (DESIGN.md §
//! Simulation): a person guides the back-drivable, gravity-compensated arm
//! by a hand force through a virtual spring–damper along a human-like path,
//! rest → approach → contact → wipe back and forth while pushing 5–15 N into
//! the surface → lift → return to rest, and the sensors record it at 1 kHz.
//!
//! - [`scenario`]: the scenes (`wipe`, `tilted`, `wall`, `edge`, `curved`).
//! - `layout`: where on the given surfaces the person works.
//! - `motion`: minimum-jerk moves and wobble.
//! - [`plan`]: the seeded plan (pace, strokes, push profile, wobble).
//! - [`hand`]: the hand's spring–damper and push.
//! - [`config`]: what a run is built from (noise, motors, torque feedback).
//! - [`run`]: the 1 kHz run that records the arrays; [`truth`] is what it knows.
//!
//! ```
//! use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};
//! let run = run_teacher(&TeacherConfig::new(Scenario::Wipe, 0)).unwrap();
//! assert_eq!(run.truth.contact_intervals.len(), 1);
//! ```

pub mod demonstrate;
pub mod hand;
mod layout;
mod motion;
pub mod plan;
pub mod scenario;
pub mod teacher_config;
pub mod truth;

pub use demonstrate::{run_teacher, TeacherRun};
pub use hand::Hand;
pub use plan::Phase;
pub use scenario::{Scenario, CURVED_RADIUS, TILT_DEG};
pub use teacher_config::{DemoNoise, TeacherConfig};
pub use truth::{SurfaceTruth, Truth};
