//! Issue test 4: force control against the default table (2e4 N/m,
//! 50 N·s/m, μ = 0.3) in the closed loop (controller × rapier plant,
//! flexible joints, ideal sensors), judged on the plant's TRUE contact force.
//!
//! The task is one contact segment of a program ([`GuardedPress`]): approach
//! at 0.1 m/s under position control, switch on the measured force
//! (hysteresis 1 N on / 0.3 N off) to force control along the normal with a
//! 10 N set-point.
//!
//! Gains, from the physics rather than the test:
//! - approach: 1000 N/m, critically damped for the tip's apparent mass
//!   (rotors included) — stiff enough to track a 0.1 m/s ramp to < 1 mm;
//! - press, along the normal: no stiffness (force control: `F = F_ff − d_n ẋ_n`,
//!   so the static force is the set-point whatever the penetration); `d_n`
//!   damps the contact mode, the apparent mass `m_n` on the table's spring,
//!   to ζ = 0.7 together with the table's own damping:
//!   `d_n = 2·0.7·√(K m_n) − D`. An impact at 0.1 m/s into an undamped
//!   contact (ζ ≈ 0.1) would bounce; at ζ = 0.7 the first overshoot is 5 %.
//! - press, along the surface: 1000 N/m holding the touch point (critically
//!   damped), so friction is not exercised.
//!
//! Checks: (a) the true normal force converges to 10 ± 0.5 N (every sample
//! of the last 0.5 s of a 1.5 s press); (b) no bounce: from 100 ms after the
//! first touch (first sample with penetration > 0) the true normal force
//! never stays below 0.5 N for 5 ms or more.

#[path = "support/rollout_setup.rs"]
mod rollout_setup;

use rollout_setup::{normal_force, press, PRESS};
use segreplay::sim::MotorParams;

#[test]
fn press_converges_to_ten_newtons_without_bouncing() {
    let p = press(2.5, MotorParams::default(), 1.0, |_| 10.0);
    let tr = &p.trace;
    let touch = p.first_touch;
    let switched = tr
        .mode
        .iter()
        .position(|&m| m == PRESS)
        .expect("switches to force control");
    println!(
        "first touch at {:.3} s, force control from {:.3} s (d_n = {:.0} N·s/m)",
        tr.t[touch], tr.t[switched], p.d_n
    );
    // (b) no bounce after 100 ms.
    let (mut run_below, mut longest) = (0usize, 0usize);
    let mut peak: f64 = 0.0;
    for i in touch..tr.len() {
        let f = normal_force(tr, i);
        peak = peak.max(f);
        if i < touch + 100 {
            continue;
        }
        run_below = if f < 0.5 { run_below + 1 } else { 0 };
        longest = longest.max(run_below);
    }
    println!("peak normal force {peak:.2} N; longest stretch below 0.5 N after 100 ms: {longest} ms");
    assert!(longest < 5, "the contact was lost for {longest} ms");
    // (a) convergence: every sample of the last 0.5 s within 10 ± 0.5 N.
    assert!(tr.t[tr.len() - 1] - tr.t[switched] >= 1.4, "pressed for at least 1.4 s");
    let last = tr.len() - 500..tr.len();
    let forces: Vec<f64> = last.clone().map(|i| normal_force(tr, i)).collect();
    let worst = forces.iter().map(|f| (f - 10.0).abs()).fold(0.0, f64::max);
    let mean = forces.iter().sum::<f64>() / forces.len() as f64;
    let penetration = tr.penetration[tr.len() - 1];
    println!(
        "last 0.5 s: mean {mean:.4} N, worst error {worst:.4} N; penetration {:.4} mm (F/K = {:.4} mm)",
        1e3 * penetration,
        1e3 * mean / 2e4
    );
    assert!(worst <= 0.5, "normal force off by {worst} N");
}
