//! The Coriolis matrix `C(q, q̇)` in the factorisation that makes `Ṁ − 2C`
//! skew-symmetric (the passivity property every energy-based controller
//! relies on; Siciliano et al. 2009, § 7.2.1).
//!
//! From the kinetic energy `T = ½ Σₖ (mₖ |Jᵥₖ q̇|² + (J_ωₖ q̇)ᵀ Iₖ J_ωₖ q̇)`:
//! `C = Σₖ mₖ Jᵥₖᵀ J̇ᵥₖ + J_ωₖᵀ Iₖ J̇_ωₖ + J_ωₖᵀ [ωₖ]× Iₖ J_ωₖ`, with `Jᵥₖ`, `J_ωₖ`
//! the Jacobians of link k's centre of mass and angular velocity
//! (`Ṁ − 2C = Σ mₖ (J̇ᵀJ − JᵀJ̇) + (J̇_ωᵀ I J_ω − J_ωᵀ I J̇_ω) − J_ωᵀ([ω]× I + I [ω]×) J_ω`,
//! a sum of skew matrices). `C q̇` equals the RNEA [`ArmModel::coriolis`].

use super::arm::ArmModel;
use super::array3::{M3, V3};
use super::kinematics::Kinematics;
use super::{JointMatrix, JointVector, MAX_JOINTS};

impl ArmModel {
    /// The Coriolis matrix `C(q, q̇)` with `Ṁ − 2C` skew-symmetric, O(n³).
    pub fn coriolis_matrix(&self, k: &Kinematics, qd: &JointVector) -> JointMatrix {
        let n = self.n();
        let w = k.angular_velocities(qd);
        // Axis rates żⱼ = ωⱼ₋₁ × zⱼ, joint-origin velocities ȯⱼ.
        let mut zd = [V3::ZERO; MAX_JOINTS];
        let mut od = [V3::ZERO; MAX_JOINTS];
        for j in 1..n {
            zd[j] = w[j - 1].cross(k.axis[j]);
            od[j] = od[j - 1] + w[j - 1].cross(k.origin[j] - k.origin[j - 1]);
        }
        let mut c = JointMatrix::zeros();
        for l in 0..n {
            let m = self.kernel.links[l].mass;
            let inertia = k.inertia[l];
            let cd = od[l] + w[l].cross(k.com[l] - k.origin[l]); // ċₗ
            let gyro = M3::cross_matrix(w[l]).mul_m(&inertia); // [ωₗ]× Iₗ
            for j in 0..=l {
                let jd_v = zd[j].cross(k.com[l] - k.origin[j]) + k.axis[j].cross(cd - od[j]); // column j of J̇ᵥₗ
                let rhs = inertia * zd[j] + gyro * k.axis[j];
                for i in 0..=l {
                    let j_v = k.axis[i].cross(k.com[l] - k.origin[i]);
                    c[(i, j)] += m * j_v.dot(jd_v) + k.axis[i].dot(rhs);
                }
            }
        }
        c
    }
}
