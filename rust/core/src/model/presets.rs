//! The two arms of DESIGN.md: `planar2` and `spatial3`.
//!
//! A lightweight arm bolted to the bench it works on: the base frame's origin
//! is the mounting point on the bench top, z up (DESIGN.md), and the shoulder
//! joint sits [`SHOULDER_HEIGHT`] = 0.30 m above it, so a table in the bench
//! plane `z = 0` is reachable up to `|x| = 0.69 m` from the base
//! (comfortably, away from the stretched-out singularity, for
//! `x ≈ 0.3–0.55 m`).
//!
//! Joint order: `planar2` has `q = (q₁, q₂)` = (shoulder, elbow) at indices
//! 0, 1; `spatial3` has `q = (q₀, q₁, q₂)` = (yaw, shoulder, elbow).
//!
//! Links (solid cylinders, mass including the actuators they carry):
//! - upper arm: 0.40 m, 2.0 kg, radius 0.03 m → COM 0.20 m from the
//!   shoulder, `I_yy = I_zz = 0.027117`, `Iₓₓ = 0.0009` kg·m² about the COM;
//! - forearm: 0.35 m, 1.2 kg, radius 0.025 m, plus a 0.3 kg tool (force
//!   sensor and wiping pad, a point mass at the tip) → 1.5 kg, COM 0.21 m
//!   from the elbow, `I_yy = I_zz = 0.0197875`, `Iₓₓ = 0.000375` kg·m².
//!
//! These are the masses of a 0.75 m-reach arm with a 1–2 kg payload; total
//! 3.5 kg moving, peak static shoulder torque 12.9 N·m (arm horizontal).
//!
//! Zero pose: the arm stretched horizontally along +x, tip at
//! `(0.75, 0, 0.30)`. The tool tip is the end of the forearm, `(0.35, 0, 0)`
//! in its frame (link length 0.35 m = elbow to tool tip).
//!
//! Signs: the pitch joints turn about the base y axis with the axis vector
//! `−ŷ`, so that positive `q` is counter-clockwise in the X–Z plane seen
//! with x to the right and z up: **positive `q₁` raises the tip from the
//! horizontal, positive `q₂` bends the forearm up**; `q₂ < 0` is the
//! elbow-up branch (elbow above the shoulder–tip line), the natural posture
//! for reaching down to a table (e.g. `q = (0.3, −1.6)` puts the tip at
//! `(0.476, 0, 0.081)`). The textbook two-link formulas hold (Siciliano et
//! al. 2009, ch. 2): `x = l₁ c₁ + l₂ c₁₂`, `z = h + l₁ s₁ + l₂ s₁₂`.
//! In `spatial3` the base yaw joint turns about `+ẑ`: positive `q₀` swings
//! the arm from +x towards +y; then `x = r cos q₀`, `y = r sin q₀` with `r`
//! the planar reach.
//!
//! Joint limits (the mechanical stops of an arm of this build, carried by
//! the model, [`JointLimits`]): yaw ±[`YAW_LIMIT_DEG`], shoulder
//! ±[`SHOULDER_LIMIT_DEG`], elbow ±[`ELBOW_LIMIT_DEG`] (the forearm cannot
//! fold onto the upper arm).

use super::arm::{ArmModel, Link, GRAVITY};
use super::body::RigidBody;
use super::JointLimits;
use crate::error::{CoreError, Result};
use nalgebra::{Isometry3, Vector3};

/// The preset arms' names, in the order they are offered (the default first).
pub const PRESETS: [&str; 2] = ["planar2", "spatial3"];

/// Shoulder and elbow angles of the elbow-up rest pose, rad: the pitch joints
/// of either preset at `(0.3, −1.6)` put the tip at `(0.476, 0, 0.081)`,
/// 8 cm above the table (a yaw joint, where there is one, at 0).
pub const REST_ELBOW_UP: [f64; 2] = [0.3, -1.6];

/// Height of the shoulder (first pitch joint) above the base origin, m.
pub const SHOULDER_HEIGHT: f64 = 0.30;
/// Upper-arm length, shoulder to elbow, m.
pub const UPPER_ARM_LENGTH: f64 = 0.40;
/// Forearm length, elbow to tool tip, m.
pub const FOREARM_LENGTH: f64 = 0.35;

/// Base yaw joint range of `spatial3`, ± degrees.
pub const YAW_LIMIT_DEG: f64 = 170.0;
/// Shoulder joint range, ± degrees.
pub const SHOULDER_LIMIT_DEG: f64 = 150.0;
/// Elbow joint range, ± degrees.
pub const ELBOW_LIMIT_DEG: f64 = 160.0;

fn upper_arm(offset: Vector3<f64>) -> Link {
    Link {
        axis: -Vector3::y(),
        offset,
        body: RigidBody::cylinder_x(2.0, UPPER_ARM_LENGTH, 0.03),
    }
}

fn forearm() -> Link {
    let tube = RigidBody::cylinder_x(1.2, FOREARM_LENGTH, 0.025);
    let tool = RigidBody::point(0.3, Vector3::new(FOREARM_LENGTH, 0.0, 0.0));
    Link {
        axis: -Vector3::y(),
        offset: Vector3::new(UPPER_ARM_LENGTH, 0.0, 0.0),
        body: tube.combined(&tool),
    }
}

fn arm(links: &[Link], limits_deg: &[f64]) -> ArmModel {
    let tip = Vector3::new(FOREARM_LENGTH, 0.0, 0.0);
    let gravity = Vector3::new(0.0, 0.0, -GRAVITY);
    ArmModel::try_new(links, tip, Isometry3::identity(), gravity)
        .and_then(|a| a.with_joint_limits(JointLimits::symmetric_deg(limits_deg)))
        .expect("the presets are valid")
}

impl ArmModel {
    /// The default arm: two pitch joints about the base y axis, moving in the
    /// X–Z plane (shoulder 0.30 m above the base, links 0.40 m and 0.35 m;
    /// masses, signs and zero pose: [`presets`](super::presets)).
    pub fn planar2() -> ArmModel {
        arm(
            &[upper_arm(Vector3::new(0.0, 0.0, SHOULDER_HEIGHT)), forearm()],
            &[SHOULDER_LIMIT_DEG, ELBOW_LIMIT_DEG],
        )
    }

    /// `planar2` on a base yaw joint about z: a 1.5 kg turret (cylinder of
    /// radius 0.05 m, 0.30 m tall) turns about `+ẑ` at the base origin and
    /// carries the shoulder 0.30 m up; at `q₀ = 0` it is `planar2`.
    pub fn spatial3() -> ArmModel {
        let turret = Link {
            axis: Vector3::z(),
            offset: Vector3::zeros(),
            body: RigidBody::cylinder_z(1.5, SHOULDER_HEIGHT, 0.05),
        };
        arm(
            &[turret, upper_arm(Vector3::new(0.0, 0.0, SHOULDER_HEIGHT)), forearm()],
            &[YAW_LIMIT_DEG, SHOULDER_LIMIT_DEG, ELBOW_LIMIT_DEG],
        )
    }

    /// The preset named `name` (one of [`PRESETS`]).
    pub fn preset(name: &str) -> Result<ArmModel> {
        match name {
            "planar2" => Ok(ArmModel::planar2()),
            "spatial3" => Ok(ArmModel::spatial3()),
            other => Err(CoreError::data(
                "arm",
                None,
                format!("expected one of {}, got {other:?}", PRESETS.join(", ")),
            )),
        }
    }

    /// The rest pose of an arm with `n` joints: [`REST_ELBOW_UP`] on the last
    /// two (pitch) joints, 0 on the others.
    pub fn rest_pose(n: usize) -> Vec<f64> {
        let mut q = vec![0.0; n];
        for (k, v) in REST_ELBOW_UP.iter().rev().enumerate().take(n) {
            q[n - 1 - k] = *v;
        }
        q
    }
}
