//! The tip Jacobian equals central finite differences of forward kinematics
//! (to 1e-9 with h = 1e-5, error O(h²)), `J̇` equals finite differences of
//! `J` along `q̇`, and the O(n) `J̇ q̇` recursion equals `J̇ q̇`.

use proptest::prelude::*;
use segreplay::model::{ArmModel, JointVector};

fn arms() -> [ArmModel; 2] {
    [ArmModel::planar2(), ArmModel::spatial3()]
}

fn joint(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

proptest! {
    #[test]
    fn jacobian_matches_fd(q in prop::array::uniform3(-3.2f64..3.2), qd in prop::array::uniform3(-5.0f64..5.0)) {
        const H: f64 = 1e-5;
        for arm in arms() {
            let n = arm.n();
            let (q, qd) = (joint(&q[..n]), joint(&qd[..n]));
            let k = arm.kinematics(&q);
            let j = k.jacobian();
            for i in 0..n {
                let mut e = JointVector::zeros();
                e[i] = H;
                let fd = (arm.tip_position(&(q + e)) - arm.tip_position(&(q - e))) / (2.0 * H);
                prop_assert!((j.column(i) - fd).norm() < 1e-9, "joint {i}: {} vs {fd}", j.column(i));
            }
            for i in n..j.ncols() {
                prop_assert!(j.column(i).norm() == 0.0);
            }
            prop_assert!((k.tip_velocity(&qd) - j * qd).norm() < 1e-14);
            // J̇ = dJ/dt along q̇.
            let jd = k.jacobian_dot(&qd);
            let fd = (arm.kinematics(&(q + qd * H)).jacobian() - arm.kinematics(&(q - qd * H)).jacobian()) / (2.0 * H);
            prop_assert!((jd - fd).norm() < 1e-7 * (1.0 + qd.norm_squared()), "{jd} vs {fd}");
            prop_assert!((k.jacobian_dot_qdot(&qd) - jd * qd).norm() < 1e-12 * (1.0 + qd.norm_squared()));
        }
    }
}
