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
//! either; there the normal is taken from the place (below).
//!
//! The per-sample directions are averaged over a centred window of
//! [`NormalPathSettings::smoothing`] at the program's path samples. The
//! segment gets a `normal_path` only when the place on the surface
//! explains the averaged normals' turn (see [`place_field`]): a tilt that
//! friction or a bending pen gives the push turns with the stroke, not
//! with the place, so a planar contact's program is unchanged. The path's
//! normals are then the field of the place fitted to the per-sample
//! directions (exact on a sphere or a cylinder), given when some lies more
//! than [`NormalPathSettings::min_turn_deg`] from the segment's normal.

use super::path::kept;
use super::vec::dot;
use crate::error::{CoreError, Result};
use crate::program::NormalPath;
use serde::{Deserialize, Serialize};

/// The settings of the normal along the path (`AnalysisSettings::normal_path`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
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
    /// Longest half-width of the central differences of that fit, s
    /// (default 0.08). The fit takes the shortest, from
    /// `velocity_half_window` doubling, whose force noise is at most a
    /// quarter of the force's rate: a press's rate is tens of N/s, which a
    /// 0.5 N sensor noise drowns over 10 ms and not over 80 ms.
    pub still_half_window: f64,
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
    /// A `normal_path` is given only when the place on the surface explains
    /// at least this share of the per-sample normals' tilt (`R²`, see
    /// [`place_field`]; default 0.9: exactly linear on a sphere or
    /// a cylinder, measured 0.996–0.9999 on the `curved` scene, against at
    /// most 0.3 for the strokes of `synthetic_writing` on a plane).
    pub min_explained: f64,
    /// Smallest spread of the contact's place (standard deviation along a
    /// tangent direction, m) that tells how the normal turns with the place
    /// (default 0.005: a sphere of 5 cm radius turns 6° over it).
    pub min_place_spread: f64,
}

impl NormalPathSettings {
    /// Checks every setting; the error names it (`normal_path.…`).
    pub fn check(&self) -> Result<()> {
        let s = self;
        let positive = [
            ("velocity_half_window", s.velocity_half_window),
            ("min_sliding_speed", s.min_sliding_speed),
            ("still_speed", s.still_speed),
            ("still_half_window", s.still_half_window),
            ("smoothing", s.smoothing),
            ("min_turn_deg", s.min_turn_deg),
            ("min_place_spread", s.min_place_spread),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::data(
                    format!("normal_path.{name}"),
                    None,
                    format!("must be finite and > 0, got {v}"),
                ));
            }
        }
        if !(s.min_push.is_finite() && s.min_push >= 0.0) {
            return Err(CoreError::data(
                "normal_path.min_push",
                None,
                format!("must be finite and >= 0, got {}", s.min_push),
            ));
        }
        for (name, v) in [("max_climb", s.max_climb), ("min_explained", s.min_explained)] {
            if !(v.is_finite() && v > 0.0 && v < 1.0) {
                return Err(CoreError::data(
                    format!("normal_path.{name}"),
                    None,
                    format!("must be in (0, 1), got {v}"),
                ));
            }
        }
        Ok(())
    }
}

impl Default for NormalPathSettings {
    fn default() -> Self {
        NormalPathSettings {
            velocity_half_window: 0.01,
            min_sliding_speed: 0.05,
            still_speed: 0.01,
            still_half_window: 0.08,
            max_climb: 0.5,
            min_push: 1.0,
            smoothing: 0.05,
            min_turn_deg: 3.0,
            min_explained: 0.9,
            min_place_spread: 0.005,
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

/// The velocity of the contact point `p − f/K` at sample `i` (central
/// differences over `h` samples within `a..=b`) while the tool slides: at
/// least `min_sliding_speed`, and within `max_climb` of the tangent plane
/// of the push; `None` otherwise.
fn sliding_velocity(
    t: &[f64],
    (p, f, k): (&[[f64; 3]], &[[f64; 3]], f64),
    (a, b, h): (usize, usize, usize),
    i: usize,
    s: &NormalPathSettings,
) -> Option<[f64; 3]> {
    let (lo, hi) = (i.saturating_sub(h).max(a), (i + h).min(b));
    let span = t[hi] - t[lo];
    if hi == lo || span <= 0.0 {
        return None;
    }
    let on_surface = |j: usize| sub(&p[j], &scale(&f[j], k.recip()));
    let v = scale(&sub(&on_surface(hi), &on_surface(lo)), 1.0 / span);
    let speed = dot(&v, &v).sqrt();
    let climb = unit(&scale(&f[i], -1.0)).map_or(1.0, |u| dot(&u, &v).abs() / speed);
    (speed >= s.min_sliding_speed && climb <= s.max_climb).then_some(v)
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
    let v = sliding_velocity(t, (p, f, k), (a, b, h), i, s)?;
    let speed = dot(&v, &v).sqrt();
    let g = without(&scale(&f[i], -1.0), &v);
    let m = dot(&g, &g).sqrt();
    // Weighted by the push and the speed (a faster slide tells the tangent better).
    (m >= s.min_push).then(|| (scale(&g, 1.0 / m), m * speed))
}

/// The sensors' noise the fits account for (the recording's own estimate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorNoise {
    /// The force's white noise, standard deviation per component, N.
    pub force: f64,
}

/// The contact's stiffness, N/m, from the samples `a..=b` where the tool
/// stands still (`ṗ = ḟ/K`: least squares of the compliance `1/K`, central
/// differences over `h` samples), and its 95 % confidence interval from the fit's
/// residuals (neighbouring differences share samples: the variance is
/// widened by the `2h + 1` samples each spans); infinite (no correction)
/// and no interval when they do not tell it; last, the force noise's share
/// of `Σ|ḟ|²`.
///
/// The force's own noise would shrink the compliance (least squares on a
/// noisy regressor divides by `Σ|ḟ|²` plus the noise's share of it: a
/// 0.5 N force noise made a 2e4 N/m contact 8–9e4): the noise's expected
/// share, `Σ 6σ²/span²` (three components, two samples per difference), is
/// taken out of `Σ|ḟ|²`. Where it would leave less than a quarter, the
/// still samples do not tell the stiffness. The position's noise and the
/// tool's creep lie in `ṗ`, the regressand, and bias nothing.
fn compliance_stiffness(
    t: &[f64],
    p: &[[f64; 3]],
    f: &[[f64; 3]],
    (a, b, h): (usize, usize, usize),
    still: f64,
    noise: SensorNoise,
) -> (f64, Option<[f64; 2]>, f64) {
    let mut pairs: Vec<([f64; 3], [f64; 3])> = Vec::new();
    let mut noise_share = 0.0;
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
        pairs.push((v, scale(&sub(&f[hi], &f[lo]), 1.0 / span)));
        noise_share += 6.0 * (noise.force / span).powi(2);
    }
    let vf: f64 = pairs.iter().map(|(v, df)| dot(v, df)).sum();
    let ff: f64 = pairs.iter().map(|(_, df)| dot(df, df)).sum();
    let told = ff - noise_share;
    let share = noise_share / ff;
    let enough = told >= 0.25 * ff;
    if !enough {
        return (f64::INFINITY, None, share);
    }
    let c = vf / told;
    if !(c.is_finite() && c > 0.0) {
        return (f64::INFINITY, None, share);
    }
    let rss: f64 = pairs
        .iter()
        .map(|(v, df)| {
            let e = sub(v, &scale(df, c));
            dot(&e, &e)
        })
        .sum();
    let dof = (3 * pairs.len()).saturating_sub(1) as f64;
    let se = ((2 * h + 1) as f64 * rss / dof / ff).sqrt();
    let (lo, hi) = (c - 1.96 * se, c + 1.96 * se);
    let interval = (se.is_finite() && lo > 0.0).then(|| [hi.recip(), lo.recip()]);
    (c.recip(), interval, share)
}

/// A contact on a curved part: its normal along the path, and the contact's
/// stiffness with its 95 % interval (N/m) where the tool stood still long
/// enough to tell it. A window's stiffness along the segment's fixed
/// normal is not the contact's there: sliding over the curve moves the
/// tool along that normal by the part's sagitta at a steady push.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvedContact {
    /// The normal along the path.
    pub path: NormalPath,
    /// The contact's stiffness and its 95 % interval, N/m.
    pub stiffness: Option<(f64, [f64; 2])>,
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
    (s, noise): (&NormalPathSettings, SensorNoise),
) -> Option<CurvedContact> {
    if b <= a {
        return None;
    }
    let dt = (t[b] - t[a]) / (b - a) as f64;
    let samples = |seconds: f64| ((seconds / dt).round() as usize).max(1);
    let (h, w) = (samples(s.velocity_half_window), samples(s.smoothing));
    // The shortest differences (from `velocity_half_window`, doubling up to
    // `still_half_window`) whose force noise is at most a quarter of the
    // force's rate: longer ones reach into the slide around the press.
    let (mut stiffness, mut interval) = (f64::INFINITY, None);
    let mut still_h = h;
    loop {
        let fit = compliance_stiffness(t, p, f, (a, b, still_h), s.still_speed, noise);
        if fit.1.is_some() && fit.2 <= 0.25 {
            (stiffness, interval) = (fit.0, fit.1);
            break;
        }
        if fit.1.is_some() {
            (stiffness, interval) = (fit.0, fit.1);
        }
        let next = 2 * still_h;
        if next > samples(s.still_half_window) {
            break;
        }
        still_h = next;
    }
    let each: Vec<Option<([f64; 3], f64)>> = (a..=b)
        .map(|i| friction_free(t, (p, f, stiffness), (a, b, h), i, s))
        .collect();
    let idx = kept(a, b, step);
    // The force-weighted mean direction over the centred window at each kept sample.
    let smooth: Vec<Option<[f64; 3]>> = idx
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
    // The averaged normals the data tell, at their places.
    let measured: Vec<Option<([f64; 3], f64)>> = smooth.iter().map(|x| x.map(|x| (x, 1.0))).collect();
    let places: Vec<[f64; 3]> = idx
        .iter()
        .map(|&i| sub(&p[i], &scale(&f[i], stiffness.recip())))
        .collect();
    let field = place_field(&measured, &places, normal, s.min_place_spread)?;
    if field.explained < s.min_explained {
        return None;
    }
    // The normals along the path: the field of the place fitted to the
    // per-sample normals (all of them, each at its own place). Unlike the
    // windowed averages it is not biased where the speed changes within a
    // window (at a stroke's reversal the faster samples pull a time average
    // towards the middle of the stroke: 1.1–1.2° on the `curved` scene,
    // against 0.10–0.12° for the field), and it gives the normal where the
    // tool does not slide (pressing, at a reversal, slowing to lift off)
    // from the place alone.
    let all_places: Vec<[f64; 3]> = (a..=b).map(|i| sub(&p[i], &scale(&f[i], stiffness.recip()))).collect();
    let fitted = place_field(&each, &all_places, normal, s.min_place_spread)?;
    let n: Vec<[f64; 3]> = places.iter().map(|x| fitted.normal_at(x)).collect();
    let cos_turn = s.min_turn_deg.to_radians().cos();
    let turns = n.iter().any(|x| dot(x, normal) < cos_turn);
    if !turns || n.iter().any(|x| dot(x, normal) <= 0.0) {
        return None;
    }
    Some(CurvedContact {
        path: NormalPath {
            t: idx.iter().map(|&i| t[i]).collect(),
            n,
        },
        stiffness: interval.map(|x| (stiffness, x)),
    })
}

/// The normal as a linear field of the place on the surface (see
/// [`place_field`]).
struct PlaceField {
    /// The segment's normal and a tangent basis of it.
    frame: [[f64; 3]; 3],
    /// The mean place and the mean tilt (tangent coordinates).
    mean_place: [f64; 2],
    mean_tilt: [f64; 2],
    /// The principal directions of the place, with the tilt's slope along each.
    axes: Vec<([f64; 2], [f64; 2])>,
    /// The share of the tilt's variance the place explains, `R²`.
    explained: f64,
}

impl PlaceField {
    fn tangent(&self, x: &[f64; 3]) -> [f64; 2] {
        [dot(x, &self.frame[1]), dot(x, &self.frame[2])]
    }

    /// The tilt (tangent coordinates) the field gives at the place with
    /// tangent coordinates `u`.
    fn tilt(&self, u: &[f64; 2]) -> [f64; 2] {
        let mut tilt = self.mean_tilt;
        for (a, sl) in &self.axes {
            let z = (u[0] - self.mean_place[0]) * a[0] + (u[1] - self.mean_place[1]) * a[1];
            tilt[0] += sl[0] * z;
            tilt[1] += sl[1] * z;
        }
        tilt
    }

    /// The unit normal the field gives at place `x`.
    fn normal_at(&self, x: &[f64; 3]) -> [f64; 3] {
        let [n, e1, e2] = self.frame;
        let [g1, g2] = self.tilt(&self.tangent(x));
        let g0 = (1.0 - g1 * g1 - g2 * g2).max(0.0).sqrt();
        unit(&std::array::from_fn(|c| g0 * n[c] + g1 * e1[c] + g2 * e2[c])).unwrap_or(n)
    }
}

/// One sample of [`place_field`]: the place's and the tilt's tangent
/// coordinates, and the weight.
type Row = ([f64; 2], [f64; 2], f64);

/// The normal's tilt fitted as a linear field of the place on the surface,
/// with the share of the measured normals' tilt that the place explains
/// (`R²` in `0..=1`); `None` when fewer than four samples tell the normal,
/// or the place spreads by less than `min_spread` in every direction.
///
/// A surface's normal is a function of the place on it, not of the time or
/// the stroke's direction. On a sphere or a cylinder it is even linear in
/// the place: `n = ±S (x − c)`, `S = I/r` or `(I − a aᵀ)/r`, so the tilt of
/// the normal out of the segment's `normal` (its two tangent components) is
/// exactly linear in the contact point's two tangent coordinates. A tilt
/// that comes from the force and not from the surface (friction across the
/// velocity, a compliant pen bending with the stroke, a sensor's tilt) turns
/// with the stroke's direction, and the same place gets different tilts on
/// different strokes: a linear field of the place explains little of it.
/// Weighted least squares of each tangent component on `[1, u₁, u₂]`
/// (weights as in the average; along the directions in which the place
/// spreads by `min_spread`), `R² = 1 − Σ w r² / Σ w (tilt − mean)²`.
fn place_field(
    each: &[Option<([f64; 3], f64)>],
    places: &[[f64; 3]],
    normal: &[f64; 3],
    min_spread: f64,
) -> Option<PlaceField> {
    // A tangent basis of the segment's normal.
    let helper = if normal[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let e1 = unit(&without(&helper, normal))?;
    let e2 = [
        normal[1] * e1[2] - normal[2] * e1[1],
        normal[2] * e1[0] - normal[0] * e1[2],
        normal[0] * e1[1] - normal[1] * e1[0],
    ];
    // Per sample: the place's and the tilt's tangent coordinates, the weight.
    let rows: Vec<Row> = each
        .iter()
        .zip(places)
        .filter_map(|(g, x)| {
            let (g, w) = (*g)?;
            Some(([dot(x, &e1), dot(x, &e2)], [dot(&g, &e1), dot(&g, &e2)], w))
        })
        .collect();
    let wsum: f64 = rows.iter().map(|r| r.2).sum();
    if rows.len() < 4 || wsum <= 0.0 {
        return None;
    }
    let mean = |f: &dyn Fn(&Row) -> [f64; 2]| {
        let mut m = [0.0; 2];
        for r in &rows {
            let v = f(r);
            m[0] += r.2 * v[0] / wsum;
            m[1] += r.2 * v[1] / wsum;
        }
        m
    };
    let (mx, mg) = (mean(&|r| r.0), mean(&|r| r.1));
    // The places' principal directions; only those along which the place
    // spreads by `min_spread` (standard deviation) tell a slope. Along the
    // others the place moves by the contact's compliance alone (a push
    // that turns presses the tip sideways by f/K), which would "explain"
    // any tilt by sub-millimetre moves, a radius of a millimetre.
    let mut cov = nalgebra::Matrix2::<f64>::zeros();
    for (x, _, w) in &rows {
        let d = nalgebra::Vector2::new(x[0] - mx[0], x[1] - mx[1]);
        cov += (*w / wsum) * d * d.transpose();
    }
    let eig = cov.symmetric_eigen();
    let axes: Vec<nalgebra::Vector2<f64>> = (0..2)
        .filter(|&k| eig.eigenvalues[k] >= min_spread * min_spread)
        .map(|k| eig.eigenvectors.column(k).into_owned())
        .collect();
    if axes.is_empty() {
        return None;
    }
    // Along the principal axes (centred, uncorrelated) each slope is its own
    // least squares: cov(tilt, z) / var(z).
    let z = |x: &[f64; 2], a: &nalgebra::Vector2<f64>| (x[0] - mx[0]) * a[0] + (x[1] - mx[1]) * a[1];
    let slopes: Vec<[f64; 2]> = axes
        .iter()
        .map(|a| {
            let (mut zg, mut zz) = ([0.0; 2], 0.0);
            for (x, g, w) in &rows {
                let zi = z(x, a);
                zg[0] += w * zi * (g[0] - mg[0]);
                zg[1] += w * zi * (g[1] - mg[1]);
                zz += w * zi * zi;
            }
            [zg[0] / zz, zg[1] / zz]
        })
        .collect();
    let mut field = PlaceField {
        frame: [*normal, e1, e2],
        mean_place: mx,
        mean_tilt: mg,
        axes: axes.iter().map(|a| [a[0], a[1]]).zip(slopes).collect(),
        explained: 0.0,
    };
    let (mut resid, mut total) = (0.0, 0.0);
    for (x, g, w) in &rows {
        let fit = field.tilt(x);
        resid += w * ((g[0] - fit[0]).powi(2) + (g[1] - fit[1]).powi(2));
        total += w * ((g[0] - mg[0]).powi(2) + (g[1] - mg[1]).powi(2));
    }
    if total <= 0.0 {
        return None;
    }
    field.explained = (1.0 - resid / total).clamp(0.0, 1.0);
    Some(field)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tests' exact samples.
    const QUIET: SensorNoise = SensorNoise { force: 0.0 };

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
        let curved =
            normal_path(&t, &p, &f, (0, t.len() - 1), &mean, 20, (&s, QUIET)).expect("the normal turns by 23°");
        // The contact's stiffness, from the still press (2 → 10 N), within its interval.
        let (k, [lo, hi]) = curved.stiffness.expect("the press tells the stiffness");
        assert!(
            (k / 2e4 - 1.0).abs() < 0.05 && lo <= 2e4 && 2e4 <= hi,
            "{k} in [{lo}, {hi}]"
        );
        let np = curved.path;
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
            normal_path(&t, &p, &f, (0, t.len() - 1), &[0.0, 0.0, 1.0], 20, (&s, QUIET)),
            None
        );
        // Not sliding at all: nothing is known.
        let still = vec![[0.0, 0.0, -5e-4]; t.len()];
        assert_eq!(
            normal_path(&t, &still, &f, (0, t.len() - 1), &[0.0, 0.0, 1.0], 20, (&s, QUIET)),
            None
        );
    }

    #[test]
    fn the_force_noise_does_not_stiffen_the_contact() {
        // The arc's still press (2 → 10 N in 0.2 s on 2e4 N/m) with a force
        // noise of σ 0.2 N, differences over 10 ms (the noise's share of
        // Σ|ḟ|² about 0.4): without the correction its compliance shrinks
        // (the stiffness rises) by that share.
        let (t, p, mut f, _) = arc(0.15, 0.3);
        let mut state = 12345u64;
        let mut gauss = || {
            let mut u = || {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
            };
            let (a, b) = (u(), u());
            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
        };
        for x in f.iter_mut() {
            for c in x.iter_mut() {
                *c += 0.2 * gauss();
            }
        }
        let h = 10;
        let noisy = SensorNoise { force: 0.2 };
        let (k, ci, _) = compliance_stiffness(&t, &p, &f, (0, t.len() - 1, h), 0.01, noisy);
        let (naive, _, _) = compliance_stiffness(&t, &p, &f, (0, t.len() - 1, h), 0.01, QUIET);
        assert!(naive > 1.2 * 2e4, "{naive}");
        assert!((k / 2e4 - 1.0).abs() < 0.1, "{k}");
        let [lo, hi] = ci.expect("an interval");
        assert!(lo <= 2e4 && 2e4 <= hi, "[{lo}, {hi}]");
    }

    /// Strokes back and forth at 0.1 m/s along x, 0.4 s each, starting at
    /// x = 0; `tilt(forward)` is the push's lean across the velocity.
    fn strokes(on_plane: bool, lean: f64) -> Run {
        let (mut t, mut p, mut f, mut truth) = (vec![], vec![], vec![], vec![]);
        for i in 0..2001 {
            let ti = i as f64 * 1e-3;
            let phase = ti / 0.4;
            let forward = phase.floor() as i64 % 2 == 0;
            let frac = phase - phase.floor();
            let x = 0.04 * if forward { frac } else { 1.0 - frac };
            let sign = if forward { 1.0 } else { -1.0 };
            // On the arc the place is the angle θ = x / r (r = 0.15 m).
            let theta = if on_plane { 0.0 } else { x / 0.15 - 0.13 };
            let n = [theta.sin(), 0.0, theta.cos()];
            let tangent = [sign * theta.cos(), 0.0, -sign * theta.sin()];
            let across = [0.0, sign, 0.0];
            let push = 10.0;
            let on_tool: [f64; 3] = std::array::from_fn(|c| push * (n[c] - 0.3 * tangent[c] + lean * across[c]));
            let r = if on_plane { 1e9 } else { 0.15 };
            let place: [f64; 3] = if on_plane {
                [x, 0.0, 0.0]
            } else {
                std::array::from_fn(|c| r * n[c] - [0.0, 0.0, r][c])
            };
            t.push(ti);
            p.push(std::array::from_fn(|c| place[c] - on_tool[c] / 2e4));
            f.push(scale(&on_tool, -1.0));
            truth.push(n);
        }
        (t, p, f, truth)
    }

    #[test]
    fn a_lean_that_turns_with_the_stroke_is_not_a_curved_surface() {
        // A pen bending sideways with each stroke on a plane: the push leans
        // 14° across the velocity, one way forward, the other way back.
        let (t, p, f, _) = strokes(true, 0.25);
        let s = NormalPathSettings::default();
        let idx = kept(0, t.len() - 1, 20);
        let each: Vec<_> = (0..t.len())
            .map(|i| friction_free(&t, (&p, &f, 2e4), (0, t.len() - 1, 10), i, &s))
            .collect();
        // The averaged normals do lean by 14° (more than the 3° turn), ...
        let leaning = idx.iter().filter_map(|&i| each[i]).filter(|(g, _)| g[2] < 0.99).count();
        assert!(leaning > idx.len() / 2, "{leaning} of {}", idx.len());
        // ... but the place does not explain it.
        assert_eq!(
            normal_path(&t, &p, &f, (0, t.len() - 1), &[0.0, 0.0, 1.0], 20, (&s, QUIET)),
            None
        );
    }

    #[test]
    fn wiping_back_and_forth_over_an_arc_keeps_its_normal_path() {
        // The same strokes over the arc: the normal turns by 15° with the
        // place, whichever way the tool slides. A small lean that reverses
        // with the stroke (0.9°) is left in the residual; one of a third of
        // the turn's spread (3°: R² 0.72) removes the path, and the contact
        // is then followed online from its mean normal (a false path on a
        // plane would override the follower: the test errs on that side).
        for lean in [0.0, 0.015] {
            let (t, p, f, truth) = strokes(false, lean);
            let mean = [0.0, 0.0, 1.0];
            let s = NormalPathSettings::default();
            let np = normal_path(&t, &p, &f, (0, t.len() - 1), &mean, 20, (&s, QUIET))
                .expect("the normal turns with the place")
                .path;
            let tilt_err =
                np.t.iter()
                    .zip(&np.n)
                    .map(|(ti, n)| {
                        let m = truth[(ti / 1e-3).round() as usize];
                        // The turn about y (the lean adds a turn about x, across).
                        (n[0].atan2(n[2]) - m[0].atan2(m[2])).abs().to_degrees()
                    })
                    .fold(0.0, f64::max);
            assert!(tilt_err < 2.0, "lean {lean}: {tilt_err}°");
        }
    }
}
