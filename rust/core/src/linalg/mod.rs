//! Small dense linear algebra for the estimation kernels.

pub mod lanes;
#[cfg(target_arch = "x86_64")]
pub(crate) mod lanes_avx2;
pub mod svd3;

pub use svd3::{svd3, svd3_batch, svd3_batch_into, svd3_batch_with, Svd3, Svd3Config};
