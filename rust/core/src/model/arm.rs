//! The description of a serial arm of revolute joints: per link the joint
//! axis, the offset from the parent joint, and the mass properties; the tool
//! tip; the base pose; gravity. Validated once, at construction.

use super::array3::{M3, V3};
use super::body::RigidBody;
use super::joint_limits::JointLimits;
use super::{JointVector, MAX_JOINTS};
use crate::error::{CoreError, Result};
use nalgebra::{Isometry3, Matrix3, Vector3};

/// Standard gravity used by default, m/s², along −z.
pub const GRAVITY: f64 = 9.81;

/// One link of the chain and the revolute joint that moves it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// The joint's axis, a unit vector in the parent link frame (the base
    /// frame for the first joint). Positive `q` turns the link right-handedly
    /// about it. Being on the axis, it is the same vector in this link's frame.
    pub axis: Vector3<f64>,
    /// Position of this joint in the parent link frame: from the parent
    /// joint (or the base origin, for the first joint) to this joint, m.
    pub offset: Vector3<f64>,
    /// Mass, centre of mass and inertia of the link, in this link's frame.
    pub body: RigidBody,
}

impl Link {
    /// Checks finiteness, the axis' unit length (within 1e-9) and the body;
    /// `field` names the link in errors (`"links[2]"`).
    pub fn validate(&self, field: &str) -> Result<()> {
        let norm = self.axis.norm();
        if !norm.is_finite() || (norm - 1.0).abs() > 1e-9 {
            let reason = format!("must be a unit vector, got {:?} (norm {norm})", self.axis.as_slice());
            return Err(CoreError::data(format!("{field}.axis"), None, reason));
        }
        if !self.offset.iter().all(|v| v.is_finite()) {
            let reason = format!("must be finite, got {:?}", self.offset.as_slice());
            return Err(CoreError::data(format!("{field}.offset"), None, reason));
        }
        self.body.validate(&format!("{field}.body"))
    }

    const PLACEHOLDER: Link = Link {
        axis: Vector3::new(0.0, 0.0, 1.0),
        offset: Vector3::new(0.0, 0.0, 0.0),
        body: RigidBody {
            mass: 1.0,
            com: Vector3::new(0.0, 0.0, 0.0),
            inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        },
    };
}

/// A link's parameters as the kernels read them (see `vec3`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct LinkKernel {
    pub axis: V3,
    pub offset: V3,
    pub mass: f64,
    pub com: V3,
    pub inertia: M3,
}

/// The whole model as the kernels read it, derived from the public fields.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Kernel {
    pub links: [LinkKernel; MAX_JOINTS],
    pub tool_tip: V3,
    pub base_rotation: M3,
    pub base_origin: V3,
    pub gravity: V3,
}

/// A validated serial arm of `n ≤ 6` revolute joints.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmModel {
    n: usize,
    links: [Link; MAX_JOINTS],
    tool_tip: Vector3<f64>,
    base: Isometry3<f64>,
    gravity: Vector3<f64>,
    limits: JointLimits,
    pub(super) kernel: Kernel,
}

impl ArmModel {
    /// An arm from its links (base to tip), the tool tip in the last link's
    /// frame, the base pose in the world and gravity in the world (m/s²; the
    /// default is `(0, 0, −9.81)`, see [`GRAVITY`]).
    ///
    /// Fails with a [`CoreError::Data`] naming the field when there are no
    /// links or more than [`MAX_JOINTS`], a value is non-finite, an axis is
    /// not a unit vector, a mass is not positive, or an inertia is not
    /// symmetric positive semi-definite (and physical).
    pub fn try_new(
        links: &[Link],
        tool_tip: Vector3<f64>,
        base: Isometry3<f64>,
        gravity: Vector3<f64>,
    ) -> Result<Self> {
        if links.is_empty() || links.len() > MAX_JOINTS {
            let reason = format!("expected 1 to {MAX_JOINTS} links, got {}", links.len());
            return Err(CoreError::data("links", None, reason));
        }
        let mut stored = [Link::PLACEHOLDER; MAX_JOINTS];
        for (i, link) in links.iter().enumerate() {
            link.validate(&format!("links[{i}]"))?;
            stored[i] = Link {
                axis: link.axis.normalize(),
                ..*link
            };
        }
        let mut model = ArmModel {
            n: links.len(),
            links: stored,
            tool_tip,
            base,
            gravity,
            limits: JointLimits::unlimited(),
            kernel: Kernel::default(),
        };
        model.validate()?;
        model.refresh_kernel();
        Ok(model)
    }

    fn refresh_kernel(&mut self) {
        let mut k = Kernel {
            tool_tip: V3::from_na(&self.tool_tip),
            base_rotation: M3::from_na(self.base.rotation.to_rotation_matrix().matrix()),
            base_origin: V3::from_na(&self.base.translation.vector),
            gravity: V3::from_na(&self.gravity),
            ..Kernel::default()
        };
        for (dst, l) in k.links.iter_mut().zip(self.links()) {
            *dst = LinkKernel {
                axis: V3::from_na(&l.axis),
                offset: V3::from_na(&l.offset),
                mass: l.body.mass,
                com: V3::from_na(&l.body.com),
                inertia: M3::from_na(&l.body.inertia),
            };
        }
        self.kernel = k;
    }

    /// Checks the whole model again (every link, tool tip, base pose,
    /// gravity); [`try_new`](Self::try_new) and the `with_` setters call it.
    pub fn validate(&self) -> Result<()> {
        for (i, link) in self.links().iter().enumerate() {
            link.validate(&format!("links[{i}]"))?;
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !finite(self.tool_tip.as_slice()) {
            return Err(CoreError::data("tool_tip", None, "must be finite"));
        }
        let q = self.base.rotation.quaternion().coords;
        if !finite(self.base.translation.vector.as_slice()) || !finite(q.as_slice()) || (q.norm() - 1.0).abs() > 1e-9 {
            return Err(CoreError::data(
                "base",
                None,
                "must be a finite rigid pose (unit quaternion)",
            ));
        }
        if !finite(self.gravity.as_slice()) {
            return Err(CoreError::data("gravity", None, "must be finite"));
        }
        Ok(())
    }

    /// The same arm under another gravity vector (world frame, m/s²).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Result<Self> {
        self.gravity = gravity;
        self.validate()?;
        self.refresh_kernel();
        Ok(self)
    }

    /// The same arm mounted at another base pose (in the world).
    pub fn with_base(mut self, base: Isometry3<f64>) -> Result<Self> {
        self.base = base;
        self.validate()?;
        self.refresh_kernel();
        Ok(self)
    }

    /// The same arm with these joint limits (none by default).
    pub fn with_joint_limits(mut self, limits: JointLimits) -> Result<Self> {
        limits.validate(self.n)?;
        self.limits = limits;
        Ok(self)
    }

    /// The joint limits (±∞ where there is none).
    pub fn joint_limits(&self) -> &JointLimits {
        &self.limits
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The links, base to tip.
    pub fn links(&self) -> &[Link] {
        &self.links[..self.n]
    }

    /// The tool tip in the last link's frame, m.
    pub fn tool_tip(&self) -> &Vector3<f64> {
        &self.tool_tip
    }

    /// The base pose in the world.
    pub fn base(&self) -> &Isometry3<f64> {
        &self.base
    }

    /// Gravity in the world, m/s².
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }

    /// Total mass of the links, kg.
    pub fn total_mass(&self) -> f64 {
        self.links().iter().map(|l| l.body.mass).sum()
    }

    /// A [`JointVector`] from exactly `n` finite values (for bindings and
    /// tests; the 1 kHz path passes [`JointVector`]s directly).
    pub fn joint_vector(&self, field: &str, values: &[f64]) -> Result<JointVector> {
        if values.len() != self.n {
            return Err(CoreError::shape(
                field,
                format!("({},)", self.n),
                format!("({},)", values.len()),
            ));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(CoreError::data(
                field,
                Some(i),
                format!("non-finite value {}", values[i]),
            ));
        }
        let mut v = JointVector::zeros();
        v.as_mut_slice()[..self.n].copy_from_slice(values);
        Ok(v)
    }
}
