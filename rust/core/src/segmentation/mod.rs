//! Segmentation: a demonstration `(t, p, f)` → a [`TaskProgram`]
//! (DESIGN.md § Constraints, § Segmentation), in named steps:
//!
//! 1. [`estimate_impedance`]: the per-window stiffness `K` (and the position
//!    noise), then the [`Recording`] every step reads.
//! 2. [`detect`]: the free-space force ([`FreeSpaceForce`]: bias, drift,
//!    measured or none) and the contacts above it, on a surface; the force
//!    stream's delay behind the pose ([`delay`]), and when it is
//!    significant, steps 1–2 again on the force moved by it.
//! 3. [`refine`]: each contact's onset and release at the local change of
//!    the force; contacts closer than `bounce_gap` are one.
//! 4. [`PartCtx::parts`]: each contact cut where its set of constrained
//!    directions really changes, each part's constraint stated with its
//!    uncertainty ([`decide`](constraint::decide)).
//! 5. [`pool_coplanar`]: contacts on one plane fitted as one surface.
//! 6. [`build`]: free and contact segments, their exits.
//!
//! Every number comes from [`AnalysisSettings`] (recorded in the program).

pub mod boundaries;
pub mod build;
pub mod constraint;
pub mod coplanar;
pub mod delay;
pub mod detection;
pub mod free_space;
pub mod normal_path;
pub mod parts;
pub mod path;
pub mod pooled;
pub mod recording;
pub mod settings;
pub mod surface;
pub mod vec;
pub mod windows;

pub use boundaries::refine;
pub use constraint::PartConstraint;
pub use coplanar::pool_coplanar;
pub use detection::{detect, Detection};
pub use free_space::{BiasSource, FreeSpaceForce};
pub use normal_path::NormalPathSettings;
pub use parts::{Part, PartCtx, Windows};
pub use recording::Recording;
pub use settings::{AnalysisSettings, FreeSpaceModel};

use crate::error::Result;
use crate::estimation::impedance::{estimate_impedance, ImpedanceEstimate, Model};
use crate::estimation::savgol::check_uniform;
use crate::program::{AnalysisParams, Segment, SegmentKind, Source, TaskProgram};
use build::{contact_segment, free_segment, set_exits};
use delay::{decide_delay, estimate_delay, shift_force};
use detection::{magnitude, merge_gaps, quantile};
use pooled::{PoolInput, PoolSettings};
use windows::{count, window_svds};

/// Per-sample diagnostics of a segmentation, for figures and debugging.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// The impedance estimate the constraints came from.
    pub estimate: ImpedanceEstimate,
    /// Contact after boundary refinement (what the program's contact segments cover).
    pub contact: Vec<bool>,
    /// Contact by the force hysteresis alone, before refinement.
    pub raw_contact: Vec<bool>,
    /// Force magnitude above the free-space force, N.
    pub force_magnitude: Vec<f64>,
    /// The free-space force removed, N (per sample).
    pub free_space: FreeSpaceForce,
    /// Singular values of each window's stiffness, N/m, descending; NaN where
    /// the window is not identifiable.
    pub singular_values: Vec<[f64; 3]>,
    /// Constrained directions per window (0 where not identifiable, in free
    /// space, or weak compared with the contacts' stiffness).
    pub n_constrained: Vec<u8>,
    /// The stated constraint of every contact segment, in program order.
    pub constraints: Vec<PartConstraint>,
    /// The surface of each hysteresis contact and its off-surface height, m.
    pub contact_surfaces: Vec<(surface::SurfaceFit, f64)>,
}

/// Segments a demonstration into a [`TaskProgram`] (see the module docs).
/// `t` (N), `p` and `f` (N,3) row-major, `t` uniform. The program's
/// `source` is left empty for the caller to fill.
pub fn segment(t: &[f64], p: &[f64], f: &[f64], s: &AnalysisSettings) -> Result<TaskProgram> {
    analyze(t, p, f, s).map(|(prog, _)| prog)
}

fn mask(n: usize, spans: &[(usize, usize)]) -> Vec<bool> {
    let mut m = vec![false; n];
    for &(a, b) in spans {
        m[a..=b].iter_mut().for_each(|x| *x = true);
    }
    m
}

/// [`segment`] and the per-sample [`Analysis`] behind it.
pub fn analyze(t: &[f64], p: &[f64], f: &[f64], s: &AnalysisSettings) -> Result<(TaskProgram, Analysis)> {
    s.check()?;
    // The streams' delay: given, or estimated on a first analysis and, when
    // significant, the whole analysis again on the force moved by it.
    let dt = || check_uniform(t, s.impedance.uniform_rtol);
    let (mut program, analysis, estimate) = match s.force_delay {
        Some(d) if d != 0.0 => analyze_once(t, p, &shift_force(f, dt()?, d), s, false)?,
        Some(_) => analyze_once(t, p, f, s, false)?,
        None => analyze_once(t, p, f, s, true)?,
    };
    let decided = decide_delay(estimate, s);
    if let Some(d) = decided.filter(|d| d.corrected && !d.given) {
        let (mut program, analysis, _) = analyze_once(t, p, &shift_force(f, dt()?, d.delay), s, false)?;
        program.analysis.stream_delay = Some(d);
        return Ok((program, analysis));
    }
    program.analysis.stream_delay = decided;
    Ok((program, analysis))
}

/// One analysis of `(t, p, f)` as given, and (with `with_delay`) the
/// streams' delay estimated on its single-surface contact parts
/// ([`estimate_delay`]).
#[allow(clippy::type_complexity)]
fn analyze_once(
    t: &[f64],
    p: &[f64],
    f: &[f64],
    s: &AnalysisSettings,
    with_delay: bool,
) -> Result<(TaskProgram, Analysis, Option<(f64, Option<f64>)>)> {
    // 1.–2. The estimate, the recording and its contacts.
    let est = estimate_impedance(t, p, f, None, &s.impedance)?;
    let rec = Recording::new(t, p, f, est.dt, est.noise_std, s)?;
    let det = detect(&rec, s);
    let n = rec.len();
    // 3. Contact boundaries.
    let r = det.free_space.residual(&rec.f);
    let contacts: Vec<(usize, usize)> = merge_gaps(&refine(&rec, &r, &det, s), rec.samples(s.bounce_gap, 1))
        .into_iter()
        .map(|(a, b)| (a, b.max(a + 1).min(n - 1)))
        .collect();
    // 4. Parts and their constraints.
    let strong = window_svds(&est.k, &est.identifiable);
    // Contacts without identifiable windows (too stiff, light or noisy for
    // the excitation test) fall back to full-rank, well-conditioned ones.
    let usable: Vec<bool> = (0..n)
        .map(|i| est.rank[i] == est.n_regressors && est.cond[i] < s.impedance.cond_max)
        .collect();
    let weak = window_svds(&est.k, &usable);
    let w = est.window_samples;
    let ctx = PartCtx {
        rec: &rec,
        r: &r,
        windows: Windows {
            strong: &strong,
            weak: &weak,
            k: &est.k,
            w,
        },
        pool: PoolInput {
            p: &rec.ps,
            v: &rec.v,
            f: &r,
            excited: &est.excited,
            noise_std: est.noise_std,
        },
        pool_settings: PoolSettings {
            ratio: s.constrained_ratio,
            push_share: s.push_share,
            snr: s.impedance.excitation_snr,
            margin: w / 2,
            correlation: rec.smoothing,
            slide_speed_min: s.slide_speed_min,
            slide_speed_fraction: s.slide_speed_fraction,
            slide_across_max: s.slide_across_max,
            tilt_tolerance: s.normal_tolerance_deg.to_radians(),
            significance: s.significance_sigmas,
        },
        settings: s,
    };
    let mut parts: Vec<Vec<parts::Part>> = contacts.iter().map(|&(a, b)| ctx.parts(a, b)).collect();
    // 5. Coplanar contacts.
    let mut flat: Vec<PartConstraint> = parts.iter().flatten().map(|p| p.constraint.clone()).collect();
    pool_coplanar(&rec, &r, &mut flat, s);
    let mut it = flat.into_iter();
    for part in parts.iter_mut().flatten() {
        if let Some(c) = it.next() {
            part.constraint = c;
        }
    }
    // 6. The program.
    let step = ((1.0 / (s.path_rate * rec.dt)).round() as usize).max(1);
    let noise = normal_path::SensorNoise { force: det.noise };
    let mut segments: Vec<Segment> = Vec::new();
    let mut prev = 0usize;
    for (&(a, _), contact_parts) in contacts.iter().zip(&parts) {
        if a > prev {
            segments.push(free_segment(t, &rec.p, prev, a, step));
        }
        for part in contact_parts {
            segments.push(contact_segment(
                t,
                &rec.p,
                &r,
                (part.start, part.end),
                &part.constraint,
                step,
                (&s.normal_path, noise),
            ));
        }
        prev = contact_parts.last().map_or(a, |x| x.end);
    }
    if prev < n - 1 || segments.is_empty() {
        segments.push(free_segment(t, &rec.p, prev, n - 1, step));
    }
    set_exits(&mut segments, det.f_on, det.f_off, s.dwell);
    // The streams' delay, on the parts against one plane: one surface, and
    // not a curved one (a segment with a `normal_path`: there the push
    // along a fixed normal is not linear in the position).
    let planar: Vec<((usize, usize), [f64; 3])> = parts
        .iter()
        .flatten()
        .zip(segments.iter().filter(|x| x.kind == SegmentKind::Contact))
        .filter(|(x, seg)| {
            x.constraint.directions.len() == 1 && seg.contact.as_ref().is_some_and(|c| c.normal_path.is_none())
        })
        .map(|(x, _)| ((x.start, x.end), x.constraint.directions[0]))
        .collect();
    let delay = if with_delay {
        estimate_delay(&rec, &r, &planar, s)
    } else {
        None
    };

    let mut inside: Vec<f64> = contacts
        .iter()
        .flat_map(|&(a, b)| ctx.inside_windows(&strong, a, b))
        .filter_map(|i| strong[i].map(|x| x.s[0]))
        .collect();
    let s_ref_all = quantile(&mut inside, 0.5);
    let analysis = Analysis {
        contact: mask(n, &contacts),
        raw_contact: mask(n, &det.raw),
        force_magnitude: magnitude(&r),
        singular_values: strong.iter().map(|x| x.map_or([f64::NAN; 3], |x| x.s)).collect(),
        n_constrained: strong
            .iter()
            .map(|x| {
                x.map_or(0, |x| {
                    if s_ref_all.is_finite() {
                        count(&x, s.constrained_ratio, s_ref_all) as u8
                    } else {
                        0
                    }
                })
            })
            .collect(),
        constraints: parts.iter().flatten().map(|p| p.constraint.clone()).collect(),
        free_space: det.free_space.clone(),
        contact_surfaces: det.surfaces.clone(),
        estimate: est,
    };
    let program = TaskProgram {
        segments,
        analysis: AnalysisParams {
            f_on: det.f_on,
            f_off: det.f_off,
            dwell: s.dwell,
            window: s.impedance.window,
            model: match s.impedance.model {
                Model::K => "K",
                Model::KB => "KB",
                Model::KBM => "KBM",
            }
            .to_string(),
            constrained_ratio: s.constrained_ratio,
            min_segment: s.min_segment,
            onset_sigmas: s.onset_sigmas,
            force_bias: det.free_space.bias,
            force_noise: det.noise,
            sample_rate: 1.0 / rec.dt,
            path_rate: s.path_rate,
            bias_source: Some(det.free_space.source),
            bias_drift: Some(det.free_space.drift),
            settings: Some(s.clone()),
            stream_delay: None,
        },
        source: Source::default(),
        start_pose: rec.p[0],
    };
    program.validate()?;
    Ok((program, analysis, delay))
}
