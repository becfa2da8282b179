//! One contact cut where its set of constrained directions changes (a wall
//! added to a table, an edge left), and only there.
//!
//! 1. Windows lying wholly inside the contact are labelled by their number
//!    of constrained directions ([`surface_count`]); their stable runs are
//!    only *proposals* of where the set changes.
//! 2. Each proposed part gets one pooled stiffness fit ([`pooled_constraint`])
//!    and one surface fit ([`fit_surface`]), and from both its stated
//!    constraint ([`decide`]).
//! 3. Neighbouring parts that touch the same surfaces ([`same_surface`]:
//!    a count change needs both counts settled, a turn of the normal must
//!    exceed `new_surface_deg` and the combined standard errors) are merged
//!    and decided again.
//! 4. The boundaries between the remaining parts move to where the tool
//!    meets or leaves the added surface ([`refine_internal`]), and each part
//!    is decided once more over its refined span.

use super::build::{refine_internal, RefineCtx};
use super::constraint::{decide, same_surface, PartConstraint};
use super::detection::quantile;
use super::pooled::{pooled_constraint, PoolInput, PoolSettings, Pooled};
use super::recording::Recording;
use super::settings::AnalysisSettings;
use super::surface::fit_surface;
use super::vec::norm;
use super::windows::{aggregate, stable_runs, surface_count, WindowSvd};

/// The windows' view of the recording, shared by every contact.
pub struct Windows<'a> {
    /// SVD of every identifiable window.
    pub strong: &'a [Option<WindowSvd>],
    /// SVD of every full-rank, well-conditioned window (the fallback).
    pub weak: &'a [Option<WindowSvd>],
    /// Each window's stiffness.
    pub k: &'a [[[f64; 3]; 3]],
    /// Window length, samples.
    pub w: usize,
}

/// A contact part: its span (inclusive) and stated constraint.
#[derive(Clone, Debug)]
pub struct Part {
    /// First sample.
    pub start: usize,
    /// Last sample.
    pub end: usize,
    /// The constraint.
    pub constraint: PartConstraint,
    /// The stiffness fit behind it.
    pub pooled: Option<Pooled>,
}

/// What cutting a contact needs.
pub struct PartCtx<'a> {
    /// The recording.
    pub rec: &'a Recording<'a>,
    /// The force with the free-space force removed.
    pub r: &'a [[f64; 3]],
    /// The windows.
    pub windows: Windows<'a>,
    /// The stiffness fit's input.
    pub pool: PoolInput<'a>,
    /// The stiffness fit's settings.
    pub pool_settings: PoolSettings,
    /// The analysis settings.
    pub settings: &'a AnalysisSettings,
}

impl PartCtx<'_> {
    /// The windows lying wholly inside `a..=b` (all of them in a short contact).
    pub fn inside_windows(&self, svds: &[Option<WindowSvd>], a: usize, b: usize) -> Vec<usize> {
        let (w, half) = (self.windows.w, self.windows.w / 2);
        let lo = a + half;
        match (b + 1 + half).checked_sub(w) {
            Some(hi) if hi >= lo => (lo..=hi).filter(|&i| svds[i].is_some()).collect(),
            _ => (a..=b).filter(|&i| svds[i].is_some()).collect(),
        }
    }

    /// Window labels of the contact `a..=b` with mean push `u`.
    fn labels(&self, svds: &[Option<WindowSvd>], a: usize, b: usize, u: &[f64; 3]) -> (Vec<usize>, Vec<Option<usize>>) {
        let s = self.settings;
        let (w, half) = (self.windows.w, self.windows.w / 2);
        let idx = self.inside_windows(svds, a, b);
        let mut top: Vec<f64> = idx.iter().filter_map(|&i| svds[i].map(|x| x.s[0])).collect();
        let s_ref = quantile(&mut top, 0.5);
        let labels = idx
            .iter()
            .map(|&i| {
                // The push over the whole contact or over the window itself
                // (a surface added or left inside the contact).
                let lo = i.saturating_sub(half).max(a);
                let hi = (i.saturating_sub(half) + w).min(b + 1).max(lo + 1);
                let u_win = mean_direction(&self.r[lo..hi]);
                svds[i].and_then(|x| {
                    surface_count(&x, s.constrained_ratio, s_ref, u, s.push_share)
                        .or_else(|| surface_count(&x, s.constrained_ratio, s_ref, &u_win, s.push_share))
                })
            })
            .collect();
        (idx, labels)
    }

    /// The part `a..=b` fitted and decided.
    fn part(&self, a: usize, b: usize, svds: &[Option<WindowSvd>], windows_identified: bool) -> Part {
        let pooled = pooled_constraint(&self.pool, (a, b), &self.pool_settings);
        let m = self.rec.smoothing;
        let idx: Vec<usize> = if b >= a + 4 * m {
            (a + m..=b - m).collect()
        } else {
            (a..=b).collect()
        };
        let surface = fit_surface(self.rec, self.r, &idx, self.settings);
        let inner: Vec<usize> = (a..=b).filter(|&i| svds[i].is_some()).collect();
        let agg = || aggregate(svds, self.windows.k, &inner, 1);
        let constraint = decide(
            pooled.as_ref(),
            surface.as_ref(),
            if pooled.is_none() { agg() } else { None },
            windows_identified,
            self.settings,
        );
        Part {
            start: a,
            end: b,
            constraint,
            pooled,
        }
    }

    /// The parts of the contact `a..=b` (module docs).
    pub fn parts(&self, a: usize, b: usize) -> Vec<Part> {
        let s = self.settings;
        let u = mean_direction(&self.r[a..=b]);
        let (mut svds, mut identified) = (self.windows.strong, true);
        let (mut idx, mut labels) = self.labels(svds, a, b, &u);
        if labels.iter().all(Option::is_none) {
            (svds, identified) = (self.windows.weak, false);
            (idx, labels) = self.labels(svds, a, b, &u);
        }
        let min_run = self.rec.samples(s.min_segment, 1);
        let runs = stable_runs(&labels, min_run.min(idx.len().max(1)));
        // Proposals: boundaries half-way between consecutive runs.
        let mut spans: Vec<(usize, usize)> = runs
            .iter()
            .enumerate()
            .map(|(j, r)| {
                let start = if j == 0 {
                    a
                } else {
                    (idx[runs[j - 1].1] + idx[r.0]) / 2 + 1
                };
                let end = runs.get(j + 1).map_or(b, |nx| (idx[r.1] + idx[nx.0]) / 2);
                (start, end)
            })
            .collect();
        if spans.is_empty() {
            spans.push((a, b));
        }
        let mut parts: Vec<Part> = spans.iter().map(|&(x, y)| self.part(x, y, svds, identified)).collect();
        while let Some(j) = (1..parts.len()).find(|&j| same_surface(&parts[j - 1].constraint, &parts[j].constraint, s))
        {
            let (x, y) = (parts[j - 1].start, parts[j].end);
            parts[j - 1] = self.part(x, y, svds, identified);
            parts.remove(j);
        }
        if parts.len() > 1 {
            self.refine_cuts(&mut parts, svds, identified);
        }
        // A cut moved next to the contact's end leaves a sliver shorter than
        // `min_segment`: it joins its longer neighbour.
        let len = |p: &Part| p.end + 1 - p.start;
        while let Some(j) = (0..parts.len()).find(|&j| parts.len() > 1 && len(&parts[j]) < min_run) {
            let k = if j == 0 {
                1
            } else if j + 1 == parts.len() || len(&parts[j - 1]) >= len(&parts[j + 1]) {
                j - 1
            } else {
                j + 1
            };
            let (x, y) = (parts[j.min(k)].start, parts[j.max(k)].end);
            parts[j.min(k)] = self.part(x, y, svds, identified);
            parts.remove(j.max(k));
        }
        parts
    }

    /// Moves the cuts between parts to where the added surface is met or
    /// left, and decides each part again over its refined span.
    fn refine_cuts(&self, parts: &mut [Part], svds: &[Option<WindowSvd>], identified: bool) {
        let ctx = RefineCtx {
            p: &self.rec.p,
            f: self.r,
            window: self.windows.w,
        };
        for j in 1..parts.len() {
            let (lo, hi) = (parts[j - 1].start + 2, parts[j].end.saturating_sub(1));
            if let (Some(c0), Some(c1)) = (&parts[j - 1].pooled, &parts[j].pooled) {
                let cut = refine_internal(
                    &ctx,
                    (&c0.constraint, &c0.samples),
                    (&c1.constraint, &c1.samples),
                    parts[j].start,
                    lo,
                    hi,
                );
                parts[j - 1].end = cut - 1;
                parts[j].start = cut;
            }
        }
        for part in parts.iter_mut() {
            let new = self.part(part.start, part.end, svds, identified);
            if new.constraint.directions.len() == part.constraint.directions.len() {
                *part = new;
            }
        }
    }
}

/// Unit direction of the sum of `x`.
fn mean_direction(x: &[[f64; 3]]) -> [f64; 3] {
    let mut m = [0.0; 3];
    for v in x {
        for a in 0..3 {
            m[a] += v[a];
        }
    }
    let n = norm(&m).max(f64::MIN_POSITIVE);
    m.map(|c| c / n)
}
