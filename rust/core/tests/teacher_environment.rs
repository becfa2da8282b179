//! The person works wherever the surfaces are: a table 2 cm lower, softer
//! or tilted is still found and pressed (one contact, 5–15 N, touching at
//! the moved height), and the truth reports the scene actually used. A scene
//! the person cannot use is refused with an error naming the field.

use nalgebra::Vector3;
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};
use segreplay::sim::{Environment, Surface};
use segreplay::CoreError;

fn table(z: f64, normal: Vector3<f64>, stiffness: f64) -> Environment {
    let Surface::Plane { damping, friction, .. } = Surface::table() else {
        unreachable!("the table is a plane")
    };
    Environment {
        surfaces: vec![Surface::Plane {
            point: Vector3::new(0.4, 0.0, z),
            normal: normal.normalize(),
            stiffness,
            damping,
            friction,
        }],
    }
}

fn field(e: CoreError) -> String {
    match e {
        CoreError::Data { field, .. } | CoreError::Shape { field, .. } => field,
        CoreError::Unreachable { .. } => "unreachable".into(),
    }
}

#[test]
fn a_moved_table_is_still_found_and_pressed() {
    let tilt = 5.0_f64.to_radians();
    for env in [
        table(-0.02, Vector3::z(), 2e4),
        table(0.0, Vector3::z(), 5e3),
        table(0.0, Vector3::new(-tilt.sin(), 0.0, tilt.cos()), 8e4),
    ] {
        let mut config = TeacherConfig::new(Scenario::Wipe, 2);
        config.environment = env.clone();
        let run = run_teacher(&config).unwrap();
        assert_eq!(run.truth.contact_intervals.len(), 1);
        assert_eq!(run.truth.primary(), &env.surfaces[0]);
        let Surface::Plane { point, normal, .. } = env.surfaces[0] else {
            panic!("a plane")
        };
        let i = run
            .t
            .iter()
            .position(|&t| t == run.truth.contact_intervals[0][0])
            .unwrap();
        let p = Vector3::from(run.p[i]);
        assert!(normal.dot(&(p - point)).abs() < 1e-4, "touch at {p:?}");
        let wipe = *run.truth.phase("wipe").unwrap();
        let forces: Vec<f64> = (0..run.t.len())
            .filter(|&i| run.t[i] >= wipe.t_start && run.t[i] < wipe.t_end)
            .map(|i| run.normal_force[i])
            .collect();
        let (lo, hi) = forces
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(l, h), &f| (l.min(f), h.max(f)));
        assert!(lo >= 5.0 && hi <= 15.0, "{lo}–{hi} N");
    }
}

#[test]
fn unusable_scenes_are_refused_naming_the_field() {
    let mut config = TeacherConfig::new(Scenario::Wipe, 0);
    config.environment = table(-0.6, Vector3::z(), 2e4);
    assert_eq!(field(run_teacher(&config).unwrap_err()), "surfaces");
    let mut config = TeacherConfig::new(Scenario::Edge, 0);
    config.environment.surfaces.truncate(1);
    assert_eq!(field(run_teacher(&config).unwrap_err()), "surfaces");
    let mut config = TeacherConfig::new(Scenario::Edge, 0);
    config.environment.surfaces[1] = config.environment.surfaces[0];
    assert_eq!(field(run_teacher(&config).unwrap_err()), "surfaces[1].normal");
    let mut config = TeacherConfig::new(Scenario::Wipe, 0);
    config.environment = table(0.0, Vector3::z(), -1.0);
    assert_eq!(field(run_teacher(&config).unwrap_err()), "surfaces[0].stiffness");
    let mut config = TeacherConfig::new(Scenario::Wipe, 0);
    config.noise.force_std = f64::NAN;
    assert_eq!(field(run_teacher(&config).unwrap_err()), "noise.force_std");
    let mut config = TeacherConfig::new(Scenario::Wipe, 0);
    config.inertia_ratio = 1.5;
    assert_eq!(field(run_teacher(&config).unwrap_err()), "inertia_ratio");
    assert_eq!(field(Scenario::parse("mop").unwrap_err()), "scenario");
}
