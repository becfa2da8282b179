//! Regression (issue 4): on the simulated teacher pressing a wall or an
//! edge, the normal barely moves inside one 0.3 s window (a few µm, near the
//! position noise), so per-window decisions split the edge into 3–5
//! segments, tilted the wall normal ~4° towards z and added a spurious
//! second direction. The pooled fit over the whole contact, with the
//! friction along the sliding velocity removed, finds one contact segment:
//! the wall's normal within 2°, the edge's two directions spanning both
//! normals within 2°, each stiffness within 25 %, and each edge direction
//! carrying push (K is isotropic in the edge's plane, so the pair shares the
//! push instead of leaving one direction without force).
use segreplay::segmentation::{segment, AnalysisSettings};
use segreplay::sim::environment::Surface;
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};

fn flat(x: &[[f64; 3]]) -> Vec<f64> {
    x.iter().flatten().copied().collect()
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[test]
fn wall_and_edge_are_one_contact_with_the_true_constraint() {
    for scenario in [Scenario::Wall, Scenario::Edge] {
        for seed in 0..4 {
            let run = run_teacher(&TeacherConfig::new(scenario, seed)).unwrap();
            let prog = segment(&run.t, &flat(&run.p), &flat(&run.f), &AnalysisSettings::default()).unwrap();
            let contacts: Vec<_> = prog.contact_segments().collect();
            let what = format!("{} seed {seed}", scenario.name());
            assert_eq!(contacts.len(), 1, "{what}: {:?}", prog.segments);
            let c = contacts[0].contact.as_ref().unwrap();
            let pressed: Vec<[f64; 3]> = run
                .truth
                .surfaces
                .iter()
                .filter(|s| s.pressed)
                .map(|s| {
                    let Surface::Plane { normal, .. } = s.surface else {
                        panic!("{what}: a plane")
                    };
                    [normal.x, normal.y, normal.z]
                })
                .collect();
            assert_eq!(c.constrained_directions.len(), pressed.len(), "{what}: {c:?}");
            for n in &pressed {
                let inside: f64 = c.constrained_directions.iter().map(|d| dot(d, n).powi(2)).sum();
                let off = inside.sqrt().min(1.0).acos().to_degrees();
                assert!(off < 2.0, "{what}: {n:?} {off}° off the constrained span");
            }
            for (k, d) in c.direction_stiffness.iter().zip(&c.constrained_directions) {
                assert!((k / 2e4 - 1.0).abs() < 0.25, "{what}: {k} along {d:?}");
            }
            if pressed.len() == 1 {
                assert!(
                    dot(&c.normal, &pressed[0]) > 2f64.to_radians().cos(),
                    "{what}: {:?}",
                    c.normal
                );
            } else {
                // Each direction pushes: the mean demonstrated force along it is
                // a fair share of the total.
                for row in &c.force_profile.directions {
                    let mean = row.iter().sum::<f64>() / row.len() as f64;
                    assert!(mean > 3.0, "{what}: mean push {mean} N along a direction");
                }
            }
        }
    }
}
