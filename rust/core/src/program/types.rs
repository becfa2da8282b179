//! The task program: what a demonstration is cut into and what the executor
//! replays (DESIGN.md § Task program). These types *are* the program file
//! format (`"format": "segreplay.program"`, `"version": 1`): serde reads and
//! writes them (unknown fields refused at every depth), the JSON Schema is
//! generated from them ([`super::format::schema`]), and each field's doc
//! comment is its unit and meaning there. [`TaskProgram::validate`] checks
//! every invariant the executor relies on.
//!
//! Adding an optional field is one change here: declare it
//! `#[serde(default, skip_serializing_if = "Option::is_none")] pub x: Option<T>`
//! on the struct it belongs to (a contact segment's: [`ContactData`]).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Free space (position control everywhere) or contact (force control along
/// the constrained directions).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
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

/// When the executor leaves a segment (`"type"` says which condition).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ExitCondition {
    /// The force pushed along `direction` (`f·direction`, N) rises above
    /// `threshold`: a guarded move until the surface is found.
    ForceAbove {
        /// Force threshold, N (≥ 0).
        #[schemars(range(min = 0.0))]
        threshold: f64,
        /// Unit vector (base frame); for a touch-down, minus the next
        /// segment's normal.
        direction: [f64; 3],
    },
    /// The normal force falls below `threshold` for `dwell` seconds: lift-off.
    ForceBelow {
        /// Force threshold, N (≥ 0).
        #[schemars(range(min = 0.0))]
        threshold: f64,
        /// How long the force must stay below the threshold, s (≥ 0).
        #[schemars(range(min = 0.0))]
        dwell: f64,
    },
    /// The segment's path has been played to its end.
    PathEnd,
    /// A fixed duration has passed.
    Time {
        /// Duration, s (> 0).
        duration: f64,
    },
}

/// A sampled path: times and tool-tip positions; the executor interpolates
/// between samples.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Path {
    /// Times in the demonstration, s, strictly increasing, inside the segment.
    #[schemars(length(min = 1))]
    pub t: Vec<f64>,
    /// Tool-tip positions at those times, m, base frame (one per time).
    pub p: Vec<[f64; 3]>,
}

/// The demonstrated contact force: times, the magnitude pushed into the
/// surface along the segment's normal, and the force pushed along each
/// constrained direction (an edge: one row per surface).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ForceProfile {
    /// Times in the demonstration, s, strictly increasing, inside the segment.
    #[schemars(length(min = 1))]
    pub t: Vec<f64>,
    /// Force pushed into the surface along the normal, N (≥ 0), one per time.
    pub force: Vec<f64>,
    /// One row per constrained direction (in the order of
    /// `constrained_directions`), one value per time: the force pushed along
    /// minus that direction (into its surface), N (≥ 0). Row 0 equals `force`.
    pub directions: Vec<Vec<f64>>,
}

/// A contact segment's normal along its path on a curved part: unit
/// normals (out of the surface, base frame) at times of the demonstration;
/// the executor interpolates between them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NormalPath {
    /// Times in the demonstration, s, strictly increasing, inside the segment.
    #[schemars(length(min = 2))]
    pub t: Vec<f64>,
    /// Unit normals at those times (one per time), each on the same side as
    /// the segment's `normal` (positive dot product).
    pub n: Vec<[f64; 3]>,
}

/// What a contact segment knows about the constraint (in the file, these
/// fields sit beside the segment's own).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContactData {
    /// The principal constrained direction (largest stiffness), unit, base
    /// frame, pointing out of the surface (against the mean contact force).
    pub normal: [f64; 3],
    /// The constrained directions, unit and mutually orthogonal, `normal`
    /// first, each pointing against the mean contact force: one for a
    /// surface, two for an edge, three for a corner.
    #[schemars(length(min = 1, max = 3))]
    pub constrained_directions: Vec<[f64; 3]>,
    /// Stiffness along `normal`, N/m (≥ 0; `nᵀ K n`, median over the
    /// segment's identifiable windows).
    #[schemars(range(min = 0.0))]
    pub stiffness_estimate: f64,
    /// Stiffness along each constrained direction, N/m (≥ 0; `dᵀ K d`).
    pub direction_stiffness: Vec<f64>,
    /// The data identify the constraint: the normal is pinned within the
    /// analysis's `normal_tolerance_deg` at `significance_sigmas` standard
    /// errors (by a sliding path that spans the surface, a coplanar
    /// neighbour, or a stiffness that confirms the push). False: the normal
    /// is the best physically justified fallback (the push with the
    /// friction along the sliding velocity removed) and
    /// `unidentified_reason` says why.
    pub identified: bool,
    /// Why the constraint is not identified (a short sentence), absent when
    /// it is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unidentified_reason: Option<String>,
    /// Standard error of the normal's direction, degrees (≥ 0; the larger of
    /// its two tilts, from the fit's own residuals; 90 when unknown).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0.0, max = 90.0))]
    pub normal_std_err_deg: Option<f64>,
    /// 95 % confidence interval of `stiffness_estimate`, N/m (`[low, high]`,
    /// `0 ≤ low ≤ high`; from the stiffness fit's residuals).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_interval: Option<[f64; 2]>,
    /// The demonstrated force, along the normal and per constrained direction.
    pub force_profile: ForceProfile,
    /// The path with its components along the constrained directions
    /// replaced by the segment's mean: the motion along the surface.
    pub tangential_path: Path,
    /// On a curved part, the normal along the path (`normal` is then its
    /// mean); absent when the normal does not turn (a plane, an edge).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_path: Option<NormalPath>,
}

/// One segment of the program. In the file: an object with `kind`,
/// `t_start`, `t_end`, `path`, `exit` and, for a contact segment, the fields
/// of [`ContactData`] beside them (its serde and schema: `segment_serde.rs`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Segment {
    /// Free or contact.
    pub kind: SegmentKind,
    /// Start time in the demonstration, s (contact: the force onset).
    pub t_start: f64,
    /// End time, s (contact: the release); `t_end > t_start`.
    pub t_end: f64,
    /// The demonstrated path (decimated to `analysis.path_rate`).
    pub path: Path,
    /// When to leave the segment.
    pub exit: ExitCondition,
    /// Constraint data, `Some` exactly for contact segments.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactData>,
}

/// The impedance models a program may name (`analysis.model`): constant +
/// stiffness, + damping, + mass.
pub const MODELS: [&str; 3] = ["K", "KB", "KBM"];

/// The parameters the analysis used (thresholds as resolved from the data).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AnalysisParams {
    /// Contact switches on above this force, N (≥ 0).
    #[schemars(range(min = 0.0))]
    pub f_on: f64,
    /// … and off below this one, N (≥ 0, `< f_on`).
    #[schemars(range(min = 0.0))]
    pub f_off: f64,
    /// Minimum dwell in each contact state, s (≥ 0).
    #[schemars(range(min = 0.0))]
    pub dwell: f64,
    /// Impedance estimation window, s (≥ 0).
    #[schemars(range(min = 0.0))]
    pub window: f64,
    /// Fitted impedance model: `"K"`, `"KB"` or `"KBM"` ([`MODELS`]).
    #[schemars(extend("enum" = ["K", "KB", "KBM"]))]
    pub model: String,
    /// A direction is constrained when its singular value exceeds this
    /// fraction of the largest (≥ 0).
    #[schemars(range(min = 0.0))]
    pub constrained_ratio: f64,
    /// Shortest stretch with one set of constrained directions, s (≥ 0).
    #[schemars(range(min = 0.0))]
    pub min_segment: f64,
    /// Onset/release refinement level, in force-noise standard deviations (≥ 0).
    #[schemars(range(min = 0.0))]
    pub onset_sigmas: f64,
    /// Free-space force bias removed before the analysis, N (base frame).
    pub force_bias: [f64; 3],
    /// Force noise (standard deviation per axis), N (≥ 0).
    #[schemars(range(min = 0.0))]
    pub force_noise: f64,
    /// Sample rate of the demonstration, Hz (≥ 0).
    #[schemars(range(min = 0.0))]
    pub sample_rate: f64,
    /// Rate of the stored paths and force profiles, Hz (≥ 0).
    #[schemars(range(min = 0.0))]
    pub path_rate: f64,
    /// Where the removed free-space force came from: `free_space` (measured
    /// on the recording's free parts), `given` (`force_bias`), or `none`
    /// (nothing removed: no free space was measured, a recording cut to the
    /// contact, or the force used as recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_source: Option<BiasSource>,
    /// How much the free-space force changed from the first free part to the
    /// last, N (removed linearly across the contacts between them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_drift: Option<[f64; 3]>,
    /// Every analysis setting used (`segreplay schema settings`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings: Option<crate::segmentation::AnalysisSettings>,
    /// The delay of the force stream behind the pose stream (absent: no
    /// contact to estimate it from).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stream_delay: Option<StreamDelay>,
}

/// The delay of the force stream behind the pose stream
/// (`analysis.stream_delay`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StreamDelay {
    /// The delay, s (positive: the force is late).
    pub delay: f64,
    /// Its standard error, s (≥ 0; `null`: given, or not identified by the
    /// recording).
    #[schemars(range(min = 0.0))]
    pub std_err: Option<f64>,
    /// Whether the force was moved by `delay` before the analysis.
    pub corrected: bool,
    /// Whether the delay was given (`force_delay`) rather than estimated.
    pub given: bool,
}

/// Where the removed free-space force came from (`analysis.bias_source`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BiasSource {
    /// Measured on the recording's free parts.
    FreeSpace,
    /// Given by the user (`force_bias`).
    Given,
    /// None removed.
    None,
}

impl BiasSource {
    /// The JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            BiasSource::FreeSpace => "free_space",
            BiasSource::Given => "given",
            BiasSource::None => "none",
        }
    }
}

/// Where the program came from (filled by the caller, who knows the file).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Source {
    /// SHA-256 of the demonstration file, hex (`null`: not known).
    pub sha256: Option<String>,
    /// The demonstration's path as given (`null`: not known).
    pub path: Option<String>,
}

/// A demonstration cut into free and contact segments. In the file, the
/// object also carries `"format": "segreplay.program"` and `"version"`
/// ([`super::format`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TaskProgram {
    /// Tool-tip position at the start of the demonstration, m, base frame.
    pub start_pose: [f64; 3],
    /// The demonstration the program was made from.
    pub source: Source,
    /// The analysis parameters.
    pub analysis: AnalysisParams,
    /// The segments in time order, non-overlapping (at least one).
    #[schemars(length(min = 1))]
    pub segments: Vec<Segment>,
}

impl TaskProgram {
    /// The contact segments.
    pub fn contact_segments(&self) -> impl Iterator<Item = &Segment> {
        self.segments.iter().filter(|s| s.kind == SegmentKind::Contact)
    }
}
