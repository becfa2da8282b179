//! The person's plan, drawn from a seed: rest → approach → descend (a gentle
//! guarded push until the tool sinks onto the surface) → press (ramp up to
//! the wiping force) → wipe (back-and-forth minimum-jerk strokes under a
//! slowly varying push) → release → lift → return → rest. The seed varies
//! the pace, the hover height, the strokes (count, lengths, dwell), the
//! wobble and each pressed surface's push profile.

use super::hand::HandTarget;
use super::layout::Layout;
use super::motion::{blend, min_jerk, move_between, uniform, Sines, Wobble};
use crate::rng::Rng;
use nalgebra::Vector3;

/// How long the person takes to switch the normal direction from following
/// the path to pushing, s.
const SWITCH: f64 = 0.2;
/// How fast the person closes the gap to the surface while sinking, 1/s.
const SINK_RATE: f64 = 1.0 / 0.3;
/// How long the person takes to stop pushing once lifting, s.
const LIFT_SWITCH: f64 = 0.12;
/// The push left when the person lets go before lifting, N.
const RELEASE_PUSH: f64 = 1.0;
/// How far above the hover point (along the approach normal) the fast part
/// of the approach ends; a slower move then settles at the hover point, m.
const PRE_HOVER: f64 = 0.03;

/// One named stretch of the demonstration, `[t_start, t_end)` in s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phase {
    /// `rest`, `approach`, `descend`, `press`, `wipe`, `release`, `lift`, `return`.
    pub name: &'static str,
    /// Start, s.
    pub t_start: f64,
    /// End, s.
    pub t_end: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Stroke {
    t0: f64,
    t1: f64,
    s0: f64,
    s1: f64,
}

/// The seeded plan of one demonstration.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Plan {
    layout: Layout,
    phases: Vec<Phase>,
    hover: f64,
    /// The approach's fast move ends `PRE_HOVER` above the hover point at this time.
    settle: f64,
    lift: f64,
    touch_push: f64,
    strokes: Vec<Stroke>,
    levels: [f64; 2],
    push_wobble: [Sines; 2],
    wobble: Wobble,
}

impl Plan {
    /// The plan for `layout` and the generator `rng`.
    pub(crate) fn draw(layout: Layout, rng: &mut Rng, push_damping: f64) -> Plan {
        let pace = uniform(rng, 0.85, 1.2);
        let fast = uniform(rng, 1.0, 1.4) / pace;
        let hover = uniform(rng, 0.012, 0.02);
        let touch_push = uniform(rng, 2.5, 3.5);
        // The gap d closes at d/τ + P/D_n: it is gone after τ ln(1 + d D_n/(P τ)).
        let tau = 1.0 / SINK_RATE;
        let sink = tau * (1.0 + hover * push_damping / (touch_push * tau)).ln();
        let n_strokes = 3 + (uniform(rng, 0.0, 3.0) as usize).min(2);
        let (mut strokes, mut s, mut t) = (Vec::with_capacity(n_strokes), 0.0, 0.0);
        for k in 0..n_strokes {
            let target = if k % 2 == 0 {
                uniform(rng, 0.07, 0.13)
            } else {
                uniform(rng, -0.005, 0.015)
            };
            let duration = (0.45 + 3.0 * (target - s).abs()) / pace * uniform(rng, 0.9, 1.1);
            strokes.push(Stroke {
                t0: t,
                t1: t + duration,
                s0: s,
                s1: target,
            });
            (s, t) = (target, t + duration + uniform(rng, 0.03, 0.12));
        }
        let durations = [
            ("rest", uniform(rng, 0.3, 0.6)),
            ("approach", fast + uniform(rng, 0.45, 0.65)),
            ("descend", SWITCH + sink + uniform(rng, 0.1, 0.25)),
            ("press", uniform(rng, 0.3, 0.5)),
            ("wipe", t),
            ("release", uniform(rng, 0.25, 0.4)),
            ("lift", uniform(rng, 0.5, 0.8) / pace),
            ("return", uniform(rng, 1.0, 1.4) / pace),
            ("rest", uniform(rng, 0.4, 0.7)),
        ];
        let mut phases = Vec::with_capacity(durations.len());
        let mut t0 = 0.0;
        for (name, d) in durations {
            phases.push(Phase {
                name,
                t_start: t0,
                t_end: t0 + d,
            });
            t0 += d;
        }
        let wipe_start = phases[4].t_start;
        for st in &mut strokes {
            (st.t0, st.t1) = (st.t0 + wipe_start, st.t1 + wipe_start);
        }
        let levels = [uniform(rng, 9.0, 11.0), uniform(rng, 9.0, 11.0)];
        let mut push_wobble = [Sines::default(); 2];
        for w in &mut push_wobble {
            let amplitude = uniform(rng, 0.6, 1.8);
            *w = Sines::draw(rng, amplitude, 0.15, 1.0);
        }
        let amplitude = uniform(rng, 4e-4, 1.5e-3);
        let wobble = Wobble::draw(rng, amplitude, t0);
        let settle = phases[1].t_start + fast;
        Plan {
            layout,
            phases,
            hover,
            settle,
            lift: uniform(rng, 0.03, 0.06),
            touch_push,
            strokes,
            levels,
            push_wobble,
            wobble,
        }
    }

    /// The phases, in order.
    pub(crate) fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// The whole duration, s.
    pub(crate) fn duration(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.t_end)
    }

    /// The points the tool is taken through (for reach checks).
    pub(crate) fn waypoints(&self) -> [Vector3<f64>; 4] {
        let l = &self.layout;
        let far = self.strokes.iter().map(|s| s.s1).fold(0.0_f64, f64::max);
        let last = self.strokes.last().map_or(0.0, |s| s.s1);
        [
            l.start,
            l.along(far),
            l.start + l.approach * self.hover,
            l.along(last) + l.leave(last) * self.lift,
        ]
    }

    /// The wiping position along the stroke direction and its rate at `t`.
    fn stroke(&self, t: f64) -> (f64, f64) {
        let mut s = (0.0, 0.0);
        for st in &self.strokes {
            if t < st.t0 {
                break;
            }
            s = blend(st.s0, st.s1, t, st.t0, st.t1);
        }
        s
    }

    /// The felt force the person aims for against pressed surface `i` at `t`.
    fn profile(&self, i: usize, t: f64) -> f64 {
        self.levels[i] + self.push_wobble[i].eval(t - self.phases[3].t_start).0
    }

    /// Where the hand is and how hard it pushes at `t`.
    pub(crate) fn sample(&self, t: f64) -> HandTarget {
        let l = &self.layout;
        let p = &self.phases;
        let k = p.iter().position(|ph| t < ph.t_end).unwrap_or(p.len() - 1);
        let (t0, t1) = (p[k].t_start, p[k].t_end);
        let hover = l.start + l.approach * self.hover;
        let (s_end, _) = self.stroke(p[5].t_start);
        let wiped = l.along(s_end);
        let lifted = wiped + l.leave(s_end) * self.lift;
        let mut target = HandTarget::at(l.rest);
        let mut push = 0.0;
        match k {
            0 => {}
            1 => {
                let pre = hover + l.approach * PRE_HOVER;
                (target.position, target.velocity) = if t < self.settle {
                    move_between(&l.rest, &pre, t, t0, self.settle)
                } else {
                    move_between(&pre, &hover, t, self.settle, t1)
                };
            }
            2 => {
                let (w, _) = min_jerk(t, t0, t0 + SWITCH);
                (target.position, target.velocity) = move_between(&hover, &l.start, t, t0, t0 + SWITCH);
                target.weight = w;
                target.sink_rate = SINK_RATE;
                push = -1.0; // the touch push, scaled by w below
            }
            3..=5 => {
                let (s, ds) = self.stroke(t);
                target.position = l.along(s);
                target.velocity = l.tangent(s) * ds;
                target.weight = 1.0;
            }
            6 => {
                (target.position, target.velocity) = move_between(&wiped, &lifted, t, t0, t1);
                target.weight = 1.0 - min_jerk(t, t0, t0 + LIFT_SWITCH).0;
            }
            7 => (target.position, target.velocity) = move_between(&lifted, &l.rest, t, t0, t1),
            _ => {}
        }
        for i in 0..l.count {
            target.push[i] = match k {
                2 => -push * self.touch_push * target.weight,
                3 => blend(self.touch_push, self.profile(i, t), t, t0, t1).0,
                4 => self.profile(i, t),
                5 => blend(self.profile(i, t), RELEASE_PUSH, t, t0, t1).0,
                6 => RELEASE_PUSH,
                _ => 0.0,
            };
        }
        let (dx, dv) = self.wobble.eval(t);
        target.position += dx;
        target.velocity += dv;
        target
    }
}
