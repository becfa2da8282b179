//! The contact law honours the surface's parameters: a point mass pressed
//! with F sits at penetration F/K; sliding gives |F_t| = μ F_n; a push below
//! μ F_n sticks; the surface never pulls.

use nalgebra::Vector3;
use segreplay::sim::{ContactState, Surface};

const K: f64 = 2e4;
const MU: f64 = 0.3;

/// A 2 kg point mass on the default table under a constant applied force,
/// semi-implicit Euler at 1 ms; returns its final position and velocity and
/// the last contact force on it.
fn point_mass(applied: Vector3<f64>, seconds: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let (surface, m, dt) = (Surface::table(), 2.0, 1e-3);
    let (mut x, mut v, mut state) = (Vector3::new(0.0, 0.0, -1e-9), Vector3::zeros(), ContactState::default());
    let mut f = Vector3::zeros();
    for _ in 0..(seconds / dt).round() as usize {
        f = state.update(&surface, &x, &v).on_tool;
        v += (f + applied) / m * dt;
        x += v * dt;
    }
    (x, v, f)
}

#[test]
fn static_press_sits_at_f_over_k() {
    let press = 10.0 + 2.0 * 9.81; // 10 N plus the weight
    let (x, v, f) = point_mass(Vector3::new(0.0, 0.0, -press), 2.0);
    let expected = press / K;
    eprintln!("press {press:.2} N: penetration {:.4e} m, F/K {expected:.4e} m", -x.z);
    assert!(((-x.z) - expected).abs() <= 0.05 * expected);
    assert!(v.norm() < 1e-6 && (f.z - press).abs() < 1e-6 * press);
}

#[test]
fn sliding_gives_mu_times_normal_force() {
    let (surface, mut state) = (Surface::table(), ContactState::default());
    let v = Vector3::new(0.05, 0.02, 0.0); // sliding along the table
    let mut x = Vector3::new(0.0, 0.0, -5e-4); // 10 N deep
    let mut c = Default::default();
    for _ in 0..500 {
        c = state.update(&surface, &x, &v);
        x += v * 1e-3;
    }
    let f_t = Vector3::new(c.on_tool.x, c.on_tool.y, 0.0);
    let ratio = f_t.norm() / (MU * c.normal);
    eprintln!(
        "sliding: F_n {:.3} N, |F_t| {:.4} N, |F_t|/(μ F_n) {ratio:.6}",
        c.normal,
        f_t.norm()
    );
    assert!(c.slipping && (ratio - 1.0).abs() <= 0.05);
    assert!(
        f_t.normalize().dot(&v.normalize()) < -0.999,
        "friction must oppose sliding"
    );
}

#[test]
fn push_below_mu_sticks_and_above_slides() {
    let normal = 10.0 + 2.0 * 9.81;
    // 90 % of the Coulomb limit: the mass only deflects the bristle.
    let (x, v, f) = point_mass(Vector3::new(0.9 * MU * normal, 0.0, -normal), 2.0);
    eprintln!(
        "stick at 0.9 μF_n: x = {:.3e} m, |v| = {:.2e} m/s, F_t = {:.3} N",
        x.x,
        v.norm(),
        f.x
    );
    assert!(x.x.abs() < 1e-3 && v.norm() < 1e-6);
    // 110 %: it accelerates at (P − μ N)/m.
    let (_, v, f) = point_mass(Vector3::new(1.1 * MU * normal, 0.0, -normal), 1.0);
    let a_expected = 0.1 * MU * normal / 2.0;
    eprintln!(
        "slide at 1.1 μF_n: v after 1 s {:.4} m/s (expected ≈ {a_expected:.4}), F_t {:.3} N",
        v.x, f.x
    );
    assert!((v.x - a_expected).abs() <= 0.05 * a_expected);
    assert!((f.x.abs() - MU * f.z).abs() <= 0.05 * MU * f.z);
}

#[test]
fn never_pulls() {
    let (surface, mut state) = (Surface::table(), ContactState::default());
    // Barely inside, leaving fast: K δ − D ẋ_out < 0 is clipped to zero.
    let c = state.update(&surface, &Vector3::new(0.0, 0.0, -1e-5), &Vector3::new(0.0, 0.0, 1.0));
    assert_eq!(c.on_tool, Vector3::zeros());
    assert!(c.penetration > 0.0 && c.normal == 0.0);
    // Above the surface nothing acts.
    let c = state.update(&surface, &Vector3::new(0.0, 0.0, 1e-3), &Vector3::zeros());
    assert_eq!(c.on_tool, Vector3::zeros());
}
