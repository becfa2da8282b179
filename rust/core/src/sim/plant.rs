//! The simulated plant: rapier links (the private `rapier_arm` module),
//! one motor and transmission per joint ([`motor`](super::motor)), the
//! contact law against the [`Environment`](super::Environment) ([`contact_law`](super::contact_law)) and
//! the sensors ([`sensors`](super::sensors)), stepped together at `dt`.
//!
//! One [`Plant::step`] of `dt` runs `link_substeps` rapier steps of
//! `h = dt / link_substeps`; in each, the contact force is evaluated at the
//! current tip and applied there, and every flexible joint's motor runs
//! `motor_substeps` implicit substeps against the linearly extrapolated link,
//! handing the link its mean joint torque. A step allocates nothing, rapier
//! included, once the links step through rapier's multibody-only step (all
//! but the first step after a reset, unless a rigid joint has dry friction;
//! `tests/sim_step_allocations.rs`); rapier's pipeline step makes about 20
//! small allocations.

use super::contact_law::{ContactForce, ContactState};
use super::motor::{MotorParams, MotorState};
use super::plant_config::PlantConfig;
use super::rapier_arm::RapierArm;
use super::readings::PlantReadings;
use crate::error::{CoreError, Result};
use crate::model::{ArmModel, JointVector, MAX_JOINTS};
use crate::rng::Rng;
use nalgebra::{DMatrix, Vector3};

/// A simulated arm in its environment.
pub struct Plant {
    arm: ArmModel,
    rapier: RapierArm,
    config: PlantConfig,
    motors: [MotorParams; MAX_JOINTS],
    rotors: [MotorState; MAX_JOINTS],
    contacts: Vec<ContactState>,
    noise: Rng,
    t: f64,
    tau_m: JointVector,
    readings: PlantReadings,
}

impl Plant {
    /// A plant of `arm` at rest at `q = 0` (see [`reset`](Self::reset)).
    ///
    /// Fails with a [`CoreError::Data`] naming the field for a wrong number
    /// of motors, invalid motor, surface or sensor parameters, a
    /// non-positive `dt`, zero substeps, or a flexible joint too stiff for
    /// the link step (`h √(K_j/I) > 1` or `h D_j / I > 1` with `I` the
    /// joint's apparent link inertia at `q = 0`; add `link_substeps`).
    pub fn new(arm: ArmModel, config: PlantConfig) -> Result<Plant> {
        let n = arm.n();
        if config.motors.len() != n {
            let reason = format!("expected one motor per joint ({n}), got {}", config.motors.len());
            return Err(CoreError::data("motors", None, reason));
        }
        for (i, m) in config.motors.iter().enumerate() {
            m.validate(&format!("motors[{i}]"))?;
        }
        config.environment.validate()?;
        config.sensors.validate()?;
        if !(config.dt.is_finite() && config.dt > 0.0) {
            return Err(CoreError::data(
                "dt",
                None,
                format!("must be finite and > 0 s, got {}", config.dt),
            ));
        }
        for (name, v) in [
            ("link_substeps", config.link_substeps),
            ("motor_substeps", config.motor_substeps),
        ] {
            if v == 0 {
                return Err(CoreError::data(name, None, "must be ≥ 1"));
            }
        }
        if !(1..=16).contains(&config.solver_substeps) {
            let why = format!("must be in 1..=16, got {}", config.solver_substeps);
            return Err(CoreError::data("solver_substeps", None, why));
        }
        let h = config.dt / config.link_substeps as f64;
        let apparent = apparent_inertia(&arm);
        let mut motors = [MotorParams::ideal(); MAX_JOINTS];
        let (mut armature, mut damping, mut friction) =
            (JointVector::zeros(), JointVector::zeros(), JointVector::zeros());
        for (i, m) in config.motors.iter().enumerate() {
            motors[i] = *m;
            if m.rigid {
                (armature[i], damping[i], friction[i]) = (m.rotor_inertia, m.viscous, m.coulomb);
            } else if h * (m.stiffness / apparent[i]).sqrt() > 1.0 || h * m.damping / apparent[i] > 1.0 {
                let reason = format!(
                    "joint stiffness {} N·m/rad / damping {} N·m·s/rad too large for a link step of {h} s \
                     (apparent link inertia {:.4} kg·m²): raise link_substeps",
                    m.stiffness, m.damping, apparent[i]
                );
                return Err(CoreError::data(format!("motors[{i}]"), None, reason));
            }
        }
        let mut rapier = RapierArm::new(&arm, h, config.solver_substeps)?;
        rapier.set_joint_terms(&armature, &damping, &friction);
        let contacts = vec![ContactState::default(); config.environment.surfaces.len()];
        let noise = Rng::new(config.sensors.seed);
        let mut plant = Plant {
            arm,
            rapier,
            config,
            motors,
            rotors: [MotorState::default(); MAX_JOINTS],
            contacts,
            noise,
            t: 0.0,
            tau_m: JointVector::zeros(),
            readings: PlantReadings::default(),
        };
        plant.reset(&JointVector::zeros(), &JointVector::zeros())?;
        Ok(plant)
    }

    /// Puts the links at `q` moving at `qd`, time 0, no contact history, the
    /// noise generator at its seed. Each flexible joint's rotor moves with
    /// the link and its spring is pre-loaded with the gravity torque,
    /// `θ = q + g(q)/K_j`, so an arm whose motors deliver `g(q)` starts in
    /// equilibrium.
    pub fn reset(&mut self, q: &JointVector, qd: &JointVector) -> Result<()> {
        let n = self.arm.n();
        if let Some(i) = (0..n).find(|&i| !q[i].is_finite() || !qd[i].is_finite()) {
            return Err(CoreError::data("q", Some(i), "q and qd must be finite"));
        }
        self.rapier.set_state(q, qd);
        let g = self.arm.gravity_torques(&self.arm.kinematics(q));
        for i in 0..n {
            let preload = if self.motors[i].rigid {
                0.0
            } else {
                g[i] / self.motors[i].stiffness
            };
            self.rotors[i] = MotorState {
                theta: q[i] + preload,
                theta_dot: qd[i],
            };
        }
        self.contacts.iter_mut().for_each(ContactState::reset);
        self.noise = Rng::new(self.config.sensors.seed);
        self.t = 0.0;
        self.tau_m = JointVector::zeros();
        self.read();
        Ok(())
    }

    /// Overrides the rotors' state (`θ`, `θ̇`) of the flexible joints.
    pub fn set_motor_state(&mut self, theta: &JointVector, theta_dot: &JointVector) -> Result<()> {
        let n = self.arm.n();
        if let Some(i) = (0..n).find(|&i| !theta[i].is_finite() || !theta_dot[i].is_finite()) {
            return Err(CoreError::data("theta", Some(i), "theta and theta_dot must be finite"));
        }
        for i in 0..n {
            self.rotors[i] = MotorState {
                theta: theta[i],
                theta_dot: theta_dot[i],
            };
        }
        self.read();
        Ok(())
    }

    /// Advances `dt` under the motor torques `tau_motor` (N·m, held over the
    /// step); fails, changing nothing, on a non-finite torque.
    pub fn step(&mut self, tau_motor: &JointVector) -> Result<()> {
        self.step_with_external_force(tau_motor, &Vector3::zeros())
    }

    /// [`step`](Self::step) with an external force `f_tip` (N, base frame,
    /// held over the step) acting **on the tool** at the tip beside the
    /// contact force — a person's hand guiding the arm. Allocation-free;
    /// fails, changing nothing, on a non-finite torque or force.
    pub fn step_with_external_force(&mut self, tau_motor: &JointVector, f_tip: &Vector3<f64>) -> Result<()> {
        let n = self.arm.n();
        if let Some(i) = (0..n).find(|&i| !tau_motor[i].is_finite()) {
            return Err(CoreError::data(
                "tau_motor",
                Some(i),
                format!("non-finite torque {}", tau_motor[i]),
            ));
        }
        if let Some(i) = (0..3).find(|&i| !f_tip[i].is_finite()) {
            return Err(CoreError::data(
                "f_tip",
                Some(i),
                format!("non-finite force {}", f_tip[i]),
            ));
        }
        self.tau_m = *tau_motor;
        let h = self.config.dt / self.config.link_substeps as f64;
        let hm = h / self.config.motor_substeps as f64;
        for s in 0..self.config.link_substeps {
            let (q, qd) = (self.rapier.q(), self.rapier.qd());
            // The first substep starts from the state `read` has just evaluated
            // (every state change ends in `read`): reuse its true tip state.
            let (tip, v) = if s == 0 {
                (self.readings.tip, self.readings.tip_velocity)
            } else {
                let k = self.arm.kinematics(&q);
                (k.tip(), k.tip_velocity(&qd))
            };
            let mut f_tool = *f_tip;
            for (state, surface) in self.contacts.iter_mut().zip(&self.config.environment.surfaces) {
                f_tool += state.update(surface, &tip, &v).on_tool;
            }
            let mut tau_link = JointVector::zeros();
            for i in 0..n {
                let (p, tau) = (&self.motors[i], tau_motor[i]);
                tau_link[i] = if p.rigid {
                    tau
                } else {
                    self.rotors[i].advance(p, tau, q[i], qd[i], hm, self.config.motor_substeps)
                };
            }
            self.rapier.step(&tau_link, &f_tool, &tip);
        }
        self.t += self.config.dt;
        self.read();
        Ok(())
    }

    /// Steps the links through rapier's whole pipeline (`PhysicsWorld::step`)
    /// on every step when `always`; by default (`false`) they step through
    /// rapier's multibody-only step wherever it applies, which gives the same
    /// results bit for bit at a fraction of the cost
    /// (`tests/sim_multibody_step_matches_pipeline.rs`). For that test and for
    /// checking a rapier upgrade.
    pub fn set_pipeline_step(&mut self, always: bool) {
        self.rapier.set_pipeline_step(always);
    }

    /// The latest readings.
    pub fn readings(&self) -> &PlantReadings {
        &self.readings
    }

    /// The arm's model.
    pub fn arm(&self) -> &ArmModel {
        &self.arm
    }

    /// The configuration the plant was built with.
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// The true contact forces on the tool at the current state, one per
    /// surface (evaluated on copies: the stick–slip state is not advanced).
    pub fn contact_force(&self, surface: usize) -> Option<ContactForce> {
        let r = &self.readings;
        let mut state = *self.contacts.get(surface)?;
        Some(state.update(&self.config.environment.surfaces[surface], &r.tip, &r.tip_velocity))
    }

    fn read(&mut self) {
        let n = self.arm.n();
        let (q, qd) = (self.rapier.q(), self.rapier.qd());
        let k = self.arm.kinematics(&q);
        let (tip, tip_velocity) = (k.tip(), k.tip_velocity(&qd));
        let (mut f_tool, mut penetration) = (Vector3::zeros(), 0.0_f64);
        for (state, surface) in self.contacts.iter().zip(&self.config.environment.surfaces) {
            let mut copy = *state;
            let c = copy.update(surface, &tip, &tip_velocity);
            f_tool += c.on_tool;
            penetration = penetration.max(c.penetration);
        }
        let s = self.config.sensors;
        let r = &mut self.readings;
        (r.t, r.qd, r.tip, r.tip_velocity, r.penetration) = (self.t, qd, tip, tip_velocity, penetration);
        for i in 0..n {
            let (p, rotor) = (&self.motors[i], &self.rotors[i]);
            let (theta, theta_dot, tau_j) = if p.rigid {
                (q[i], qd[i], self.tau_m[i])
            } else {
                (rotor.theta, rotor.theta_dot, rotor.joint_torque(p, q[i], qd[i]))
            };
            r.q[i] = q[i] + self.noise.scaled(s.angle_noise);
            r.theta[i] = theta + self.noise.scaled(s.angle_noise);
            r.theta_dot[i] = theta_dot;
            r.tau_j[i] = tau_j + self.noise.scaled(s.torque_noise);
        }
        r.force_true = -f_tool;
        for a in 0..3 {
            r.force[a] = r.force_true[a] + s.force_bias[a] + self.noise.scaled(s.force_noise);
        }
    }
}

/// Each joint's apparent link inertia `1 / (M⁻¹)ᵢᵢ` at `q = 0` (what a
/// joint spring drives when the other joints are free); `M_ii` if singular.
fn apparent_inertia(arm: &ArmModel) -> [f64; MAX_JOINTS] {
    let n = arm.n();
    let m = arm.mass_matrix(&arm.kinematics(&JointVector::zeros()));
    let block = DMatrix::from_fn(n, n, |i, j| m[(i, j)]);
    let inverse = block.clone().try_inverse();
    let mut out = [1.0; MAX_JOINTS];
    for (i, o) in out.iter_mut().enumerate().take(n) {
        *o = match &inverse {
            Some(inv) if inv[(i, i)] > 0.0 => 1.0 / inv[(i, i)],
            _ => block[(i, i)],
        };
    }
    out
}
