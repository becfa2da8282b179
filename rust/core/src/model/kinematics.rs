//! Forward kinematics of the chain and the tool tip's translational Jacobian
//! (the geometric Jacobian of Siciliano et al. 2009, § 3.1: column i of a
//! revolute joint is `zᵢ × (p − oᵢ)`), its time derivative and `J̇ q̇`.

use super::arm::ArmModel;
use super::array3::{M3, V3};
use super::{JointVector, TipJacobian, MAX_JOINTS};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Every link's pose at one configuration `q`, in world coordinates. Computed
/// once per control step by [`ArmModel::kinematics`] and shared by the
/// Jacobian, gravity and dynamics functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    pub(super) n: usize,
    pub(super) rotation: [M3; MAX_JOINTS],
    pub(super) origin: [V3; MAX_JOINTS],
    pub(super) axis: [V3; MAX_JOINTS],
    pub(super) com: [V3; MAX_JOINTS],
    /// Link inertias about their centres of mass in world axes, `R I Rᵀ`.
    pub(super) inertia: [M3; MAX_JOINTS],
    pub(super) base: V3,
    pub(super) tip: V3,
}

/// `exp([a]× θ) = cos θ 1 + sin θ [a]× + (1 − cos θ) a aᵀ` for a unit axis
/// `a` (Rodrigues' formula), element by element.
fn axis_rotation(a: V3, s: f64, c: f64) -> M3 {
    let ([x, y, z], v) = (a.0, 1.0 - c);
    M3([
        [c + v * x * x, v * x * y - s * z, v * x * z + s * y],
        [v * x * y + s * z, c + v * y * y, v * y * z - s * x],
        [v * x * z - s * y, v * y * z + s * x, c + v * z * z],
    ])
}

impl Kinematics {
    /// Number of joints.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The tool tip's position, m.
    pub fn tip(&self) -> Vector3<f64> {
        self.tip.to_na()
    }

    /// Orientation of link `i`'s frame (columns: its axes in the world).
    /// Panics if `i ≥ n`.
    pub fn rotation(&self, i: usize) -> Matrix3<f64> {
        self.rotation[..self.n][i].to_na()
    }

    /// Origin of link `i`'s frame: a point on joint `i`'s axis, m. Panics if `i ≥ n`.
    pub fn origin(&self, i: usize) -> Vector3<f64> {
        self.origin[..self.n][i].to_na()
    }

    /// Joint `i`'s axis (unit vector). Panics if `i ≥ n`.
    pub fn axis(&self, i: usize) -> Vector3<f64> {
        self.axis[..self.n][i].to_na()
    }

    /// Link `i`'s centre of mass, m. Panics if `i ≥ n`.
    pub fn com(&self, i: usize) -> Vector3<f64> {
        self.com[..self.n][i].to_na()
    }

    /// Link `i`'s pose as an isometry (for a simulator's bodies). Panics if `i ≥ n`.
    pub fn link_pose(&self, i: usize) -> Isometry3<f64> {
        let r = Rotation3::from_matrix_unchecked(self.rotation(i));
        Isometry3::from_parts(
            Translation3::from(self.origin(i)),
            UnitQuaternion::from_rotation_matrix(&r),
        )
    }

    /// Column `i` of the Jacobian.
    #[inline]
    pub(super) fn column(&self, i: usize) -> V3 {
        self.axis[i].cross(self.tip - self.origin[i])
    }

    /// The tool tip's translational Jacobian `J` (`ẋ = J q̇`).
    pub fn jacobian(&self) -> TipJacobian {
        let mut j = TipJacobian::zeros();
        for i in 0..self.n {
            let c = self.column(i).0;
            j[(0, i)] = c[0];
            j[(1, i)] = c[1];
            j[(2, i)] = c[2];
        }
        j
    }

    /// The tool tip's velocity `J q̇`, m/s.
    pub fn tip_velocity(&self, qd: &JointVector) -> Vector3<f64> {
        self.tip_velocity_v3(qd).to_na()
    }

    pub(super) fn tip_velocity_v3(&self, qd: &JointVector) -> V3 {
        (0..self.n).fold(V3::ZERO, |v, i| v + self.column(i) * qd[i])
    }

    /// The angular velocity of every link, `ωᵢ = ωᵢ₋₁ + zᵢ q̇ᵢ`.
    pub(super) fn angular_velocities(&self, qd: &JointVector) -> [V3; MAX_JOINTS] {
        let mut w = [V3::ZERO; MAX_JOINTS];
        let mut acc = V3::ZERO;
        for i in 0..self.n {
            acc += self.axis[i] * qd[i];
            w[i] = acc;
        }
        w
    }

    /// `J̇` along the motion `q̇`: column i is
    /// `(ωᵢ₋₁ × zᵢ) × (p − oᵢ) + zᵢ × (ṗ − ȯᵢ)` (each axis turns with its
    /// parent link).
    pub fn jacobian_dot(&self, qd: &JointVector) -> TipJacobian {
        let w = self.angular_velocities(qd);
        let tip_v = self.tip_velocity_v3(qd);
        let mut jd = TipJacobian::zeros();
        let (mut origin_v, mut w_parent) = (V3::ZERO, V3::ZERO); // ȯᵢ, ωᵢ₋₁
        for i in 0..self.n {
            if i > 0 {
                w_parent = w[i - 1];
                origin_v += w_parent.cross(self.origin[i] - self.origin[i - 1]);
            }
            let zd = w_parent.cross(self.axis[i]);
            let c = (zd.cross(self.tip - self.origin[i]) + self.axis[i].cross(tip_v - origin_v)).0;
            jd[(0, i)] = c[0];
            jd[(1, i)] = c[1];
            jd[(2, i)] = c[2];
        }
        jd
    }

    /// `J̇ q̇`: the tip's acceleration when `q̈ = 0`, by the outward recursion
    /// `αᵢ = αᵢ₋₁ + ωᵢ₋₁ × zᵢ q̇ᵢ`, `aᵢ₊₁ = aᵢ + αᵢ × r + ωᵢ × (ωᵢ × r)`
    /// (Siciliano et al. 2009, § 7.5), O(n).
    pub fn jacobian_dot_qdot(&self, qd: &JointVector) -> Vector3<f64> {
        let (mut w, mut alpha, mut a) = (V3::ZERO, V3::ZERO, V3::ZERO);
        for i in 0..self.n {
            let next = if i + 1 < self.n { self.origin[i + 1] } else { self.tip };
            let zq = self.axis[i] * qd[i];
            alpha += w.cross(zq);
            w += zq;
            let r = next - self.origin[i];
            a += alpha.cross(r) + w.cross(w.cross(r));
        }
        a.to_na()
    }
}

impl ArmModel {
    /// Forward kinematics at `q`: link frames `Rᵢ = Rᵢ₋₁ exp([aᵢ]× qᵢ)`,
    /// origins `oᵢ = oᵢ₋₁ + Rᵢ₋₁ dᵢ`, the centres of mass and the tool tip.
    pub fn kinematics(&self, q: &JointVector) -> Kinematics {
        let kp = &self.kernel;
        let mut k = Kinematics {
            n: self.n(),
            rotation: [M3::ZERO; MAX_JOINTS],
            origin: [V3::ZERO; MAX_JOINTS],
            axis: [V3::ZERO; MAX_JOINTS],
            com: [V3::ZERO; MAX_JOINTS],
            inertia: [M3::ZERO; MAX_JOINTS],
            base: kp.base_origin,
            tip: V3::ZERO,
        };
        let (mut r, mut o) = (kp.base_rotation, kp.base_origin);
        for i in 0..self.n() {
            let link = &kp.links[i];
            o += r * link.offset;
            k.axis[i] = r * link.axis;
            let (s, c) = q[i].sin_cos();
            r = r.mul_m(&axis_rotation(link.axis, s, c));
            k.rotation[i] = r;
            k.origin[i] = o;
            k.com[i] = o + r * link.com;
            k.inertia[i] = r.congruence(&link.inertia);
        }
        k.tip = o + r * kp.tool_tip;
        k
    }

    /// The tool tip's position at `q`, m.
    pub fn tip_position(&self, q: &JointVector) -> Vector3<f64> {
        self.kinematics(q).tip()
    }
}
