//! The mass matrix `M(q)` (CRBA) is symmetric positive definite, equals the
//! columns of RNEA (`M eᵢ = ID(q, 0, eᵢ) − ID(q, 0, 0)`), gives the kinetic
//! energy computed from link velocities, and forward dynamics inverts
//! inverse dynamics; for planar2 and spatial3 at random `q`, `q̇`.

use nalgebra::{DMatrix, SymmetricEigen};
use proptest::prelude::*;
use segreplay::model::{ArmModel, JointVector};

fn joint(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

proptest! {
    #[test]
    fn mass_matrix_is_spd_and_consistent(
        q in prop::array::uniform3(-3.2f64..3.2),
        qd in prop::array::uniform3(-6.0f64..6.0),
        tau in prop::array::uniform3(-20.0f64..20.0),
    ) {
        for arm in [ArmModel::planar2(), ArmModel::spatial3()] {
            let n = arm.n();
            let (q, qd, tau) = (joint(&q[..n]), joint(&qd[..n]), joint(&tau[..n]));
            let k = arm.kinematics(&q);
            let m = arm.mass_matrix(&k);
            prop_assert!((m - m.transpose()).abs().max() <= 1e-15);
            let block = DMatrix::from_fn(n, n, |i, j| m[(i, j)]);
            let eig = SymmetricEigen::new(block).eigenvalues;
            prop_assert!(eig.min() > 1e-4, "eigenvalues {eig}");
            let bias = arm.bias(&k, &JointVector::zeros());
            for i in 0..n {
                let mut e = JointVector::zeros();
                e[i] = 1.0;
                let col = arm.inverse_dynamics(&k, &JointVector::zeros(), &e) - bias;
                prop_assert!((m.column(i) - col).norm() < 1e-13, "column {i}");
            }
            let t = arm.kinetic_energy(&k, &qd);
            prop_assert!((t - 0.5 * qd.dot(&(m * qd))).abs() <= 1e-13 * (1.0 + t));
            let qdd = arm.forward_dynamics(&k, &qd, &tau).expect("M is positive definite");
            let back = arm.inverse_dynamics(&k, &qd, &qdd);
            prop_assert!((back - tau).norm() < 1e-11 * (1.0 + tau.norm()), "{back} vs {tau}");
        }
    }
}
