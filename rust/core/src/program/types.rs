//! The task program: what a demonstration is cut into and what the executor
//! replays (DESIGN.md § Task program). Plain data; [`TaskProgram::validate`]
//! checks every invariant the executor relies on.

/// Free space (position control everywhere) or contact (force control along
/// the constrained directions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SegmentKind {
    /// No contact.
    Free,
    /// In contact with one or more surfaces.
    Contact,
}

impl SegmentKind {
    /// `"free"` or `"contact"` (the JSON spelling).
    pub fn as_str(self) -> &'static str {
        match self {
            SegmentKind::Free => "free",
            SegmentKind::Contact => "contact",
        }
    }
}

/// When the executor leaves a segment.
#[derive(Clone, Debug, PartialEq)]
pub enum ExitCondition {
    /// The force pushed along `direction` (unit; `f·direction`, N) rises above
    /// `threshold`: a guarded move until the surface is found.
    ForceAbove {
        /// N, ≥ 0.
        threshold: f64,
        /// Unit vector; for a touch-down, minus the next segment's normal.
        direction: [f64; 3],
    },
    /// The normal force falls below `threshold` (N) for `dwell` seconds: lift-off.
    ForceBelow {
        /// N, ≥ 0.
        threshold: f64,
        /// s, ≥ 0.
        dwell: f64,
    },
    /// The segment's path has been played to its end.
    PathEnd,
    /// A fixed duration has passed, s (> 0).
    Time {
        /// s.
        duration: f64,
    },
}

/// A sampled path: times (s, increasing) and positions (m, base frame). The
/// executor interpolates between samples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Path {
    /// Times, s, strictly increasing.
    pub t: Vec<f64>,
    /// Positions, m.
    pub p: Vec<[f64; 3]>,
}

/// The demonstrated contact force: times (s), the magnitude pushed into the
/// surface along the segment's normal (N, ≥ 0), and the force pushed along
/// each constrained direction (an edge: one row per surface).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ForceProfile {
    /// Times, s, strictly increasing.
    pub t: Vec<f64>,
    /// Normal force pushed into the surface, N, ≥ 0.
    pub force: Vec<f64>,
    /// One row per constrained direction (in the order of
    /// `constrained_directions`), at the times `t`: the force pushed along
    /// minus that direction (into its surface), N, ≥ 0. Row 0 equals `force`.
    pub directions: Vec<Vec<f64>>,
}

/// What a contact segment knows about the constraint.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactData {
    /// The principal constrained direction (largest stiffness), unit, pointing
    /// out of the surface (against the mean contact force).
    pub normal: [f64; 3],
    /// The constrained directions, unit and mutually orthogonal, `normal`
    /// first, each pointing against the mean contact force: one for a
    /// surface, two for an edge, three for a corner.
    pub constrained_directions: Vec<[f64; 3]>,
    /// Stiffness along `normal`, N/m (`nᵀ K n`, median over the segment's
    /// identifiable windows).
    pub stiffness_estimate: f64,
    /// Stiffness along each constrained direction, N/m (`dᵀ K d`).
    pub direction_stiffness: Vec<f64>,
    /// The constraint comes from windows that passed the estimator's
    /// identifiability test. False: none did (too short, too stiff, too light
    /// a push or too noisy); the directions then come from full-rank but
    /// weakly excited windows, whose stiffness is biased low by errors in
    /// variables, or — without those either — from the mean force alone,
    /// with stiffness 0.
    pub identified: bool,
    /// The demonstrated force, along the normal and per constrained direction.
    pub force_profile: ForceProfile,
    /// The path with its components along the constrained directions
    /// replaced by the segment's mean: the motion along the surface.
    pub tangential_path: Path,
}

/// One segment of the program.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Free or contact.
    pub kind: SegmentKind,
    /// Start time in the demonstration, s (contact: the force onset).
    pub t_start: f64,
    /// End time, s (contact: the release); `t_end > t_start`.
    pub t_end: f64,
    /// The demonstrated path (decimated).
    pub path: Path,
    /// When to leave the segment.
    pub exit: ExitCondition,
    /// Constraint data, `Some` exactly for contact segments.
    pub contact: Option<ContactData>,
}

/// The parameters the analysis used (thresholds as resolved from the data).
#[derive(Clone, Debug, PartialEq)]
pub struct AnalysisParams {
    /// Contact switches on above this force, N.
    pub f_on: f64,
    /// … and off below this one, N (`< f_on`).
    pub f_off: f64,
    /// Minimum dwell in each contact state, s.
    pub dwell: f64,
    /// Impedance estimation window, s.
    pub window: f64,
    /// Fitted model (`"K"`, `"KB"`, `"KBM"`).
    pub model: String,
    /// A direction is constrained when its singular value exceeds this
    /// fraction of the largest.
    pub constrained_ratio: f64,
    /// Shortest stretch with one set of constrained directions, s.
    pub min_segment: f64,
    /// Onset/release refinement level, in force-noise standard deviations.
    pub onset_sigmas: f64,
    /// Free-space force bias removed before the analysis, N.
    pub force_bias: [f64; 3],
    /// Force noise (standard deviation per axis), N.
    pub force_noise: f64,
    /// Sample rate of the demonstration, Hz.
    pub sample_rate: f64,
    /// Rate of the stored paths and force profiles, Hz.
    pub path_rate: f64,
}

/// Where the program came from (filled by the caller, who knows the file).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Source {
    /// SHA-256 of the demonstration file, hex.
    pub sha256: Option<String>,
    /// The demonstration's path as given.
    pub path: Option<String>,
}

/// A demonstration cut into free and contact segments.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskProgram {
    /// The segments in time order, non-overlapping.
    pub segments: Vec<Segment>,
    /// The analysis parameters.
    pub analysis: AnalysisParams,
    /// The demonstration the program was made from.
    pub source: Source,
    /// Tool-tip position at the start of the demonstration, m.
    pub start_pose: [f64; 3],
}

impl TaskProgram {
    /// The contact segments.
    pub fn contact_segments(&self) -> impl Iterator<Item = &Segment> {
        self.segments.iter().filter(|s| s.kind == SegmentKind::Contact)
    }
}
