//! Issue test 5: with 1 N·m of stick–slip motor friction (Karnopp:
//! Coulomb 1 N·m, breakaway 1 N·m, on both joints), the normal-force
//! tracking error during a 2 s ramp of the set-point from 5 to 15 N is, with
//! negative joint-torque feedback `B₀ = B/5`, at most a third of the error
//! without it. Judged on the plant's true contact force.
//!
//! Why a factor is expected (Albu-Schäffer & Hirzinger 2001): with
//! `τ_m = (B/B₀) u + (1 − B/B₀) τ_j` the motor equation becomes
//! `B₀ θ̈ + τ_j = u − (B₀/B) τ_f`, so the friction torque that reaches the
//! joint shrinks by `B₀/B = 1/5`; in particular a stuck rotor (net drive
//! `(B/B₀)(u − τ_j)` within the breakaway torque) leaves a joint-torque error
//! of at most `τ_s B₀/B` instead of `τ_s`. The tip force error is that
//! torque error through `J⁻ᵀ`, the same map with and without feedback.
//!
//! The tracking error is therefore measured as that bound is stated: the
//! peak |F_n − F_set| over the ramp (L∞). The mean is printed too; it
//! shrinks less (measured ≈ 1.75×), because the two runs are in different
//! friction regimes: during the ramp the rotors must creep at about
//! 1e-3 rad/s (the joint springs wind up by `Δτ/K_j`), and with the light
//! apparent rotor `B₀` they slide continuously, so the reduced Coulomb
//! torque `τ_c B₀/B` acts all the time (error ≈ its peak), whereas without
//! feedback they stick and slip, and the sawtooth's mean is ≈ 1/3 of its peak.
//!
//! The segment is the guarded press of `rollout_force_setpoint.rs` (same
//! gains), holding 5 N for 0.5 s after the touch, then ramping to 15 N.

#[path = "support/rollout_setup.rs"]
mod rollout_setup;

use rollout_setup::{normal_force, press};
use segreplay::sim::MotorParams;

const HOLD: f64 = 0.5;
const RAMP: f64 = 2.0;

fn set_force(t: f64) -> f64 {
    5.0 + 10.0 * ((t - HOLD) / RAMP).clamp(0.0, 1.0)
}

/// Mean and worst |F_n − F_set| over the ramp, N.
fn ramp_error(coulomb: f64, ratio: f64) -> (f64, f64) {
    let motor = MotorParams {
        coulomb,
        stiction: coulomb,
        ..MotorParams::default()
    };
    let p = press(0.9 + HOLD + RAMP + 0.1, motor, ratio, set_force);
    let tr = &p.trace;
    let t_touch = tr.t[tr
        .mode
        .iter()
        .position(|&m| m == rollout_setup::PRESS)
        .expect("touches")];
    let (mut sum, mut worst, mut count) = (0.0, 0.0f64, 0);
    for i in 0..tr.len() {
        let s = tr.t[i] - t_touch;
        if (HOLD..=HOLD + RAMP).contains(&s) {
            let e = (normal_force(tr, i) - set_force(s)).abs();
            sum += e;
            worst = worst.max(e);
            count += 1;
        }
    }
    assert!(count >= 1900, "the ramp ran ({count} samples)");
    (sum / count as f64, worst)
}

#[test]
fn torque_feedback_cuts_the_peak_friction_force_error_threefold() {
    let (off, off_worst) = ramp_error(1.0, 1.0);
    let (on, on_worst) = ramp_error(1.0, 5.0);
    let (ideal_off, _) = ramp_error(0.0, 1.0);
    let (ideal_on, _) = ramp_error(0.0, 5.0);
    println!("normal-force error over the 5 → 15 N ramp (mean / worst):");
    println!("  no friction:  feedback off {ideal_off:.4} N, on {ideal_on:.4} N");
    println!("  1 N·m:        feedback off {off:.4} / {off_worst:.3} N, on (B₀ = B/5) {on:.4} / {on_worst:.3} N");
    println!("  ratio off/on: peak {:.2}, mean {:.2}", off_worst / on_worst, off / on);
    assert!(off_worst > 1.0, "friction must matter without feedback ({off_worst} N)");
    assert!(
        on_worst <= off_worst / 3.0,
        "peak error with feedback {on_worst} N, without {off_worst} N"
    );
    assert!(on < off, "the mean error must shrink too");
}
