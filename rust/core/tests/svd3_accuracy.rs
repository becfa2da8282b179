//! svd3 invariants against nalgebra's SVD: `UΣVᵀ = A`, `U`, `V` orthogonal,
//! `σ` sorted, non-negative and equal to the reference within 1e-12·σ_max,
//! on random, rank-deficient, repeated, diagonal, reflected and scaled inputs.

use nalgebra::Matrix3;
use proptest::prelude::*;
use segreplay::linalg::{svd3, svd3_batch, Svd3};
use segreplay::rng::Rng;

const TOL: f64 = 1e-12;

/// A random matrix with entries uniform in `[-1, 1)`.
fn matrix(rng: &mut Rng) -> Matrix3<f64> {
    Matrix3::from_fn(|_, _| rng.symmetric())
}

/// A random proper rotation (QR of a random matrix, sign fixed).
fn rotation(rng: &mut Rng) -> Matrix3<f64> {
    let q = matrix(rng).qr().q();
    if q.determinant() < 0.0 {
        -q
    } else {
        q
    }
}

fn to_arr(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

/// Checks `d` against `a`; `known` are the singular values `a` was built
/// from (more trustworthy than nalgebra's, which loses ~1e-11·σ_max on
/// matrices like `R diag(1, 1e-9, 0) Qᵀ`), else nalgebra's are the reference.
fn check_against(a: &Matrix3<f64>, d: &Svd3, known: Option<[f64; 3]>) {
    let amax = a.amax();
    let u = Matrix3::from_fn(|r, c| d.u[r][c]);
    let vt = Matrix3::from_fn(|r, c| d.vt[r][c]);
    let s = Matrix3::from_diagonal(&nalgebra::Vector3::new(d.s[0], d.s[1], d.s[2]));
    let rec = u * s * vt;
    if amax > 0.0 {
        let err = (rec - a).amax() / amax;
        assert!(err <= TOL, "reconstruction error {err:e} for {a}");
    } else {
        assert!(rec.amax() == 0.0);
    }
    let ortho_u = (u.transpose() * u - Matrix3::identity()).amax();
    let ortho_v = (vt * vt.transpose() - Matrix3::identity()).amax();
    assert!(
        ortho_u <= TOL && ortho_v <= TOL,
        "orthogonality {ortho_u:e} {ortho_v:e} for {a}"
    );
    assert!(d.s[0] >= d.s[1] && d.s[1] >= d.s[2] && d.s[2] >= 0.0, "order {:?}", d.s);
    // nalgebra's SVD underflows near 1e-200: decompose the normalised matrix.
    let norm = if amax > 0.0 { amax } else { 1.0 };
    let mut reference: Vec<f64> = match known {
        Some(s) => s.to_vec(),
        None => (a / norm)
            .svd(false, false)
            .singular_values
            .iter()
            .map(|x| x * norm)
            .collect(),
    };
    reference.sort_by(|x, y| y.partial_cmp(x).unwrap());
    for k in 0..3 {
        assert!(
            (d.s[k] - reference[k]).abs() <= TOL * reference[0].max(f64::MIN_POSITIVE),
            "σ{k} {} vs nalgebra {} for {a}",
            d.s[k],
            reference[k]
        );
    }
}

fn check(a: &Matrix3<f64>, d: &Svd3) {
    check_against(a, d, None);
}

fn with_singular_values(rng: &mut Rng, s: [f64; 3]) -> Matrix3<f64> {
    rotation(rng) * Matrix3::from_diagonal(&nalgebra::Vector3::from(s)) * rotation(rng).transpose()
}

/// Checks every case through both paths: one matrix at a time (scalar) and
/// batched (four SIMD lanes plus a scalar tail).
fn check_all(cases: &[(Matrix3<f64>, Option<[f64; 3]>)]) {
    let n = cases.len();
    let a: Vec<f64> = cases
        .iter()
        .flat_map(|(m, _)| to_arr(m).into_iter().flatten())
        .collect();
    let (mut u, mut s, mut vt) = (vec![0.0; 9 * n], vec![0.0; 3 * n], vec![0.0; 9 * n]);
    svd3_batch(&a, &mut u, &mut s, &mut vt).unwrap();
    for (i, (m, known)) in cases.iter().enumerate() {
        let batched = Svd3 {
            u: std::array::from_fn(|r| std::array::from_fn(|c| u[i * 9 + r * 3 + c])),
            s: [s[i * 3], s[i * 3 + 1], s[i * 3 + 2]],
            vt: std::array::from_fn(|r| std::array::from_fn(|c| vt[i * 9 + r * 3 + c])),
        };
        check_against(m, &batched, *known);
        check_against(m, &svd3(&to_arr(m)), *known);
    }
}

#[test]
fn random_matrices() {
    let mut rng = Rng::new(1);
    let cases: Vec<_> = (0..20_003).map(|_| (matrix(&mut rng), None)).collect();
    check_all(&cases);
}

#[test]
fn rank_deficient_matrices() {
    let mut rng = Rng::new(2);
    let mut cases = vec![(Matrix3::zeros(), Some([0.0; 3]))];
    for _ in 0..5_000 {
        for s in [[1.0, 0.0, 0.0], [2.0, 0.5, 0.0], [1.0, 1e-9, 0.0], [3.0, 3.0, 0.0]] {
            cases.push((with_singular_values(&mut rng, s), Some(s)));
        }
        // Exactly rank one: an outer product.
        let x = matrix(&mut rng).column(0).into_owned();
        let y = matrix(&mut rng).column(1).into_owned();
        cases.push((x * y.transpose(), None));
        // A zero column or row.
        let mut z = matrix(&mut rng);
        z.set_column(1, &nalgebra::Vector3::zeros());
        cases.push((z, None));
    }
    check_all(&cases);
}

#[test]
fn repeated_singular_values_and_diagonals() {
    let mut rng = Rng::new(3);
    let mut cases = vec![
        (Matrix3::identity(), Some([1.0; 3])),
        (-Matrix3::identity(), Some([1.0; 3])),
    ];
    for _ in 0..5_000 {
        for s in [[1.0, 1.0, 1.0], [2.0, 1.0, 1.0], [2.0, 2.0, 1.0], [1.0, 1.0, 1e-12]] {
            cases.push((with_singular_values(&mut rng, s), Some(s)));
        }
        let d = nalgebra::Vector3::new(rng.symmetric(), rng.symmetric(), rng.symmetric());
        let known = [d[0].abs(), d[1].abs(), d[2].abs()];
        cases.push((Matrix3::from_diagonal(&d), Some(known)));
    }
    check_all(&cases);
}

#[test]
fn negative_determinant_and_scaled_inputs() {
    let mut rng = Rng::new(4);
    let mut cases = Vec::new();
    for exp in (-200..=200).step_by(20) {
        let scale = 10f64.powi(exp);
        for _ in 0..500 {
            let mut a = matrix(&mut rng);
            if a.determinant() > 0.0 {
                a = -a;
            }
            cases.push((a * scale, None));
        }
        let s = [3.0 * scale, 1e-6 * scale, 0.0];
        cases.push((with_singular_values(&mut rng, s), Some(s)));
    }
    check_all(&cases);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn prop_invariants(v in proptest::collection::vec(-1e3f64..1e3, 9), e in -150i32..150) {
        let a = Matrix3::from_fn(|r, c| v[3 * r + c]) * 10f64.powi(e);
        check(&a, &svd3(&to_arr(&a)));
    }

    #[test]
    fn prop_integer_matrices(v in proptest::collection::vec(-2i8..=2, 9)) {
        // Small integers hit exact zeros, repeats and rank drops often.
        let a = Matrix3::from_fn(|r, c| f64::from(v[3 * r + c]));
        check(&a, &svd3(&to_arr(&a)));
    }
}
