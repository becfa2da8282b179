//! `TaskProgram::validate` refuses every broken invariant with an error that
//! names the field; `segment` refuses bad input data and bad settings.
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::ContactTaskConfig;
use segreplay::program::{ExitCondition, TaskProgram};
use segreplay::segmentation::{segment, AnalysisSettings};
use segreplay::CoreError;

fn program() -> TaskProgram {
    run(
        &ContactTaskConfig {
            strokes: 2,
            ..Default::default()
        },
        &AnalysisSettings::default(),
    )
    .1
}

fn field_of(e: CoreError) -> String {
    match e {
        CoreError::Data { field, .. } | CoreError::Shape { field, .. } => field,
        CoreError::Unreachable { .. } => "unreachable".into(),
    }
}

#[test]
fn broken_programs_are_refused_naming_the_field() {
    let good = program();
    good.validate().unwrap();
    type Edit = fn(&mut TaskProgram);
    let cases: Vec<(Edit, &str)> = vec![
        (|p| p.segments.clear(), "segments"),
        (
            |p| p.segments[1].contact.as_mut().unwrap().normal = [0.0, 0.0, 1.1],
            "segments[1].normal",
        ),
        (
            |p| p.segments[1].contact.as_mut().unwrap().normal[0] = f64::NAN,
            "segments[1].normal",
        ),
        (|p| p.segments[1].t_end = p.segments[1].t_start, "segments[1].t_end"),
        (|p| p.segments[2].t_start -= 0.5, "segments[2].t_start"),
        (|p| p.segments[0].path.t.swap(1, 2), "segments[0].path.t"),
        (|p| p.segments[0].path.t.clear(), "segments[0].path.t"),
        (
            |p| p.segments[1].contact.as_mut().unwrap().stiffness_estimate = -1.0,
            "segments[1].stiffness_estimate",
        ),
        (
            |p| p.segments[1].contact.as_mut().unwrap().force_profile.force[3] = -0.5,
            "segments[1].force_profile.force",
        ),
        (
            |p| p.segments[1].contact.as_mut().unwrap().force_profile.directions[0][2] = -0.5,
            "segments[1].force_profile.directions[0]",
        ),
        (
            |p| p.segments[1].contact.as_mut().unwrap().force_profile.directions[0][2] += 1.0,
            "segments[1].force_profile.directions[0]",
        ),
        (
            |p| {
                p.segments[1].contact.as_mut().unwrap().force_profile.directions[0]
                    .pop()
                    .map_or((), |_| ())
            },
            "segments[1].force_profile.directions[0]",
        ),
        (
            |p| {
                let fp = &mut p.segments[1].contact.as_mut().unwrap().force_profile;
                fp.directions.push(fp.force.clone());
            },
            "segments[1].force_profile.directions",
        ),
        (
            |p| p.segments[1].contact.as_mut().unwrap().constrained_directions.clear(),
            "segments[1].constrained_directions",
        ),
        (|p| p.segments[0].contact = p.segments[1].contact.clone(), "segments[0]"),
        (|p| p.segments[1].contact = None, "segments[1]"),
        (
            |p| p.segments[2].exit = ExitCondition::Time { duration: 0.0 },
            "segments[2].exit.duration",
        ),
        (
            |p| {
                p.segments[0].exit = ExitCondition::ForceAbove {
                    threshold: 1.0,
                    direction: [1.0, 1.0, 0.0],
                }
            },
            "segments[0].exit.direction",
        ),
        (|p| p.analysis.f_off = p.analysis.f_on, "analysis.f_off"),
        (|p| p.start_pose[1] = f64::INFINITY, "start_pose"),
    ];
    for (edit, field) in cases {
        let mut p = good.clone();
        edit(&mut p);
        let e = p.validate().expect_err(field);
        assert!(e.to_string().starts_with(field), "{e}");
        assert_eq!(field_of(e), field);
    }
}

#[test]
fn bad_data_and_settings_are_refused() {
    let demo = segreplay::datasets::contact_task(&ContactTaskConfig {
        strokes: 2,
        ..Default::default()
    });
    let p: Vec<f64> = demo.p.iter().flatten().copied().collect();
    let mut f: Vec<f64> = demo.f.iter().flatten().copied().collect();
    let cfg = AnalysisSettings::default();
    f[3 * 100 + 2] = f64::NAN;
    let e = segment(&demo.t, &p, &f, &cfg).unwrap_err();
    assert!(
        matches!(&e, CoreError::Data { field, index: Some(100), .. } if field == "f"),
        "{e}"
    );
    f[3 * 100 + 2] = 0.0;
    let e = segment(&demo.t, &p[..30], &f, &cfg).unwrap_err();
    assert_eq!(field_of(e), "p");
    let mut t = demo.t.clone();
    t[500] += 0.0004;
    assert_eq!(field_of(segment(&t, &p, &f, &cfg).unwrap_err()), "t");
    for (bad, field) in [
        (
            AnalysisSettings {
                f_on: Some(1.0),
                f_off: Some(2.0),
                ..Default::default()
            },
            "f_off",
        ),
        (
            AnalysisSettings {
                constrained_ratio: 1.5,
                ..Default::default()
            },
            "constrained_ratio",
        ),
        (
            AnalysisSettings {
                path_rate: 0.0,
                ..Default::default()
            },
            "path_rate",
        ),
        (
            AnalysisSettings {
                dwell: f64::NAN,
                ..Default::default()
            },
            "dwell",
        ),
    ] {
        assert_eq!(field_of(segment(&demo.t, &p, &f, &bad).unwrap_err()), field);
    }
}

#[test]
fn no_contact_is_one_free_segment() {
    let cfg = ContactTaskConfig::default();
    let demo = segreplay::datasets::contact_task(&cfg);
    // Lift the whole recording 5 cm off the table and drop the force.
    let p: Vec<f64> = demo.p.iter().flat_map(|q| [q[0], q[1], q[2] + 0.05]).collect();
    let f: Vec<f64> = demo
        .f
        .iter()
        .zip(&demo.f_true)
        .flat_map(|(x, y)| [x[0] - y[0], x[1] - y[1], x[2] - y[2]])
        .collect();
    let prog = segment(&demo.t, &p, &f, &AnalysisSettings::default()).unwrap();
    assert_eq!(
        prog.segments.len(),
        1,
        "{:?}",
        prog.segments.iter().map(|s| s.kind).collect::<Vec<_>>()
    );
    assert_eq!(prog.contact_segments().count(), 0);
}
