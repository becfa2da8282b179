//! The one boundary between the core's nalgebra types and rapier's glam
//! types (rapier ≥ 0.32 takes glam `Vector`/`Pose` in its public API). Every
//! conversion of the simulator goes through these functions.

use nalgebra::{Isometry3, Matrix3, Vector3};
use rapier3d_f64::math::{Matrix, Pose, Rotation, Vector};

/// A nalgebra vector as a rapier (glam) vector.
pub(crate) fn vec_to_rapier(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A rapier (glam) vector as a nalgebra vector.
pub(crate) fn vec_from_rapier(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A nalgebra 3×3 matrix as a rapier (glam, column-major) matrix.
pub(crate) fn mat_to_rapier(m: &Matrix3<f64>) -> Matrix {
    Matrix::from_cols(
        vec_to_rapier(&m.column(0).into_owned()),
        vec_to_rapier(&m.column(1).into_owned()),
        vec_to_rapier(&m.column(2).into_owned()),
    )
}

/// A nalgebra rigid pose as a rapier pose.
pub(crate) fn pose_to_rapier(p: &Isometry3<f64>) -> Pose {
    let q = p.rotation.quaternion().coords; // (i, j, k, w)
    let rotation = Rotation::from_xyzw(q.x, q.y, q.z, q.w).normalize();
    Pose::from_parts(vec_to_rapier(&p.translation.vector), rotation)
}
