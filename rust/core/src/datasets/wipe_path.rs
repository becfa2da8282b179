//! The tool's path in task coordinates: minimum-jerk moves and wiping
//! strokes, with the pressing force turned into depth (`h = −F/k_eff`).

use std::f64::consts::PI;

pub(super) fn min_jerk(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
}
pub(super) fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// One phase of the path in task coordinates `(u along the stroke, h above the contact)`.
pub(super) enum Phase {
    Move {
        t0: f64,
        dur: f64,
        from: [f64; 2],
        to: [f64; 2],
    },
    Wipe {
        t0: f64,
        dur: f64,
        u0: f64,
    },
}

pub(super) struct Plan {
    pub start: [f64; 2],
    pub phases: Vec<Phase>,
    pub end: f64,
    pub k_eff: f64,
    pub f_start: f64,
    pub amp: [f64; 3],
    pub freq: [f64; 3],
    pub phase: [f64; 4],
    pub stroke_length: f64,
    pub stroke_time: f64,
    pub strokes: f64,
    /// Sliding into a second surface mid-wipe (see [`Slide`]).
    pub slide: Option<Slide>,
}

/// The tool starts `gap` (m) short of a second surface along the lateral
/// axis, slides into it after one stroke, presses into the edge with
/// `force` (N, varying ±35 % at 0.9 and 2.9 Hz, stiffness `stiffness` N/m) and slides back out one
/// stroke before the end of the wipe.
pub(super) struct Slide {
    pub gap: f64,
    pub force: f64,
    pub stiffness: f64,
}

impl Plan {
    pub fn force(&self, tau: f64, dur: f64) -> f64 {
        let ramp = smoothstep(tau / 0.5) * smoothstep((dur - tau) / 0.5);
        let wave = self.amp[1] * (2.0 * PI * self.freq[0] * tau + self.phase[0]).sin()
            + self.amp[2] * (2.0 * PI * self.freq[1] * tau + self.phase[1]).sin();
        self.f_start + ramp * (self.amp[0] + wave)
    }

    /// Lateral offset (toward the second surface) during a wipe, `tau` s in.
    fn lateral(&self, tau: f64, dur: f64) -> f64 {
        let Some(sl) = &self.slide else { return 0.0 };
        let t_in = 0.3 + self.stroke_time;
        let t_out = dur - 0.3 - self.stroke_time - 0.5;
        let ramp = min_jerk((tau - t_in) / 0.5) - min_jerk((tau - t_out) / 0.5);
        let wave =
            0.2 * (2.0 * PI * 0.9 * tau + self.phase[1]).sin() + 0.15 * (2.0 * PI * 2.9 * tau + self.phase[2]).sin();
        let press = sl.force * (1.0 + wave) / sl.stiffness;
        -sl.gap + ramp * (sl.gap + press)
    }

    /// `(u, h, lateral offset)` at time `t`.
    pub fn at(&self, t: f64) -> [f64; 3] {
        let base = self.slide.as_ref().map_or(0.0, |s| -s.gap);
        let mut last = [self.start[0], self.start[1], base];
        for ph in &self.phases {
            match *ph {
                Phase::Move { t0, dur, from, to } => {
                    if t < t0 {
                        return last;
                    }
                    let s = min_jerk((t - t0) / dur);
                    last = [from[0] + s * (to[0] - from[0]), from[1] + s * (to[1] - from[1]), base];
                    if t <= t0 + dur {
                        return last;
                    }
                }
                Phase::Wipe { t0, dur, u0 } => {
                    if t < t0 {
                        return last;
                    }
                    let tau = (t - t0).min(dur);
                    let s = ((tau - 0.3) / self.stroke_time).clamp(0.0, self.strokes);
                    last = [
                        u0 + 0.5 * self.stroke_length * (1.0 - (PI * s).cos()),
                        -self.force(tau, dur) / self.k_eff,
                        self.lateral(tau, dur),
                    ];
                    if t <= t0 + dur {
                        return last;
                    }
                }
            }
        }
        last
    }
}
