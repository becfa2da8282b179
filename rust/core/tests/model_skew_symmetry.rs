//! `Ṁ − 2C` is skew-symmetric (Siciliano et al. 2009, § 7.2.1), with `Ṁ`
//! from central finite differences of the CRBA mass matrix along `q̇`, and
//! `C q̇` equals the RNEA Coriolis torques; planar2 and spatial3.

use proptest::prelude::*;
use segreplay::model::{ArmModel, JointVector};

fn joint(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

proptest! {
    #[test]
    fn mdot_minus_2c_is_skew(q in prop::array::uniform3(-3.2f64..3.2), qd in prop::array::uniform3(-6.0f64..6.0)) {
        const H: f64 = 1e-6;
        for arm in [ArmModel::planar2(), ArmModel::spatial3()] {
            let n = arm.n();
            let (q, qd) = (joint(&q[..n]), joint(&qd[..n]));
            let k = arm.kinematics(&q);
            let c = arm.coriolis_matrix(&k, &qd);
            let mdot = (arm.mass_matrix(&arm.kinematics(&(q + qd * H))) - arm.mass_matrix(&arm.kinematics(&(q - qd * H)))) / (2.0 * H);
            let s = mdot - c * 2.0;
            let scale = 1.0 + mdot.abs().max();
            prop_assert!((s + s.transpose()).abs().max() < 1e-8 * scale, "Ṁ − 2C + (Ṁ − 2C)ᵀ = {}", s + s.transpose());
            let cq = arm.coriolis(&k, &qd);
            prop_assert!((c * qd - cq).norm() < 1e-12 * (1.0 + cq.norm()), "{} vs {cq}", c * qd);
        }
    }
}
