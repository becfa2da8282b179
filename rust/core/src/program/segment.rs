//! Segmentation: a demonstration `(t, p, f)` → a [`TaskProgram`].
//!
//! 1. Impedance estimate (per window `K`) and its SVD per window.
//! 2. Contact from the force: bias and noise of free space, hysteresis
//!    `f_on > f_off` with a minimum dwell, then each boundary moved to the
//!    force onset / release (the estimator lags by half a window; the force
//!    does not).
//! 3. Inside each contact, windows lying wholly inside it are labelled by
//!    their number of constrained directions ([`surface_count`]); their
//!    runs are only proposals of where the constrained set changes.
//! 4. Each proposed part gets one pooled fit over all of its samples
//!    ([`pooled_constraint`]: friction along the sliding velocity removed,
//!    sticking and turning samples left out), which sees the normal's
//!    micro-motion that a single window misses. Neighbouring parts whose
//!    pooled constraints agree, or of which one cannot tell, are merged and
//!    fitted again; the boundaries between the remaining parts are refined
//!    ([`refine_internal`]); the normal's sign comes from the mean contact
//!    force. A part too short to fit falls back to the windows' [`aggregate`].

use super::build::{contact_segment, free_segment, refine_internal, set_exits, RefineCtx};
use super::config::{Analysis, SegmentConfig};
use super::constraints::{aggregate, count, stable_runs, surface_count, window_svds, WindowSvd};
use super::contact::{
    force_stats, free_mask, hysteresis_intervals, magnitude, quantile, quiet_samples, refine_boundaries,
};
use super::pooled::{pooled_constraint, span_angle_deg, PoolSettings, Pooled, Recording};
use super::types::{AnalysisParams, Segment, Source, TaskProgram};
use crate::error::Result;
use crate::estimation::impedance::{estimate_impedance, Model};
use crate::estimation::savgol::SavGol;

fn rows(x: &[f64]) -> Vec<[f64; 3]> {
    x.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Unit direction of the mean of `f − bias`.
fn mean_direction(f: &[[f64; 3]], bias: &[f64; 3]) -> [f64; 3] {
    let m: [f64; 3] = std::array::from_fn(|a| f.iter().map(|x| x[a] - bias[a]).sum::<f64>());
    let n = dot(&m, &m).sqrt().max(f64::MIN_POSITIVE);
    m.map(|x| x / n)
}

/// Two neighbouring parts of a contact are one when their pooled
/// constraints agree (as many directions, spans within 5°), or when either
/// cannot tell (no fit, or a count not settled by the motion).
fn agree(a: &Option<Pooled>, b: &Option<Pooled>) -> bool {
    match (a, b) {
        (Some(x), Some(y)) => {
            let (dx, dy) = (&x.constraint.directions, &y.constraint.directions);
            !x.conclusive || !y.conclusive || (dx.len() == dy.len() && span_angle_deg(dx, dy) < 5.0)
        }
        _ => true,
    }
}

/// Segments a demonstration into a [`TaskProgram`] (see the module docs).
/// `t` (N), `p` and `f` (N,3) row-major, `t` uniform. The program's
/// `source` is left empty for the caller to fill.
pub fn segment(t: &[f64], p: &[f64], f: &[f64], cfg: &SegmentConfig) -> Result<TaskProgram> {
    analyze(t, p, f, cfg).map(|(prog, _)| prog)
}

/// [`segment`] and the per-sample [`Analysis`] behind it.
pub fn analyze(t: &[f64], p: &[f64], f: &[f64], cfg: &SegmentConfig) -> Result<(TaskProgram, Analysis)> {
    cfg.check()?;
    let est = estimate_impedance(t, p, f, None, &cfg.impedance)?;
    let (n, dt, w) = (t.len(), est.dt, est.window_samples);
    let (p3, f3) = (rows(p), rows(f));

    // 2. Contact from the force.
    let dwell_n = ((cfg.dwell / dt).round() as usize).max(2);
    let thresholds = |noise: f64, scale: f64| {
        // A force that is exactly zero (a recording without a sensor signal)
        // has no noise and no scale: a nanonewton floor keeps the automatic
        // f_on > f_off and finds no contact there.
        let on = cfg.f_on.unwrap_or_else(|| (10.0 * noise).max(0.1 * scale).max(1e-9));
        (on, cfg.f_off.unwrap_or(0.5 * on))
    };
    let mut stats = force_stats(&f3, &quiet_samples(&f3));
    if let Some(b) = cfg.force_bias {
        stats = force_stats(&f3, &vec![true; n]);
        stats.bias = b;
    }
    let (mut f_on, mut f_off) = thresholds(stats.noise, stats.scale);
    let mut m = magnitude(&f3, &stats.bias);
    let mut raw = hysteresis_intervals(&m, f_on, f_off, dwell_n);
    if cfg.force_bias.is_none() {
        let free: Vec<bool> = free_mask(n, &raw, w / 2)
            .iter()
            .zip(&m)
            .map(|(&fr, &x)| fr && x < f_off)
            .collect();
        if free.iter().filter(|&&x| x).count() > 10 {
            stats = force_stats(&f3, &free);
            (f_on, f_off) = thresholds(stats.noise, stats.scale);
            m = magnitude(&f3, &stats.bias);
            raw = hysteresis_intervals(&m, f_on, f_off, dwell_n);
        }
    }
    // The boundaries go to where the force leaves the noise. A noisy sensor
    // (the level above 3 % of the force scale: a slow release plateaus
    // near 1 N) refines on a moving average of at most 20 ms, which brings
    // the level down toward that fraction; dips shorter than 5 ms are noise.
    let sigma_level = (cfg.onset_sigmas * stats.noise).max(1e-3 * f_on);
    let floor = 0.03 * stats.scale;
    let max_smooth = ((0.02 / dt).round() as usize).max(1);
    let smooth = if floor > 0.0 && sigma_level > floor {
        ((sigma_level / floor).powi(2).ceil().min(max_smooth as f64) as usize).max(1)
    } else {
        1
    };
    let level = sigma_level / (smooth as f64).sqrt();
    let sustain = ((0.005 / dt).round() as usize).max(2);
    let mut contacts: Vec<(usize, usize)> = Vec::new();
    for (a, b) in refine_boundaries(&f3, &stats.bias, &raw, level, smooth, sustain) {
        match contacts.last_mut() {
            Some(last) if a <= last.1 + 1 => last.1 = b,
            _ => contacts.push((a, b.max(a + 1).min(n - 1))),
        }
    }

    // 1./3. Window SVDs and classification.
    let strong = window_svds(&est.k, &est.identifiable);
    // Fallback for contacts without identifiable windows (too stiff, too
    // light or too noisy for the excitation test): full-rank, well-conditioned
    // windows; their stiffness is biased low (errors in variables), so such
    // segments are marked not identified.
    let usable: Vec<bool> = (0..n)
        .map(|i| est.rank[i] == est.n_regressors && est.cond[i] < cfg.impedance.cond_max)
        .collect();
    let weak = window_svds(&est.k, &usable);
    let half = w / 2;
    let inside = |svds: &[Option<WindowSvd>], a: usize, b: usize| -> Vec<usize> {
        let lo = a + half;
        let hi = (b + 1 + half).checked_sub(w);
        match hi {
            Some(hi) if hi >= lo => (lo..=hi).filter(|&i| svds[i].is_some()).collect(),
            _ => (a..=b).filter(|&i| svds[i].is_some()).collect(),
        }
    };
    let s_ref_of = |svds: &[Option<WindowSvd>], idx: &[usize]| {
        let mut s: Vec<f64> = idx.iter().filter_map(|&i| svds[i].map(|x| x.s[0])).collect();
        quantile(&mut s, 0.5)
    };
    let all_inside: Vec<usize> = contacts.iter().flat_map(|&(a, b)| inside(&strong, a, b)).collect();
    let s_ref_all = s_ref_of(&strong, &all_inside);
    let step = ((1.0 / (cfg.path_rate * dt)).round() as usize).max(1);
    let min_run = ((cfg.min_segment / dt).round() as usize).max(1);
    let ratio = cfg.constrained_ratio;

    // Smoothed positions and velocities for the pooled fits.
    let order = cfg.impedance.derivative_order;
    let sg_half = ((cfg.impedance.derivative_window / dt / 2.0).round() as usize).max(order / 2 + 1);
    let sg = SavGol::new(sg_half, order)?;
    let ps3 = rows(&sg.apply(p, n, 3, 0, dt)?);
    let vs3 = rows(&sg.apply(p, n, 3, 1, dt)?);
    let rec = Recording {
        p: &ps3,
        v: &vs3,
        f: &f3,
        bias: &stats.bias,
        excited: &est.excited,
        noise_std: est.noise_std,
    };
    let pool_cfg = PoolSettings {
        ratio,
        push_share: cfg.push_share,
        snr: cfg.impedance.excitation_snr,
        margin: half,
        correlation: 2 * sg_half + 1,
    };
    let mut segments: Vec<Segment> = Vec::new();
    let mut prev = 0usize;
    for &(a, b) in &contacts {
        let u = mean_direction(&f3[a..=b], &stats.bias);
        let label = |svds: &[Option<WindowSvd>]| -> (Vec<usize>, Vec<Option<usize>>) {
            let idx = inside(svds, a, b);
            let s_ref = s_ref_of(svds, &idx);
            let labels = idx
                .iter()
                .map(|&i| {
                    // The push over the whole contact (stroke friction
                    // averages out) or over the window itself (a surface
                    // added or left inside the contact): friction is bounded
                    // by μ F_n in both.
                    let lo = i.saturating_sub(half).max(a);
                    let hi = (i.saturating_sub(half) + w).min(b + 1).max(lo + 1);
                    let u_win = mean_direction(&f3[lo..hi], &stats.bias);
                    svds[i].and_then(|x: WindowSvd| {
                        surface_count(&x, ratio, s_ref, &u, cfg.push_share)
                            .or_else(|| surface_count(&x, ratio, s_ref, &u_win, cfg.push_share))
                    })
                })
                .collect();
            (idx, labels)
        };
        let (mut svds, mut identified) = (&strong, true);
        let (mut idx, mut labels) = label(svds);
        if labels.iter().all(Option::is_none) {
            (svds, identified) = (&weak, false);
            (idx, labels) = label(svds);
        }
        let runs = stable_runs(&labels, min_run.min(idx.len().max(1)));
        // Sub-segments: boundaries half-way between consecutive runs.
        let mut subs: Vec<(usize, usize, usize, Vec<usize>)> = Vec::new();
        for (j, r) in runs.iter().enumerate() {
            let start = if j == 0 {
                a
            } else {
                (idx[runs[j - 1].1] + idx[r.0]) / 2 + 1
            };
            let end = runs.get(j + 1).map_or(b, |nx| (idx[r.1] + idx[nx.0]) / 2);
            let used: Vec<usize> = (r.0..=r.1)
                .filter(|&k| labels[k] == Some(r.2))
                .map(|k| idx[k])
                .collect();
            subs.push((start, end, r.2, used));
        }
        if subs.is_empty() {
            subs.push((a, b, 1, Vec::new()));
        }
        if a > prev {
            segments.push(free_segment(t, &p3, prev, a, step));
        }
        // Each run's constraint from one pooled fit over it; neighbours that
        // agree, or of which one cannot tell (its next direction never moved
        // enough to show it is soft), become one part and are fitted again.
        let pool = |s: usize, e: usize| pooled_constraint(&rec, (s, e), &pool_cfg);
        let mut parts: Vec<(usize, usize, Option<Pooled>)> = subs.iter().map(|s| (s.0, s.1, pool(s.0, s.1))).collect();
        while let Some(j) = (1..parts.len()).find(|&j| agree(&parts[j - 1].2, &parts[j].2)) {
            let (s0, e1) = (parts[j - 1].0, parts[j].1);
            parts[j - 1] = (s0, e1, pool(s0, e1));
            parts.remove(j);
        }
        // The boundaries between parts moved to the onset / release of the
        // force along the direction that changes, then each part fitted over
        // its refined span (a fit straddling a slide into a wall mixes both).
        if parts.len() > 1 {
            let r = &RefineCtx {
                p: &p3,
                f: &f3,
                bias: &stats.bias,
                window: w,
            };
            for j in 1..parts.len() {
                let (lo, hi) = (parts[j - 1].0 + 2, parts[j].1.saturating_sub(1));
                if let (Some(c0), Some(c1)) = (&parts[j - 1].2, &parts[j].2) {
                    let cut = refine_internal(
                        r,
                        (&c0.constraint, &c0.samples),
                        (&c1.constraint, &c1.samples),
                        parts[j].0,
                        lo,
                        hi,
                    );
                    parts[j - 1].1 = cut - 1;
                    parts[j].0 = cut;
                }
            }
            for part in parts.iter_mut() {
                let count = part.2.as_ref().map(|x| x.constraint.directions.len());
                if let Some(new) = pool(part.0, part.1).filter(|x| Some(x.constraint.directions.len()) == count) {
                    part.2 = Some(new);
                }
            }
        }
        for (start, end, pooled) in parts {
            // Without a pooled fit (too short a contact): the windows' aggregate.
            let (con, ok) = match pooled {
                Some(x) => (Some(x.constraint), x.identified),
                None => {
                    let inner: Vec<usize> = (start..=end).filter(|&i| svds[i].is_some()).collect();
                    (aggregate(svds, &est.k, &inner, 1), identified)
                }
            };
            segments.push(contact_segment(t, &p3, &f3, &stats.bias, (start, end), con, ok, step));
        }
        prev = b;
    }
    if prev < n - 1 || segments.is_empty() {
        segments.push(free_segment(t, &p3, prev, n - 1, step));
    }
    set_exits(&mut segments, f_on, f_off, cfg.dwell);

    let mut contact_mask = vec![false; n];
    for &(a, b) in &contacts {
        contact_mask[a..=b].iter_mut().for_each(|x| *x = true);
    }
    let mut raw_mask = vec![false; n];
    for &(a, b) in &raw {
        raw_mask[a..=b].iter_mut().for_each(|x| *x = true);
    }
    let analysis = Analysis {
        contact: contact_mask,
        raw_contact: raw_mask,
        force_magnitude: m,
        singular_values: strong.iter().map(|s| s.map_or([f64::NAN; 3], |x| x.s)).collect(),
        n_constrained: strong
            .iter()
            .map(|s| {
                s.map_or(0, |x| {
                    if s_ref_all.is_finite() {
                        count(&x, ratio, s_ref_all) as u8
                    } else {
                        0
                    }
                })
            })
            .collect(),
        estimate: est,
    };
    let program = TaskProgram {
        segments,
        analysis: AnalysisParams {
            f_on,
            f_off,
            dwell: cfg.dwell,
            window: cfg.impedance.window,
            model: match cfg.impedance.model {
                Model::K => "K",
                Model::KB => "KB",
                Model::KBM => "KBM",
            }
            .to_string(),
            constrained_ratio: ratio,
            min_segment: cfg.min_segment,
            onset_sigmas: cfg.onset_sigmas,
            force_bias: stats.bias,
            force_noise: stats.noise,
            sample_rate: 1.0 / dt,
            path_rate: cfg.path_rate,
        },
        source: Source::default(),
        start_pose: p3[0],
    };
    program.validate()?;
    Ok((program, analysis))
}
