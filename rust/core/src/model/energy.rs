//! Mechanical energy of the arm, from the link velocities directly (an
//! independent check of the mass matrix): `T = Σ ½ mᵢ |ċᵢ|² + ½ ωᵢᵀ Iᵢ ωᵢ`,
//! `V = −Σ mᵢ gᵀ (cᵢ − o_base)` (zero with all centres of mass at the base
//! origin's height, for gravity along −z).

use super::arm::ArmModel;
use super::array3::V3;
use super::kinematics::Kinematics;
use super::JointVector;

impl ArmModel {
    /// Kinetic energy `½ q̇ᵀ M(q) q̇`, J.
    pub fn kinetic_energy(&self, k: &Kinematics, qd: &JointVector) -> f64 {
        let (mut w, mut origin_v, mut energy) = (V3::ZERO, V3::ZERO, 0.0);
        for i in 0..self.n() {
            if i > 0 {
                origin_v += w.cross(k.origin[i] - k.origin[i - 1]);
            }
            w += k.axis[i] * qd[i];
            let com_v = origin_v + w.cross(k.com[i] - k.origin[i]);
            energy += 0.5 * (self.kernel.links[i].mass * com_v.norm_squared() + w.dot(k.inertia[i] * w));
        }
        energy
    }

    /// Gravitational potential energy `V(q)`, J; `∂V/∂q = g(q)`.
    pub fn potential_energy(&self, k: &Kinematics) -> f64 {
        let g = self.kernel.gravity;
        (0..self.n())
            .map(|i| -self.kernel.links[i].mass * g.dot(k.com[i] - k.base))
            .sum()
    }

    /// Total mechanical energy `T + V`, J.
    pub fn total_energy(&self, k: &Kinematics, qd: &JointVector) -> f64 {
        self.kinetic_energy(k, qd) + self.potential_energy(k)
    }
}
