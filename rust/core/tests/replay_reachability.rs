//! Reachability (issue 11): the whole path is checked before anything runs
//! (a program whose start is in reach but whose stroke leaves it is refused
//! in one line naming the first point out of reach), and a run the arm
//! cannot follow ends `unreachable: …`, not `no contact found`.
#[path = "support/replay_setup.rs"]
mod replay_setup;

use replay_setup::{program_mode, run_from, table, wipe_program};
use segreplay::model::ArmModel;
use segreplay::program::TaskProgram;
use segreplay::replay::{prepare, reach_band, start_pose, Place, Placement, Workspace};
use segreplay::rollout::RunEnd;
use segreplay::CoreError;

fn wipe(z: f64, stroke: f64) -> TaskProgram {
    wipe_program(z, 1, stroke, 3.0)
}

/// The reach band of planar2 from the two-link geometry: the elbow bent
/// so that σ_min = 0.10 m/rad (outer) and at its limit less 5° (inner).
#[test]
fn the_reach_band_is_the_two_link_one() {
    let ws = Workspace::default();
    let (near, far) = reach_band(&ArmModel::planar2(), &ws);
    let (l1, l2) = (0.40f64, 0.35f64);
    let d = |q2: f64| (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * q2.cos()).sqrt();
    let sigma = |q2: f64| {
        let tr = l1 * l1 + 2.0 * l2 * l2 + 2.0 * l1 * l2 * q2.cos();
        let det = l1 * l2 * q2.sin().abs();
        ((tr - (tr * tr - 4.0 * det * det).max(0.0).sqrt()) / 2.0).sqrt()
    };
    // Outer: the smallest bend with σ ≥ 0.10 (bisection on the formula).
    let (mut a, mut b) = (1e-3, 1.5);
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if sigma(m) >= 0.10 {
            b = m
        } else {
            a = m
        }
    }
    assert!((far - d(b)).abs() < 2e-3, "far {far} vs {}", d(b));
    let inner_q = (160.0f64 - 5.0).to_radians();
    let inner = if sigma(inner_q) >= 0.10 { d(inner_q) } else { f64::NAN };
    assert!((near - inner).abs() < 2e-3, "near {near} vs {inner}");
}

#[test]
fn a_stroke_that_leaves_the_reach_is_refused_before_it_runs() {
    let program = wipe(0.0, 0.40); // from x ≈ 0.45 to 0.85: past the reach
    let arm = ArmModel::planar2();
    // The start pose alone is within reach.
    assert!(start_pose(&arm, &program, None).is_ok());
    let ws = Workspace::default();
    let e = prepare(
        &arm,
        "planar2",
        &program,
        Place::Fixed(Placement::identity()),
        Some(0.05),
        &ws,
        None,
    )
    .unwrap_err();
    let CoreError::Unreachable { t, point, .. } = &e else {
        panic!("expected unreachable, got {e}")
    };
    let text = e.to_string();
    // The first point out of the band, independently: distance from the
    // shoulder (0, 0, 0.30) beyond the outer radius of the band.
    let (_, far) = reach_band(&arm, &ws);
    let shoulder = nalgebra::Vector3::new(0.0, 0.0, 0.30);
    let p = nalgebra::Vector3::from(*point);
    assert!((p - shoulder).norm() > far - 0.01, "{text}");
    assert!(*t > program.segments[0].t_end, "{text}");
    let pattern = format!(
        "planar2 reaches {:.2}–{far:.2} m from its shoulder at (0.000, 0.000, 0.300) m",
        reach_band(&arm, &ws).0
    );
    assert!(
        text.starts_with("unreachable at t=") && text.ends_with(&pattern),
        "{text}"
    );
    assert!(!text.contains('\n'));
}

/// Without the check (the stroke out of reach, replayed from its start
/// pose) the arm stalls stretched out: the run ends `unreachable: …`.
#[test]
fn a_run_the_arm_cannot_follow_ends_unreachable() {
    let program = wipe(-0.30, 0.10);
    let arm = ArmModel::planar2();
    let env = table(-0.30, 2e4, 0.0);
    let q0 = start_pose(&arm, &program, None).unwrap();
    let tr = run_from(&arm, &q0, &program, &env, program_mode());
    let RunEnd::Finished(why) = tr.end else {
        panic!("ended {}", tr.end)
    };
    assert!(why.starts_with("unreachable: "), "{why}");
}

/// A planar arm follows a path a few millimetres out of its plane (a
/// tremor; its position control leaves y alone) and refuses one 1 cm out,
/// naming the plane it reaches.
#[test]
fn planar2_follows_a_path_near_its_plane_and_refuses_one_off_it() {
    let arm = ArmModel::planar2();
    let ws = Workspace::default();
    let identity = Place::Fixed(Placement::identity());
    for (dy, ok) in [(0.003, true), (0.010, false)] {
        let mut program = wipe(0.0, 0.10);
        program.start_pose[1] += dy;
        for s in &mut program.segments {
            for p in &mut s.path.p {
                p[1] += dy;
            }
        }
        let got = prepare(&arm, "planar2", &program, identity, Some(0.05), &ws, None);
        match got {
            Ok(_) => assert!(ok, "{dy} m off the plane was accepted"),
            Err(e) => {
                assert!(!ok, "{e}");
                assert!(
                    e.to_string().ends_with("planar2 reaches only the plane y = 0.000 m"),
                    "{e}"
                );
            }
        }
    }
}
