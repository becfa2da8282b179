//! Joint-torque feedback hides motor friction from the person: with
//! 0.4 N·m of stick–slip friction in every motor, the guided arm still
//! makes one contact pressed at 5–15 N, and with the feedback on
//! (`B₀ = B/5`) the tool follows the hand more closely than with it off
//! (the person's spring is stretched less in free motion).

use segreplay::sim::teacher::{run_teacher, Scenario, TeacherConfig};
use segreplay::sim::MotorParams;

fn run(ratio: f64) -> (usize, f64, f64, f64) {
    let mut config = TeacherConfig::new(Scenario::Wipe, 0);
    let friction = MotorParams {
        coulomb: 0.4,
        stiction: 0.5,
        ..MotorParams::default()
    };
    config.motors = vec![friction; 2];
    config.inertia_ratio = ratio;
    let r = run_teacher(&config).unwrap();
    let approach = *r.truth.phase("approach").unwrap();
    let free: Vec<f64> = (0..r.t.len())
        .filter(|&i| r.t[i] >= approach.t_start && r.t[i] < approach.t_end)
        .map(|i| r.hand_force[i].iter().map(|f| f * f).sum::<f64>().sqrt())
        .collect();
    let rms = (free.iter().map(|f| f * f).sum::<f64>() / free.len() as f64).sqrt();
    let wipe = *r.truth.phase("wipe").unwrap();
    let forces = (0..r.t.len())
        .filter(|&i| r.t[i] >= wipe.t_start && r.t[i] < wipe.t_end)
        .map(|i| r.normal_force[i]);
    let (lo, hi) = forces.fold((f64::INFINITY, 0.0_f64), |(l, h), f| (l.min(f), h.max(f)));
    (r.truth.contact_intervals.len(), rms, lo, hi)
}

#[test]
fn torque_feedback_hides_motor_friction_from_the_hand() {
    let (contacts_on, hand_on, lo, hi) = run(0.2);
    let (contacts_off, hand_off, lo_off, hi_off) = run(1.0);
    eprintln!("hand force rms in the approach: feedback on {hand_on:.2} N, off {hand_off:.2} N");
    eprintln!("wiping push: on {lo:.2}–{hi:.2} N, off {lo_off:.2}–{hi_off:.2} N");
    assert_eq!((contacts_on, contacts_off), (1, 1));
    assert!(lo >= 5.0 && hi <= 15.0);
    assert!(hand_on < 0.8 * hand_off);
}
