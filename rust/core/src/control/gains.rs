//! Cartesian stiffness and damping in a task frame: `K_d = R diag(k) Rᵀ`,
//! `D_d = R diag(d) Rᵀ`, with `R`'s columns the frame's axes (e.g. a contact
//! frame whose third axis is the surface normal: low `k₃` = force control
//! along the normal, high `k₁`, `k₂` = position control along the surface).
//!
//! Damping is given per axis in N·s/m. A damping *ratio* needs a mass, and
//! this arm's apparent mass at the tip is 1–5 kg and direction-dependent, so a
//! unit mass would give ζ = 1 only in name; [`ImpedanceGains::critically_damped_at`]
//! uses the arm's own apparent mass `1/(uᵀ Λ⁻¹ u)` along each axis
//! (Albu-Schäffer, Ott, Frese & Hirzinger 2003, "Cartesian impedance control
//! of redundant robots: recent results with the DLR-light-weight-arms",
//! choose `D_d` from `Λ` and `K_d`; here with constant gains).

use crate::error::{CoreError, Result};
use crate::model::{ArmModel, Kinematics};
use nalgebra::{Matrix3, Vector3};

/// Stiffness and damping of the Cartesian impedance, in a task frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpedanceGains {
    frame: Matrix3<f64>,
    stiffness: Vector3<f64>,
    damping: Vector3<f64>,
    k: Matrix3<f64>,
    d: Matrix3<f64>,
}

fn check_axes(field: &str, v: &[f64; 3]) -> Result<()> {
    match v.iter().position(|x| !(x.is_finite() && *x >= 0.0)) {
        Some(i) => Err(CoreError::data(
            field,
            Some(i),
            format!("must be finite and >= 0, got {}", v[i]),
        )),
        None => Ok(()),
    }
}

impl ImpedanceGains {
    /// Gains with per-axis `stiffness` (N/m) and `damping` (N·s/m) along the
    /// columns of `frame`, a rotation matrix (orthonormal within 1e-9,
    /// determinant +1). Fails on a non-rotation frame or a negative or
    /// non-finite gain.
    pub fn try_new(frame: Matrix3<f64>, stiffness: [f64; 3], damping: [f64; 3]) -> Result<Self> {
        let orthonormal = (frame.transpose() * frame - Matrix3::identity()).abs().max() <= 1e-9;
        if !frame.iter().all(|v| v.is_finite()) || !orthonormal || frame.determinant() <= 0.0 {
            return Err(CoreError::data(
                "frame",
                None,
                "must be a rotation matrix (orthonormal columns, det +1)",
            ));
        }
        check_axes("stiffness", &stiffness)?;
        check_axes("damping", &damping)?;
        let (ks, ds) = (Vector3::from(stiffness), Vector3::from(damping));
        let k = frame * Matrix3::from_diagonal(&ks) * frame.transpose();
        let d = frame * Matrix3::from_diagonal(&ds) * frame.transpose();
        Ok(ImpedanceGains {
            frame,
            stiffness: ks,
            damping: ds,
            k,
            d,
        })
    }

    /// The same stiffness and damping in every direction.
    pub fn isotropic(stiffness: f64, damping: f64) -> Result<Self> {
        Self::try_new(Matrix3::identity(), [stiffness; 3], [damping; 3])
    }

    /// `d = 2 ζ √(k m)`: the damping giving ratio `ζ` to a mass `m` on a
    /// spring `k`.
    pub fn damping_for_ratio(stiffness: f64, ratio: f64, mass: f64) -> f64 {
        2.0 * ratio * (stiffness * mass).sqrt()
    }

    /// Per-axis critical damping for the given per-axis apparent masses (kg).
    pub fn critically_damped(frame: Matrix3<f64>, stiffness: [f64; 3], mass: [f64; 3]) -> Result<Self> {
        check_axes("mass", &mass)?;
        let d = std::array::from_fn(|i| Self::damping_for_ratio(stiffness[i], 1.0, mass[i]));
        Self::try_new(frame, stiffness, d)
    }

    /// Critical damping for `arm` at the pose `k`: along each frame axis `u`
    /// the apparent mass `1/(uᵀ Λ⁻¹ u)`, `Λ⁻¹ = J M⁻¹ Jᵀ`; zero damping along
    /// an axis the arm cannot move in. Exactly critical (decoupled modes) when
    /// the axes are principal axes of `Λ`, e.g. its eigenvectors; approximate
    /// elsewhere and as the pose changes. Not for the 1 kHz path.
    pub fn critically_damped_at(
        arm: &ArmModel,
        k: &Kinematics,
        frame: Matrix3<f64>,
        stiffness: [f64; 3],
    ) -> Result<Self> {
        let lambda_inv = arm
            .task_inertia_inverse(k)
            .ok_or_else(|| CoreError::data("q", None, "mass matrix not positive definite at this pose"))?;
        let mass = std::array::from_fn(|i| {
            let u = frame.column(i);
            let inv = (u.transpose() * lambda_inv * u)[0];
            if inv > 1e-9 * lambda_inv.norm() {
                1.0 / inv
            } else {
                0.0
            }
        });
        Self::critically_damped(frame, stiffness, mass)
    }

    /// The task frame `R` (columns: axes).
    pub fn frame(&self) -> &Matrix3<f64> {
        &self.frame
    }

    /// Per-axis stiffness `k`, N/m.
    pub fn stiffness(&self) -> &Vector3<f64> {
        &self.stiffness
    }

    /// Per-axis damping `d`, N·s/m.
    pub fn damping(&self) -> &Vector3<f64> {
        &self.damping
    }

    /// `K_d = R diag(k) Rᵀ`, N/m.
    pub fn stiffness_matrix(&self) -> &Matrix3<f64> {
        &self.k
    }

    /// `D_d = R diag(d) Rᵀ`, N·s/m.
    pub fn damping_matrix(&self) -> &Matrix3<f64> {
        &self.d
    }
}
