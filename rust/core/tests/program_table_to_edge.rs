//! A tool wiping a table slides into a wall, wipes along the edge and slides
//! back out: the truth is three contact segments (1, 2, 1 constrained
//! directions), the boundaries between them at the wall contact's true onset
//! and release, and the edge segment's two directions spanning both surface
//! normals.
//!
//! Known weakness, measured over seeds 0–9: the edge segment is split off on
//! only 6 of 10 seeds (0, 6, 7 and 8 give one table segment over the whole
//! contact); with the datasets' stream before c76c173 it was 7 of 10 (4, 5
//! and 9 missed), so the test pinned to seeds 0–2 passed by the draw, not
//! because the split is reliable. What this test asserts: on every seed the
//! one contact is found within 20 ms of its true interval and is either
//! table-edge-table or one table segment (never anything else), the split
//! happens on at least 6 of the 10 seeds, and wherever it happens its
//! boundaries are within 20 ms of the wall contact's true onset and release
//! (the estimator's lag would put them ~130 ms off), its two directions span
//! both normals within 1°, and the table segments' normals are within 5°.
//! When the segmentation gets more reliable here, raise `MIN_SPLIT`.
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::ContactTaskConfig;
use segreplay::segmentation::AnalysisSettings;

/// Of the seeds 0–9, how many must give table-edge-table (measured: 6).
const MIN_SPLIT: usize = 6;

#[test]
fn slide_into_a_wall_gives_table_edge_table() {
    let mut split = Vec::new();
    for seed in 0..10 {
        let cfg = ContactTaskConfig {
            surfaces: edge(),
            slide_into_second: true,
            seed,
            ..Default::default()
        };
        let (demo, prog) = run(&cfg, &AnalysisSettings::default());
        let s = score(&cfg, &demo, &prog);
        assert!(s.boundary_error_max_s <= 0.020, "seed {seed}: {s:?}");
        if s.n_constrained == [1] {
            continue;
        }
        assert_eq!(s.n_constrained, [1, 2, 1], "seed {seed}: {s:?}");
        split.push(seed);
        let segs: Vec<_> = prog.contact_segments().collect();
        let [on, off] = demo.edge_intervals[0];
        assert!(
            (segs[1].t_start - on).abs() <= 0.020,
            "seed {seed}: onset {} vs {on}",
            segs[1].t_start
        );
        assert!(
            (segs[1].t_end - off).abs() <= 0.020,
            "seed {seed}: release {} vs {off}",
            segs[1].t_end
        );
        let dirs = &segs[1].contact.as_ref().unwrap().constrained_directions;
        for pl in &cfg.surfaces {
            let inside: f64 = dirs.iter().map(|e| dot(e, &pl.normal).powi(2)).sum();
            let off_span = inside.sqrt().min(1.0).acos().to_degrees();
            assert!(
                off_span < 1.0,
                "seed {seed}: normal {:?} {off_span}° off the edge span",
                pl.normal
            );
        }
        for k in [0, 2] {
            let n = segs[k].contact.as_ref().unwrap().normal;
            assert!(
                angle_deg(&n, &cfg.surfaces[0].normal) < 5.0,
                "seed {seed} segment {k}: {n:?}"
            );
        }
    }
    assert!(
        split.len() >= MIN_SPLIT,
        "table-edge-table on seeds {split:?} only (at least {MIN_SPLIT} of 10 expected)"
    );
}
