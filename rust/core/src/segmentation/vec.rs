//! Small fixed-size vector and matrix helpers on `[f64; 3]` rows, shared by
//! every step of the segmentation (the recordings are stored as rows).

/// A 3×3 matrix as rows.
pub type M3 = [[f64; 3]; 3];

/// `a · b`.
pub fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `‖a‖`.
pub fn norm(a: &[f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// `a − b`.
pub fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `s a`.
pub fn scale(a: &[f64; 3], s: f64) -> [f64; 3] {
    a.map(|x| x * s)
}

/// `a / ‖a‖` (`a` itself if it is zero).
pub fn unit(a: &[f64; 3]) -> [f64; 3] {
    let n = norm(a);
    if n > 0.0 && n.is_finite() {
        scale(a, 1.0 / n)
    } else {
        *a
    }
}

/// The mean of `rows`.
pub fn mean(rows: impl ExactSizeIterator<Item = [f64; 3]>) -> [f64; 3] {
    let n = rows.len().max(1) as f64;
    let mut s = [0.0; 3];
    for r in rows {
        for a in 0..3 {
            s[a] += r[a];
        }
    }
    s.map(|x| x / n)
}

/// `Aᵀ x`.
pub fn matvec_t(a: &M3, x: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|j| (0..3).map(|i| a[i][j] * x[i]).sum())
}

/// `A B`.
pub fn mat_mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `dᵀ M d`.
pub fn quad(m: &M3, d: &[f64; 3]) -> f64 {
    (0..3).map(|a| d[a] * (0..3).map(|b| m[a][b] * d[b]).sum::<f64>()).sum()
}

/// `Σ e eᵀ` over the rows `e`: the projector onto their span when orthonormal.
pub fn projector(e: &[[f64; 3]]) -> M3 {
    std::array::from_fn(|a| std::array::from_fn(|b| e.iter().map(|d| d[a] * d[b]).sum()))
}

/// Eigenvalues (ascending) and unit eigenvectors (rows, in the same order)
/// of the symmetric `m`.
pub fn sym_eigen(m: &M3) -> ([f64; 3], [[f64; 3]; 3]) {
    let a = nalgebra::Matrix3::from_fn(|i, j| 0.5 * (m[i][j] + m[j][i]));
    let e = a.symmetric_eigen();
    let mut order = [0usize, 1, 2];
    order.sort_by(|&x, &y| e.eigenvalues[x].total_cmp(&e.eigenvalues[y]));
    let vals = order.map(|k| e.eigenvalues[k]);
    let vecs = order.map(|k| std::array::from_fn(|a| e.eigenvectors[(a, k)]));
    (vals, vecs)
}

/// The angle between two unit vectors, degrees.
pub fn angle_deg(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    dot(a, b).clamp(-1.0, 1.0).acos().to_degrees()
}
