//! One joint's motor and flexible transmission (Spong 1987's flexible-joint
//! model): a rotor of reflected inertia `B` at motor angle `θ` (link-side
//! units), coupled to the link angle `q` by a spring–damper,
//!
//! `B θ̈ = τ_m − τ_j − b θ̇ − τ_f`,   `τ_j = K_j (θ − q) + D_j (θ̇ − q̇)`,
//!
//! where `τ_j` is what the joint-torque sensor reads and what drives the
//! link. Friction `b θ̇ + τ_f` acts on the rotor; `τ_f` is Coulomb friction
//! with stiction in Karnopp's (1985) stick–slip form: while `|θ̇| < ε` and
//! the net driving torque `|τ_m − τ_j|` is at most `τ_s`, the rotor is stuck
//! (`θ̇ = 0`); otherwise `τ_f = τ_c sgn(θ̇)` (or `sgn` of the driving torque
//! when starting), and a slip that would reverse the rotor stops it instead.
//!
//! Integration: within one link step the link is extrapolated linearly
//! (`q + q̇ t`) and the motor advanced by `substeps` steps of a semi-implicit
//! Euler in which the spring, the damper and the viscous friction are
//! implicit (unconditionally stable for any `K_j/B`); the link receives the
//! mean `τ_j` over those substeps.
//!
//! The `rigid` option joins motor and link: the motor torque drives the link
//! directly, `B` becomes rapier's joint armature (added link-side inertia),
//! `b` its implicit joint damping and `τ_c` its dry joint friction (rapier's
//! stick–slip friction constraint, static = kinetic: `τ_s` is not used; it
//! is regularised, so a load below the limit still creeps slowly — about
//! 4e-3 rad/s for `planar2` under 65 % of it — use flexible joints where
//! true sticking matters);
//! `K_j`, `D_j` are unused and the torque sensor reads the motor torque.

use crate::error::{CoreError, Result};

/// Below this rotor speed (rad/s) Karnopp's stick test applies.
pub const STICK_VELOCITY: f64 = 1e-3;

/// Parameters of one joint's motor and transmission (link-side units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorParams {
    /// Reflected rotor inertia `B`, kg·m² (> 0 flexible, ≥ 0 rigid).
    pub rotor_inertia: f64,
    /// Joint stiffness `K_j`, N·m/rad (> 0 unless rigid).
    pub stiffness: f64,
    /// Joint damping `D_j`, N·m·s/rad (≥ 0).
    pub damping: f64,
    /// Viscous motor friction `b`, N·m·s/rad (≥ 0).
    pub viscous: f64,
    /// Kinetic Coulomb friction `τ_c`, N·m (≥ 0).
    pub coulomb: f64,
    /// Breakaway (static) friction `τ_s ≥ τ_c`, N·m.
    pub stiction: f64,
    /// Motor and link as one body (see the module docs).
    pub rigid: bool,
}

impl Default for MotorParams {
    /// A small harmonic-drive joint: `B = 0.05` kg·m², `K_j = 5000` N·m/rad,
    /// `D_j = 10` N·m·s/rad, no friction, flexible.
    fn default() -> Self {
        MotorParams {
            rotor_inertia: 0.05,
            stiffness: 5000.0,
            damping: 10.0,
            viscous: 0.0,
            coulomb: 0.0,
            stiction: 0.0,
            rigid: false,
        }
    }
}

impl MotorParams {
    /// A rigid, frictionless joint with no rotor inertia: the motor torque
    /// acts on the link unchanged.
    pub fn ideal() -> MotorParams {
        MotorParams {
            rotor_inertia: 0.0,
            damping: 0.0,
            rigid: true,
            ..MotorParams::default()
        }
    }

    /// Checks finiteness and signs; `field` names it in errors (`"motors[1]"`).
    pub fn validate(&self, field: &str) -> Result<()> {
        let positive = |v: f64| v.is_finite() && (v > 0.0 || (self.rigid && v >= 0.0));
        let nonneg = |v: f64| v.is_finite() && v >= 0.0;
        let checks = [
            ("rotor_inertia", self.rotor_inertia, positive(self.rotor_inertia)),
            ("stiffness", self.stiffness, positive(self.stiffness)),
            ("damping", self.damping, nonneg(self.damping)),
            ("viscous", self.viscous, nonneg(self.viscous)),
            ("coulomb", self.coulomb, nonneg(self.coulomb)),
            (
                "stiction",
                self.stiction,
                nonneg(self.stiction) && self.stiction >= self.coulomb,
            ),
        ];
        for (name, value, ok) in checks {
            if !ok {
                let reason = match name {
                    "stiction" => format!("must be finite and ≥ coulomb ({}), got {value}", self.coulomb),
                    "rotor_inertia" | "stiffness" if !self.rigid => format!("must be finite and > 0, got {value}"),
                    _ => format!("must be finite and ≥ 0, got {value}"),
                };
                return Err(CoreError::data(format!("{field}.{name}"), None, reason));
            }
        }
        Ok(())
    }
}

/// The rotor's state: motor angle and speed (link-side units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotorState {
    /// Motor angle `θ`, rad.
    pub theta: f64,
    /// Motor speed `θ̇`, rad/s.
    pub theta_dot: f64,
}

impl MotorState {
    /// The joint spring's torque `τ_j = K_j (θ − q) + D_j (θ̇ − q̇)`, N·m.
    pub fn joint_torque(&self, p: &MotorParams, q: f64, qd: f64) -> f64 {
        p.stiffness * (self.theta - q) + p.damping * (self.theta_dot - qd)
    }

    /// Advances the rotor by `substeps × h` under the motor torque `tau_m`
    /// with the link at `q + qd t`; returns the mean `τ_j` over the interval
    /// (what the link receives). Flexible joints only.
    pub fn advance(&mut self, p: &MotorParams, tau_m: f64, q: f64, qd: f64, h: f64, substeps: usize) -> f64 {
        let mut sum = 0.0;
        for s in 0..substeps {
            let q_now = q + qd * (s as f64 * h);
            sum += self.joint_torque(p, q_now, qd);
            let q_next = q_now + qd * h;
            // Driving torque on a resting rotor (spring at θ, no speed).
            let drive = tau_m - p.stiffness * (self.theta - q_next) + p.damping * qd;
            let w = self.theta_dot;
            if w.abs() < STICK_VELOCITY && drive.abs() <= p.stiction {
                self.theta_dot = 0.0;
                continue;
            }
            let sign = if w.abs() >= STICK_VELOCITY {
                w.signum()
            } else {
                drive.signum()
            };
            // B(w⁺ − w)/h = τ_m − K(θ + h w⁺ − q⁺) − D(w⁺ − q̇) − b w⁺ − τ_c sgn
            let lhs = 1.0 + (h * h * p.stiffness + h * (p.damping + p.viscous)) / p.rotor_inertia;
            let mut w_next = (w + h * (drive - p.coulomb * sign) / p.rotor_inertia) / lhs;
            if w.abs() >= STICK_VELOCITY && w_next * w < 0.0 && p.coulomb > 0.0 {
                w_next = 0.0; // Coulomb friction stops the rotor, never reverses it
            }
            self.theta_dot = w_next;
            self.theta += h * w_next;
        }
        sum / substeps.max(1) as f64
    }
}
