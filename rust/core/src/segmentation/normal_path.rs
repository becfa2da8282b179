//! A contact segment's normal along its path on a curved part
//! (`normal_path` in the program), from the friction-free push.
//!
//! The surface pushes the tool with `−f = n F_n + f_t`, and while the tool
//! slides Coulomb friction `f_t` lies along the sliding velocity, in the
//! tangent plane. So the push with its component along the sliding
//! velocity `v` removed, `g = −f − (−f·v̂) v̂`, is the normal force `n F_n`
//! itself, sample by sample — wherever the surface curves (the stiffness
//! `K` of a window sees only the average over it). `v` must be tangent:
//! the tip's own velocity is not (the penetration `F_n/K` changes with the
//! push, mm/s, which tilts a slow tip's velocity by degrees), so it is
//! taken of the contact point on the surface, `p − f/K` (the compliant
//! contact's tip sits `F/K` inside it, friction's elastic part included).
//! `K` is fitted here, on the samples where the tool stands still on the
//! surface (pressing, releasing, at a reversal): there the contact point
//! does not move, so `ṗ = ḟ/K` (least squares over those samples;
//! measured 2.05–2.16e4 N/m on the `curved` scene's 2e4). Samples whose
//! velocity leaves the tangent plane by more than 30° (a lift) are left
//! out, as are slow ones. While the tool sticks (at a stroke's reversal, while pressing)
//! friction can point anywhere in its cone: those samples are left out, and
//! as the tool does not move there, the surface under it does not turn
//! either; the gaps are filled from their neighbours along the path.
//!
//! The per-sample directions are averaged over a centred window of
//! [`NormalPathSettings::smoothing`] at the program's path samples. The
//! segment gets a `normal_path` only when the normal really turns: some
//! path normal lies more than [`NormalPathSettings::min_turn_deg`] from
//! the segment's normal, so a planar contact's program is unchanged.

use super::path::kept;
use super::vec::dot;
use crate::program::NormalPath;

/// The settings of the normal along the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalPathSettings {
    /// Half-width of the central difference giving the velocity, s (default 0.01).
    pub velocity_half_window: f64,
    /// Slowest speed at which a sample tells the normal, m/s (default 0.05;
    /// friction is along the velocity only while sliding, and a slow
    /// tip's velocity direction is the least certain).
    pub min_sliding_speed: f64,
    /// Fastest speed at which the tool stands still, for the fit of the
    /// contact's compliance, m/s (default 0.01).
    pub still_speed: f64,
    /// Largest `|v̂·û|` between the velocity and the push's direction (the
    /// sine of the velocity's angle out of the tangent plane; default 0.5).
    pub max_climb: f64,
    /// Smallest friction-free push a sample must carry, N (default 1).
    pub min_push: f64,
    /// Half-width of the centred average of the per-sample normals, s (default 0.05).
    pub smoothing: f64,
    /// A `normal_path` is given when some path normal lies more than this
    /// far from the segment's normal, degrees (default 3; a plane's path
    /// normals stay within 0.6° of its normal on the simulated scenes).
    pub min_turn_deg: f64,
}

impl Default for NormalPathSettings {
    fn default() -> Self {
        NormalPathSettings {
            velocity_half_window: 0.01,
            min_sliding_speed: 0.05,
            still_speed: 0.01,
            max_climb: 0.5,
            min_push: 1.0,
            smoothing: 0.05,
            min_turn_deg: 3.0,
        }
    }
}

fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| a[i] - b[i])
}

fn scale(a: &[f64; 3], s: f64) -> [f64; 3] {
    a.map(|x| x * s)
}

fn unit(a: &[f64; 3]) -> Option<[f64; 3]> {
    let n = dot(a, a).sqrt();
    (n.is_finite() && n > 0.0).then(|| scale(a, 1.0 / n))
}

/// `a` with its component along the direction of `along` removed (`a` when
/// `along` is zero).
fn without(a: &[f64; 3], along: &[f64; 3]) -> [f64; 3] {
    match unit(along) {
        Some(u) => sub(a, &scale(&u, dot(a, &u))),
        None => *a,
    }
}

/// The friction-free push `g` of sample `i` (see the module docs) and its
/// magnitude, or `None` where the tool does not slide or barely pushes.
fn friction_free(
    t: &[f64],
    (p, f, k): (&[[f64; 3]], &[[f64; 3]], f64),
    (a, b, h): (usize, usize, usize),
    i: usize,
    s: &NormalPathSettings,
) -> Option<([f64; 3], f64)> {
    let (lo, hi) = (i.saturating_sub(h).max(a), (i + h).min(b));
    let span = t[hi] - t[lo];
    if hi == lo || span <= 0.0 {
        return None;
    }
    let on_surface = |j: usize| sub(&p[j], &scale(&f[j], k.recip()));
    let v = scale(&sub(&on_surface(hi), &on_surface(lo)), 1.0 / span);
    let speed = dot(&v, &v).sqrt();
    let push = scale(&f[i], -1.0);
    let climb = unit(&push).map_or(1.0, |u| dot(&u, &v).abs() / speed);
    if speed < s.min_sliding_speed || climb > s.max_climb {
        return None;
    }
    let g = without(&push, &v);
    let m = dot(&g, &g).sqrt();
    // Weighted by the push and the speed (a faster slide tells the tangent better).
    (m >= s.min_push).then(|| (scale(&g, 1.0 / m), m * speed))
}

/// The contact's stiffness, N/m, from the samples `a..=b` where the tool
/// stands still (`ṗ = ḟ/K`, least squares; central differences over `h`
/// samples); infinite (no correction) when they do not tell it.
fn compliance_stiffness(
    t: &[f64],
    p: &[[f64; 3]],
    f: &[[f64; 3]],
    (a, b, h): (usize, usize, usize),
    still: f64,
) -> f64 {
    let (mut vf, mut ff) = (0.0, 0.0);
    for i in a..=b {
        let (lo, hi) = (i.saturating_sub(h).max(a), (i + h).min(b));
        let span = t[hi] - t[lo];
        if hi == lo || span <= 0.0 {
            continue;
        }
        let v = scale(&sub(&p[hi], &p[lo]), 1.0 / span);
        if dot(&v, &v).sqrt() >= still {
            continue;
        }
        let df = scale(&sub(&f[hi], &f[lo]), 1.0 / span);
        vf += dot(&v, &df);
        ff += dot(&df, &df);
    }
    let c = vf / ff;
    if c.is_finite() && c > 0.0 {
        c.recip()
    } else {
        f64::INFINITY
    }
}

/// The normal along the path of the contact over samples `a..=b` (`f` with
/// the free-space force removed) at the program's path samples (stride
/// `step`), when it turns by more than `min_turn_deg` from `normal`; `None`
/// otherwise, or when the tool never slid.
pub fn normal_path(
    t: &[f64],
    p: &[[f64; 3]],
    f: &[[f64; 3]],
    (a, b): (usize, usize),
    normal: &[f64; 3],
    step: usize,
    s: &NormalPathSettings,
) -> Option<NormalPath> {
    if b <= a {
        return None;
    }
    let dt = (t[b] - t[a]) / (b - a) as f64;
    let samples = |seconds: f64| ((seconds / dt).round() as usize).max(1);
    let (h, w) = (samples(s.velocity_half_window), samples(s.smoothing));
    let stiffness = compliance_stiffness(t, p, f, (a, b, h), s.still_speed);
    let each: Vec<Option<([f64; 3], f64)>> = (a..=b)
        .map(|i| friction_free(t, (p, f, stiffness), (a, b, h), i, s))
        .collect();
    let idx = kept(a, b, step);
    // The force-weighted mean direction over the centred window at each kept sample.
    let mut smooth: Vec<Option<[f64; 3]>> = idx
        .iter()
        .map(|&i| {
            let (lo, hi) = (i.saturating_sub(w).max(a), (i + w).min(b));
            let mut sum = [0.0; 3];
            for (g, m) in each[lo - a..=hi - a].iter().flatten() {
                for (acc, x) in sum.iter_mut().zip(g) {
                    *acc += x * m;
                }
            }
            unit(&sum)
        })
        .collect();
    fill_gaps(&mut smooth)?;
    let n: Vec<[f64; 3]> = smooth.into_iter().flatten().collect();
    let cos_turn = s.min_turn_deg.to_radians().cos();
    let turns = n.iter().any(|x| dot(x, normal) < cos_turn);
    if !turns || n.iter().any(|x| dot(x, normal) <= 0.0) {
        return None;
    }
    Some(NormalPath {
        t: idx.iter().map(|&i| t[i]).collect(),
        n,
    })
}

/// Fills each run of `None` from its neighbours: linearly between two
/// (renormalised), constant before the first and after the last known
/// value. `None` when nothing is known.
fn fill_gaps(x: &mut [Option<[f64; 3]>]) -> Option<()> {
    let known: Vec<usize> = (0..x.len()).filter(|&i| x[i].is_some()).collect();
    let (first, last) = (*known.first()?, *known.last()?);
    for i in 0..x.len() {
        if x[i].is_some() {
            continue;
        }
        x[i] = if i < first {
            x[first]
        } else if i > last {
            x[last]
        } else {
            let k = known.partition_point(|&j| j < i);
            let (j0, j1) = (known[k - 1], known[k]);
            let (u, v) = (x[j0]?, x[j1]?);
            let r = (i - j0) as f64 / (j1 - j0) as f64;
            unit(&std::array::from_fn(|c| u[c] * (1.0 - r) + v[c] * r))
        };
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tool pressing still for 0.2 s (the push ramping 2 → 10 N), then
    /// sliding at constant speed over the top of a cylinder along y (radius
    /// `r`, centre at the origin), pushing `10 + 5 sin(2π t)` N with friction
    /// μ against its velocity, its tip `F/K` inside the surface (K = 2e4
    /// N/m): the path normal is the radial direction.
    /// Times, positions, forces on the environment and true normals.
    type Run = (Vec<f64>, Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<[f64; 3]>);

    fn arc(r: f64, mu: f64) -> Run {
        let n_samples = 1201;
        let (mut t, mut p, mut f, mut truth) = (vec![], vec![], vec![], vec![]);
        for i in 0..n_samples {
            let ti = i as f64 * 1e-3;
            let moving = (ti - 0.2).max(0.0);
            let theta = -0.4 + 0.8 * moving; // rad; 0.8 rad/s
            let n = [theta.sin(), 0.0, theta.cos()];
            let tangent = [theta.cos(), 0.0, -theta.sin()];
            let push = if ti < 0.2 {
                2.0 + 40.0 * ti
            } else {
                10.0 + 5.0 * (std::f64::consts::TAU * moving).sin()
            };
            // The force on the tool: the normal push less friction along the velocity.
            let on_tool: [f64; 3] = std::array::from_fn(|c| push * (n[c] - mu * tangent[c]));
            t.push(ti);
            p.push(std::array::from_fn(|c| r * n[c] - on_tool[c] / 2e4));
            f.push(scale(&on_tool, -1.0));
            truth.push(n);
        }
        (t, p, f, truth)
    }

    #[test]
    fn recovers_the_radial_normal_on_an_arc() {
        let (t, p, f, truth) = arc(0.15, 0.3);
        let mean = [0.0, 0.0, 1.0];
        let s = NormalPathSettings::default();
        let np = normal_path(&t, &p, &f, (0, t.len() - 1), &mean, 20, &s).expect("the normal turns by 23°");
        for (ti, n) in np.t.iter().zip(&np.n) {
            let i = (ti / 1e-3).round() as usize;
            let err = dot(n, &truth[i]).min(1.0).acos().to_degrees();
            // The push-weighted average of a direction turning uniformly is
            // biased only by the push's slope across the window (≈ 0.1°
            // here); at the ends the window is one-sided (0.05 s × 0.8 rad/s / 2).
            let bound = if *ti < 0.3 || *ti > 1.1 { 1.5 } else { 0.2 };
            assert!(err < bound, "t = {ti}: {err}°");
        }
    }

    #[test]
    fn a_plane_gets_no_normal_path() {
        // Sliding along x on the table z = 0, with the same friction.
        let (t, _, _, _) = arc(0.15, 0.3);
        let p: Vec<[f64; 3]> = t.iter().map(|&ti| [0.1 * ti, 0.0, -5e-4]).collect();
        let f: Vec<[f64; 3]> = t.iter().map(|_| [3.0, 0.0, -10.0]).collect();
        let s = NormalPathSettings::default();
        assert_eq!(
            normal_path(&t, &p, &f, (0, t.len() - 1), &[0.0, 0.0, 1.0], 20, &s),
            None
        );
        // Not sliding at all: nothing is known.
        let still = vec![[0.0, 0.0, -5e-4]; t.len()];
        assert_eq!(
            normal_path(&t, &still, &f, (0, t.len() - 1), &[0.0, 0.0, 1.0], 20, &s),
            None
        );
    }

    #[test]
    fn gaps_are_filled_from_their_neighbours() {
        let mut x = vec![None, Some([1.0, 0.0, 0.0]), None, Some([0.0, 1.0, 0.0]), None];
        fill_gaps(&mut x).unwrap();
        let h = 0.5f64.sqrt();
        assert_eq!(x[0], Some([1.0, 0.0, 0.0]));
        assert!((x[2].unwrap()[0] - h).abs() < 1e-15 && (x[2].unwrap()[1] - h).abs() < 1e-15);
        assert_eq!(x[4], Some([0.0, 1.0, 0.0]));
        assert_eq!(fill_gaps(&mut [None, None]), None);
    }
}
