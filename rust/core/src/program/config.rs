//! Settings of [`segment`](super::segment) and the per-sample analysis it can return.

use crate::error::{CoreError, Result};
use crate::estimation::impedance::{ImpedanceConfig, ImpedanceEstimate};

/// Settings of the segmentation. Thresholds left `None` adapt to the data.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentConfig {
    /// Impedance estimation (window 0.3 s, model `K`, …).
    pub impedance: ImpedanceConfig,
    /// Contact on above this force magnitude, N. Default: `max(10 σ_f, 0.1 F₉₅)`
    /// with `σ_f` the free-space force noise and `F₉₅` the 95th percentile of
    /// the force magnitude.
    pub f_on: Option<f64>,
    /// Contact off below this force, N. Default `f_on / 2`.
    pub f_off: Option<f64>,
    /// Minimum dwell in each contact state, s (shorter touches are dropped,
    /// shorter gaps bridged). Default 0.03 s.
    pub dwell: f64,
    /// A direction is constrained when its singular value is at least this
    /// fraction of the window's largest. Default 0.2.
    pub constrained_ratio: f64,
    /// A stiff direction counts as a surface only when the contact's mean
    /// force pushes along it by at least this share of its magnitude
    /// (friction, bounded by `μ F_n` and reversing with the strokes, stays
    /// well below: `μ/√(1+μ²)` ≈ 0.29 at μ = 0.3 while sliding one way, far
    /// less on average). Default 0.4.
    pub push_share: f64,
    /// Shortest stretch of one set of constrained directions inside a
    /// contact, s; shorter stretches (stroke reversals) join a neighbour.
    /// Default 0.3 s.
    pub min_segment: f64,
    /// Boundaries are refined to where the force along the contact's mean
    /// force direction leaves the noise: this many noise σ. Default 4. When
    /// that level exceeds 3 % of the force scale (a noisy sensor), the force
    /// is averaged over up to 20 ms first and the level divided by the
    /// square root of the samples averaged; dips shorter than 5 ms do not
    /// end a contact.
    pub onset_sigmas: f64,
    /// The free-space force bias, N; `None` estimates it (median of the
    /// force away from contact).
    pub force_bias: Option<[f64; 3]>,
    /// Rate of the stored paths and force profiles, Hz. Default 100.
    pub path_rate: f64,
}

impl Default for SegmentConfig {
    fn default() -> Self {
        SegmentConfig {
            impedance: ImpedanceConfig::default(),
            f_on: None,
            f_off: None,
            dwell: 0.03,
            constrained_ratio: 0.2,
            push_share: 0.4,
            min_segment: 0.3,
            onset_sigmas: 4.0,
            force_bias: None,
            path_rate: 100.0,
        }
    }
}

impl SegmentConfig {
    /// Checks the settings that the impedance estimate does not.
    pub fn check(&self) -> Result<()> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(CoreError::data(name, None, format!("must be finite and > 0, got {v}")))
            }
        };
        let nonneg = |name: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(CoreError::data(name, None, format!("must be finite and >= 0, got {v}")))
            }
        };
        nonneg("dwell", self.dwell)?;
        nonneg("min_segment", self.min_segment)?;
        nonneg("onset_sigmas", self.onset_sigmas)?;
        positive("path_rate", self.path_rate)?;
        if !(self.push_share > 0.0 && self.push_share < 1.0) {
            return Err(CoreError::data(
                "push_share",
                None,
                format!("must be in (0, 1), got {}", self.push_share),
            ));
        }
        if !(self.constrained_ratio > 0.0 && self.constrained_ratio < 1.0) {
            return Err(CoreError::data(
                "constrained_ratio",
                None,
                format!("must be in (0, 1), got {}", self.constrained_ratio),
            ));
        }
        if let Some(v) = self.f_on {
            positive("f_on", v)?;
        }
        if let Some(v) = self.f_off {
            nonneg("f_off", v)?;
        }
        if let (Some(on), Some(off)) = (self.f_on, self.f_off) {
            if off >= on {
                return Err(CoreError::data(
                    "f_off",
                    None,
                    format!("must be < f_on = {on}, got {off}"),
                ));
            }
        }
        if let Some(b) = self.force_bias {
            if b.iter().any(|x| !x.is_finite()) {
                return Err(CoreError::data("force_bias", None, "non-finite value"));
            }
        }
        Ok(())
    }
}

/// Per-sample diagnostics of a segmentation, for figures and debugging.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// The impedance estimate the constraints came from.
    pub estimate: ImpedanceEstimate,
    /// Contact after boundary refinement (what the program's contact segments cover).
    pub contact: Vec<bool>,
    /// Contact by the force hysteresis alone, before refinement.
    pub raw_contact: Vec<bool>,
    /// Force magnitude with the bias removed, N.
    pub force_magnitude: Vec<f64>,
    /// Singular values of each window's stiffness, N/m, descending; NaN where
    /// the window is not identifiable.
    pub singular_values: Vec<[f64; 3]>,
    /// Constrained directions per window (0 where not identifiable, in free
    /// space, or weak compared with the contacts' stiffness).
    pub n_constrained: Vec<u8>,
}
