//! Inverse dynamics by the recursive Newton–Euler algorithm (Featherstone
//! 2008, § 5.3; written with 3-vectors in world coordinates as in Siciliano
//! et al. 2009, § 7.5), and the terms derived from it: gravity torques
//! `g(q)`, Coriolis/centrifugal torques `C(q, q̇) q̇` and the bias `C q̇ + g`.
//!
//! Conventions: `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`, `g = ∂V/∂q` with the
//! potential `V = −Σ mᵢ gᵀ cᵢ`.

use super::arm::ArmModel;
use super::array3::V3;
use super::kinematics::Kinematics;
use super::{JointVector, MAX_JOINTS};

impl ArmModel {
    /// RNEA with an arbitrary gravity vector (base acceleration `−gravity`).
    ///
    /// Outward pass: `ωᵢ = ωᵢ₋₁ + zᵢ q̇ᵢ`, `αᵢ = αᵢ₋₁ + zᵢ q̈ᵢ + ωᵢ₋₁ × zᵢ q̇ᵢ`,
    /// origin and centre-of-mass accelerations by rigid transport; link wrench
    /// `Fᵢ = mᵢ a_cᵢ`, `Nᵢ = Iᵢ αᵢ + ωᵢ × Iᵢ ωᵢ` (about the COM, `Iᵢ = Rᵢ I Rᵢᵀ`).
    /// Inward pass: `fᵢ = Fᵢ + fᵢ₊₁`,
    /// `nᵢ = Nᵢ + (cᵢ − oᵢ) × Fᵢ + nᵢ₊₁ + (oᵢ₊₁ − oᵢ) × fᵢ₊₁`, `τᵢ = zᵢ · nᵢ`.
    pub(super) fn rnea(&self, k: &Kinematics, qd: &JointVector, qdd: &JointVector, gravity: V3) -> JointVector {
        let n = self.n();
        let mut force = [V3::ZERO; MAX_JOINTS];
        let mut moment = [V3::ZERO; MAX_JOINTS];
        let (mut w, mut alpha, mut a) = (V3::ZERO, V3::ZERO, -gravity);
        for i in 0..n {
            if i > 0 {
                let r = k.origin[i] - k.origin[i - 1];
                a += alpha.cross(r) + w.cross(w.cross(r));
            }
            let zq = k.axis[i] * qd[i];
            alpha += k.axis[i] * qdd[i] + w.cross(zq);
            w += zq;
            let rc = k.com[i] - k.origin[i];
            let a_com = a + alpha.cross(rc) + w.cross(w.cross(rc));
            force[i] = a_com * self.kernel.links[i].mass;
            moment[i] = k.inertia[i] * alpha + w.cross(k.inertia[i] * w);
        }
        let mut tau = JointVector::zeros();
        let (mut f_next, mut n_next) = (V3::ZERO, V3::ZERO);
        for i in (0..n).rev() {
            let rc = k.com[i] - k.origin[i];
            let mut n_i = moment[i] + rc.cross(force[i]) + n_next;
            if i + 1 < n {
                n_i += (k.origin[i + 1] - k.origin[i]).cross(f_next);
            }
            f_next += force[i];
            n_next = n_i;
            tau[i] = k.axis[i].dot(n_i);
        }
        tau
    }

    /// Inverse dynamics `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)` at the
    /// configuration of `k`, by RNEA.
    pub fn inverse_dynamics(&self, k: &Kinematics, qd: &JointVector, qdd: &JointVector) -> JointVector {
        self.rnea(k, qd, qdd, self.kernel.gravity)
    }

    /// Coriolis and centrifugal torques `C(q, q̇) q̇` (RNEA without gravity, `q̈ = 0`).
    pub fn coriolis(&self, k: &Kinematics, qd: &JointVector) -> JointVector {
        self.rnea(k, qd, &JointVector::zeros(), V3::ZERO)
    }

    /// The bias torques `C(q, q̇) q̇ + g(q)` (RNEA with `q̈ = 0`).
    pub fn bias(&self, k: &Kinematics, qd: &JointVector) -> JointVector {
        self.rnea(k, qd, &JointVector::zeros(), self.kernel.gravity)
    }

    /// Gravity torques `g(q) = ∂V/∂q`, the torques that hold the arm still:
    /// `gᵢ = zᵢ · ((hᵢ − mᵢ oᵢ) × (−g))` with `mᵢ`, `hᵢ` the mass and first
    /// moment of links `i..n` (an O(n) inward sum; equals RNEA at rest).
    pub fn gravity_torques(&self, k: &Kinematics) -> JointVector {
        let mut tau = JointVector::zeros();
        let (mut mass, mut first_moment) = (0.0, V3::ZERO);
        let minus_g = -self.kernel.gravity;
        for i in (0..self.n()).rev() {
            let m = self.kernel.links[i].mass;
            mass += m;
            first_moment += (k.com[i] - k.base) * m;
            let arm = first_moment - (k.origin[i] - k.base) * mass; // Σ mⱼ (cⱼ − oᵢ)
            tau[i] = k.axis[i].dot(arm.cross(minus_g));
        }
        tau
    }
}
