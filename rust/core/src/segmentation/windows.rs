//! Constrained directions from the estimated stiffness (DESIGN.md §
//! Constraints). Per window `K = U Σ Vᵀ`: a direction is constrained when its
//! singular value is a large fraction of the largest one. Directions are the
//! RIGHT singular vectors (position space): with Coulomb friction the force
//! follows `K = k (n − μ t̂) nᵀ`, whose left vector is tilted by `atan μ` but
//! whose right vector is the normal exactly. At stroke reversals friction
//! also leaks into `K`; those windows have a large first unconstrained
//! singular value and are left out of the aggregate.

use super::detection::quantile;
use super::vec::mat_mul;
use crate::linalg::{svd3, Svd3};

/// Per-window singular values (descending) and right singular vectors (rows).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowSvd {
    /// Singular values, N/m, descending.
    pub s: [f64; 3],
    /// Right singular vectors as rows.
    pub vt: [[f64; 3]; 3],
}

/// The SVD of every identifiable window (`None` elsewhere).
pub fn window_svds(k: &[[[f64; 3]; 3]], identifiable: &[bool]) -> Vec<Option<WindowSvd>> {
    k.iter()
        .zip(identifiable)
        .map(|(m, &ok)| {
            if !ok || m.iter().flatten().any(|x| !x.is_finite()) {
                return None;
            }
            let Svd3 { s, vt, .. } = svd3(m);
            Some(WindowSvd { s, vt })
        })
        .collect()
}

/// Number of constrained directions of a window: singular values at least
/// `ratio` times the largest; 0 if the largest is itself below `ratio`
/// times the contact's reference stiffness `s_ref` (a weak window).
pub fn count(w: &WindowSvd, ratio: f64, s_ref: f64) -> usize {
    if w.s[0] < ratio * s_ref {
        return 0;
    }
    w.s.iter().filter(|&&x| x >= ratio * w.s[0]).count()
}

/// The number of surfaces a window sees: its [`count`] of constrained
/// directions, accepted only when each of them carries a sustained push.
/// A surface pushes back along its normal, and the tool pushes into it: the
/// contact's mean force `u` (unit) has a large component along every
/// constrained direction. Friction — sliding or the stick bristle, whose
/// spring reads as a tangential stiffness during a press without wiping —
/// is bounded by `μ F_n` and changes sign with the motion, so its share of
/// the mean force stays small. A window whose stiff directions include one
/// without push (`|u·v| < push_share`), or whose stiff subspace misses the
/// mean force (`‖P_E u‖ < 1 − push_share / 2`), is not a clean view of the
/// constraint: `None`.
pub fn surface_count(w: &WindowSvd, ratio: f64, s_ref: f64, u: &[f64; 3], push_share: f64) -> Option<usize> {
    let c = count(w, ratio, s_ref);
    if c == 0 {
        return None;
    }
    let along: Vec<f64> = (0..c).map(|j| (0..3).map(|a| w.vt[j][a] * u[a]).sum::<f64>()).collect();
    let inside = along.iter().map(|x| x * x).sum::<f64>().sqrt();
    if along.iter().any(|x| x.abs() < push_share) || inside < 1.0 - 0.5 * push_share {
        return None;
    }
    Some(c)
}

/// Runs `(first, last, value)` of a labelled sequence, with runs shorter than
/// `min_len` (and unlabelled entries, `None`) absorbed by their neighbours.
pub fn stable_runs(labels: &[Option<usize>], min_len: usize) -> Vec<(usize, usize, usize)> {
    let mut runs: Vec<(usize, usize, usize)> = Vec::new();
    for (i, l) in labels.iter().enumerate() {
        let Some(l) = *l else { continue };
        match runs.last_mut() {
            Some(r) if r.2 == l => r.1 = i,
            _ => runs.push((i, i, l)),
        }
    }
    loop {
        if runs.len() <= 1 {
            break;
        }
        let (k, len) = runs
            .iter()
            .enumerate()
            .map(|(k, r)| (k, r.1 - r.0 + 1))
            .min_by_key(|&(_, len)| len)
            .unwrap_or((0, usize::MAX));
        if len >= min_len {
            break;
        }
        // Merge into the longer neighbour.
        let left = k.checked_sub(1).map(|j| runs[j].1 - runs[j].0);
        let right = runs.get(k + 1).map(|r| r.1 - r.0);
        let into = match (left, right) {
            (Some(l), Some(r)) => {
                if l >= r {
                    k - 1
                } else {
                    k + 1
                }
            }
            (Some(_), None) => k - 1,
            _ => k + 1,
        };
        let (a, b) = (runs[k].0.min(runs[into].0), runs[k].1.max(runs[into].1));
        runs[into].0 = a;
        runs[into].1 = b;
        runs.remove(k);
        // Neighbours that now carry the same label become one run.
        let mut j = 1;
        while j < runs.len() {
            if runs[j].2 == runs[j - 1].2 {
                runs[j - 1].1 = runs[j].1;
                runs.remove(j);
            } else {
                j += 1;
            }
        }
    }
    runs
}

/// The constraint of one segment, aggregated over its windows.
#[derive(Clone, Debug, PartialEq)]
pub struct Constraint {
    /// Constrained directions (orthonormal, by decreasing stiffness), sign not yet fixed.
    pub directions: Vec<[f64; 3]>,
    /// `dᵀ K d` per direction, N/m (median over the windows).
    pub stiffness: Vec<f64>,
    /// Windows that entered the direction estimate.
    pub windows_used: usize,
}

/// Aggregates `c` constrained directions over the windows `idx`: windows are
/// ranked by their purity `σ_c / σ_{c−1}` (first unconstrained over last
/// constrained singular value; friction leaking in at stroke reversals makes
/// it large) and the cleaner half is kept; the mean of their constrained
/// parts `Σ_{j<c} σ_j v_j v_jᵀ` is decomposed once more. The stiffness along
/// each resulting direction is the median of `dᵀ K d` over all of `idx`.
pub fn aggregate(svds: &[Option<WindowSvd>], k: &[[[f64; 3]; 3]], idx: &[usize], c: usize) -> Option<Constraint> {
    let c = c.clamp(1, 3);
    let mut cand: Vec<(usize, f64)> = idx
        .iter()
        .filter_map(|&i| {
            svds[i].map(|w| {
                (
                    i,
                    if c < 3 {
                        w.s[c] / w.s[c - 1].max(f64::MIN_POSITIVE)
                    } else {
                        0.0
                    },
                )
            })
        })
        .collect();
    if cand.is_empty() {
        return None;
    }
    let mut purity: Vec<f64> = cand.iter().map(|x| x.1).collect();
    let cut = quantile(&mut purity, 0.5);
    cand.retain(|x| x.1 <= cut);
    let m = cand.len() as f64;
    let s_mean: [[f64; 3]; 3] = std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            cand.iter()
                .filter_map(|&(i, _)| svds[i])
                .map(|w| (0..c).map(|j| w.s[j] * w.vt[j][a] * w.vt[j][b]).sum::<f64>() / m)
                .sum()
        })
    });
    // The constrained subspace E, first guess: the top c eigenvectors of the mean.
    let mut e: Vec<[f64; 3]> = svd3(&s_mean).vt[..c].to_vec();
    let k_mean: [[f64; 3]; 3] =
        std::array::from_fn(|a| std::array::from_fn(|b| cand.iter().map(|&(i, _)| k[i][a][b] / m).sum()));
    // Refinement on the constrained force components: the rows Eᵀ K. Friction
    // and its leakage act along the surface (orthogonal to E), so the row
    // space of E Eᵀ K is the constraint's however large they are; an error ε
    // in E comes back as O(ε · leak / k), so two or three passes converge.
    let projector = |e: &[[f64; 3]]| -> [[f64; 3]; 3] {
        std::array::from_fn(|a| std::array::from_fn(|b| e.iter().map(|d| d[a] * d[b]).sum()))
    };
    for _ in 0..4 {
        e = svd3(&mat_mul(&projector(&e), &k_mean)).vt[..c].to_vec();
    }
    // Within E, the principal directions of E Eᵀ sym(K̄) E Eᵀ (friction drops
    // out of this projection too; it does not drop out of KᵀK: in an edge
    // with friction along it, V of K mixes the normals by ~μ² k₁k₂/(k₁² − k₂²)).
    let sym: [[f64; 3]; 3] = std::array::from_fn(|a| std::array::from_fn(|b| 0.5 * (k_mean[a][b] + k_mean[b][a])));
    let proj = projector(&e);
    let pk = mat_mul(&mat_mul(&proj, &sym), &proj);
    let directions: Vec<[f64; 3]> = if c == 1 { e } else { svd3(&pk).vt[..c].to_vec() };
    let stiffness = directions
        .iter()
        .map(|d| {
            let mut v: Vec<f64> = idx
                .iter()
                .filter(|&&i| svds[i].is_some())
                .map(|&i| {
                    (0..3)
                        .map(|a| d[a] * (0..3).map(|b| k[i][a][b] * d[b]).sum::<f64>())
                        .sum::<f64>()
                })
                .collect();
            quantile(&mut v, 0.5).max(0.0)
        })
        .collect();
    Some(Constraint {
        directions,
        stiffness,
        windows_used: cand.len(),
    })
}
