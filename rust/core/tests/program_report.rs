//! Not a check: prints the segmentation scores on every synthetic case
//! (`cargo test -p segreplay --test program_report -- --ignored --nocapture`).
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::ContactTaskConfig;
use segreplay::segmentation::AnalysisSettings;

#[test]
#[ignore]
fn report() {
    let mut all = cases();
    let plane = |f: &dyn Fn(&mut segreplay::datasets::Plane)| {
        let mut p = segreplay::datasets::Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0]);
        f(&mut p);
        vec![p]
    };
    all.extend([
        (
            "mu=1",
            ContactTaskConfig {
                surfaces: plane(&|p| p.friction = 1.0),
                ..Default::default()
            },
        ),
        (
            "k=2e3",
            ContactTaskConfig {
                surfaces: plane(&|p| p.stiffness = 2e3),
                ..Default::default()
            },
        ),
        (
            "k=1e5",
            ContactTaskConfig {
                surfaces: plane(&|p| p.stiffness = 1e5),
                ..Default::default()
            },
        ),
        (
            "noise4x",
            ContactTaskConfig {
                force_noise: 0.2,
                position_noise: 8e-6,
                ..Default::default()
            },
        ),
        (
            "bias2N",
            ContactTaskConfig {
                force_bias: [1.5, -1.0, 2.0],
                ..Default::default()
            },
        ),
        (
            "light",
            ContactTaskConfig {
                force_range: [1.0, 3.0],
                ..Default::default()
            },
        ),
        (
            "50Hz",
            ContactTaskConfig {
                rate: 50.0,
                ..Default::default()
            },
        ),
        (
            "slow",
            ContactTaskConfig {
                stroke_time: 3.0,
                strokes: 2,
                ..Default::default()
            },
        ),
    ]);
    let only = std::env::var("CASES").unwrap_or_default();
    for (name, cfg) in all
        .into_iter()
        .filter(|c| only.is_empty() || only.split(',').any(|o| o == c.0))
    {
        for seed in 0..seeds() {
            let cfg = ContactTaskConfig { seed, ..cfg.clone() };
            let (demo, prog) = run(&cfg, &AnalysisSettings::default());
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

fn seeds() -> u64 {
    std::env::var("SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(10)
}
