//! With Coulomb friction the raw force direction while wiping is tilted by
//! `atan μ` (17° at μ = 0.3, 31° at μ = 0.6), and friction leaks into the
//! fitted K at stroke reversals; the normal (right singular vectors, clean
//! windows, refined on the rows `nᵀK` of the normal force) stays within
//! 0.5°.
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::{ContactTaskConfig, Plane};
use segreplay::segmentation::AnalysisSettings;

#[test]
fn friction_tilts_the_force_not_the_normal() {
    for (mu, tilt_deg) in [(0.3, 10.0), (0.6, 0.0)] {
        let mut plane = tilted(tilt_deg);
        plane.friction = mu;
        let cfg = ContactTaskConfig {
            surfaces: vec![plane],
            seed: 4,
            ..Default::default()
        };
        let (demo, prog) = run(&cfg, &AnalysisSettings::default());
        // Largest tilt of the true force off the normal while sliding fast.
        let n = plane.normal;
        let (a, b) = demo.contact_samples[0];
        let raw_tilt = demo.f_true[a..=b]
            .iter()
            .map(|f| angle_deg(&f.map(|x| -x), &n))
            .fold(0.0f64, f64::max);
        assert!(raw_tilt > 0.9 * mu.atan().to_degrees(), "mu {mu}: raw tilt {raw_tilt}");
        let s = score(&cfg, &demo, &prog);
        assert_targets(&format!("mu {mu}"), &s);
        // Well inside the 2° target: the refinement on the normal-force row
        // removes what friction leaks into K (without it: ~0.5–0.9°).
        assert!(s.normal_error_deg < 0.5, "mu {mu}: {s:?}");
    }
}

#[test]
fn frictionless_normal_is_nearly_exact() {
    let mut plane = Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0]);
    plane.friction = 0.0;
    let cfg = ContactTaskConfig {
        surfaces: vec![plane],
        ..Default::default()
    };
    let (demo, prog) = run(&cfg, &AnalysisSettings::default());
    let s = score(&cfg, &demo, &prog);
    assert!(s.normal_error_deg < 0.2, "{s:?}");
}
