//! Shared by the `program_*` tests: run the segmentation on an analytic
//! contact demonstration and score it against the truth. Include with
//! `#[path = "support/contact_cases.rs"] mod contact_cases;`.
#![allow(dead_code)]

use segreplay::datasets::{contact_task, ContactTask, ContactTaskConfig, Plane};
use segreplay::program::{SegmentKind, TaskProgram};
use segreplay::segmentation::{segment, AnalysisSettings};

/// Scores of one segmentation against the truth.
#[derive(Debug)]
pub struct Scores {
    pub n_contact_segments: usize,
    pub n_true: usize,
    pub boundary_error_max_s: f64,
    pub normal_error_deg: f64,
    pub stiffness_error_rel: f64,
    pub n_constrained: Vec<usize>,
}

pub fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn angle_deg(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    dot(a, b).clamp(-1.0, 1.0).acos().to_degrees()
}

pub fn tilted(deg: f64) -> Plane {
    let r = deg.to_radians();
    Plane::new([0.45, 0.0, 0.12], [-r.sin(), 0.0, r.cos()])
}

pub fn wall() -> Plane {
    Plane::new([0.6, 0.0, 0.3], [-1.0, 0.0, 0.0])
}

pub fn edge() -> Vec<Plane> {
    let mut w = wall();
    w.point = [0.6, 0.0, 0.12];
    w.stiffness = 1e4;
    vec![Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0]), w]
}

pub fn run(cfg: &ContactTaskConfig, seg: &AnalysisSettings) -> (ContactTask, TaskProgram) {
    let demo = contact_task(cfg);
    let p: Vec<f64> = demo.p.iter().flatten().copied().collect();
    let f: Vec<f64> = demo.f.iter().flatten().copied().collect();
    let prog = segment(&demo.t, &p, &f, seg).expect("segmentation");
    (demo, prog)
}

/// Scores against the first surface: boundaries of contact segment groups
/// (consecutive contact segments form one contact) against the truth, the
/// normal against the first surface's normal, `stiffness_estimate` against
/// its stiffness.
pub fn score(cfg: &ContactTaskConfig, demo: &ContactTask, prog: &TaskProgram) -> Scores {
    let truth_n = cfg.surfaces[0].normal;
    let k_true = cfg.surfaces[0].stiffness;
    let mut groups: Vec<(f64, f64)> = Vec::new();
    let mut prev_contact = false;
    for s in &prog.segments {
        let c = s.kind == SegmentKind::Contact;
        if c && prev_contact {
            groups.last_mut().unwrap().1 = s.t_end;
        } else if c {
            groups.push((s.t_start, s.t_end));
        }
        prev_contact = c;
    }
    let mut bmax: f64 = 0.0;
    for (g, tr) in groups.iter().zip(&demo.contact_intervals) {
        bmax = bmax.max((g.0 - tr[0]).abs()).max((g.1 - tr[1]).abs());
    }
    if groups.len() != demo.contact_intervals.len() {
        bmax = f64::INFINITY;
    }
    let (mut nerr, mut kerr): (f64, f64) = (0.0, 0.0);
    let mut counts = Vec::new();
    for s in prog.contact_segments() {
        let c = s.contact.as_ref().unwrap();
        counts.push(c.constrained_directions.len());
        // The direction closest to the first surface's normal.
        let (best, k_est) = c
            .constrained_directions
            .iter()
            .zip(&c.direction_stiffness)
            .max_by(|a, b| dot(a.0, &truth_n).total_cmp(&dot(b.0, &truth_n)))
            .unwrap();
        nerr = nerr.max(angle_deg(best, &truth_n));
        kerr = kerr.max((k_est / k_true - 1.0).abs());
    }
    Scores {
        n_contact_segments: prog.contact_segments().count(),
        n_true: demo.contact_intervals.len(),
        boundary_error_max_s: bmax,
        normal_error_deg: nerr,
        stiffness_error_rel: kerr,
        n_constrained: counts,
    }
}

/// The named synthetic cases.
pub fn cases() -> Vec<(&'static str, ContactTaskConfig)> {
    vec![
        ("table", ContactTaskConfig::default()),
        (
            "tilted",
            ContactTaskConfig {
                surfaces: vec![tilted(10.0)],
                ..Default::default()
            },
        ),
        (
            "wall",
            ContactTaskConfig {
                surfaces: vec![wall()],
                ..Default::default()
            },
        ),
        (
            "edge",
            ContactTaskConfig {
                surfaces: edge(),
                ..Default::default()
            },
        ),
        (
            "100Hz",
            ContactTaskConfig {
                rate: 100.0,
                ..Default::default()
            },
        ),
        (
            "bias",
            ContactTaskConfig {
                force_bias: [0.4, -0.3, 0.5],
                ..Default::default()
            },
        ),
        (
            "two",
            ContactTaskConfig {
                contacts: 2,
                ..Default::default()
            },
        ),
        (
            "planar",
            ContactTaskConfig {
                lateral_amplitude: Some(0.0),
                ..Default::default()
            },
        ),
        (
            "slide",
            ContactTaskConfig {
                surfaces: edge(),
                slide_into_second: true,
                ..Default::default()
            },
        ),
    ]
}

/// Asserts the targets: one contact segment per true contact,
/// boundaries within 20 ms, normal within 2°, stiffness within 25 %.
pub fn assert_targets(name: &str, s: &Scores) {
    assert_eq!(s.n_contact_segments, s.n_true, "{name}: {s:?}");
    assert!(s.boundary_error_max_s <= 0.020, "{name}: {s:?}");
    assert!(s.normal_error_deg <= 2.0, "{name}: {s:?}");
    assert!(s.stiffness_error_rel <= 0.25, "{name}: {s:?}");
}
