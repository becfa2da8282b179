//! Placement (issue 11): a placed arm's kinematics are the unplaced arm's
//! moved by the placement; the automatic placement is the identity for a
//! program inside the workspace and moves a program recorded in another
//! arm's frame (the table 0.30 m lower) to where planar2 replays it well;
//! a yaw on planar2 is refused.
#[path = "support/replay_setup.rs"]
mod replay_setup;

use nalgebra::Vector3;
use replay_setup::{program_mode, run_from, score, table, wipe_program};
use segreplay::model::{ArmModel, JointVector};
use segreplay::program::TaskProgram;
use segreplay::replay::{path_points, prepare, walk, Place, Placement, Workspace};
use segreplay::rng::Rng;
use segreplay::rollout::RunEnd;
use segreplay::CoreError;

fn program_on_table(z: f64) -> TaskProgram {
    wipe_program(z, 4, 0.1, 1.0)
}

#[test]
fn a_placed_arm_is_the_arm_moved_by_the_placement() {
    let mut rng = Rng::new(11);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.uniform();
    for arm in [ArmModel::planar2(), ArmModel::spatial3()] {
        for _ in 0..20 {
            let yaw = if arm.n() == 3 { u(-3.0, 3.0) } else { 0.0 };
            let pl = Placement {
                offset: Vector3::new(u(-0.5, 0.5), u(-0.5, 0.5), u(-0.5, 0.5)),
                yaw,
            };
            let placed = pl.place_arm(&arm).unwrap();
            let mut q = JointVector::zeros();
            for i in 0..arm.n() {
                q[i] = u(-2.0, 2.0);
            }
            // The unplaced tip in the arm's frame, rotated and shifted by hand.
            let tip_arm = arm.tip_position(&q);
            let (c, s) = (yaw.cos(), yaw.sin());
            let d = tip_arm - pl.offset;
            let by_hand = Vector3::new(c * d.x + s * d.y, -s * d.x + c * d.y, d.z);
            assert!((placed.tip_position(&q) - by_hand).norm() < 1e-12);
            assert!((pl.to_arm(&pl.to_program(&tip_arm)) - tip_arm).norm() < 1e-12);
            // Gravity stays along −z: the same joint torques hold the arm still.
            let (g0, g1) = (
                arm.gravity_torques(&arm.kinematics(&q)),
                placed.gravity_torques(&placed.kinematics(&q)),
            );
            assert!((g0 - g1).norm() < 1e-9);
        }
    }
}

#[test]
fn auto_is_the_identity_inside_the_workspace() {
    let program = program_on_table(0.0);
    let ready = prepare(
        &ArmModel::planar2(),
        "planar2",
        &program,
        Place::Auto,
        Some(0.05),
        &Workspace::default(),
        None,
    )
    .unwrap();
    assert_eq!(ready.placement, Placement::identity());
}

#[test]
fn a_yaw_on_planar2_is_refused_in_one_line() {
    let program = program_on_table(0.0);
    let place = Place::Fixed(Placement {
        offset: Vector3::zeros(),
        yaw: 0.3,
    });
    let e = prepare(
        &ArmModel::planar2(),
        "planar2",
        &program,
        place,
        Some(0.05),
        &Workspace::default(),
        None,
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(text.starts_with("place: a yaw needs") && !text.contains('\n'), "{text}");
}

/// The first case: the table 0.30 m below planar2's bench (a
/// recording in a frame whose origin is the shoulder). At the identity the
/// stroke is out of the workspace (refused before it runs); auto moves it
/// up, into the workspace, and the replay presses the demonstrated force.
#[test]
fn a_program_from_another_arms_frame_is_placed_and_replayed() {
    let program = program_on_table(-0.30);
    let arm = ArmModel::planar2();
    let ws = Workspace::default();
    let identity = Place::Fixed(Placement::identity());
    let refused = prepare(&arm, "planar2", &program, identity, Some(0.05), &ws, None).unwrap_err();
    assert!(matches!(refused, CoreError::Unreachable { .. }), "{refused}");
    let ready = prepare(&arm, "planar2", &program, Place::Auto, Some(0.05), &ws, None).unwrap();
    let off = ready.placement.offset;
    assert!(off.z > 0.1 && off.y.abs() < 1e-4, "{}", ready.placement);
    // The placed path is inside the workspace by the stated measure.
    let w = walk(
        &ready.arm,
        &ws,
        &path_points(&program, Some(0.05)),
        &ready.start,
        f64::NEG_INFINITY,
    );
    assert!(w.failure.is_none() && w.margin >= 1.0);
    let env = table(-0.30, 2e4, 0.0);
    let tr = run_from(&ready.arm, &ready.start, &program, &env, program_mode());
    assert_eq!(tr.end, RunEnd::Finished(segreplay::replay::COMPLETE));
    // The trace is in the program's frame: the tip presses the table at z = −0.30.
    let s = score(&program, &env, &tr);
    assert!(s.losses == 0 && s.force_rms_rel <= 0.10, "{s:?}");
    let lowest = (0..tr.len()).map(|i| tr.tip[3 * i + 2]).fold(f64::INFINITY, f64::min);
    assert!((lowest + 0.30).abs() < 5e-3, "lowest tip z {lowest}");
}
