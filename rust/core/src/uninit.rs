//! Output buffers that may start uninitialised: the batched kernels write
//! every element exactly once, so a caller (the Python binding's fresh NumPy
//! arrays) need not zero megabytes that are overwritten anyway.

use std::mem::MaybeUninit;

/// An initialised slice viewed as possibly-uninitialised, for a callee that
/// only ever writes initialised values through it (so it stays initialised).
pub(crate) fn as_uninit(x: &mut [f64]) -> &mut [MaybeUninit<f64>] {
    // SAFETY: `MaybeUninit<f64>` has the layout of `f64`; the callee only
    // writes initialised values, so `x` remains valid `f64`s.
    unsafe { &mut *(x as *mut [f64] as *mut [MaybeUninit<f64>]) }
}
