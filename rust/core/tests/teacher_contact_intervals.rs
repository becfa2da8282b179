//! The teacher's contact truth is the force trace's: for seeds 0–9 of the
//! default scene there is exactly one contact, it begins while the person
//! sinks the tool onto the table and ends while lifting, and its edges are
//! where the true contact force becomes non-zero (the first sample with
//! penetration is the first with force; the last with force is at most a
//! few ms before the last with penetration, where the damper's pull is
//! clipped).

use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};

#[test]
fn one_contact_per_seed_with_edges_where_the_true_force_is_nonzero() {
    for seed in 0..10 {
        let run = run_teacher(&TeacherConfig::new(Scenario::Wipe, seed)).unwrap();
        let truth = &run.truth;
        assert_eq!(
            truth.contact_intervals.len(),
            1,
            "seed {seed}: {:?}",
            truth.contact_intervals
        );
        let [t0, t1] = truth.contact_intervals[0];
        let (descend, lift) = (truth.phase("descend").unwrap(), truth.phase("lift").unwrap());
        assert!(t0 > descend.t_start && t0 < descend.t_end, "seed {seed}: touch at {t0}");
        assert!(t1 > lift.t_start && t1 < lift.t_end, "seed {seed}: lift-off at {t1}");
        // Independent of the truth: the samples with a non-zero true force.
        let on: Vec<usize> = (0..run.t.len())
            .filter(|&i| run.force_true[i].iter().any(|f| *f != 0.0))
            .collect();
        let (first, last) = (on[0], on[on.len() - 1]);
        assert_eq!(
            on.len(),
            last - first + 1,
            "seed {seed}: the force vanished inside the contact"
        );
        assert_eq!(run.t[first], t0, "seed {seed}");
        let lag = (t1 - run.t[last]) / truth.dt;
        assert!(
            (0.0..=5.5).contains(&lag),
            "seed {seed}: force ends {lag} samples before penetration"
        );
        assert_eq!(truth.surfaces[0].contact_intervals, truth.contact_intervals);
        eprintln!("seed {seed}: contact [{t0:.3}, {t1:.3}] s, force ends {lag:.0} ms before");
    }
}
