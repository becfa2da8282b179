//! Every scenario runs and touches the right surfaces: the pressed ones,
//! each in one contact covering the whole wipe with 5–15 N, and never the
//! others (the table below the wall); the truth reports the scene's own
//! surfaces (normal, point, stiffness, damping, friction).

use nalgebra::Vector3;
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig, TILT_DEG};
use segreplay::sim::Surface;

fn normal(s: &Surface) -> Vector3<f64> {
    let Surface::Plane { normal, .. } = s else {
        panic!("a plane scenario: {s:?}")
    };
    *normal
}

#[test]
fn each_scenario_presses_into_its_surfaces_only() {
    for scenario in Scenario::ALL {
        for seed in [0, 7] {
            let config = TeacherConfig::new(scenario, seed);
            let run = run_teacher(&config).unwrap();
            let truth = &run.truth;
            assert_eq!(run.n_joints, if scenario.planar() { 2 } else { 3 });
            assert_eq!(truth.surfaces.len(), config.environment.surfaces.len());
            assert_eq!(truth.contact_intervals.len(), 1, "{scenario:?} {seed}");
            let wipe = *truth.phase("wipe").unwrap();
            let duration = run.t[run.t.len() - 1];
            assert!((6.0..=12.5).contains(&duration), "{duration} s");
            for (s, st) in truth.surfaces.iter().enumerate() {
                assert_eq!(st.surface, config.environment.surfaces[s]);
                assert_eq!(st.pressed, s < scenario.pressed_surfaces());
                if !st.pressed {
                    assert!(st.contact_intervals.is_empty(), "{scenario:?}: touched surface {s}");
                    continue;
                }
                assert_eq!(st.contact_intervals.len(), 1, "{scenario:?} {seed} surface {s}");
                let [t0, t1] = st.contact_intervals[0];
                assert!(t0 < wipe.t_start && t1 > wipe.t_end);
                let forces = run
                    .t
                    .iter()
                    .enumerate()
                    .filter(|(_, &t)| t >= wipe.t_start && t < wipe.t_end)
                    .map(|(i, _)| run.normal_force[i * run.n_surfaces + s]);
                let (lo, hi) = forces.fold((f64::INFINITY, 0.0_f64), |(lo, hi), f| (lo.min(f), hi.max(f)));
                eprintln!("{scenario:?} seed {seed} surface {s}: [{t0:.3}, {t1:.3}] s, {lo:.2}–{hi:.2} N");
                assert!(lo >= 5.0 && hi <= 15.0, "{scenario:?} {seed} surface {s}: {lo}–{hi} N");
            }
        }
    }
    let tilted = Scenario::Tilted.environment();
    let tilt = normal(&tilted.surfaces[0]).angle(&Vector3::z()).to_degrees();
    assert!((tilt - TILT_DEG).abs() < 1e-9);
    let edge = Scenario::Edge.environment();
    assert!(normal(&edge.surfaces[0]).dot(&normal(&edge.surfaces[1])).abs() < 1e-12);
}
