//! The contact law on curved surfaces honours the analytic geometry: a tip
//! held still at depth δ inside a sphere, a bowl, a rod or a pipe feels
//! `K δ` along the exact radial normal into free space (`+r̂` outside, `−r̂`
//! inside); sliding at speed it feels friction `μ F_n` opposing the
//! velocity, tangent to the surface; outside the solid it feels nothing.
use nalgebra::Vector3;
use segreplay::sim::{ContactState, Side, Surface};

const K: f64 = 2e4;
const D: f64 = 50.0;
const MU: f64 = 0.3;

fn shapes() -> Vec<(Surface, &'static str)> {
    let center = Vector3::new(0.4, 0.1, -0.15);
    let axis = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    let mut out = Vec::new();
    for side in [Side::Outside, Side::Inside] {
        out.push((
            Surface::Sphere {
                center,
                radius: 0.15,
                side,
                stiffness: K,
                damping: D,
                friction: MU,
            },
            "sphere",
        ));
        out.push((
            Surface::Cylinder {
                center,
                axis,
                radius: 0.15,
                side,
                stiffness: K,
                damping: D,
                friction: MU,
            },
            "cylinder",
        ));
    }
    out
}

/// The radial unit vector of `x` (from the centre, or from the axis) and its distance.
fn radial(s: &Surface, x: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let r = match s {
        Surface::Sphere { center, .. } => x - center,
        Surface::Cylinder { center, axis, .. } => {
            let r = x - center;
            r - axis * axis.dot(&r)
        }
        Surface::Plane { .. } => unreachable!(),
    };
    (r.normalize(), r.norm())
}

#[test]
fn static_press_is_k_delta_along_the_radial_normal() {
    let delta = 4e-4;
    for (s, name) in shapes() {
        let inside = matches!(
            s,
            Surface::Sphere { side: Side::Inside, .. } | Surface::Cylinder { side: Side::Inside, .. }
        );
        for dir in [Vector3::new(0.3, -0.5, 0.8), Vector3::new(-1.0, 0.2, 0.1)] {
            let (center, axis) = match s {
                Surface::Sphere { center, .. } => (center, Vector3::zeros()),
                Surface::Cylinder { center, axis, .. } => (center, axis),
                Surface::Plane { .. } => unreachable!(),
            };
            let u = (dir - axis * axis.dot(&dir)).normalize();
            let r = if inside { 0.15 + delta } else { 0.15 - delta };
            let x = center + axis * 0.07 + u * r;
            let (rhat, dist) = radial(&s, &x);
            assert!((dist - r).abs() < 1e-15);
            let n_true = if inside { -rhat } else { rhat };
            let mut state = ContactState::default();
            let c = state.update(&s, &x, &Vector3::zeros());
            assert!((c.penetration - delta).abs() < 1e-13, "{name}: {}", c.penetration);
            assert!((c.normal - K * delta).abs() < 1e-8, "{name}: {}", c.normal);
            assert!((c.on_tool - n_true * K * delta).norm() < 1e-8, "{name}: {}", c.on_tool);
            // Just outside the solid: nothing.
            let free = center + axis * 0.07 + u * if inside { 0.15 - 1e-6 } else { 0.15 + 1e-6 };
            assert_eq!(state.update(&s, &free, &Vector3::zeros()).on_tool, Vector3::zeros());
        }
    }
}

#[test]
fn sliding_friction_is_tangent_and_opposes_the_velocity() {
    for (s, name) in shapes() {
        let x = match s {
            Surface::Sphere { center, side, .. } | Surface::Cylinder { center, side, .. } => {
                let u = Vector3::new(0.0, -0.6, 0.8);
                let u = match s {
                    Surface::Cylinder { axis, .. } => (u - axis * axis.dot(&u)).normalize(),
                    _ => u,
                };
                center + u * if side == Side::Inside { 0.1505 } else { 0.1495 }
            }
            Surface::Plane { .. } => unreachable!(),
        };
        let n = s.normal_at(&x);
        let v = n.cross(&Vector3::x()).normalize() * 0.1; // tangent
        let mut state = ContactState::default();
        let mut c = state.update(&s, &x, &v);
        // Drag the anchor until the bristle slips (the tip held, the velocity kept).
        let held = x + v * 1e-3;
        for _ in 0..50 {
            c = state.update(&s, &held, &v);
        }
        let n = s.normal_at(&held);
        assert!(c.slipping, "{name}");
        let f_t = c.on_tool - n * n.dot(&c.on_tool);
        assert!((f_t.norm() - MU * c.normal).abs() < 1e-9 * c.normal, "{name}");
        assert!(f_t.normalize().dot(&v.normalize()) < -0.999, "{name}: {f_t} vs {v}");
        assert!((n.dot(&c.on_tool) - c.normal).abs() < 1e-9, "{name}");
    }
}
