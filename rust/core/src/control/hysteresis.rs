//! The contact switch: free → contact when a force (a scalar such as the
//! normal-force magnitude) rises above `f_on`, contact → free when it falls
//! below `f_off < f_on`, and never before a minimum dwell time in the current
//! mode has passed (DESIGN.md § Segmentation). The band `[f_off, f_on]`
//! rejects sensor noise; the dwell rejects bounces at the touch.

use crate::error::{CoreError, Result};

/// The two modes of the switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactMode {
    /// No contact: position control everywhere.
    Free,
    /// In contact: the constrained directions are force-controlled.
    Contact,
}

/// A force-threshold switch with hysteresis and a minimum dwell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hysteresis {
    f_on: f64,
    f_off: f64,
    dwell: f64,
    mode: ContactMode,
    time_in_mode: f64,
}

/// Dwell comparisons forgive this much accumulated rounding of `Σ dt`, s.
const TIME_EPS: f64 = 1e-9;

impl Hysteresis {
    /// A switch turning on above `f_on` and off below `f_off` (N, finite,
    /// `f_off < f_on`), staying at least `min_dwell` seconds (finite, ≥ 0) in
    /// each mode. It starts [`ContactMode::Free`], free to switch at once.
    pub fn try_new(f_on: f64, f_off: f64, min_dwell: f64) -> Result<Self> {
        if !f_on.is_finite() || !f_off.is_finite() || f_off >= f_on {
            let reason = format!("need finite thresholds with f_off < f_on, got f_on = {f_on}, f_off = {f_off}");
            return Err(CoreError::data("f_off", None, reason));
        }
        if !(min_dwell.is_finite() && min_dwell >= 0.0) {
            return Err(CoreError::data(
                "min_dwell",
                None,
                format!("must be finite and >= 0 s, got {min_dwell}"),
            ));
        }
        Ok(Hysteresis {
            f_on,
            f_off,
            dwell: min_dwell,
            mode: ContactMode::Free,
            time_in_mode: f64::INFINITY,
        })
    }

    /// Feeds one sample `force` taken `dt` seconds after the previous one and
    /// returns the new mode if the switch changed mode (`None` otherwise). A
    /// NaN force never switches; a negative or non-finite `dt` counts as 0.
    #[inline]
    pub fn update(&mut self, dt: f64, force: f64) -> Option<ContactMode> {
        if dt.is_finite() && dt > 0.0 {
            self.time_in_mode += dt;
        }
        if self.time_in_mode + TIME_EPS < self.dwell {
            return None;
        }
        let next = match self.mode {
            ContactMode::Free if force > self.f_on => ContactMode::Contact,
            ContactMode::Contact if force < self.f_off => ContactMode::Free,
            _ => return None,
        };
        self.mode = next;
        self.time_in_mode = 0.0;
        Some(next)
    }

    /// The current mode.
    pub fn mode(&self) -> ContactMode {
        self.mode
    }

    /// Seconds since the last switch (infinite before the first).
    pub fn time_in_mode(&self) -> f64 {
        self.time_in_mode
    }

    /// Forces `mode`, free to switch at once (a new segment's start).
    pub fn reset(&mut self, mode: ContactMode) {
        self.mode = mode;
        self.time_in_mode = f64::INFINITY;
    }

    /// The thresholds `(f_on, f_off)`, N.
    pub fn thresholds(&self) -> (f64, f64) {
        (self.f_on, self.f_off)
    }

    /// The minimum dwell, s.
    pub fn min_dwell(&self) -> f64 {
        self.dwell
    }
}
