//! The teacher is deterministic: one seed gives the same demonstration bit
//! for bit, run after run; another seed gives another demonstration.

use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};

#[test]
fn same_seed_same_bits_other_seed_other_demo() {
    for scenario in [Scenario::Wipe, Scenario::Edge] {
        let a = run_teacher(&TeacherConfig::new(scenario, 3)).unwrap();
        let b = run_teacher(&TeacherConfig::new(scenario, 3)).unwrap();
        let bits = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<u64>>();
        assert_eq!(bits(&a.p), bits(&b.p));
        assert_eq!(bits(&a.f), bits(&b.f));
        assert!(a.q.iter().zip(&b.q).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert!(a.tau.iter().zip(&b.tau).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(a, b);
        let c = run_teacher(&TeacherConfig::new(scenario, 4)).unwrap();
        assert_ne!(a.truth.contact_intervals, c.truth.contact_intervals);
        assert_ne!(a.truth.phases, c.truth.phases);
    }
}
