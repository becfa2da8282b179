//! The guarded approach: a table far below the demonstrated one is searched
//! for only up to the configured distance; the run then retracts to where
//! the search began and stops with its reason, never touching anything.

#[path = "support/replay_setup.rs"]
mod replay_setup;

use replay_setup::{demo_program, program_mode, run, table};
use segreplay::replay::{ReplayConfig, NO_CONTACT};
use segreplay::rollout::{RunEnd, Trace};

#[test]
fn a_missing_surface_stops_the_run_after_retracting() {
    let program = demo_program(1);
    let search = ReplayConfig::default().search_distance;
    let env = table(-0.1, 2e4, 0.0); // 10 cm lower: beyond the 5 cm search
    let tr = run(&program, &env, program_mode());
    assert_eq!(tr.end, RunEnd::Finished(NO_CONTACT));
    assert!(tr.penetration.iter().all(|&p| p <= 0.0), "never touched");
    // The search went at most `search` (+ tracking lag) below where it began,
    // and the tip came back up to within 5 mm of that point.
    let approach: Vec<usize> = (0..tr.len()).filter(|&i| tr.mode[i] & 15 == 1).collect();
    let start = Trace::row3(&tr.tip, approach[0]);
    let lowest = (0..tr.len())
        .map(|i| Trace::row3(&tr.tip, i).z)
        .fold(f64::INFINITY, f64::min);
    let last = Trace::row3(&tr.tip, tr.len() - 1);
    println!(
        "search began at z = {:.4}, lowest {:.4}, ended at {:.4}",
        start.z, lowest, last.z
    );
    assert!(start.z - lowest <= search + 0.005);
    assert!((last - start).norm() <= 0.005);
}
