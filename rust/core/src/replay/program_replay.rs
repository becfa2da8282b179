//! The segmented replay of a task program (DESIGN.md § Task program,
//! § Execution; the poster's "segmented replay"): a [`Supervisor`] that
//! walks the program's segments and switches the controller between
//!
//! - **free**: the demonstrated path under stiff position control (blended
//!   in from wherever the segment starts); before a contact the segment is
//!   *guarded*: as soon as the measured force along the next contact's
//!   inward normal exceeds `f_on` (hysteresis with dwell) the contact begins;
//! - **approach**: if the path ends before the surface is felt, the tip
//!   keeps moving along the demonstrated touch-down direction at the
//!   demonstrated speed, up to `search_distance`; found nothing → **retract**
//!   to where the search began and stop with a reason;
//! - **contact**: force control along the constrained directions (low or
//!   zero stiffness, the demonstrated normal force as feed-forward plus an
//!   integral term on the measured force) and stiff position control along
//!   the surface following the demonstrated tangential path; time restarts
//!   at the detected onset, so the force profile is aligned with the touch;
//! - **lift**: after the demonstrated push, stiff control moving out along
//!   the normal until the force falls below `f_off` (the hysteresis), then
//!   the next free segment.
//!
//! The trace's mode label is `segment << 4 | phase` ([`Phase::code`]).
//! Nothing here allocates per tick.

use super::interp::{min_jerk, path_at, scalar_at};
use super::normal_follower::{FollowSettings, NormalFollower};
use super::normal_path;
use super::replay_config::ReplayConfig;
use super::segment_plan::{plan, SegmentPlan};
use super::surface_tracker::SurfaceTracker;
use crate::control::{ContactMode, Hysteresis, ImpedanceGains, Setpoint};
use crate::error::Result;
use crate::model::JointVector;
use crate::program::{SegmentKind, TaskProgram};
use crate::rollout::{Command, Flow, Observation, Supervisor};
use nalgebra::{Matrix3, Vector3};

/// The run ended after the last segment.
pub const COMPLETE: &str = "program complete";
/// The guarded approach found no surface.
pub const NO_CONTACT: &str = "no contact found within the search distance: retracted";
/// The force never fell below `f_off` while lifting.
pub const NO_LIFT_OFF: &str = "lift-off not detected: the force stayed above f_off";

/// Time the arm settles at the end of the last path before the run ends, s.
const SETTLE: f64 = 0.2;
/// Memory of the contact's surface-shape fit, s.
const SURFACE_MEMORY: f64 = 1.0;
/// Tangential spread below which the fitted slope is shrunk to zero, m.
const SURFACE_RESOLUTION: f64 = 5e-3;

/// The executor's phase within a segment (the low 4 bits of the trace's mode).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Free {
        offset: Vector3<f64>,
        /// Demonstration time of the path, s (slowed near the expected surface).
        tau: f64,
    },
    Approach {
        from: Vector3<f64>,
    },
    Contact {
        offset: Vector3<f64>,
        anchor: Vector3<f64>,
        /// Force-loop integral per constrained direction, N.
        integral: [f64; 3],
    },
    Lift {
        from: Vector3<f64>,
    },
    Retract {
        from: Vector3<f64>,
        to: Vector3<f64>,
    },
}

impl Phase {
    /// 0 free, 1 approach, 2 contact, 3 lift, 4 retract.
    fn code(&self) -> u32 {
        match self {
            Phase::Free { .. } => 0,
            Phase::Approach { .. } => 1,
            Phase::Contact { .. } => 2,
            Phase::Lift { .. } => 3,
            Phase::Retract { .. } => 4,
        }
    }
}

/// Replays a [`TaskProgram`] (see the module docs).
#[derive(Clone, Debug)]
pub struct ProgramReplay {
    program: TaskProgram,
    plans: Vec<SegmentPlan>,
    cfg: ReplayConfig,
    f_on: f64,
    hysteresis: Hysteresis,
    seg: usize,
    phase: Option<Phase>,
    t0: f64,
    last_t: Option<f64>,
    hints: [usize; 2],
    /// The felt surface of the current contact.
    surface: SurfaceTracker,
    /// The followed normal of the current contact.
    follower: NormalFollower,
}

impl ProgramReplay {
    /// A replay of `program` (validated here) with `cfg`.
    pub fn try_new(program: TaskProgram, cfg: ReplayConfig) -> Result<Self> {
        program.validate()?;
        cfg.validate()?;
        let a = &program.analysis;
        let f_on = cfg.f_on.unwrap_or(a.f_on);
        let f_off = cfg.f_off.unwrap_or(a.f_off);
        let hysteresis = Hysteresis::try_new(f_on, f_off, cfg.dwell.unwrap_or(a.dwell))?;
        let plans = plan(&program, f_on, [cfg.approach_speed_min, cfg.approach_speed_max]);
        Ok(ProgramReplay {
            program,
            plans,
            cfg,
            f_on,
            hysteresis,
            seg: 0,
            phase: None,
            t0: 0.0,
            last_t: None,
            hints: [0; 2],
            surface: SurfaceTracker::new(
                Matrix3::identity(),
                1,
                Vector3::zeros(),
                SURFACE_MEMORY,
                SURFACE_RESOLUTION,
            ),
            follower: NormalFollower::new(Vector3::z(), follow_settings(&cfg)),
        })
    }

    /// The program being replayed.
    pub fn program(&self) -> &TaskProgram {
        &self.program
    }

    /// Demonstration time of the current segment at run time `t`.
    fn tau(&self, t: f64) -> f64 {
        self.program.segments[self.seg].t_start + (t - self.t0)
    }

    fn enter(&mut self, seg: usize, phase: Phase, obs: &Observation, cmd: &mut Command<'_>) {
        self.seg = seg;
        self.t0 = obs.t;
        self.hints = [0; 2];
        let p = &self.plans[seg];
        let (frame, stiffness, constrained) = match phase {
            Phase::Contact { .. } => {
                let (kt, kc) = (self.cfg.tangential_stiffness, self.cfg.constrained_stiffness);
                let s = std::array::from_fn(|i| if i >= 3 - p.constrained { kc } else { kt });
                (p.frame, s, p.constrained)
            }
            _ => (Matrix3::identity(), [self.cfg.free_stiffness; 3], 0),
        };
        let damping = ContactDamping {
            fixed: self.cfg.constrained_damping,
            ratio: self.cfg.contact_damping_ratio,
            stiffness: p.stiffness,
        };
        set_gains(cmd, &obs.state.q, frame, stiffness, constrained, damping);
        self.phase = Some(phase);
    }

    fn enter_free(&mut self, seg: usize, obs: &Observation, cmd: &mut Command<'_>) {
        let s = &self.program.segments[seg];
        let offset = obs.tip - Vector3::from(s.path.p[0]);
        let tau = s.t_start;
        self.enter(seg, Phase::Free { offset, tau }, obs, cmd);
    }

    fn enter_contact(&mut self, seg: usize, obs: &Observation, cmd: &mut Command<'_>) {
        let path = &self.program.segments[seg].contact.as_ref().map(|c| &c.tangential_path);
        let start = path.map_or(obs.tip, |p| Vector3::from(p.p[0]));
        let free = free_projector(&self.plans[seg]);
        let offset = free * (obs.tip - start);
        let p = &self.plans[seg];
        self.surface = SurfaceTracker::new(p.frame, p.constrained, obs.tip, SURFACE_MEMORY, SURFACE_RESOLUTION);
        self.follower = NormalFollower::new(p.normal, follow_settings(&self.cfg));
        let phase = Phase::Contact {
            offset,
            anchor: obs.tip,
            integral: [0.0; 3],
        };
        self.enter(seg, phase, obs, cmd);
        self.hysteresis.reset(ContactMode::Contact);
    }

    /// The next segment after `seg` ends, or the end of the run.
    fn advance(&mut self, obs: &Observation, cmd: &mut Command<'_>) -> Flow {
        let next = self.seg + 1;
        match self.program.segments.get(next).map(|s| s.kind) {
            None => Flow::Finish(COMPLETE),
            Some(SegmentKind::Free) => {
                self.enter_free(next, obs, cmd);
                Flow::Continue
            }
            Some(SegmentKind::Contact) => {
                self.enter_contact(next, obs, cmd);
                Flow::Continue
            }
        }
    }

    /// The outward normal of the current contact (followed) or of the next one, unit.
    fn normal(&self) -> Vector3<f64> {
        match self.phase {
            Some(Phase::Contact { .. } | Phase::Lift { .. }) => self.follower.normal(),
            _ => self.plans[self.seg].normal,
        }
    }

    /// The measured push along the inward normal of the current or next contact, N.
    fn push(&self, obs: &Observation) -> f64 {
        -obs.state.force.dot(&self.normal())
    }

    /// The approach's largest speed into the surface near it, m/s.
    fn slow_speed(&self) -> f64 {
        let c = &self.cfg;
        c.approach_slow_speed.clamp(c.approach_speed_min, c.approach_speed_max)
    }

    fn free_tick(&mut self, offset: Vector3<f64>, tau: f64, obs: &Observation, cmd: &mut Command<'_>) -> Flow {
        let dt = self.last_t.map_or(0.0, |l| (obs.t - l).max(0.0));
        let slow = self.slow_speed();
        let (s, p) = (&self.program.segments[self.seg], &self.plans[self.seg]);
        let (x, v) = path_at(&s.path.t, &s.path.p, tau, &mut self.hints[0]);
        let (b, db) = min_jerk(obs.t - self.t0, self.cfg.blend_time);
        let position = x + offset * (1.0 - b);
        let rate = match p.approach {
            Some(_) => approach_rate(&position, &v, p, self.cfg.approach_slow_distance, slow),
            None => 1.0,
        };
        cmd.setpoint = Setpoint {
            position,
            velocity: v * rate - offset * db,
            force: Vector3::zeros(),
        };
        self.phase = Some(Phase::Free {
            offset,
            tau: tau + rate * dt,
        });
        let t_end = s.t_end;
        if p.approach.is_some() {
            if self.hysteresis.mode() == ContactMode::Contact {
                return self.advance(obs, cmd);
            }
            if tau >= t_end {
                let from = cmd.setpoint.position;
                let speed = if self.cfg.approach_slow_distance > 0.0 {
                    self.plans[self.seg].approach_speed.min(slow)
                } else {
                    self.plans[self.seg].approach_speed
                };
                self.plans[self.seg].approach_speed = speed;
                self.enter(self.seg, Phase::Approach { from }, obs, cmd);
            }
        } else if tau >= t_end + SETTLE {
            return self.advance(obs, cmd);
        }
        Flow::Continue
    }

    fn contact_tick(&mut self, obs: &Observation, cmd: &mut Command<'_>) -> Flow {
        let Some(Phase::Contact {
            offset,
            anchor,
            mut integral,
        }) = self.phase
        else {
            return Flow::Continue;
        };
        let (s, p) = (&self.program.segments[self.seg], &self.plans[self.seg]);
        let Some(c) = s.contact.as_ref() else {
            return Flow::Continue;
        };
        let tau = self.tau(obs.t);
        // A curved part: the frame turns with the normal along the path, and
        // the free directions follow the demonstrated path itself.
        let turn = normal_path::turn_at(c, normal_path::place_time(&s.path.t, &s.path.p, tau, &obs.tip));
        let path = if turn.is_some() { &s.path } else { &c.tangential_path };
        let (x, v) = path_at(&path.t, &path.p, tau, &mut self.hints[0]);
        let (b, db) = min_jerk(obs.t - self.t0, self.cfg.blend_time);
        let dt = self.last_t.map_or(0.0, |l| (obs.t - l).max(0.0));
        // The frame: on a curved part turned with the demonstrated normal
        // along the path; on one surface turned onto the normal of the
        // surface met (the follower); an edge keeps the program's frame.
        let rot = match turn {
            Some(r) => r.into_inner(),
            None if p.constrained == 1 => {
                self.follower.update(dt, &obs.state.force, &obs.tip_velocity);
                self.follower.rotation()
            }
            None => Matrix3::identity(),
        };
        let frame = rot * p.frame;
        let free = projector(&frame, p.constrained);
        let constrained = Matrix3::identity() - free;
        let limit = 0.5 * p.peak_force + 2.0;
        let prof = &c.force_profile;
        let mut force = Vector3::zeros();
        for (i, d) in c.constrained_directions.iter().enumerate().take(3) {
            let d = rot * Vector3::from(*d);
            let row = prof.directions.get(i).map_or(&prof.force, |r| r);
            // The demonstrated push along −d, never below the contact
            // threshold while in contact (the executor must not lose a
            // surface by itself), plus the integral of its error.
            let wanted = scalar_at(&prof.t, row, tau, &mut self.hints[1]).max(self.f_on);
            let pushed = -obs.state.force.dot(&d);
            let gain = self.cfg.force_integral_gain * dt;
            integral[i] = (integral[i] + gain * (wanted - pushed))
                .clamp(-limit, limit)
                .max(self.f_on - wanted);
            force -= d * (wanted + integral[i]);
        }
        self.surface.update(dt, &obs.tip);
        turn_gains(cmd, frame);
        // Along the surface: on a curved part the demonstrated path itself;
        // on one surface the followed plane (the demonstrated tangential
        // velocity, lifted along the program's normal onto it); on an edge
        // the tracker's fitted slope.
        let velocity = if turn.is_some() {
            // The constrained axes damp the velocity relative to the
            // demonstrated one: sliding over the curve at `v` along a normal
            // off by θ is `v sin θ` into it, which a damping against zero
            // would push back on (`d v sin θ`, N at 0.2 m/s and 1°).
            free * (v - offset * db) + constrained * v
        } else {
            let along = free_projector(p) * (v - offset * db);
            if p.constrained == 1 {
                onto_plane(&along, &p.normal, &self.follower.normal())
            } else {
                along + self.surface.follow(&along)
            }
        };
        cmd.setpoint = Setpoint {
            position: free * (x + offset * (1.0 - b)) + constrained * anchor,
            velocity,
            force,
        };
        self.phase = Some(Phase::Contact {
            offset,
            anchor,
            integral,
        });
        if tau < p.release {
            return Flow::Continue;
        }
        match self.program.segments.get(self.seg + 1).map(|n| n.kind) {
            Some(SegmentKind::Contact) => self.advance(obs, cmd),
            _ => {
                let from = obs.tip;
                self.enter(self.seg, Phase::Lift { from }, obs, cmd);
                Flow::Continue
            }
        }
    }
}

impl Supervisor for ProgramReplay {
    fn tick(&mut self, obs: &Observation, cmd: &mut Command<'_>) -> Flow {
        let dt = self.last_t.map_or(0.0, |l| (obs.t - l).max(0.0));
        if self.phase.is_none() {
            match self.program.segments[0].kind {
                SegmentKind::Free => self.enter_free(0, obs, cmd),
                SegmentKind::Contact => {
                    // Starting in contact: search for the surface along −n first.
                    self.plans[0].approach = Some(-self.plans[0].normal);
                    self.enter(0, Phase::Approach { from: obs.tip }, obs, cmd);
                }
            }
        }
        self.hysteresis.update(dt, self.push(obs));
        let elapsed = obs.t - self.t0;
        let flow = match self.phase.unwrap_or(Phase::Free {
            offset: Vector3::zeros(),
            tau: 0.0,
        }) {
            Phase::Free { offset, tau } => self.free_tick(offset, tau, obs, cmd),
            Phase::Approach { from } => {
                let p = &self.plans[self.seg];
                let dir = p.approach.unwrap_or(-p.normal);
                let travelled = (p.approach_speed * elapsed).min(self.cfg.search_distance);
                cmd.setpoint = Setpoint::at(from + dir * travelled);
                if travelled < self.cfg.search_distance {
                    cmd.setpoint.velocity = dir * p.approach_speed;
                }
                if self.hysteresis.mode() == ContactMode::Contact {
                    let seg = if self.program.segments[self.seg].kind == SegmentKind::Contact {
                        self.seg
                    } else {
                        self.seg + 1
                    };
                    self.enter_contact(seg, obs, cmd);
                } else if travelled >= self.cfg.search_distance {
                    let to = from;
                    self.enter(
                        self.seg,
                        Phase::Retract {
                            from: cmd.setpoint.position,
                            to,
                        },
                        obs,
                        cmd,
                    );
                }
                Flow::Continue
            }
            Phase::Contact { .. } => self.contact_tick(obs, cmd),
            Phase::Lift { from } => {
                let n = self.follower.normal();
                cmd.setpoint = Setpoint::at(from + n * (self.cfg.lift_speed * elapsed));
                cmd.setpoint.velocity = n * self.cfg.lift_speed;
                if self.hysteresis.mode() == ContactMode::Free {
                    self.advance(obs, cmd)
                } else if elapsed > self.cfg.lift_timeout {
                    Flow::Finish(NO_LIFT_OFF)
                } else {
                    Flow::Continue
                }
            }
            Phase::Retract { from, to } => {
                let span = (to - from).norm();
                let duration = span / self.cfg.approach_speed_max.max(1e-3);
                let (b, db) = min_jerk(elapsed, duration);
                cmd.setpoint = Setpoint {
                    position: from + (to - from) * b,
                    velocity: (to - from) * db,
                    force: Vector3::zeros(),
                };
                if elapsed >= duration + SETTLE {
                    Flow::Finish(NO_CONTACT)
                } else {
                    Flow::Continue
                }
            }
        };
        self.last_t = Some(obs.t);
        let code = self.phase.map_or(0, |p| p.code());
        cmd.mode = ((self.seg as u32) << 4) | code;
        flow
    }
}

/// The projector onto a contact's free directions (`I` when free).
fn free_projector(p: &SegmentPlan) -> Matrix3<f64> {
    projector(&p.frame, p.constrained)
}

/// The projector onto the first `3 − constrained` columns of `frame`.
fn projector(frame: &Matrix3<f64>, constrained: usize) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    for i in 0..3 - constrained.min(3) {
        let e = frame.column(i);
        m += e * e.transpose();
    }
    m
}

/// The follower's settings from the replay's.
fn follow_settings(cfg: &ReplayConfig) -> FollowSettings {
    FollowSettings {
        max_angle: cfg.follow_max_angle.to_radians(),
        time_constant: cfg.follow_time_constant,
        min_speed: cfg.follow_min_speed,
        min_force: cfg.follow_min_force,
    }
}

/// The rate (≤ 1) at which a free path leading into a contact is run so that,
/// within `distance` of the expected surface, the set-point (at `position`,
/// path velocity `velocity`) moves into it no faster than `speed`.
fn approach_rate(position: &Vector3<f64>, velocity: &Vector3<f64>, p: &SegmentPlan, distance: f64, speed: f64) -> f64 {
    let height = (position - p.touch).dot(&p.normal);
    let inward = -velocity.dot(&p.normal);
    if distance > 0.0 && height < distance && inward > speed {
        speed / inward
    } else {
        1.0
    }
}

/// `v` moved along `nominal` into the plane orthogonal to `normal` (unit
/// vectors less than 90° apart, as the follower keeps them).
fn onto_plane(v: &Vector3<f64>, nominal: &Vector3<f64>, normal: &Vector3<f64>) -> Vector3<f64> {
    v - nominal * (v.dot(normal) / nominal.dot(normal))
}

/// The contact's gains turned onto `frame` (same per-axis stiffness and damping).
fn turn_gains(cmd: &mut Command<'_>, frame: Matrix3<f64>) {
    let g = *cmd.controller.impedance().gains();
    if *g.frame() == frame {
        return;
    }
    if let Ok(turned) = ImpedanceGains::try_new(frame, (*g.stiffness()).into(), (*g.damping()).into()) {
        cmd.controller.impedance_mut().set_gains(turned);
    }
}

/// How the constrained directions of a contact are damped.
#[derive(Clone, Copy, Debug)]
struct ContactDamping {
    /// A fixed damping, N·s/m, if configured.
    fixed: Option<f64>,
    /// Otherwise the contact mode's damping ratio…
    ratio: f64,
    /// … on the surface's estimated stiffness, N/m.
    stiffness: f64,
}

/// Fallback when the surface's stiffness is unknown, N/m (the default table's).
const DEFAULT_SURFACE_STIFFNESS: f64 = crate::sim::environment::TABLE_STIFFNESS;

/// Switches the controller to `stiffness` in `frame`, critically damped with
/// the arm's apparent mass `m` at `q` along each axis; the last
/// `constrained` axes get the contact damping `2 ζ √(K m)` (or the fixed one).
fn set_gains(
    cmd: &mut Command<'_>,
    q: &JointVector,
    frame: Matrix3<f64>,
    stiffness: [f64; 3],
    constrained: usize,
    contact: ContactDamping,
) {
    let model = cmd.controller.impedance().model();
    let k = model.kinematics(q);
    let lambda_inv = model.task_inertia_inverse(&k);
    let mass = |i: usize| -> f64 {
        let Some(l) = lambda_inv else { return 1.0 };
        let u = frame.column(i);
        let inv = (u.transpose() * l * u)[0];
        if inv > 1e-9 * l.norm() {
            1.0 / inv
        } else {
            0.0
        }
    };
    let mut damping: [f64; 3] = std::array::from_fn(|i| ImpedanceGains::damping_for_ratio(stiffness[i], 1.0, mass(i)));
    let surface = if contact.stiffness > 0.0 {
        contact.stiffness
    } else {
        DEFAULT_SURFACE_STIFFNESS
    };
    for (i, d) in damping.iter_mut().enumerate().skip(3 - constrained) {
        *d = contact
            .fixed
            .unwrap_or_else(|| ImpedanceGains::damping_for_ratio(surface, contact.ratio, mass(i)));
    }
    if let Ok(g) = ImpedanceGains::try_new(frame, stiffness, damping) {
        cmd.controller.impedance_mut().set_gains(g);
    }
}
