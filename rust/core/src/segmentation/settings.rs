//! The analysis settings: every number the segmentation uses, in one
//! documented struct (unit, meaning and the reason for its default), recorded
//! in the program's `analysis` block and settable from Python and the CLI
//! (`--config FILE`, TOML or JSON: any subset of the fields).
//!
//! No threshold is a fixed number of newtons or metres: forces are compared
//! with the recording's own free-space noise and contact-force scale, and
//! positions with its own position noise and contact band, so a recording
//! scaled by any factor gives the same boundaries.

use serde::{Deserialize, Serialize};

use super::normal_path::NormalPathSettings;
use crate::error::{CoreError, Result};
use crate::estimation::impedance::ImpedanceConfig;

/// What to do with the force of free space (DESIGN.md's `f` is the force on
/// the environment: in free space it should be zero).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FreeSpaceModel {
    /// The force measured in free space (a sensor bias, its drift between
    /// free parts, the pose-dependent weight of a cable) is followed through
    /// every free part and interpolated linearly across each contact; before
    /// the first and after the last free part it is held. Nothing is removed
    /// where no free space was measured (`bias_source: none`).
    Drift,
    /// One constant bias: the free-space force of the first free part.
    Constant,
    /// The force is used as recorded (it is already bias-free).
    None,
}

/// The analysis settings (module docs). `Default` is the documented set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct AnalysisSettings {
    /// Impedance estimation (window 0.3 s, model `K`, Savitzky–Golay
    /// derivatives over 31 ms, excitation SNR 3, …).
    pub impedance: ImpedanceConfig,

    // ---- free space and contact detection
    /// How the free-space force is modelled and removed. Default `drift`.
    pub free_space: FreeSpaceModel,
    /// A known free-space force bias, N; `None` measures it (see `free_space`).
    pub force_bias: Option<[f64; 3]>,
    /// Contact switches on above this force (magnitude above the free-space
    /// force), N. `None`: `max(on_noise_sigmas σ_f, on_scale_fraction F₉₅)`.
    pub f_on: Option<f64>,
    /// Contact switches off below this force, N. `None`: `off_fraction · f_on`.
    pub f_off: Option<f64>,
    /// Automatic `f_on` is at least this many free-space noise σ: a false
    /// switch on pure Gaussian noise is then a 10σ event. Default 10.
    pub on_noise_sigmas: f64,
    /// Automatic `f_on` is at least this fraction of `F₉₅` (the 95th
    /// percentile of the bias-free force): a light touch-down of a press
    /// still switches on, slow free-space wander a tenth of the contact force
    /// does not. Default 0.1.
    pub on_scale_fraction: f64,
    /// Automatic `f_off` as a fraction of `f_on` (hysteresis). Default 0.5.
    pub off_fraction: f64,
    /// Minimum time in each contact state of the hysteresis, s: shorter
    /// touches are dropped and shorter gaps bridged. Default 0.03 s (three
    /// periods of a 100 Hz sensor).
    pub dwell: f64,
    /// Contacts closer than this after the boundary refinement are one
    /// contact (a touch-down bounce), s. Default 0.05 s.
    pub bounce_gap: f64,
    /// The first guess of free space: the quietest fraction of samples (by
    /// force magnitude) of every block of `quiet_block`. Default 0.3.
    pub quiet_fraction: f64,
    /// Block of the first guess, s: long against a contact, short against
    /// the drift of a model-based force estimate over minutes. Default 20 s.
    pub quiet_block: f64,
    /// Samples this close to a contact are not used to measure the
    /// free-space force (onset and release transients), s. Default 0.15 s.
    pub free_margin: f64,
    /// Inside a free part the free-space force is followed by a running
    /// median over this window, s: slower changes are free space (a drift, a
    /// cable's weight in a new pose), faster ones are not. Default 1 s.
    pub baseline_window: f64,
    /// The free-space force next to a contact is the median over this much
    /// of the neighbouring free part, s. Default 0.3 s.
    pub baseline_edge: f64,
    /// The tool has left a surface when it is farther above it than this
    /// many times the contact's own height band (the 95 % spread of its
    /// height over the firmly pressed samples). Default 3.
    pub surface_band_factor: f64,
    /// … and than this many position-noise σ. Default 6.
    pub surface_band_noise_sigmas: f64,
    /// … and than this fraction of the contact's RMS excursion along the
    /// surface: a lift small against the path (a compliant tool's light
    /// touch, a curved part under a flat fit) is a touch that varied, not a
    /// departure. Default 0.2.
    pub surface_lift_fraction: f64,
    /// Whether the tool left a contact's surface is judged against the
    /// surface of its firmly pressed samples: those whose force along the
    /// contact's mean push is at least this fraction of the contact's firm
    /// force (its 95th percentile along the push). A
    /// fraction of the firm force, not a quantile of the contact's samples:
    /// when a slowly erring force estimate merges free stretches into a
    /// contact, they can be most of its samples, but they stay far below
    /// its presses and out of the fit. The boundary walk stops off the same
    /// surface. Default 0.5 (the push's upper half: a light touch's own
    /// samples still pin the plane).
    pub pressed_fraction: f64,

    // ---- boundaries
    /// Boundaries go to where the force along the contact's push leaves the
    /// free-space force just outside the contact by this many noise σ.
    /// Default 4.
    pub onset_sigmas: f64,
    /// … and by this many times that free-space force's own slow wander
    /// (its MAD over `onset_reference` beyond the white noise). Default 3.
    pub onset_wander_factor: f64,
    /// Length of the free-space reference just outside each boundary, s.
    /// Default 0.3 s.
    pub onset_reference: f64,
    /// The reference ends this far from the hysteresis boundary, s (the
    /// rise itself is not reference). Default 0.03 s.
    pub onset_gap: f64,
    /// A boundary walk goes on through dips shorter than this, s (noise near
    /// the level is not the release). Default 0.005 s.
    pub onset_sustain: f64,
    /// A noisy sensor (its level above this fraction of `F₉₅`) is refined on
    /// a moving average, which brings the level down toward it. Default 0.03.
    pub noisy_fraction: f64,
    /// Longest such moving average, s. Default 0.02 s.
    pub max_smoothing: f64,

    // ---- constraints
    /// A direction is constrained when its stiffness is at least this
    /// fraction of the largest. Default 0.2.
    pub constrained_ratio: f64,
    /// A stiff direction counts as a surface only when the contact's mean
    /// force pushes along it by at least this share of its magnitude
    /// (friction, bounded by `μ F_n` and reversing with the strokes, stays
    /// well below: `μ/√(1+μ²)` ≈ 0.29 at μ = 0.3). Default 0.4.
    pub push_share: f64,
    /// Shortest stretch of one set of constrained directions inside a
    /// contact, s; shorter stretches (stroke reversals) join a neighbour.
    /// Default 0.3 s.
    pub min_segment: f64,
    /// A sample slides when faster than this, m/s (far above the velocity
    /// noise of a smoothed position; a stick–slip creep is slower).
    /// Default 0.01 m/s.
    pub slide_speed_min: f64,
    /// … and faster than this fraction of the contact's 90th-percentile
    /// speed (reversals and turns are slow). Default 0.3.
    pub slide_speed_fraction: f64,
    /// … and moving across the force: `|v̂·ĝ| ≤` this (friction alone tilts
    /// the force by at most `atan μ` from the normal). Default 0.5.
    pub slide_across_max: f64,
    /// A force interval is a hand dragging the tool through free space, not
    /// a contact, when at least this share of its samples (net of those
    /// moving the other way) move faster than `slide_speed_min` along the
    /// force, one way (`v̂·f̂` beyond `±drag_alignment`): a surface pushes
    /// across the motion it allows, friction alone is bounded by `μ F_n`,
    /// and a compliant tool's deflection goes both ways. Default 0.5.
    pub drag_share: f64,
    /// … and "along the force" is within `acos` of this of the motion:
    /// friction tilts a contact's force from the normal by `atan μ` only
    /// (31° at μ = 0.6), so a force within 37° of the motion (0.8: friction
    /// above μ = 0.75 on every moving sample) is no surface's. Default 0.8.
    pub drag_alignment: f64,
    /// The sliding path pins the normal when its second principal
    /// excursion across the normal is at least this many times the excursion
    /// along the push (which a compliant tool's deflection and the
    /// penetration produce; a straight stroke's sideways wobble is about as
    /// large). Default 2.
    pub plane_ratio: f64,
    /// A statistical test is significant at this many standard errors
    /// (≈ 0.3 % two-sided for a Gaussian). Default 3.
    pub significance_sigmas: f64,
    /// A normal counts as identified when this many standard errors stay
    /// within `normal_tolerance_deg`. Default 5°.
    pub normal_tolerance_deg: f64,
    /// Two parts of one contact are one surface unless their normals differ
    /// by more than this (and significantly): a curved part turns slowly.
    /// Default 15°.
    pub new_surface_deg: f64,
    /// Rate of the stored paths and force profiles, Hz. Default 100.
    pub path_rate: f64,

    // ---- stream alignment (`segmentation::delay`)
    /// A known delay of the force stream behind the pose stream, s
    /// (positive: the force is late); corrected as given. `None` estimates
    /// it from the contacts.
    pub force_delay: Option<f64>,
    /// The delay is searched within ± this, s. Default 0.25 (a quarter of a
    /// second: two sensors' clocks or buffers, not a re-timed file).
    pub delay_max: f64,
    /// An estimated delay is corrected only when it is at least this, s
    /// (and `significance_sigmas` standard errors). Default 0.005: a
    /// surface's damping makes the push lead the height by d/k, a few ms
    /// (50 N·s/m on 20 kN/m: 2.5 ms), and a shorter delay moves the
    /// boundaries by less than their own resolution.
    pub delay_min: f64,
    /// The normal along the path of a contact on a curved part (its own
    /// group: speeds, windows and the test that the place explains the
    /// turn).
    pub normal_path: NormalPathSettings,
}

impl Default for AnalysisSettings {
    fn default() -> Self {
        AnalysisSettings {
            impedance: ImpedanceConfig::default(),
            free_space: FreeSpaceModel::Drift,
            force_bias: None,
            f_on: None,
            f_off: None,
            on_noise_sigmas: 10.0,
            on_scale_fraction: 0.1,
            off_fraction: 0.5,
            dwell: 0.03,
            bounce_gap: 0.05,
            quiet_fraction: 0.3,
            quiet_block: 20.0,
            free_margin: 0.15,
            baseline_window: 1.0,
            baseline_edge: 0.3,
            surface_band_factor: 3.0,
            surface_band_noise_sigmas: 6.0,
            surface_lift_fraction: 0.2,
            pressed_fraction: 0.5,
            onset_sigmas: 4.0,
            onset_wander_factor: 3.0,
            onset_reference: 0.3,
            onset_gap: 0.03,
            onset_sustain: 0.005,
            noisy_fraction: 0.03,
            max_smoothing: 0.02,
            constrained_ratio: 0.2,
            push_share: 0.4,
            min_segment: 0.3,
            drag_share: 0.5,
            drag_alignment: 0.8,
            slide_speed_min: 0.01,
            slide_speed_fraction: 0.3,
            slide_across_max: 0.5,
            plane_ratio: 2.0,
            significance_sigmas: 3.0,
            normal_tolerance_deg: 5.0,
            new_surface_deg: 15.0,
            path_rate: 100.0,
            force_delay: None,
            delay_max: 0.25,
            delay_min: 0.005,
            normal_path: NormalPathSettings::default(),
        }
    }
}

fn check(name: &str, v: f64, ok: bool, what: &str) -> Result<()> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(CoreError::data(name, None, format!("must be {what}, got {v}")))
    }
}

impl AnalysisSettings {
    /// Checks every setting that the impedance estimate does not; the error
    /// names the setting.
    pub fn check(&self) -> Result<()> {
        let s = self;
        for (name, v) in [
            ("dwell", s.dwell),
            ("bounce_gap", s.bounce_gap),
            ("free_margin", s.free_margin),
            ("min_segment", s.min_segment),
            ("onset_sigmas", s.onset_sigmas),
            ("onset_wander_factor", s.onset_wander_factor),
            ("onset_gap", s.onset_gap),
            ("onset_sustain", s.onset_sustain),
            ("max_smoothing", s.max_smoothing),
            ("slide_speed_min", s.slide_speed_min),
            ("on_noise_sigmas", s.on_noise_sigmas),
            ("delay_min", s.delay_min),
        ] {
            check(name, v, v >= 0.0, "finite and >= 0")?;
        }
        for (name, v) in [
            ("path_rate", s.path_rate),
            ("delay_max", s.delay_max),
            ("baseline_window", s.baseline_window),
            ("quiet_block", s.quiet_block),
            ("baseline_edge", s.baseline_edge),
            ("onset_reference", s.onset_reference),
            ("surface_band_factor", s.surface_band_factor),
            ("surface_band_noise_sigmas", s.surface_band_noise_sigmas),
            ("plane_ratio", s.plane_ratio),
            ("significance_sigmas", s.significance_sigmas),
            ("normal_tolerance_deg", s.normal_tolerance_deg),
            ("new_surface_deg", s.new_surface_deg),
        ] {
            check(name, v, v > 0.0, "finite and > 0")?;
        }
        for (name, v) in [
            ("push_share", s.push_share),
            ("constrained_ratio", s.constrained_ratio),
            ("on_scale_fraction", s.on_scale_fraction),
            ("off_fraction", s.off_fraction),
            ("quiet_fraction", s.quiet_fraction),
            ("noisy_fraction", s.noisy_fraction),
            ("slide_speed_fraction", s.slide_speed_fraction),
            ("slide_across_max", s.slide_across_max),
            ("surface_lift_fraction", s.surface_lift_fraction),
            ("drag_share", s.drag_share),
            ("drag_alignment", s.drag_alignment),
            ("pressed_fraction", s.pressed_fraction),
        ] {
            check(name, v, v > 0.0 && v < 1.0, "in (0, 1)")?;
        }
        if let Some(v) = s.force_delay {
            check(
                "force_delay",
                v,
                v.abs() <= s.delay_max,
                "finite and within ± delay_max",
            )?;
        }
        if let Some(v) = s.f_on {
            check("f_on", v, v > 0.0, "finite and > 0")?;
        }
        if let Some(v) = s.f_off {
            check("f_off", v, v >= 0.0, "finite and >= 0")?;
        }
        if let (Some(on), Some(off)) = (s.f_on, s.f_off) {
            if off >= on {
                return Err(CoreError::data(
                    "f_off",
                    None,
                    format!("must be < f_on = {on}, got {off}"),
                ));
            }
        }
        if let Some(b) = s.force_bias {
            if b.iter().any(|x| !x.is_finite()) {
                return Err(CoreError::data("force_bias", None, "non-finite value"));
            }
        }
        s.normal_path.check()
    }

    /// The settings as JSON (every field).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Parses settings from JSON (any subset of the fields; unknown ones are
    /// refused with their path).
    pub fn from_json(text: &str) -> Result<Self> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let s: AnalysisSettings = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            CoreError::data(format!("settings.{path}"), None, e.into_inner().to_string())
        })?;
        s.check()?;
        Ok(s)
    }
}
