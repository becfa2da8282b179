//! Safety: per-joint torque saturation (clamps and reports which joints),
//! and limits on the measured tip force, the tip speed and the joint speeds
//! that latch a stop with its reason until [`Safety::reset`]. A non-finite
//! measurement also latches a stop.

use super::ArmState;
use crate::error::{CoreError, Result};
use crate::model::{JointVector, MAX_JOINTS};
use std::fmt;

/// The limits; `f64::INFINITY` disables one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SafetyLimits {
    /// Per-joint motor torque bound `|τᵢ| ≤ torqueᵢ`, N·m (> 0).
    pub torque: JointVector,
    /// Bound on the measured tip force magnitude `|f|`, N (> 0).
    pub force: f64,
    /// Bound on the tip speed `|ẋ|`, m/s (> 0).
    pub tip_speed: f64,
    /// Bound on every joint speed `|q̇ᵢ|`, rad/s (> 0).
    pub joint_speed: f64,
}

impl SafetyLimits {
    /// No limits at all.
    pub fn unlimited() -> Self {
        SafetyLimits {
            torque: JointVector::from_element(f64::INFINITY),
            force: f64::INFINITY,
            tip_speed: f64::INFINITY,
            joint_speed: f64::INFINITY,
        }
    }

    /// Checks that every limit of the first `n` joints is > 0 (NaN is not).
    pub fn validate(&self, n: usize) -> Result<()> {
        let positive = |v: f64| v > 0.0;
        if let Some(i) = self.torque.iter().take(n).position(|t| !positive(*t)) {
            return Err(CoreError::data(
                "torque",
                Some(i),
                format!("limit must be > 0, got {}", self.torque[i]),
            ));
        }
        for (field, v) in [
            ("force", self.force),
            ("tip_speed", self.tip_speed),
            ("joint_speed", self.joint_speed),
        ] {
            if !positive(v) {
                return Err(CoreError::data(field, None, format!("limit must be > 0, got {v}")));
            }
        }
        Ok(())
    }
}

/// Why a run was stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopReason {
    /// The measured tip force exceeded its limit.
    ForceLimit {
        /// `|f|`, N.
        force: f64,
        /// The limit, N.
        limit: f64,
    },
    /// The tip moved faster than its limit.
    TipSpeedLimit {
        /// `|ẋ|`, m/s.
        speed: f64,
        /// The limit, m/s.
        limit: f64,
    },
    /// A joint moved faster than the limit.
    JointSpeedLimit {
        /// The joint's index.
        joint: usize,
        /// `|q̇ᵢ|`, rad/s.
        speed: f64,
        /// The limit, rad/s.
        limit: f64,
    },
    /// A measurement (q, q̇, τⱼ or the force) was NaN or infinite.
    NonFiniteState,
}

impl fmt::Display for StopReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            StopReason::ForceLimit { force, limit } => {
                write!(f, "tip force {force:.3} N exceeded the limit of {limit} N")
            }
            StopReason::TipSpeedLimit { speed, limit } => {
                write!(f, "tip speed {speed:.3} m/s exceeded the limit of {limit} m/s")
            }
            StopReason::JointSpeedLimit { joint, speed, limit } => {
                write!(
                    f,
                    "joint {joint} speed {speed:.3} rad/s exceeded the limit of {limit} rad/s"
                )
            }
            StopReason::NonFiniteState => write!(f, "a measurement was not finite (NaN or infinite)"),
        }
    }
}

/// Which joints a saturation clamped (a bit per joint).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Saturation(u8);

impl Saturation {
    /// Whether any joint was clamped.
    pub fn any(self) -> bool {
        self.0 != 0
    }

    /// Whether joint `i` was clamped.
    pub fn joint(self, i: usize) -> bool {
        i < MAX_JOINTS && self.0 & (1 << i) != 0
    }

    /// How many joints were clamped.
    pub fn count(self) -> u32 {
        self.0.count_ones()
    }

    /// The bit mask (bit i = joint i).
    pub fn mask(self) -> u8 {
        self.0
    }
}

/// The limits of one arm with the latched stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Safety {
    limits: SafetyLimits,
    n: usize,
    stop: Option<StopReason>,
}

impl Safety {
    /// Safety for an arm of `n` joints; fails on a non-positive limit.
    pub fn try_new(limits: SafetyLimits, n: usize) -> Result<Self> {
        if n == 0 || n > MAX_JOINTS {
            return Err(CoreError::data(
                "n",
                None,
                format!("expected 1 to {MAX_JOINTS} joints, got {n}"),
            ));
        }
        limits.validate(n)?;
        Ok(Safety { limits, n, stop: None })
    }

    /// Checks one measurement (`tip_speed` = `|ẋ|` from the kinematics) and
    /// returns the latched stop, if any. The first violation latches; later
    /// ones do not replace it.
    #[inline]
    pub fn check(&mut self, state: &ArmState, tip_speed: f64) -> Option<StopReason> {
        if self.stop.is_some() {
            return self.stop;
        }
        let n = self.n;
        let finite = |v: &JointVector| v.iter().take(n).all(|x| x.is_finite());
        let l = &self.limits;
        let force = state.force.norm();
        self.stop = if !(finite(&state.q)
            && finite(&state.qd)
            && finite(&state.tau_j)
            && force.is_finite()
            && tip_speed.is_finite())
        {
            Some(StopReason::NonFiniteState)
        } else if force > l.force {
            Some(StopReason::ForceLimit { force, limit: l.force })
        } else if tip_speed > l.tip_speed {
            Some(StopReason::TipSpeedLimit {
                speed: tip_speed,
                limit: l.tip_speed,
            })
        } else {
            (0..n)
                .find(|&i| state.qd[i].abs() > l.joint_speed)
                .map(|joint| StopReason::JointSpeedLimit {
                    joint,
                    speed: state.qd[joint].abs(),
                    limit: l.joint_speed,
                })
        };
        self.stop
    }

    /// Clamps each joint torque into `[−limitᵢ, limitᵢ]` (a non-finite
    /// torque becomes 0) and reports which joints were changed.
    #[inline]
    pub fn saturate(&self, tau: &mut JointVector) -> Saturation {
        let mut mask = 0u8;
        for i in 0..self.n {
            let limit = self.limits.torque[i];
            let t = tau[i];
            let clamped = if t.is_finite() { t.clamp(-limit, limit) } else { 0.0 };
            if clamped != t || !t.is_finite() {
                mask |= 1 << i;
                tau[i] = clamped;
            }
        }
        Saturation(mask)
    }

    /// The latched stop, if any.
    pub fn stop(&self) -> Option<StopReason> {
        self.stop
    }

    /// Clears the latched stop (an operator's acknowledgement).
    pub fn reset(&mut self) {
        self.stop = None;
    }

    /// The limits.
    pub fn limits(&self) -> &SafetyLimits {
        &self.limits
    }
}
