//! Gravity torques are the gradient of the potential energy, `g = ∂V/∂q`
//! (central finite differences, 1e-8), and equal RNEA at rest; also under a
//! tilted gravity vector and a moved base.

use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;
use segreplay::model::{ArmModel, JointVector};

fn joint(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

proptest! {
    #[test]
    fn gravity_is_potential_gradient(q in prop::array::uniform3(-3.2f64..3.2)) {
        const H: f64 = 1e-5;
        let tilted = ArmModel::spatial3()
            .with_gravity(Vector3::new(1.0, -2.0, -9.0)).unwrap()
            .with_base(Isometry3::new(Vector3::new(0.3, -0.2, 0.8), Vector3::new(0.1, 0.2, -0.3))).unwrap();
        for arm in [ArmModel::planar2(), ArmModel::spatial3(), tilted] {
            let n = arm.n();
            let q = joint(&q[..n]);
            let k = arm.kinematics(&q);
            let g = arm.gravity_torques(&k);
            for i in 0..n {
                let mut e = JointVector::zeros();
                e[i] = H;
                let dv = (arm.potential_energy(&arm.kinematics(&(q + e))) - arm.potential_energy(&arm.kinematics(&(q - e)))) / (2.0 * H);
                prop_assert!((g[i] - dv).abs() < 1e-8, "joint {i}: g {} vs ∂V/∂q {dv}", g[i]);
            }
            let rest = arm.inverse_dynamics(&k, &JointVector::zeros(), &JointVector::zeros());
            prop_assert!((rest - g).norm() < 1e-13, "{rest} vs {g}");
        }
    }
}
