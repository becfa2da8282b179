//! Issue 4's replay targets, on an analytic demonstration (independent of
//! the simulator) replayed on the simulated planar2 arm and scored on the
//! plant's true contact force: in the demonstrated environment the program
//! completes with no contact loss and a force error ≤ 10 %; with the table
//! 2 cm lower, tilted 5°, or 4× softer or stiffer it still completes with no
//! loss and ≤ 20 %; plain playback loses (or never makes) contact on the
//! moved table and has at least twice the program's force error on the
//! changed stiffness.

#[path = "support/replay_setup.rs"]
mod replay_setup;

use replay_setup::{demo_program, playback_mode, program_mode, run, score, table};
use segreplay::replay::{COMPLETE, PLAYBACK_COMPLETE};
use segreplay::rollout::RunEnd;

#[test]
fn program_reproduces_the_force_in_the_demonstrated_and_changed_environments() {
    let program = demo_program(0);
    for (label, env, bound) in [
        ("demonstrated", table(0.0, 2e4, 0.0), 0.10),
        ("2 cm lower", table(-0.02, 2e4, 0.0), 0.20),
        ("tilted 5°", table(0.0, 2e4, 5.0), 0.20),
        ("stiffness x0.25", table(0.0, 5e3, 0.0), 0.20),
        ("stiffness x4", table(0.0, 8e4, 0.0), 0.20),
    ] {
        let tr = run(&program, &env, program_mode());
        let s = score(&program, &env, &tr);
        println!("{label}: {:?}, {s:?}", tr.end);
        assert_eq!(tr.end, RunEnd::Finished(COMPLETE), "{label}");
        assert!(s.contact_rows > 3000, "{label}: {s:?}");
        assert_eq!(s.losses, 0, "{label}: {s:?}");
        assert!(s.force_rms_rel <= bound, "{label}: {s:?}");
    }
}

#[test]
fn plain_playback_does_not_generalise() {
    let program = demo_program(0);
    let lower = table(-0.02, 2e4, 0.0);
    let tr = run(&program, &lower, playback_mode());
    assert_eq!(tr.end, RunEnd::Finished(PLAYBACK_COMPLETE));
    let s = score(&program, &lower, &tr);
    println!("playback, 2 cm lower: {s:?}");
    assert!(s.peak < 0.5 || s.losses > 0, "{s:?}");
    for k in [5e3, 8e4] {
        let env = table(0.0, k, 0.0);
        let pb = score(&program, &env, &run(&program, &env, playback_mode()));
        let pr = score(&program, &env, &run(&program, &env, program_mode()));
        println!("stiffness {k}: playback {pb:?}, program {pr:?}");
        assert!(pb.force_rms_rel >= 2.0 * pr.force_rms_rel, "{k}: {pb:?} vs {pr:?}");
    }
}
