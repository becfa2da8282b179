//! Sensor models: Gaussian white noise and a constant bias on the tip force
//! sensor, white noise on the encoders and the joint-torque sensors, from
//! the crate's seeded generator ([`Rng`](crate::rng::Rng)), so a run is
//! reproducible bit for bit for a seed.

use crate::error::{CoreError, Result};
use nalgebra::Vector3;

/// What the sensors add to the true values. All zero by default (ideal).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SensorConfig {
    /// Standard deviation of the force sensor's noise per axis, N.
    pub force_noise: f64,
    /// Constant bias of the force sensor (base frame), N.
    pub force_bias: Vector3<f64>,
    /// Standard deviation of the link and motor encoders' noise, rad.
    pub angle_noise: f64,
    /// Standard deviation of the joint-torque sensors' noise, N·m.
    pub torque_noise: f64,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl SensorConfig {
    /// Checks that every value is finite and every deviation ≥ 0.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("force_noise", self.force_noise),
            ("angle_noise", self.angle_noise),
            ("torque_noise", self.torque_noise),
        ] {
            if !v.is_finite() || v < 0.0 {
                return Err(CoreError::data(
                    format!("sensors.{name}"),
                    None,
                    format!("must be finite and ≥ 0, got {v}"),
                ));
            }
        }
        if !self.force_bias.iter().all(|v| v.is_finite()) {
            return Err(CoreError::data("sensors.force_bias", None, "must be finite"));
        }
        Ok(())
    }
}
