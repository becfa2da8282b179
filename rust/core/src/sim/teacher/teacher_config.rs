//! What a teacher run is built from: the scene, the seed, the sensors'
//! noise, the motors and their torque feedback, and the hand.

use super::hand::Hand;
use super::scenario::Scenario;
use crate::error::{CoreError, Result};
use crate::sim::{Environment, MotorParams};
use nalgebra::Vector3;

/// The sensors' imperfections in a demonstration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DemoNoise {
    /// Force sensor noise, N (σ per axis; default 0.05).
    pub force_std: f64,
    /// Tip position noise, m (σ per axis; default 2e-6).
    pub position_std: f64,
    /// Force sensor bias (base frame), N (default 0).
    pub force_bias: Vector3<f64>,
    /// Encoder noise, rad (default 0).
    pub angle_std: f64,
    /// Joint-torque sensor noise, N·m (default 0).
    pub torque_std: f64,
}

impl Default for DemoNoise {
    fn default() -> Self {
        DemoNoise {
            force_std: 0.05,
            position_std: 2e-6,
            force_bias: Vector3::zeros(),
            angle_std: 0.0,
            torque_std: 0.0,
        }
    }
}

/// What a teacher run is built from.
#[derive(Clone, Debug, PartialEq)]
pub struct TeacherConfig {
    /// The scene.
    pub scenario: Scenario,
    /// Varies the person's pace, strokes, wobble and push; the run is the
    /// same bit for bit for a seed.
    pub seed: u64,
    /// The surfaces (default: the scenario's); the person presses into the first
    /// [`Scenario::pressed_surfaces`] of them wherever they are placed.
    pub environment: Environment,
    /// Sensor noise and bias.
    pub noise: DemoNoise,
    /// One motor per joint (default [`MotorParams::default`]: flexible, no friction).
    pub motors: Vec<MotorParams>,
    /// `B₀/B` of the joint-torque feedback, in (0, 1] (default 1/3; 1 = off).
    pub inertia_ratio: f64,
    /// The hand.
    pub hand: Hand,
}

impl TeacherConfig {
    /// The defaults for `scenario` and `seed`.
    pub fn new(scenario: Scenario, seed: u64) -> TeacherConfig {
        TeacherConfig {
            scenario,
            seed,
            environment: scenario.environment(),
            noise: DemoNoise::default(),
            motors: vec![MotorParams::default(); scenario.arm().n()],
            inertia_ratio: 1.0 / 3.0,
            hand: Hand::default(),
        }
    }
}

fn check(field: &str, v: f64, ok: bool, reason: &str) -> Result<()> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(CoreError::data(field, None, format!("{reason}, got {v}")))
    }
}

impl TeacherConfig {
    /// Checks the parameters the plant does not check itself.
    pub fn validate(&self) -> Result<()> {
        let n = &self.noise;
        for (name, v) in [
            ("noise.force_std", n.force_std),
            ("noise.position_std", n.position_std),
            ("noise.angle_std", n.angle_std),
            ("noise.torque_std", n.torque_std),
        ] {
            check(name, v, v >= 0.0, "must be finite and ≥ 0")?;
        }
        if !n.force_bias.iter().all(|v| v.is_finite()) {
            return Err(CoreError::data("noise.force_bias", None, "must be finite"));
        }
        let r = self.inertia_ratio;
        check("inertia_ratio", r, r > 0.0 && r <= 1.0, "must lie in (0, 1]")?;
        let h = &self.hand;
        check(
            "hand.stiffness",
            h.stiffness,
            h.stiffness > 0.0,
            "must be finite and > 0",
        )?;
        check("hand.damping", h.damping, h.damping >= 0.0, "must be finite and ≥ 0")?;
        check(
            "hand.push_damping",
            h.push_damping,
            h.push_damping > 0.0,
            "must be finite and > 0",
        )
    }
}
