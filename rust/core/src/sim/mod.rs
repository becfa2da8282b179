//! The simulated plant (DESIGN.md § Simulation): rapier3d (f64) integrates
//! the arm's links as a reduced-coordinate multibody; the motors and
//! flexible joints, the compliant contact law and the sensors are ours.
//! It sits above the [`model`](crate::model) and beside the controller,
//! which never depends on it: the loop couples the two.
//!
//! - [`environment`]: compliant surfaces (stiffness, damping, friction), also
//!   the environment file format ([`environment_format`] reads and writes it).
//! - [`surface_geometry`]: each shape's exact distance, normal and geodesics.
//! - [`contact`]: the tip–surface contact law with stick–slip friction.
//! - [`motor`]: rotor inertia, joint spring, Karnopp friction, torque sensor.
//! - [`sensors`]: seeded noise and bias.
//! - [`plant`]: all of it stepped together at 1 kHz ([`config`] builds it,
//!   [`readings`] is what it reports).
//! - [`teacher`]: a simulated person guiding the arm (the default demonstration).
//!
//! Conventions are the model's and DESIGN.md's: SI units, base frame z up,
//! the force sensor reads the force the tool exerts *on the environment*.

pub mod contact_law;
pub mod environment;
pub mod environment_format;
pub mod motor;
pub mod plant;
pub mod plant_config;
mod rapier_arm;
mod rapier_conv;
pub mod readings;
pub mod sensors;
pub mod surface_geometry;
pub mod teacher;

pub use contact_law::{ContactForce, ContactState};
pub use environment::{Environment, Side, Surface};
pub use motor::{MotorParams, MotorState};
pub use plant::Plant;
pub use plant_config::PlantConfig;
pub use readings::PlantReadings;
pub use sensors::SensorConfig;
pub use surface_geometry::ContactParams;
