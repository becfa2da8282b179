//! A tool pushed into the edge between a table (2e4 N/m) and a wall
//! (1e4 N/m) gives one contact segment with two constrained directions:
//! the two surface normals (within 2°) with their stiffness (within 25 %).
//! With friction along the edge, `KᵀK` mixes the two normals (by ~3° here);
//! the projected symmetric stiffness does not.
#[path = "support/contact_cases.rs"]
mod contact_cases;
use contact_cases::*;
use segreplay::datasets::ContactTaskConfig;
use segreplay::segmentation::AnalysisSettings;

#[test]
fn edge_has_two_constrained_directions() {
    for seed in 0..3 {
        let cfg = ContactTaskConfig {
            surfaces: edge(),
            seed,
            ..Default::default()
        };
        let (demo, prog) = run(&cfg, &AnalysisSettings::default());
        let s = score(&cfg, &demo, &prog);
        assert_targets(&format!("edge seed {seed}"), &s);
        assert_eq!(s.n_constrained, [2], "seed {seed}: {s:?}");
        let c = prog.contact_segments().next().unwrap().contact.as_ref().unwrap();
        for (k, surf) in cfg.surfaces.iter().enumerate() {
            let d = c.constrained_directions[k];
            assert!(angle_deg(&d, &surf.normal) < 2.0, "seed {seed} surface {k}: {d:?}");
            let rel = c.direction_stiffness[k] / surf.stiffness - 1.0;
            assert!(rel.abs() < 0.25, "seed {seed} surface {k}: {rel}");
            // The force pushed into each surface is recorded for the executor.
            let row = &c.force_profile.directions[k];
            let mut mid: Vec<f64> = row[row.len() / 4..3 * row.len() / 4].to_vec();
            mid.sort_by(f64::total_cmp);
            assert!(
                mid[mid.len() / 2] > 1.0,
                "seed {seed} surface {k}: push {}",
                mid[mid.len() / 2]
            );
        }
        assert_eq!(c.force_profile.directions[0], c.force_profile.force);
    }
}
