//! The person pushes 5–15 N into the table while wiping (the true normal
//! force, seeds 0–9), and friction (μ = 0.3) tilts the contact force by up
//! to atan μ ≈ 16.7° from the normal while the tool slides, never more.

use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};

#[test]
fn wiping_pushes_between_5_and_15_newtons_with_friction_tilt() {
    for seed in 0..10 {
        let run = run_teacher(&TeacherConfig::new(Scenario::Wipe, seed)).unwrap();
        let wipe = *run.truth.phase("wipe").unwrap();
        let (mut lo, mut hi, mut tilt) = (f64::INFINITY, 0.0_f64, 0.0_f64);
        for (i, &t) in run.t.iter().enumerate() {
            if t < wipe.t_start || t >= wipe.t_end {
                continue;
            }
            let f = run.force_true[i]; // on the table: pressing down is f_z < 0
            let (normal, tangential) = (-f[2], f[0].hypot(f[1]));
            assert!((normal - run.normal_force[i]).abs() < 1e-9);
            (lo, hi) = (lo.min(normal), hi.max(normal));
            tilt = tilt.max(tangential.atan2(normal).to_degrees());
        }
        eprintln!("seed {seed}: normal force {lo:.2}–{hi:.2} N while wiping, tilt up to {tilt:.2}°");
        assert!(lo >= 5.0 && hi <= 15.0, "seed {seed}: {lo}–{hi} N");
        assert!(
            tilt > 16.0 && tilt <= 0.3_f64.atan().to_degrees() + 1e-6,
            "seed {seed}: {tilt}°"
        );
    }
}
