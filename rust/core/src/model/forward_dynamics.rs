//! Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)`: the mass matrix by CRBA, the
//! bias by RNEA, and a Cholesky solve of the n × n system (Featherstone
//! 2008, § 6.1 calls this the "CRBA + Cholesky" method; for n ≤ 6 it costs
//! about as much as the articulated-body algorithm). Also the inverse
//! task-space inertia `Λ⁻¹ = J M⁻¹ Jᵀ` (Khatib 1987) for choosing gains.

use super::arm::ArmModel;
use super::kinematics::Kinematics;
use super::{JointMatrix, JointVector};
use nalgebra::Matrix3;

/// In-place Cholesky factor `M = L Lᵀ` of the top-left `n × n` block (`L` in
/// the lower triangle); `None` unless positive definite.
pub(super) fn cholesky(m: &mut JointMatrix, n: usize) -> Option<()> {
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= m[(j, k)] * m[(j, k)];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let d = d.sqrt();
        m[(j, j)] = d;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= m[(i, k)] * m[(j, k)];
            }
            m[(i, j)] = s / d;
        }
    }
    Some(())
}

/// Solves `L Lᵀ x = b` in place for the factor of [`cholesky`].
pub(super) fn cholesky_solve(l: &JointMatrix, n: usize, b: &mut JointVector) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

impl ArmModel {
    /// Joint accelerations `q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q))` under joint
    /// torques `tau`; `None` if `M` is not positive definite at this
    /// configuration (a degenerate mass distribution) or not finite.
    pub fn forward_dynamics(&self, k: &Kinematics, qd: &JointVector, tau: &JointVector) -> Option<JointVector> {
        let n = self.n();
        let mut m = self.mass_matrix(k);
        cholesky(&mut m, n)?;
        let mut qdd = tau - self.bias(k, qd);
        qdd.as_mut_slice()[n..].fill(0.0);
        cholesky_solve(&m, n, &mut qdd);
        Some(qdd)
    }

    /// The inverse task-space inertia of the tool tip `Λ⁻¹ = J M⁻¹ Jᵀ`, 3 × 3,
    /// in 1/kg: `1 / (uᵀ Λ⁻¹ u)` is the apparent mass
    /// the tip shows when pushed along the unit vector `u` (`uᵀ Λ⁻¹ u = 0`,
    /// an infinite mass, along a direction the arm cannot move in, such as
    /// `planar2`'s y).
    pub fn task_inertia_inverse(&self, k: &Kinematics) -> Option<Matrix3<f64>> {
        let n = self.n();
        let mut l = self.mass_matrix(k);
        cholesky(&mut l, n)?;
        let j = k.jacobian();
        let mut out = Matrix3::zeros();
        let mut cols = [JointVector::zeros(); 3]; // M⁻¹ Jᵀ, column per row of J
        for (r, col) in cols.iter_mut().enumerate() {
            for i in 0..n {
                col[i] = j[(r, i)];
            }
            cholesky_solve(&l, n, col);
        }
        for r in 0..3 {
            for c in 0..3 {
                out[(r, c)] = (0..n).map(|i| j[(r, i)] * cols[c][i]).sum();
            }
        }
        Some(out)
    }
}
