//! The constraint frame of a contact segment: a rotation whose last columns
//! are the constrained directions (the normal last) and whose first ones
//! span the free directions along the surface, for
//! `K_d = R diag(k) Rᵀ` (DESIGN.md § Execution).

use nalgebra::{Matrix3, Vector3};

/// A right-handed orthonormal frame `[e₀ e₁ e₂]` with `e₂ = normal` and, for
/// an edge, `e₁` = the second constrained direction (made orthogonal to the
/// normal). Returns the frame and how many of its columns (from the last)
/// are constrained.
pub fn constraint_frame(constrained: &[[f64; 3]]) -> (Matrix3<f64>, usize) {
    let n = Vector3::from(constrained[0]).normalize();
    let second = constrained
        .get(1)
        .map(|d| {
            let d = Vector3::from(*d);
            d - n * n.dot(&d)
        })
        .filter(|d| d.norm() > 1e-6);
    let (e1, count) = match second {
        Some(d) if constrained.len() >= 3 => (d.normalize(), 3),
        Some(d) => (d.normalize(), 2),
        None => (any_orthogonal(&n), 1),
    };
    let e0 = e1.cross(&n);
    (Matrix3::from_columns(&[e0, e1, n]), count)
}

/// A unit vector orthogonal to the unit `n`, preferring the base x axis
/// projected onto the plane (so a table's frame is x, y, z).
fn any_orthogonal(n: &Vector3<f64>) -> Vector3<f64> {
    let x = Vector3::x();
    let candidate = x - n * n.dot(&x);
    if candidate.norm() > 0.1 {
        // e1 × n = e0, so pick e1 with e0 along the projected x: e1 = n × e0.
        n.cross(&candidate.normalize())
    } else {
        let y = Vector3::y();
        (y - n * n.dot(&y)).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_rotations_with_the_normal_last() {
        for c in [
            vec![[0.0, 0.0, 1.0]],
            vec![[0.1, 0.0, 0.99]],
            vec![[1.0, 0.0, 0.0]],
            vec![[0.0, 0.0, 1.0], [-1.0, 0.0, 0.05]],
            vec![[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        ] {
            let (r, k) = constraint_frame(&c);
            assert_eq!(k, c.len());
            assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            assert!((r.column(2) - Vector3::from(c[0]).normalize()).norm() < 1e-12);
        }
        let (r, _) = constraint_frame(&[[0.0, 0.0, 1.0]]);
        assert!((r.column(0) - Vector3::x()).norm() < 1e-12);
    }
}
