//! The settings of the analytic contact demonstration that it can honour:
//! finite numbers in their ranges, one or two planes that are not parallel,
//! and a recording of at most [`MAX_SAMPLES`] samples.

use super::task_config::ContactTaskConfig;
use crate::{CoreError, Result};

/// Most samples [`try_contact_task`](super::try_contact_task) generates
/// (2.8 h at 1 kHz; each sample holds ~20 floats).
pub const MAX_SAMPLES: f64 = 1e7;

fn finite(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(CoreError::data(
            field,
            None,
            format!("expected a finite value, got {v}"),
        ))
    }
}

fn at_least(field: &str, v: f64, lo: f64, strict: bool) -> Result<()> {
    let ok = finite(field, v)? > lo || (!strict && v == lo);
    if ok {
        Ok(())
    } else {
        let op = if strict { ">" } else { ">=" };
        Err(CoreError::data(
            field,
            None,
            format!("expected a value {op} {lo}, got {v}"),
        ))
    }
}

impl ContactTaskConfig {
    /// Length of the recording this configuration generates, s.
    pub fn duration(&self) -> f64 {
        let contact = 1.2 + 0.6 + self.strokes as f64 * self.stroke_time + 0.8;
        0.5 + self.contacts as f64 * contact + 1.2 + 0.5
    }

    /// Checks every setting (see the module docs).
    ///
    /// # Errors
    /// [`CoreError::Data`] naming the first setting out of range.
    pub fn validate(&self) -> Result<()> {
        let s = &self.surfaces;
        if !(1..=2).contains(&s.len()) {
            return Err(CoreError::data(
                "surfaces",
                None,
                format!("expected 1 or 2 planes, got {}", s.len()),
            ));
        }
        for (i, p) in s.iter().enumerate() {
            let name = |what: &str| format!("surfaces[{i}].{what}");
            for v in p.point {
                finite(&name("point"), v)?;
            }
            let len = p.normal.iter().map(|v| v * v).sum::<f64>().sqrt();
            let unit = (len - 1.0).abs() <= 1e-6; // false for NaN too
            if !unit {
                return Err(CoreError::data(
                    name("normal"),
                    None,
                    format!("expected a unit vector, got length {len}"),
                ));
            }
            at_least(&name("stiffness"), p.stiffness, 0.0, true)?;
            at_least(&name("damping"), p.damping, 0.0, false)?;
            at_least(&name("friction"), p.friction, 0.0, false)?;
        }
        if s.len() == 2 {
            let c: f64 = (0..3).map(|a| s[0].normal[a] * s[1].normal[a]).sum();
            if 1.0 - c * c <= 1e-9 {
                return Err(CoreError::data(
                    "surfaces",
                    None,
                    "the two planes are parallel: no edge",
                ));
            }
        }
        at_least("rate", self.rate, 0.0, true)?;
        at_least("force_noise", self.force_noise, 0.0, false)?;
        at_least("position_noise", self.position_noise, 0.0, false)?;
        for v in self.force_bias {
            finite("force_bias", v)?;
        }
        let [lo, hi] = self.force_range;
        at_least("force_range", lo, 0.0, false)?;
        at_least("force_range", hi, lo, false)?;
        at_least("stroke_length", self.stroke_length, 0.0, true)?;
        at_least("stroke_time", self.stroke_time, 0.0, true)?;
        if let Some(a) = self.lateral_amplitude {
            at_least("lateral_amplitude", a, 0.0, false)?;
        }
        at_least("stick_velocity", self.stick_velocity, 0.0, true)?;
        at_least("approach_height", self.approach_height, 0.0, true)?;
        let samples = self.duration() * self.rate;
        let fits = samples <= MAX_SAMPLES; // false for NaN too
        if !fits {
            return Err(CoreError::data(
                "rate",
                None,
                format!(
                    "{} s at {} Hz is {samples:.3e} samples, more than {MAX_SAMPLES:e} (fewer strokes, contacts or a lower rate)",
                    self.duration(),
                    self.rate
                ),
            ));
        }
        Ok(())
    }
}
