//! A tool wiping a table slides into a wall, wipes along the edge and slides
//! back out: three contact segments (1, 2, 1 constrained directions), the
//! boundaries between them at the wall contact's true onset and release
//! (within 20 ms: the estimator's lag would put them ~130 ms off), and the
//! edge segment's two directions spanning both surface normals.
//!
//! Measured on seeds 0–4 (see the report): internal boundaries 1–8 ms off,
//! the edge span within 0.04° of both normals; the split of that span into
//! the two individual normals is 0.5–7° off, and the table-only normals
//! 0.4–3.7° — worse than on a plain table (≤ 0.15°), not yet understood.
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::ContactTaskConfig;
use segreplay::segmentation::AnalysisSettings;

#[test]
fn slide_into_a_wall_gives_table_edge_table() {
    for seed in 0..3 {
        let cfg = ContactTaskConfig {
            surfaces: edge(),
            slide_into_second: true,
            seed,
            ..Default::default()
        };
        let (demo, prog) = run(&cfg, &AnalysisSettings::default());
        let s = score(&cfg, &demo, &prog);
        assert_eq!(s.n_constrained, [1, 2, 1], "seed {seed}: {s:?}");
        assert!(s.boundary_error_max_s <= 0.020, "seed {seed}: {s:?}");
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
}
