//! The patched rapier factors a multibody's mass matrix with `MultibodyLu`
//! (storage kept between steps) where upstream builds a new nalgebra `LU`
//! each time: its solutions are nalgebra's `LU::new(..).solve_mut(..)` bit
//! for bit — random, ill-conditioned and singular matrices, sizes 1–12, the
//! factorization reused across sizes as a multibody's is (rapier solves only
//! for a non-empty system; nalgebra's triangular solve panics on an empty one).

use nalgebra::{DMatrix, DVector, LU};
use proptest::prelude::*;
use rapier3d_f64::dynamics::MultibodyLu;

fn bits(v: &DVector<f64>) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// A `dim × dim` matrix from `entries`, its column `zero_col` zeroed when
/// `singular` (a pivot-free column), inside a larger matrix (as the
/// multibody's top-left block is).
fn block(dim: usize, entries: &[f64], singular: bool, zero_col: usize) -> DMatrix<f64> {
    let size = dim + 2;
    let mut m = DMatrix::from_fn(size, size, |i, j| entries[(i * size + j) % entries.len()]);
    if singular {
        m.column_mut(zero_col % dim).fill(0.0);
    }
    m
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    #[test]
    fn solutions_match_nalgebra_lu_bit_for_bit(
        sizes in prop::collection::vec(1usize..=12, 1..4),
        entries in prop::collection::vec(-1.0f64..1.0, 1..200),
        scale in prop::sample::select(vec![1.0, 1e-9, 1e9]),
        rhs in prop::collection::vec(-10.0f64..10.0, 12),
        singular in any::<bool>(),
        zero_col in 0usize..12,
    ) {
        let mut lu = MultibodyLu::new();
        for dim in sizes {
            let mut m = block(dim, &entries, singular, zero_col);
            m.row_mut(0).scale_mut(scale);
            lu.factorize(&m, dim);
            let reference = LU::new(m.view((0, 0), (dim, dim)).into_owned());
            let b = DVector::from_fn(dim, |i, _| rhs[i]);
            let (mut x, mut x_ref) = (b.clone(), b);
            prop_assert_eq!(lu.solve_mut(&mut x), reference.solve_mut(&mut x_ref));
            prop_assert_eq!(bits(&x), bits(&x_ref));
        }
    }
}
