//! An analytic contact demonstration with known ground truth: a tool tip
//! guided like a person wiping a surface (rest, approach, press with a
//! varying force, wipe strokes back and forth, lift, return), against
//! compliant planes with Coulomb friction.
//!
//! Contact law of each plane (point `o`, outward unit normal `n`): penetration
//! `δ = (o − x)·n`; when `δ > 0` the tool pushes with `F = max(0, k δ + d δ̇)`
//! and drags the surface along its sliding velocity `v_t` with
//! `μ F v_t / √(|v_t|² + v_s²)` (Coulomb with a smooth stick transition).
//! The force on the environment is `f = −F n + μ F v̂_t`. Pressing is
//! kinematic: along the approach direction the tip sits at `−F(t)/k_eff`, so
//! the demonstrated force profile `F(t)` becomes micro-motion into the
//! surface (what makes the stiffness identifiable). Independent of the
//! estimation and segmentation code; velocities by central differences of
//! the analytic path.

use super::task_config::ContactTaskConfig;
use super::wipe_path::{Phase, Plan, Slide};
use crate::rng::Rng;
use std::f64::consts::PI;

/// The recording and its ground truth.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactTask {
    /// Time, s.
    pub t: Vec<f64>,
    /// Measured tip position, m.
    pub p: Vec<[f64; 3]>,
    /// Measured force on the environment, N.
    pub f: Vec<[f64; 3]>,
    /// True position, m.
    pub p_true: Vec<[f64; 3]>,
    /// True force, N (no noise, no bias).
    pub f_true: Vec<[f64; 3]>,
    /// Largest penetration over the surfaces, m (≤ 0 in free space).
    pub penetration: Vec<f64>,
    /// First and last sample with penetration > 0, per contact (inclusive).
    pub contact_samples: Vec<(usize, usize)>,
    /// The same as times, s.
    pub contact_intervals: Vec<[f64; 2]>,
    /// Intervals (s, inclusive) in which two surfaces are penetrated at once.
    pub edge_intervals: Vec<[f64; 2]>,
}

pub(super) fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = dot(&v, &v).sqrt();
    v.map(|x| x / n)
}
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
/// [`contact_task`] after [`ContactTaskConfig::validate`]: an error instead
/// of a meaningless or unallocatable recording.
///
/// # Errors
/// [`CoreError::Data`](crate::CoreError::Data) naming the first setting out of range.
pub fn try_contact_task(cfg: &ContactTaskConfig) -> crate::Result<ContactTask> {
    cfg.validate()?;
    Ok(contact_task(cfg))
}

/// Generates the demonstration (see the module docs). Deterministic for `cfg.seed`.
///
/// # Panics
/// Where [`ContactTaskConfig::validate`] fails (a recording too long to
/// allocate); use [`try_contact_task`] for settings from users.
pub fn contact_task(cfg: &ContactTaskConfig) -> ContactTask {
    let s = &cfg.surfaces;
    let n0 = s[0].normal;
    // Contact frame: origin o on all surfaces, approach direction d, stroke w, lateral l.
    let (o, d, w, l) = if s.len() >= 2 {
        let (n1, n2) = (s[0].normal, s[1].normal);
        let c = dot(&n1, &n2);
        let r1 = 0.0;
        let r2 = dot(&n2, &std::array::from_fn(|a| s[1].point[a] - s[0].point[a]));
        let det = 1.0 - c * c;
        let (al, be) = ((r1 - c * r2) / det, (r2 - c * r1) / det);
        let o: [f64; 3] = std::array::from_fn(|a| s[0].point[a] + al * n1[a] + be * n2[a]);
        if cfg.slide_into_second {
            // Press on the first surface; lateral = into the second one.
            let l = unit(std::array::from_fn(|a| -(n2[a] - c * n1[a])));
            (o, n1, unit(cross(&l, &n1)), l)
        } else {
            let d = unit(std::array::from_fn(|a| n1[a] + n2[a]));
            let w = unit(cross(&n1, &n2));
            (o, d, w, unit(cross(&d, &w)))
        }
    } else {
        let e = if n0[0].abs() <= n0[2].abs() {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 0.0, 1.0]
        };
        let w = unit(std::array::from_fn(|a| e[a] - dot(&e, &n0) * n0[a]));
        (s[0].point, n0, w, unit(cross(&n0, &w)))
    };
    let slide = cfg.slide_into_second && s.len() >= 2;
    let pressed = if slide { &s[..1] } else { &s[..] };
    let k_eff: f64 = pressed.iter().map(|p| p.stiffness * dot(&d, &p.normal).powi(2)).sum();
    let mut rng = Rng::new(cfg.seed);
    let [lo, hi] = cfg.force_range;
    let span = hi - lo;
    let f_start = lo + 0.1 * span;
    let start = [-0.04, cfg.approach_height];
    let mut plan = Plan {
        start,
        phases: Vec::new(),
        end: 0.0,
        k_eff,
        f_start,
        amp: [0.5 * (lo + hi) - f_start, 0.3 * span, 0.1 * span],
        freq: [0.6 + 0.2 * rng.uniform(), 2.0 + 0.6 * rng.uniform(), 0.0],
        phase: std::array::from_fn(|_| 2.0 * PI * rng.uniform()),
        stroke_length: cfg.stroke_length,
        stroke_time: cfg.stroke_time,
        strokes: cfg.strokes as f64,
        slide: slide.then(|| Slide {
            gap: 0.03,
            force: f_start,
            stiffness: s[1].stiffness,
        }),
    };
    let (h_top, h_press) = (cfg.approach_height, -f_start / k_eff);
    let mut t0 = 0.5;
    let mut from = start;
    for j in 0..cfg.contacts {
        let u0 = 0.15 * j as f64;
        plan.phases.push(Phase::Move {
            t0,
            dur: 1.2,
            from,
            to: [u0, h_press],
        });
        t0 += 1.2;
        let dur = 0.6 + cfg.strokes as f64 * cfg.stroke_time;
        plan.phases.push(Phase::Wipe { t0, dur, u0 });
        t0 += dur;
        let u_end = u0 + if cfg.strokes % 2 == 1 { cfg.stroke_length } else { 0.0 };
        plan.phases.push(Phase::Move {
            t0,
            dur: 0.8,
            from: [u_end, h_press],
            to: [u_end + 0.03, h_top],
        });
        t0 += 0.8;
        from = [u_end + 0.03, h_top];
    }
    plan.phases.push(Phase::Move {
        t0,
        dur: 1.2,
        from,
        to: start,
    });
    plan.end = t0 + 1.2 + 0.5;

    let amp = cfg.lateral_amplitude.unwrap_or(if s.len() >= 2 { 1e-4 } else { 2e-3 });
    let (fl1, fl2) = (1.1 + 0.4 * rng.uniform(), 0.35 + 0.1 * rng.uniform());
    let pos = |t: f64| -> [f64; 3] {
        let [u, h, side] = plan.at(t);
        let lat = amp * ((2.0 * PI * fl1 * t + plan.phase[2]).sin() + 0.5 * (2.0 * PI * fl2 * t + plan.phase[3]).sin());
        std::array::from_fn(|a| o[a] + u * w[a] + h * d[a] + (side + lat) * l[a])
    };
    let n = (plan.end * cfg.rate).round() as usize + 1;
    let mut out = ContactTask {
        t: Vec::with_capacity(n),
        p: Vec::with_capacity(n),
        f: Vec::with_capacity(n),
        p_true: Vec::with_capacity(n),
        f_true: Vec::with_capacity(n),
        penetration: Vec::with_capacity(n),
        contact_samples: Vec::new(),
        contact_intervals: Vec::new(),
        edge_intervals: Vec::new(),
    };
    let mut in_both = Vec::with_capacity(n);
    let eps = 1e-7;
    for i in 0..n {
        let t = i as f64 / cfg.rate;
        let x = pos(t);
        let (xp, xm) = (pos(t + eps), pos(t - eps));
        let v: [f64; 3] = std::array::from_fn(|a| (xp[a] - xm[a]) / (2.0 * eps));
        let mut f = [0.0; 3];
        let mut pen = f64::NEG_INFINITY;
        let mut touching = 0;
        for pl in s {
            let delta = dot(&std::array::from_fn(|a| pl.point[a] - x[a]), &pl.normal);
            pen = pen.max(delta);
            if delta <= 0.0 {
                continue;
            }
            touching += 1;
            let vn = dot(&v, &pl.normal);
            let force = (pl.stiffness * delta - pl.damping * vn).max(0.0);
            let vt: [f64; 3] = std::array::from_fn(|a| v[a] - vn * pl.normal[a]);
            let speed = (dot(&vt, &vt) + cfg.stick_velocity.powi(2)).sqrt();
            for a in 0..3 {
                f[a] += -force * pl.normal[a] + pl.friction * force * vt[a] / speed;
            }
        }
        out.t.push(t);
        out.p_true.push(x);
        out.f_true.push(f);
        out.penetration.push(pen);
        in_both.push(touching >= 2);
        out.p.push(x.map(|xa| xa + cfg.position_noise * rng.normal()));
        out.f.push(std::array::from_fn(|a| {
            f[a] + cfg.force_bias[a] + cfg.force_noise * rng.normal()
        }));
    }
    let runs = |mask: &dyn Fn(usize) -> bool| -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let mut start_i = None;
        for i in 0..=n {
            match (start_i, i < n && mask(i)) {
                (None, true) => start_i = Some(i),
                (Some(a), false) => {
                    out.push((a, i - 1));
                    start_i = None;
                }
                _ => {}
            }
        }
        out
    };
    out.contact_samples = runs(&|i| out.penetration[i] > 0.0);
    out.contact_intervals = out.contact_samples.iter().map(|&(a, b)| [out.t[a], out.t[b]]).collect();
    out.edge_intervals = runs(&|i| in_both[i])
        .iter()
        .map(|&(a, b)| [out.t[a], out.t[b]])
        .collect();
    out
}
