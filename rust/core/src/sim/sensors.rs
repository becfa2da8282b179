//! Sensor models: Gaussian white noise and a constant bias on the tip force
//! sensor, white noise on the encoders and the joint-torque sensors, from a
//! seeded generator (SplitMix64, Steele et al. 2014, with the Box–Muller
//! transform), so a run is reproducible bit for bit for a seed.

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

/// A seeded source of standard normal samples (allocation-free).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    state: u64,
    spare: Option<f64>,
}

impl Noise {
    /// A generator for `seed`.
    pub fn new(seed: u64) -> Noise {
        Noise {
            state: seed,
            spare: None,
        }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform sample in (0, 1].
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal sample.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let phi = std::f64::consts::TAU * v;
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }

    /// `sigma` times a standard normal sample (no draw when `sigma == 0`).
    pub fn scaled(&mut self, sigma: f64) -> f64 {
        if sigma == 0.0 {
            0.0
        } else {
            sigma * self.normal()
        }
    }
}
