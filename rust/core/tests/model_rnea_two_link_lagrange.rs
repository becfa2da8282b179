//! RNEA, CRBA and the gravity torques of `planar2` equal the closed-form
//! two-link Lagrangian equations (the planar elbow manipulator of Spong, Hutchinson & Vidyasagar 2006, ch. 7;
//! Siciliano et al. 2009, § 7.3.2), within 1e-12 relative:
//!
//! ```text
//! M11 = m1 lc1² + I1 + m2 (l1² + lc2² + 2 l1 lc2 c2) + I2
//! M12 = m2 (lc2² + l1 lc2 c2) + I2,     M22 = m2 lc2² + I2
//! h   = −m2 l1 lc2 s2
//! C q̇ = [h q̇2² + 2 h q̇1 q̇2,  −h q̇1²]
//! g   = [(m1 lc1 + m2 l1) g c1 + m2 lc2 g c12,  m2 lc2 g c12]
//! ```
//!
//! with the parameters derived here from the preset's geometry (rods plus a
//! point tool), independently of the crate's `RigidBody::combined`.

use proptest::prelude::*;
use segreplay::model::{ArmModel, JointVector};

struct TwoLink {
    m1: f64,
    lc1: f64,
    i1: f64,
    l1: f64,
    m2: f64,
    lc2: f64,
    i2: f64,
    g: f64,
}

fn reference() -> TwoLink {
    let rod = |m: f64, l: f64, r: f64| m * (3.0 * r * r + l * l) / 12.0;
    let (rod2, tool, l2) = (1.2, 0.3, 0.35);
    let m2 = rod2 + tool;
    let lc2 = (rod2 * l2 / 2.0 + tool * l2) / m2;
    let i2 = rod(rod2, l2, 0.025) + rod2 * (lc2 - l2 / 2.0).powi(2) + tool * (l2 - lc2).powi(2);
    TwoLink {
        m1: 2.0,
        lc1: 0.2,
        i1: rod(2.0, 0.4, 0.03),
        l1: 0.4,
        m2,
        lc2,
        i2,
        g: 9.81,
    }
}

/// `(M, C q̇, g)` of the closed form.
fn closed_form(p: &TwoLink, q: [f64; 2], qd: [f64; 2]) -> ([[f64; 2]; 2], [f64; 2], [f64; 2]) {
    let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
    let m11 = p.m1 * p.lc1 * p.lc1 + p.i1 + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2.0 * p.l1 * p.lc2 * c2) + p.i2;
    let m12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.i2;
    let m22 = p.m2 * p.lc2 * p.lc2 + p.i2;
    let h = -p.m2 * p.l1 * p.lc2 * s2;
    let cqd = [h * qd[1] * qd[1] + 2.0 * h * qd[0] * qd[1], -h * qd[0] * qd[0]];
    let g = [
        (p.m1 * p.lc1 + p.m2 * p.l1) * p.g * c1 + p.m2 * p.lc2 * p.g * c12,
        p.m2 * p.lc2 * p.g * c12,
    ];
    ([[m11, m12], [m12, m22]], cqd, g)
}

fn joint(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

const REL: f64 = 1e-12;

proptest! {
    #[test]
    fn rnea_crba_gravity_match_lagrange(
        q in prop::array::uniform2(-3.2f64..3.2),
        qd in prop::array::uniform2(-6.0f64..6.0),
        qdd in prop::array::uniform2(-30.0f64..30.0),
    ) {
        let arm = ArmModel::planar2();
        let p = reference();
        let (m, cqd, g) = closed_form(&p, q, qd);
        let k = arm.kinematics(&joint(&q));
        let tau = arm.inverse_dynamics(&k, &joint(&qd), &joint(&qdd));
        let mm = arm.mass_matrix(&k);
        let cor = arm.coriolis(&k, &joint(&qd));
        let grav = arm.gravity_torques(&k);
        for i in 0..2 {
            let expected = m[i][0] * qdd[0] + m[i][1] * qdd[1] + cqd[i] + g[i];
            let scale = 1.0 + m[i][0].abs() * qdd[0].abs() + m[i][1].abs() * qdd[1].abs() + cqd[i].abs() + g[i].abs();
            prop_assert!((tau[i] - expected).abs() <= REL * scale, "tau[{i}] {} vs {expected}", tau[i]);
            for j in 0..2 {
                prop_assert!((mm[(i, j)] - m[i][j]).abs() <= REL * m[0][0], "M[{i}{j}] {} vs {}", mm[(i, j)], m[i][j]);
            }
            prop_assert!((cor[i] - cqd[i]).abs() <= REL * (1.0 + cqd[i].abs()), "Cq̇[{i}] {} vs {}", cor[i], cqd[i]);
            prop_assert!((grav[i] - g[i]).abs() <= REL * (1.0 + g[i].abs()), "g[{i}] {} vs {}", grav[i], g[i]);
        }
        prop_assert!(tau.as_slice()[2..].iter().all(|v| *v == 0.0));
    }
}

#[test]
fn preset_parameters_are_the_documented_ones() {
    let p = reference();
    let links = ArmModel::planar2().links().to_vec();
    assert!((links[1].body.mass - p.m2).abs() < 1e-15);
    assert!((links[1].body.com.x - p.lc2).abs() < 1e-15 && (p.lc2 - 0.21).abs() < 1e-15);
    assert!((links[1].body.inertia[(1, 1)] - p.i2).abs() < 1e-15 && (p.i2 - 0.0197875).abs() < 1e-15);
    assert!((links[0].body.inertia[(1, 1)] - p.i1).abs() < 1e-15 && (p.i1 - 0.0271166666666666).abs() < 1e-15);
}
