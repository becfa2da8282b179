//! The segmentation meets the targets on the analytic wiping
//! demonstrations: one contact segment per true contact, boundaries within
//! 20 ms of the truth, normal within 2°, stiffness within 25 % — on a
//! horizontal table, a table tilted 10°, a wall, at 100 Hz, with a force
//! bias, with two contacts, and without sideways motion (planar).
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::ContactTaskConfig;
use segreplay::program::{ExitCondition, SegmentKind};
use segreplay::segmentation::AnalysisSettings;

fn check(name: &str, seeds: std::ops::Range<u64>) {
    let cfg0 = cases().into_iter().find(|c| c.0 == name).unwrap().1;
    for seed in seeds {
        let cfg = ContactTaskConfig { seed, ..cfg0.clone() };
        let (demo, prog) = run(&cfg, &AnalysisSettings::default());
        let s = score(&cfg, &demo, &prog);
        assert_targets(&format!("{name} seed {seed}"), &s);
        assert!(s.n_constrained.iter().all(|&c| c == 1), "{name}: {s:?}");
    }
}

#[test]
fn horizontal_table() {
    check("table", 0..3);
}

#[test]
fn tilted_table() {
    check("tilted", 0..2);
}

#[test]
fn wall() {
    check("wall", 0..2);
}

#[test]
fn sampled_at_100_hz() {
    check("100Hz", 0..2);
}

#[test]
fn constant_force_bias() {
    check("bias", 0..2);
}

#[test]
fn two_contacts() {
    check("two", 0..2);
}

#[test]
fn planar_motion_leaves_y_unexcited() {
    check("planar", 0..2);
}

#[test]
fn program_structure_and_exits() {
    let cfg = ContactTaskConfig::default();
    let (_, prog) = run(&cfg, &AnalysisSettings::default());
    let kinds: Vec<SegmentKind> = prog.segments.iter().map(|s| s.kind).collect();
    assert_eq!(kinds, [SegmentKind::Free, SegmentKind::Contact, SegmentKind::Free]);
    let n = prog.segments[1].contact.as_ref().unwrap().normal;
    match prog.segments[0].exit {
        ExitCondition::ForceAbove { threshold, direction } => {
            assert_eq!(threshold, prog.analysis.f_on);
            assert!(dot(&direction, &n) < -0.999);
        }
        ref e => panic!("approach exit {e:?}"),
    }
    assert!(matches!(prog.segments[1].exit, ExitCondition::ForceBelow { .. }));
    assert!(matches!(prog.segments[2].exit, ExitCondition::PathEnd));
    // Segments tile the recording; paths decimated to ~100 Hz.
    assert_eq!(prog.segments[0].t_start, 0.0);
    for w in prog.segments.windows(2) {
        assert_eq!(w[0].t_end, w[1].t_start);
    }
    let c = prog.segments[1].contact.as_ref().unwrap();
    let dt = c.force_profile.t[1] - c.force_profile.t[0];
    assert!((dt - 0.01).abs() < 1e-9, "{dt}");
    // The force profile is the demonstrated 5..15 N push (box-averaged).
    let mid: Vec<f64> = c.force_profile.force[60..c.force_profile.force.len() - 60].to_vec();
    assert!(mid.iter().all(|&f| (5.0..=15.5).contains(&f)), "{mid:?}");
    // The tangential path stays on the plane through the contact's mean point.
    let z0 = c.tangential_path.p[0][2];
    assert!(c
        .tangential_path
        .p
        .iter()
        .all(|q| (dot(q, &n) - dot(&c.tangential_path.p[0], &n)).abs() < 1e-12));
    assert!((z0 - 0.12).abs() < 1e-3, "{z0}");
    prog.validate().unwrap();
}
