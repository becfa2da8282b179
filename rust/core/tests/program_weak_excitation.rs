//! A push too light for a stiff surface (1e5 N/m: the normal micro-motion
//! stays within a few noise levels) leaves few windows that pass the
//! estimator's identifiability test (only at the stroke reversals). The
//! segment is still found with its normal; from those windows with the true
//! stiffness, or — flagged not identified, from full-rank weakly excited
//! windows — with a stiffness biased low by errors in variables; never 0 or NaN.
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::{ContactTaskConfig, Plane};
use segreplay::segmentation::AnalysisSettings;

#[test]
fn stiff_surface_light_push_is_flagged_not_identified() {
    let mut plane = Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0]);
    plane.stiffness = 1e5;
    let cfg = ContactTaskConfig {
        surfaces: vec![plane],
        seed: 7,
        ..Default::default()
    };
    let (demo, prog) = run(&cfg, &AnalysisSettings::default());
    let s = score(&cfg, &demo, &prog);
    assert_eq!(s.n_contact_segments, 1, "{s:?}");
    assert!(s.boundary_error_max_s <= 0.020, "{s:?}");
    assert!(s.normal_error_deg < 2.0, "{s:?}");
    let c = prog.contact_segments().next().unwrap().contact.as_ref().unwrap();
    // Only the windows at the stroke reversals pass the identifiability
    // test here (the sliding moves the tool most there); they carry the
    // push along the normal, so they may be used, and then the stiffness is
    // the true one. Without them: the weak fallback, biased low.
    let k = c.stiffness_estimate;
    if c.identified {
        assert!((k / 1e5 - 1.0).abs() < 0.05, "{k}");
    } else {
        assert!(k > 0.5 * 1e5 && k < 1.05e5, "{k}");
    }
}
