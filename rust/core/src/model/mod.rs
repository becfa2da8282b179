//! The arm's model: kinematics, Jacobian and rigid-body dynamics of a serial
//! chain of up to [`MAX_JOINTS`] revolute joints. It sits below both the
//! controller and the simulator (DESIGN.md § Layout) and knows neither.
//!
//! Frames and conventions:
//! - *World*: the frame the base pose and gravity are given in. With the
//!   default (identity) base pose it is DESIGN.md's base frame, z up.
//! - *Link i*: origin on joint i's axis, rotating with joint i. At `q = 0`
//!   every link frame is parallel to the base frame.
//! - Joint-space quantities are fixed-capacity [`JointVector`]s and
//!   [`JointMatrix`]es: entries at index ≥ `n` are ignored on input and zero
//!   on output, so nothing allocates and nothing can index out of bounds.
//!
//! Methods: forward kinematics and the geometric Jacobian as in Siciliano,
//! Sciavicco, Villani & Oriolo, *Robotics: Modelling, Planning and Control*
//! (2009) ch. 2–3; the recursive Newton–Euler algorithm, the composite rigid
//! body algorithm and the `τ = M q̈ + C q̇ + g` conventions of Featherstone,
//! *Rigid Body Dynamics Algorithms* (2008) ch. 5–6 (written here with 3-vectors
//! in world coordinates, Siciliano § 7.5).

mod arm;
mod array3;
mod body;
mod coriolis;
mod crba;
mod energy;
mod forward_dynamics;
mod integrate;
mod inverse_kinematics;
mod joint_limits;
mod kinematics;
pub mod presets;
mod rnea;

pub use arm::{ArmModel, Link, GRAVITY};
pub use body::RigidBody;
pub use inverse_kinematics::IkOptions;
pub use joint_limits::JointLimits;
pub use kinematics::Kinematics;

use nalgebra::{SMatrix, SVector};

/// The most joints an [`ArmModel`] may have.
pub const MAX_JOINTS: usize = 6;

/// Joint angles, velocities, accelerations or torques (rad, rad/s, rad/s², N·m);
/// entries at index ≥ `n` are ignored on input and zero on output.
pub type JointVector = SVector<f64, MAX_JOINTS>;

/// A joint-space matrix (mass matrix, Coriolis matrix): the top-left `n × n`
/// block is used, the rest is zero on output.
pub type JointMatrix = SMatrix<f64, MAX_JOINTS, MAX_JOINTS>;

/// The 3 × n translational Jacobian of the tool tip, `ẋ = J q̇`; columns ≥ `n`
/// are zero, so `Jᵀ F` is a valid [`JointVector`].
pub type TipJacobian = SMatrix<f64, 3, MAX_JOINTS>;
