//! Finding contact (DESIGN.md § Segmentation): force hysteresis
//! (`f_on > f_off`, minimum dwell) on the force *above the free-space
//! force* ([`FreeSpaceForce`]), and the physical test that the tool is on a
//! surface at all: a push while the tool moves far out along the surface's
//! normal (lifted between two wipes while the hand still presses lightly, a
//! guided reach) is not contact, nor is a force interval whose tool moves
//! mostly along the force (a hand dragging it: a surface pushes across the
//! motion it allows).
//!
//! The free-space force and the contacts are found together, three times
//! at most: a first guess of free space (the quietest samples) gives
//! contacts, the samples well away from them measure the free-space force
//! again, and so on. Free space counts as *measured* only when some free
//! part has the tool off the surface of a neighbouring contact (or the
//! recording has no contact): a recording cut to the contact, whose
//! quietest samples are a light push on the same surface, gets no
//! free-space force removed (`bias_source: none`).

use super::free_space::{BiasSource, FreeSpaceForce};
use super::recording::{white_noise, Recording};
use super::settings::{AnalysisSettings, FreeSpaceModel};
use super::surface::{fit_surface, pressed_samples, SurfaceFit};
use super::vec::{dot, norm};

/// `q`-quantile (0..1) of `v` (by selection; `v` is reordered); NaN if empty.
pub fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let k = ((v.len() - 1) as f64 * q).round() as usize;
    let (_, x, _) = v.select_nth_unstable_by(k, |a, b| a.total_cmp(b));
    *x
}

/// Maximal runs `(first, last)` (inclusive) of `true` in `mask`.
pub fn runs(mask: &[bool]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &m) in mask.iter().enumerate() {
        match (m, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, mask.len() - 1));
    }
    out
}

/// Contact intervals `(first, last)` sample (inclusive) by hysteresis on `m`:
/// on at `m ≥ f_on`, off after `m < f_off`; contacts shorter than `dwell`
/// samples are dropped and gaps shorter than `dwell` bridged.
pub fn hysteresis_intervals(m: &[f64], f_on: f64, f_off: f64, dwell: usize) -> Vec<(usize, usize)> {
    let mut raw = Vec::new();
    let mut start = None;
    for (i, &x) in m.iter().enumerate() {
        match start {
            None if x >= f_on => start = Some(i),
            Some(s) if x < f_off => {
                raw.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        raw.push((s, m.len() - 1));
    }
    merge_gaps(&raw, dwell)
}

/// `intervals` with gaps shorter than `gap` samples bridged and, after
/// that, intervals shorter than `gap` dropped.
pub fn merge_gaps(intervals: &[(usize, usize)], gap: usize) -> Vec<(usize, usize)> {
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for &(a, b) in intervals {
        match merged.last_mut() {
            Some(last) if a <= last.1 + gap => last.1 = last.1.max(b),
            _ => merged.push((a, b)),
        }
    }
    merged.retain(|&(a, b)| b - a + 1 >= gap.max(1));
    merged
}

/// Force magnitudes `|r|`.
pub fn magnitude(r: &[[f64; 3]]) -> Vec<f64> {
    r.iter().map(norm).collect()
}

/// What the detection found.
#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    /// Contacts `(first, last)` (inclusive), before the boundary refinement.
    pub contacts: Vec<(usize, usize)>,
    /// Contacts by the force hysteresis alone.
    pub raw: Vec<(usize, usize)>,
    /// The free-space force.
    pub free_space: FreeSpaceForce,
    /// Contact-on threshold used, N.
    pub f_on: f64,
    /// Contact-off threshold used, N.
    pub f_off: f64,
    /// White force noise σ of free space, N.
    pub noise: f64,
    /// 95th percentile of the force above free space, N.
    pub scale: f64,
    /// The surface of each hysteresis contact and the height above it that
    /// still touches it, m (the off-surface test).
    pub surfaces: Vec<(SurfaceFit, f64)>,
}

/// How far above a surface's level the tool may be and still touch it, m
/// ([`SurfaceFit::tolerance`]).
pub fn surface_tolerance(fit: &SurfaceFit, noise_along: f64, s: &AnalysisSettings) -> f64 {
    fit.tolerance(noise_along, s)
}

/// Contacts cut where the tool left their surfaces.
struct SurfaceSplit {
    /// The on-surface runs of every contact.
    contacts: Vec<(usize, usize)>,
    /// Per sample of a contact or a free neighbour: off that contact's surface.
    off: Vec<Option<bool>>,
    /// Each contact's surface and off-surface height.
    surfaces: Vec<(SurfaceFit, f64)>,
}

/// Splits each contact where the tool is off its surface: the surface of
/// the contact's firmly pressed samples, the tool farther above it than
/// [`surface_tolerance`]. Also reports whether a sample is off the surface
/// of the contact it lies in or next to (`off[i]`).
fn split_off_surface(
    rec: &Recording,
    r: &[[f64; 3]],
    contacts: &[(usize, usize)],
    dwell: usize,
    s: &AnalysisSettings,
) -> SurfaceSplit {
    let n = rec.len();
    let mut off: Vec<Option<bool>> = vec![None; n];
    let mut out = Vec::new();
    let mut surfaces = Vec::new();
    for (k, &(a, b)) in contacts.iter().enumerate() {
        let pressed = pressed_samples(r, a, b, s);
        let Some(fit) = fit_surface(rec, r, &pressed, s) else {
            out.push((a, b));
            continue;
        };
        let tol = surface_tolerance(&fit, rec.position_noise_along(&fit.normal), s);
        let height = |i: usize| dot(&rec.ps[i], &fit.normal) - fit.level;
        // The free neighbours on either side, for the free-space test.
        let lo = contacts.get(k.wrapping_sub(1)).map_or(0, |c| c.1 + 1);
        let hi = contacts.get(k + 1).map_or(n - 1, |c| c.0 - 1);
        // Away from the surface either way (a tool cannot be far inside it:
        // a force sign reversed puts the "normal" into the surface).
        for (i, o) in off.iter_mut().enumerate().take(hi + 1).skip(lo) {
            let away = height(i).abs() > tol;
            *o = Some(o.unwrap_or(false) || away);
        }
        // Off the surface only for at least `min_segment`: a shorter lift is
        // a touch that varied (a compliant tool's light moment), not a departure.
        let mut on: Vec<bool> = (a..=b).map(|i| height(i) <= tol).collect();
        let shortest = rec.samples(s.min_segment, 1);
        for (x, y) in runs(&on.iter().map(|&o| !o).collect::<Vec<bool>>()) {
            if y + 1 - x < shortest {
                on[x..=y].iter_mut().for_each(|o| *o = true);
            }
        }
        out.extend(
            runs(&on)
                .into_iter()
                .map(|(x, y)| (a + x, a + y))
                .filter(|&(x, y)| y + 1 - x >= dwell),
        );
        surfaces.push((fit, tol));
    }
    SurfaceSplit {
        contacts: out,
        off,
        surfaces,
    }
}

/// A hand dragging the tool, not a contact (`AnalysisSettings::drag_share`):
/// most of the interval's samples move along its force, one way. (A
/// compliant tool moves along the force too, as the push rises and falls:
/// both ways, about as often.)
fn is_drag(rec: &Recording, r: &[[f64; 3]], (a, b): (usize, usize), s: &AnalysisSettings) -> bool {
    let net: i64 = (a..=b)
        .map(|i| {
            let (sp, fm) = (norm(&rec.v[i]), norm(&r[i]));
            let c = if sp > s.slide_speed_min && fm > 0.0 {
                dot(&rec.v[i], &r[i]) / (sp * fm)
            } else {
                0.0
            };
            i64::from(c > s.drag_alignment) - i64::from(c < -s.drag_alignment)
        })
        .sum();
    net.unsigned_abs() as f64 >= s.drag_share * (b + 1 - a) as f64
}

/// The first guess of the free-space force: in every block of
/// `quiet_block` seconds, the median of its quietest `quiet_fraction` of
/// samples (by force magnitude), interpolated between the blocks' centres
/// (a slowly erring force estimate is followed from the start).
fn quiet_guess(rec: &Recording, s: &AnalysisSettings) -> FreeSpaceForce {
    let n = rec.len();
    let block = rec.samples(s.quiet_block, 10).min(n);
    let mags = magnitude(&rec.f);
    let mut quiet = vec![false; n];
    for start in (0..n).step_by(block) {
        let end = (start + block).min(n);
        let (start, end) = if end - start < block / 2 && start > 0 {
            (n.saturating_sub(block), n)
        } else {
            (start, end)
        };
        let mut m = mags[start..end].to_vec();
        let level = quantile(&mut m, s.quiet_fraction);
        for i in start..end {
            quiet[i] |= mags[i] <= level;
        }
    }
    let mut guess = FreeSpaceForce::measure(&rec.f, &quiet, FreeSpaceModel::Drift, block, block)
        .unwrap_or_else(|| FreeSpaceForce::none(n));
    guess.source = BiasSource::FreeSpace;
    guess
}

/// One pass: the contacts above the free-space force `fs` (whose white
/// noise is `noise`), with the force magnitude above it and each sample's
/// off-surface mark (see [`SurfaceSplit`]).
fn detect_once(
    rec: &Recording,
    fs: &FreeSpaceForce,
    noise: f64,
    dwell: usize,
    s: &AnalysisSettings,
) -> (Detection, Vec<f64>, Vec<Option<bool>>) {
    let r = fs.residual(&rec.f);
    let m = magnitude(&r);
    let mut sorted = m.clone();
    let scale = quantile(&mut sorted, 0.95);
    let f_on = s
        .f_on
        .unwrap_or_else(|| (s.on_noise_sigmas * noise).max(s.on_scale_fraction * scale).max(1e-9));
    let f_off = s.f_off.unwrap_or(s.off_fraction * f_on);
    let raw = hysteresis_intervals(&m, f_on, f_off, dwell);
    // Each piece against its own surface again: a contact that merged
    // several presses (a slowly erring force estimate) spans a wide
    // surface, and a lift tolerance to match; its pieces do not.
    let mut split = split_off_surface(rec, &r, &raw, dwell, s);
    for _ in 0..2 {
        let again = split_off_surface(rec, &r, &split.contacts, dwell, s);
        let done = again.contacts == split.contacts;
        split = again;
        if done {
            break;
        }
    }
    let SurfaceSplit {
        contacts,
        off,
        surfaces,
    } = split;
    let contacts: Vec<(usize, usize)> = contacts.into_iter().filter(|&c| !is_drag(rec, &r, c, s)).collect();
    let det = Detection {
        contacts,
        raw,
        free_space: fs.clone(),
        f_on,
        f_off,
        noise,
        scale,
        surfaces,
    };
    (det, m, off)
}

/// Finds the contacts and the free-space force (module docs).
pub fn detect(rec: &Recording, s: &AnalysisSettings) -> Detection {
    let n = rec.len();
    let dwell = rec.samples(s.dwell, 2);
    let margin = rec.samples(s.free_margin, 0);
    let measured = s.force_bias.is_none() && s.free_space != FreeSpaceModel::None;
    let mut fs = match (s.force_bias, s.free_space) {
        (Some(b), _) => FreeSpaceForce::given(n, b),
        (None, FreeSpaceModel::None) => FreeSpaceForce::none(n),
        _ => quiet_guess(rec, s),
    };
    let mut noise = rec.force_noise;
    let mut last: Option<Detection> = None;
    for _ in 0..4 {
        let (det, m, off) = detect_once(rec, &fs, noise, dwell, s);
        if !measured
            || last
                .as_ref()
                .is_some_and(|l| l.contacts == det.contacts && l.raw == det.raw)
        {
            return det;
        }
        // Free space: away from every contact (and its transients), below f_off.
        let mut free = vec![true; n];
        for &(a, b) in det.raw.iter().chain(&det.contacts) {
            free[a.saturating_sub(margin)..=(b + margin).min(n - 1)]
                .iter_mut()
                .for_each(|x| *x = false);
        }
        for (x, &mi) in free.iter_mut().zip(&m) {
            *x &= mi < det.f_off;
        }
        // A free part lasts at least `free_margin`: the noise's dips of a
        // light contact's plateau under `f_off` are not free space.
        let shortest = rec.samples(s.free_margin, 2);
        for (a, b) in runs(&free) {
            if b + 1 - a < shortest {
                free[a..=b].iter_mut().for_each(|x| *x = false);
            }
        }
        let off_surface = det.raw.is_empty() || (0..n).any(|i| free[i] && off[i] == Some(true));
        let window = rec.samples(s.baseline_window, 1);
        let edge = rec.samples(s.baseline_edge, 1);
        fs = if off_surface {
            match FreeSpaceForce::measure(&rec.f, &free, s.free_space, window, edge) {
                Some(new) => {
                    noise = white_noise(&rec.f, |i| free[i]);
                    new
                }
                None => FreeSpaceForce::none(n),
            }
        } else {
            FreeSpaceForce::none(n)
        };
        if fs.source == BiasSource::None {
            noise = rec.force_noise;
        }
        last = Some(det);
    }
    detect_once(rec, &fs, noise, dwell, s).0
}
