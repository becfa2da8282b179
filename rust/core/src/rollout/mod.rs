//! The closed loop (DESIGN.md § Layout, the "loop" layer): a controller ×
//! a plant over a whole horizon. It sits above both [`control`](crate::control)
//! and [`sim`](crate::sim), which know nothing of each other:
//!
//! - [`Driver`]: the plant as the loop sees it (measure, command one period);
//!   [`sim::Plant`](crate::sim::Plant) implements it, so could a real robot.
//! - [`Supervisor`]: the per-tick decisions above the controller (set-point,
//!   gain switches, mode label, finish); [`ArraySetpoints`] replays arrays,
//!   a task program's replay is another implementation.
//! - [`run`]: the loop itself, into a preallocated [`Trace`].
//!
//! ```
//! use segreplay::control::{ArmController, CartesianImpedance, ImpedanceGains, Safety, SafetyLimits, TorqueFeedback};
//! use segreplay::model::{ArmModel, JointVector};
//! use segreplay::rollout::{run, ArraySetpoints, RunEnd, Trace};
//! use segreplay::sim::{Plant, PlantConfig};
//!
//! let arm = ArmModel::planar2();
//! let mut plant = Plant::new(arm.clone(), PlantConfig::new(2)).unwrap();
//! let q0 = arm.joint_vector("q0", &[0.3, -1.6]).unwrap();
//! plant.reset(&q0, &JointVector::zeros()).unwrap();
//! let tip = arm.tip_position(&q0);
//! let gains = ImpedanceGains::isotropic(1000.0, 60.0).unwrap();
//! let safety = Safety::try_new(SafetyLimits::unlimited(), 2).unwrap();
//! let mut ctrl = ArmController::try_new(CartesianImpedance::new(arm, gains), TorqueFeedback::off(2), safety).unwrap();
//! let positions: Vec<f64> = (0..100).flat_map(|_| [tip.x, tip.y, tip.z + 0.01]).collect();
//! let mut setpoints = ArraySetpoints::try_new(&positions, None, None).unwrap();
//! let mut trace = Trace::with_capacity(2, 200);
//! let end = run(&mut plant, &mut ctrl, &mut setpoints, &mut trace).unwrap();
//! assert_eq!(end, RunEnd::Finished("set-points exhausted"));
//! assert_eq!(trace.len(), 100);
//! ```

mod array_setpoints;
mod closed_loop;
mod driver;
mod sim_driver;
mod supervisor;
mod trace;

pub use array_setpoints::{ArraySetpoints, SETPOINTS_EXHAUSTED};
pub use closed_loop::run;
pub use driver::{Driver, GroundTruth, Measurement};
pub use supervisor::{Command, Flow, Observation, Supervisor};
pub use trace::{RunEnd, Trace};
