//! The joint-space mass matrix by the composite rigid body algorithm
//! (Featherstone 2008, § 6.2), with every quantity in world coordinates about
//! the base origin: `Mᵢⱼ = sᵢᵀ I^c_{max(i,j)} sⱼ`, where `sᵢ = [zᵢ; rᵢ × zᵢ]`
//! is joint i's motion axis (angular; linear velocity of the point at the
//! reference) and `I^c_j` the spatial inertia of links `j..n` together.

use super::arm::ArmModel;
use super::array3::{M3, V3};
use super::kinematics::Kinematics;
use super::JointMatrix;

/// A spatial inertia about the reference point: mass `m`, first moment
/// `h = m c` and rotational inertia `Ī = I_c + m (|c|² 1 − c cᵀ)`.
#[derive(Clone, Copy)]
struct SpatialInertia {
    m: f64,
    h: V3,
    i: M3,
}

impl SpatialInertia {
    /// The momentum `[Ī ω + h × v; m v + ω × h]` of motion `[ω; v]`.
    fn apply(&self, w: V3, v: V3) -> (V3, V3) {
        (self.i * w + self.h.cross(v), v * self.m + w.cross(self.h))
    }
}

impl ArmModel {
    /// The joint-space mass matrix `M(q)`, symmetric positive definite for a
    /// physical arm away from degenerate mass distributions (entries beyond
    /// `n × n` are zero).
    pub fn mass_matrix(&self, k: &Kinematics) -> JointMatrix {
        let n = self.n();
        let mut m = JointMatrix::zeros();
        let mut composite = SpatialInertia {
            m: 0.0,
            h: V3::ZERO,
            i: M3::ZERO,
        };
        // Motion axes sⱼ = [zⱼ; rⱼ × zⱼ] about the base origin.
        let s: [(V3, V3); super::MAX_JOINTS] =
            std::array::from_fn(|j| (k.axis[j], (k.origin[j] - k.base).cross(k.axis[j])));
        for j in (0..n).rev() {
            let mass = self.kernel.links[j].mass;
            let c = k.com[j] - k.base;
            composite.m += mass;
            composite.h += c * mass;
            composite.i = composite.i.add_m(&k.inertia[j]).add_m(&M3::parallel_axis(c, mass));
            let (ang, lin) = composite.apply(s[j].0, s[j].1);
            for i in 0..=j {
                let mij = s[i].0.dot(ang) + s[i].1.dot(lin);
                m[(i, j)] = mij;
                m[(j, i)] = mij;
            }
        }
        m
    }
}
