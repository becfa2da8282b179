//! Not a check: prints the segmentation scores on every synthetic case
//! (`cargo test -p segreplay --test program_report -- --ignored --nocapture`).
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::ContactTaskConfig;
use segreplay::program::SegmentConfig;

#[test]
#[ignore]
fn report() {
    for (name, cfg) in cases() {
        for seed in 0..10 {
            let cfg = ContactTaskConfig { seed, ..cfg.clone() };
            let (demo, prog) = run(&cfg, &SegmentConfig::default());
            let s = score(&cfg, &demo, &prog);
            println!(
                "{name:8} seed {seed}: segments {}/{} boundary {:5.1} ms normal {:.3} deg stiffness {:5.2} % dirs {:?}",
                s.n_contact_segments,
                s.n_true,
                1e3 * s.boundary_error_max_s,
                s.normal_error_deg,
                100.0 * s.stiffness_error_rel,
                s.n_constrained
            );
        }
    }
}
