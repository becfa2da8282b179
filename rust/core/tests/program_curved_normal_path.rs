//! Issue 11 (curved surfaces): on the simulated teacher wiping across a
//! cylinder's side (`curved`), the program's normal along the path — the
//! contact segment's `normal_path`, or its fixed `normal` where it has none —
//! stays within 2° of the true surface normal under the tool (the truth's
//! per-sample normals, from the exact cylinder geometry) over every contact
//! sample less 50 ms at each end; on the flat scenes no segment gets a
//! `normal_path`, so their programs are unchanged.
use segreplay::program::{Segment, TaskProgram};
use segreplay::segmentation::{segment, AnalysisSettings};
use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig, TeacherRun};

fn flat(x: &[[f64; 3]]) -> Vec<f64> {
    x.iter().flatten().copied().collect()
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The program's normal at demonstration time `t` in contact segment `s`:
/// `normal_path` interpolated linearly (renormalised), else `normal`.
fn program_normal(s: &Segment, t: f64) -> [f64; 3] {
    let c = s.contact.as_ref().unwrap();
    let Some(np) = &c.normal_path else { return c.normal };
    let k = np.t.partition_point(|&x| x <= t).clamp(1, np.t.len() - 1);
    let r = ((t - np.t[k - 1]) / (np.t[k] - np.t[k - 1])).clamp(0.0, 1.0);
    let v: [f64; 3] = std::array::from_fn(|i| np.n[k - 1][i] * (1.0 - r) + np.n[k][i] * r);
    let len = dot(&v, &v).sqrt();
    v.map(|x| x / len)
}

/// The largest angle, degrees, between the program's normal and the truth's
/// over the contact samples less `trim` s at each end of each contact.
fn worst_angle(run: &TeacherRun, prog: &TaskProgram, trim: f64) -> f64 {
    let normals = run
        .truth
        .surface_normals
        .as_ref()
        .expect("a curved scene records its normals");
    let mut worst: f64 = 0.0;
    for [t0, t1] in &run.truth.contact_intervals {
        for (i, &t) in run.t.iter().enumerate() {
            if t < t0 + trim || t > t1 - trim {
                continue;
            }
            let seg = prog
                .contact_segments()
                .find(|s| s.t_start <= t && t <= s.t_end)
                .unwrap_or_else(|| panic!("t = {t}: no contact segment"));
            let n = program_normal(seg, t);
            worst = worst.max(dot(&n, &normals[i]).clamp(-1.0, 1.0).acos().to_degrees());
        }
    }
    worst
}

#[test]
fn curved_normal_path_follows_the_true_normal() {
    for seed in [0, 1, 2] {
        let run = run_teacher(&TeacherConfig::new(Scenario::Curved, seed)).unwrap();
        let prog = segment(&run.t, &flat(&run.p), &flat(&run.f), &AnalysisSettings::default()).unwrap();
        let contacts: Vec<_> = prog.contact_segments().collect();
        assert!(
            contacts
                .iter()
                .any(|s| s.contact.as_ref().unwrap().normal_path.is_some()),
            "seed {seed}: no normal_path on a cylinder"
        );
        let worst = worst_angle(&run, &prog, 0.05);
        eprintln!("seed {seed}: {} contact segment(s), worst {worst:.3}°", contacts.len());
        // The target: 2° (measured 0.07–0.11° on seeds 0–2).
        assert!(worst <= 2.0, "seed {seed}: worst {worst}°");
    }
}

#[test]
fn a_curved_contact_does_not_fake_a_stream_delay() {
    // The teacher's streams are aligned. On a cylinder the push along the
    // segment's fixed normal is not linear in the position, and the delay
    // fit (which assumes a plane) once found −121 ms on seed 7 and corrected
    // it, moving both boundaries by it: curved contacts are left out of it.
    let run = run_teacher(&TeacherConfig::new(Scenario::Curved, 7)).unwrap();
    let prog = segment(&run.t, &flat(&run.p), &flat(&run.f), &AnalysisSettings::default()).unwrap();
    let d = prog.analysis.stream_delay;
    assert!(d.is_none_or(|d| !d.corrected), "{d:?}");
    let [t0, t1] = run.truth.contact_intervals[0];
    let seg = prog.contact_segments().next().unwrap();
    assert!(
        (seg.t_start - t0).abs() <= 0.02 && (seg.t_end - t1).abs() <= 0.02,
        "{seg:?}"
    );
}

#[test]
fn flat_scenes_get_no_normal_path() {
    for scenario in [Scenario::Wipe, Scenario::Tilted, Scenario::Wall, Scenario::Edge] {
        for seed in [0, 3] {
            let run = run_teacher(&TeacherConfig::new(scenario, seed)).unwrap();
            let prog = segment(&run.t, &flat(&run.p), &flat(&run.f), &AnalysisSettings::default()).unwrap();
            for s in prog.contact_segments() {
                let c = s.contact.as_ref().unwrap();
                assert!(
                    c.normal_path.is_none(),
                    "{} seed {seed}: {:?}",
                    scenario.name(),
                    c.normal_path
                );
            }
        }
    }
}
