//! Contacts of one recording on one surface, fitted as one.
//!
//! Four words written on one board are four contacts on one plane. A word
//! that is a single straight stroke cannot pin the board's tilt about the
//! stroke by itself (see [`surface`](super::surface)); the same board under
//! the other words can. Single-surface contact parts whose firmly pressed
//! samples lie on another part's plane — their median height off it within
//! the [`surface_tolerance`] of both bands, and, where a part pins its own
//! normal, that normal within `new_surface_deg` or the combined standard
//! errors (`significance_sigmas`) — are grouped, and each group is
//! fitted once with a common plane (not each contact about its own centre:
//! the distance between the contacts is what sharpens the tilt). A group's
//! fit replaces its members' normals where some member's own sliding path
//! pins its plane.

use super::constraint::PartConstraint;
use super::detection::{quantile, surface_tolerance};
use super::recording::Recording;
use super::settings::AnalysisSettings;
use super::surface::{fit_surface_with, SurfaceFit};
use super::vec::{angle_deg, dot};

fn median_height(rec: &Recording, idx: &[usize], n: &[f64; 3]) -> f64 {
    let mut h: Vec<f64> = idx.iter().map(|&i| dot(&rec.ps[i], n)).collect();
    quantile(&mut h, 0.5)
}

fn fit_group(rec: &Recording, r: &[[f64; 3]], fits: &[&SurfaceFit], s: &AnalysisSettings) -> Option<SurfaceFit> {
    let mut idx: Vec<usize> = fits.iter().flat_map(|f| f.samples.iter().copied()).collect();
    let mut slide: Vec<usize> = fits.iter().flat_map(|f| f.slide.iter().copied()).collect();
    idx.sort_unstable();
    idx.dedup();
    slide.sort_unstable();
    slide.dedup();
    fit_surface_with(rec, r, &idx, &slide, s)
}

fn fits_plane(rec: &Recording, g: &SurfaceFit, m: &SurfaceFit, s: &AnalysisSettings) -> bool {
    let noise = rec.position_noise_along(&g.normal);
    let tol = surface_tolerance(if g.band >= m.band { g } else { m }, noise, s);
    if (median_height(rec, &m.samples, &g.normal) - g.level).abs() > tol {
        return false;
    }
    // Two planes that pin their normals are one unless they turn by more
    // than a new surface does, significantly (as inside one contact).
    if m.pinned {
        let a = angle_deg(&m.normal, &g.normal);
        let se = m.normal_se_deg.hypot(g.normal_se_deg);
        return a <= s.new_surface_deg.max(s.significance_sigmas * se);
    }
    true
}

/// Groups the single-surface sliding parts of `parts` that lie on one plane
/// and gives each member of a group that pins its plane the group's normal
/// (module docs). Returns the number of parts changed.
pub fn pool_coplanar(rec: &Recording, r: &[[f64; 3]], parts: &mut [PartConstraint], s: &AnalysisSettings) -> usize {
    let mut order: Vec<usize> = (0..parts.len())
        .filter(|&k| parts[k].directions.len() == 1 && parts[k].surface.as_ref().is_some_and(|f| f.sliding))
        .collect();
    // The best-determined first: a pinned plane, then the smallest error.
    order.sort_by(|&x, &y| {
        let key = |k: usize| {
            let f = parts[k]
                .surface
                .as_ref()
                .map_or((true, f64::INFINITY), |f| (!f.pinned, f.normal_se_deg));
            f
        };
        key(x).partial_cmp(&key(y)).unwrap_or(std::cmp::Ordering::Equal)
    });
    let mut grouped = vec![false; parts.len()];
    let mut changed = 0;
    for (pos, &k) in order.iter().enumerate() {
        if grouped[k] {
            continue;
        }
        grouped[k] = true;
        let Some(first) = parts[k].surface.clone() else {
            continue;
        };
        let mut members = vec![k];
        let mut group = first.clone();
        for &j in &order[pos + 1..] {
            let Some(m) = parts[j].surface.as_ref() else { continue };
            if grouped[j] || !fits_plane(rec, &group, m, s) {
                continue;
            }
            let fits: Vec<&SurfaceFit> = members
                .iter()
                .chain(std::iter::once(&j))
                .filter_map(|&x| parts[x].surface.as_ref())
                .collect();
            if let Some(g) = fit_group(rec, r, &fits, s) {
                members.push(j);
                grouped[j] = true;
                group = g;
            }
        }
        // The group pins its plane when a member's own path does (the fit of
        // several contacts only sharpens it).
        let pinned = members
            .iter()
            .any(|&m| parts[m].surface.as_ref().is_some_and(|f| f.pinned));
        if members.len() < 2 || !pinned || s.significance_sigmas * group.normal_se_deg > s.normal_tolerance_deg {
            continue;
        }
        for &m in &members {
            let p = &mut parts[m];
            let n = if dot(&group.normal, &p.directions[0]) < 0.0 {
                group.normal.map(|x| -x)
            } else {
                group.normal
            };
            p.directions = vec![n];
            p.normal_se_deg = group.normal_se_deg;
            p.identified = true;
            p.reason = None;
            if let Some(e) = &p.errors {
                let k = e.stiffness(&n).max(0.0);
                p.stiffness = vec![k];
                p.stiffness_interval = super::constraint::interval(k, e.stiffness_se(&n));
            }
            changed += 1;
        }
    }
    changed
}
