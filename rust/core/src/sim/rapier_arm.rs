//! The arm's links in rapier: a fixed base body and one dynamic body per
//! link, chained by revolute *multibody* (reduced-coordinate) joints built
//! from the [`ArmModel`] — same axes, offsets, masses, centres of mass and
//! inertias, no colliders (the contact law is ours, so rapier never sees a
//! contact). rapier integrates the link dynamics under gravity; joint torques
//! and the tip force are applied as external body loads every step.
//!
//! rapier 0.36 quirks handled here: multibody joints have no torque setter,
//! so a joint torque τ about axis `a` is `+τ a` on the child body and `−τ a`
//! on the parent (the generalised force of body torques `Jᵀ` then is exactly
//! τ on that joint); user forces persist until reset, so they are reset every
//! step; each angular DoF starts with a joint damping of 0.1, zeroed here;
//! the revolute angle lives in `coords()[3]` (the free angular DoF, x of the
//! joint frame) and `apply_displacements` *adds* to the coordinates.
//!
//! Stepping: the arm's multibody is alone in its island (no collider, no
//! impulse joint), so whenever its joints carry no constraint of their own
//! (no rigid joint with dry friction: `Multibody::has_internal_constraints`)
//! a step is `Multibody::step_isolated` — rapier's multibody functions in
//! the order its solver calls them, without the pipeline's bookkeeping;
//! bit-identical to `PhysicsWorld::step` (`vendor/README.md`,
//! `tests/sim_multibody_step_matches_pipeline.rs`). The first step after
//! construction or [`RapierArm::set_state`] still goes through the pipeline:
//! only it computes the links' mass properties from
//! `additional_mass_properties` and processes rapier's user changes.

use super::rapier_conv::{mat_to_rapier, pose_to_rapier, vec_from_rapier, vec_to_rapier};
use crate::error::{CoreError, Result};
use crate::model::{ArmModel, JointVector, MAX_JOINTS};
use nalgebra::Vector3;
use rapier3d_f64::math::Rotation;
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::{
    MultibodyJointHandle, PhysicsWorld, RevoluteJointBuilder, RigidBodyBuilder, RigidBodyHandle,
};

/// Index of a revolute joint's angle in `MultibodyJoint::coords()`.
const REVOLUTE_COORD: usize = 3;

/// The rapier world holding the arm's links.
pub(crate) struct RapierArm {
    world: PhysicsWorld,
    n: usize,
    /// The fixed base body's orientation (it never moves).
    base_rotation: Rotation,
    bodies: [RigidBodyHandle; MAX_JOINTS],
    joints: [MultibodyJointHandle; MAX_JOINTS],
    /// Joint axes in the parent body's frame.
    axes: [Vector3<f64>; MAX_JOINTS],
    /// Generalised-coordinate index of each joint in the multibody.
    dof: [usize; MAX_JOINTS],
    /// The next step must run rapier's whole pipeline (after construction
    /// and `set_state`).
    pipeline_pending: bool,
    /// Every step runs rapier's whole pipeline ([`RapierArm::set_pipeline_step`]).
    pipeline_always: bool,
}

fn internal(reason: &str) -> CoreError {
    CoreError::data("arm", None, format!("rapier could not build the arm: {reason}"))
}

impl RapierArm {
    /// The links of `model` at `q = 0`, stepped by `dt` seconds per step in
    /// `solver_substeps` of rapier's substeps.
    pub(crate) fn new(model: &ArmModel, dt: f64, solver_substeps: usize) -> Result<RapierArm> {
        let mut world = PhysicsWorld::new();
        world.gravity = vec_to_rapier(model.gravity());
        world.integration_parameters.dt = dt;
        // rapier's solver substeps (TGS-soft) integrate the multibody too
        // (PlantConfig::solver_substeps: accuracy against cost).
        world.integration_parameters.num_solver_iterations = solver_substeps;
        let base = world
            .bodies
            .insert(RigidBodyBuilder::fixed().pose(pose_to_rapier(model.base())));
        let kin = model.kinematics(&JointVector::zeros());
        let n = model.n();
        let mut bodies = [base; MAX_JOINTS];
        let mut joints = [MultibodyJointHandle::invalid(); MAX_JOINTS];
        let mut axes = [Vector3::zeros(); MAX_JOINTS];
        for (i, link) in model.links().iter().enumerate() {
            let b = &link.body;
            let mass = MassProperties::with_inertia_matrix(vec_to_rapier(&b.com), b.mass, mat_to_rapier(&b.inertia));
            let body = RigidBodyBuilder::dynamic()
                .pose(pose_to_rapier(&kin.link_pose(i)))
                .additional_mass_properties(mass)
                .can_sleep(false)
                .gyroscopic_forces_enabled(true);
            bodies[i] = world.bodies.insert(body);
            let parent = if i == 0 { base } else { bodies[i - 1] };
            let joint = RevoluteJointBuilder::new(vec_to_rapier(&link.axis))
                .local_anchor1(vec_to_rapier(&link.offset))
                .local_anchor2(vec_to_rapier(&Vector3::zeros()))
                .contacts_enabled(false);
            joints[i] = world
                .multibody_joints
                .insert(parent, bodies[i], joint, true)
                .ok_or_else(|| internal("a multibody joint was refused"))?;
            axes[i] = link.axis;
        }
        let mut dof = [0; MAX_JOINTS];
        let (mb, _) = world
            .multibody_joints
            .get_mut(joints[n - 1])
            .ok_or_else(|| internal("no multibody"))?;
        // The root's type (fixed: no degrees of freedom) is only settled by
        // forward kinematics; until then a fresh multibody counts 6 root DoFs.
        mb.forward_kinematics(&world.bodies, true);
        if mb.ndofs() != n {
            return Err(internal(&format!(
                "expected {n} degrees of freedom, got {}",
                mb.ndofs()
            )));
        }
        for (i, d) in dof.iter_mut().enumerate().take(n) {
            // Links are numbered in insertion order: the fixed base is link 0.
            *d = mb.link(i + 1).ok_or_else(|| internal("missing link"))?.assembly_id();
        }
        mb.damping_mut().fill(0.0);
        // Without colliders there is nothing for continuous collision
        // detection to do; 0 skips its per-step bookkeeping (no effect on the
        // dynamics).
        world.integration_parameters.max_ccd_substeps = 0;
        let base_rotation = world
            .bodies
            .get(base)
            .map(|rb| rb.position().rotation)
            .unwrap_or_default();
        Ok(RapierArm {
            world,
            n,
            base_rotation,
            bodies,
            joints,
            axes,
            dof,
            pipeline_pending: true,
            pipeline_always: false,
        })
    }

    /// Steps every step through rapier's whole pipeline when `always`, else
    /// through the multibody-only step wherever it applies (the default).
    pub(crate) fn set_pipeline_step(&mut self, always: bool) {
        self.pipeline_always = always;
    }

    /// Sets per-DoF armature (added joint inertia, kg·m²), viscous damping
    /// (N·m·s/rad) and dry friction (N·m) in rapier's own implicit joint terms.
    pub(crate) fn set_joint_terms(&mut self, armature: &JointVector, damping: &JointVector, friction: &JointVector) {
        let (n, dof) = (self.n, self.dof);
        if let Some((mb, _)) = self.world.multibody_joints.get_mut(self.joints[n - 1]) {
            for i in 0..n {
                mb.armature_mut()[dof[i]] = armature[i];
                mb.damping_mut()[dof[i]] = damping[i];
                mb.frictions_mut()[dof[i]] = friction[i];
            }
        }
    }

    /// Places the links at `q` moving at `qd`.
    pub(crate) fn set_state(&mut self, q: &JointVector, qd: &JointVector) {
        let (mut disp, current) = ([0.0; MAX_JOINTS], self.q());
        for i in 0..self.n {
            disp[self.dof[i]] = q[i] - current[i];
        }
        let (n, dof) = (self.n, self.dof);
        let world = &mut self.world;
        if let Some((mb, _)) = world.multibody_joints.get_mut(self.joints[n - 1]) {
            mb.apply_displacements(&disp[..mb.ndofs()]);
            let mut v = mb.generalized_velocity_mut();
            for i in 0..n {
                v[dof[i]] = qd[i];
            }
            mb.forward_kinematics(&world.bodies, false);
            mb.update_rigid_bodies(&mut world.bodies, true);
        }
        self.pipeline_pending = true;
    }

    /// Joint angles, rad.
    pub(crate) fn q(&self) -> JointVector {
        let mut q = JointVector::zeros();
        if let Some((mb, _)) = self.world.multibody_joints.get(self.joints[self.n - 1]) {
            for i in 0..self.n {
                if let Some(link) = mb.link(i + 1) {
                    q[i] = link.joint().coords()[REVOLUTE_COORD];
                }
            }
        }
        q
    }

    /// Joint velocities, rad/s.
    pub(crate) fn qd(&self) -> JointVector {
        let mut qd = JointVector::zeros();
        if let Some((mb, _)) = self.world.multibody_joints.get(self.joints[self.n - 1]) {
            let v = mb.generalized_velocity();
            for i in 0..self.n {
                qd[i] = v[self.dof[i]];
            }
        }
        qd
    }

    /// Advances one step under joint torques `tau` (N·m) and a force `f_tip`
    /// (N, world) on the last link at the world point `tip`.
    pub(crate) fn step(&mut self, tau: &JointVector, f_tip: &Vector3<f64>, tip: &Vector3<f64>) {
        // Loads go on the links only: a torque on the fixed base body does
        // nothing (rapier ignores loads on non-dynamic bodies), and touching
        // it through `get_mut` would only add it to rapier's modified-body
        // list that the next step must process.
        let bodies = &mut self.world.bodies;
        for h in &self.bodies[..self.n] {
            if let Some(rb) = bodies.get_mut(*h) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        for i in 0..self.n {
            let Some(rotation) = (if i == 0 {
                Some(self.base_rotation)
            } else {
                bodies.get(self.bodies[i - 1]).map(|rb| rb.position().rotation)
            }) else {
                continue;
            };
            let torque = rotation * vec_to_rapier(&(self.axes[i] * tau[i]));
            if let Some(rb) = bodies.get_mut(self.bodies[i]) {
                rb.add_torque(torque, false);
            }
            if i > 0 {
                if let Some(rb) = bodies.get_mut(self.bodies[i - 1]) {
                    rb.add_torque(-torque, false);
                }
            }
        }
        if let Some(rb) = bodies.get_mut(self.bodies[self.n - 1]) {
            rb.add_force_at_point(vec_to_rapier(f_tip), vec_to_rapier(tip), false);
        }
        self.advance();
    }

    /// One rapier step of the loads just applied: the multibody-only step
    /// where it applies (module docs), else the whole pipeline.
    fn advance(&mut self) {
        let world = &mut self.world;
        if !(self.pipeline_pending || self.pipeline_always) {
            if let Some((mb, _)) = world.multibody_joints.get_mut(self.joints[self.n - 1]) {
                if !mb.has_internal_constraints() {
                    mb.step_isolated(&mut world.bodies, world.gravity, &world.integration_parameters);
                    return;
                }
            }
        }
        world.step();
        self.pipeline_pending = false;
    }

    /// The world pose of link `i`'s body origin (for checks against the model).
    #[allow(dead_code)]
    pub(crate) fn link_origin(&self, i: usize) -> Vector3<f64> {
        self.world
            .bodies
            .get(self.bodies[i])
            .map(|rb| vec_from_rapier(rb.position().translation))
            .unwrap_or_default()
    }
}
