//! Lanes: one numeric type for scalar and SIMD code.
//!
//! Kernels (`svd3`, `rolling_wls`) are written once, generic over [`Lane`],
//! and run either on `f64` (one matrix or window at a time) or on
//! [`Wide`] (four or eight at a time, structure of arrays). `Wide` is a plain
//! `[f64; N]` whose element-wise loops LLVM turns into 256-bit vector
//! instructions when the kernel is compiled inside a function with
//! `#[target_feature(enable = "avx2,fma")]` (see [`dispatch`]); elsewhere it
//! becomes two SSE2 operations. This file itself needs no `unsafe`; the
//! explicit AVX2 + FMA intrinsics (`Avx2x4`, `Pair`) are in `lanes_avx2.rs`,
//! with the safety model they rely on (created only inside
//! `#[target_feature]` functions reached after [`dispatch`] has confirmed
//! the CPU features).

use std::mem::MaybeUninit;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A number, or a fixed group of numbers processed in lock step.
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// Per-lane boolean.
    type Mask: Copy;
    /// Number of lanes.
    const LANES: usize;
    /// Every lane set to `x`.
    fn splat(x: f64) -> Self;
    /// Lane `i`.
    fn get(self, i: usize) -> f64;
    /// Sets lane `i`.
    fn set(&mut self, i: usize, x: f64);
    /// Loads the lanes from `src[..LANES]` (contiguous).
    fn load(src: &[f64]) -> Self;
    /// Stores the lanes to `dst[..LANES]` (contiguous).
    fn store(self, dst: &mut [f64]);
    /// Stores the lanes to possibly-uninitialised `dst[..LANES]`.
    #[inline(always)]
    fn store_uninit(self, dst: &mut [MaybeUninit<f64>]) {
        for (i, d) in dst[..Self::LANES].iter_mut().enumerate() {
            d.write(self.get(i));
        }
    }
    /// For a 4-lane type, the 4×4 transpose: lane `j` of result `l` is lane
    /// `l` of `c[j]` (rows of lane-interleaved columns). Other lane counts
    /// return `c` unchanged: callers use it only when `LANES == 4`.
    #[inline(always)]
    fn transpose4(c: [Self; 4]) -> [Self; 4] {
        let mut r = c;
        if Self::LANES == 4 {
            for (l, rl) in r.iter_mut().enumerate() {
                for (j, cj) in c.iter().enumerate() {
                    rl.set(j, cj.get(l));
                }
            }
        }
        r
    }
    /// Array of structures in: lane `l` of result `e` is `src[l·E + e]`
    /// (`LANES` records of `E` values, e.g. row-major 3×3 matrices).
    #[inline(always)]
    fn load_records<const E: usize>(src: &[f64]) -> [Self; E] {
        let src = &src[..Self::LANES * E];
        std::array::from_fn(|e| {
            let mut v = Self::splat(0.0);
            for l in 0..Self::LANES {
                v.set(l, src[l * E + e]);
            }
            v
        })
    }
    /// The inverse of [`Lane::load_records`]: writes lane `l` of `v[e]` to
    /// `dst[l·E + e]`, every one of the `LANES·E` values.
    #[inline(always)]
    fn store_records<const E: usize>(v: &[Self; E], dst: &mut [MaybeUninit<f64>]) {
        let dst = &mut dst[..Self::LANES * E];
        for (e, ve) in v.iter().enumerate() {
            for l in 0..Self::LANES {
                dst[l * E + e].write(ve.get(l));
            }
        }
    }
    /// `self * a + b` (fused where the lane type says so).
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Lane-wise maximum (`a` when either is NaN).
    fn max(self, o: Self) -> Self;
    /// Lane-wise minimum (`a` when either is NaN).
    fn min(self, o: Self) -> Self;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::Mask;
    /// `self <= o`.
    fn le(self, o: Self) -> Self::Mask;
    /// `self == o`.
    fn eq(self, o: Self) -> Self::Mask;
    /// Where `m`, `a`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// True when every lane of `m` is set.
    fn all(m: Self::Mask) -> bool;
    /// Copies the sign of `s` onto the magnitude of `self`.
    fn copysign(self, s: Self) -> Self;
    /// The power of two `2^-e` with `|self| = m · 2^e`, `m ∈ [1, 2)`: an exact
    /// scale that brings `|self|` into `[1, 2)` (into `[2, 4)` for
    /// `|self| ≥ 2^1023`, whose normaliser would be subnormal). Zero and
    /// subnormals give `2^1023`; the result is always finite and positive.
    fn pow2_normalizer(self) -> Self;
}

#[inline(always)]
fn pow2_normalizer_scalar(x: f64) -> f64 {
    let e = (x.to_bits() >> 52) & 0x7ff; // biased exponent of |x|
    let e = e.min(2045); // inf/nan: clamp to something finite
    f64::from_bits((2046 - e) << 52)
}

impl Lane for f64 {
    type Mask = bool;
    const LANES: usize = 1;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn get(self, _i: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set(&mut self, _i: usize, x: f64) {
        *self = x;
    }
    #[inline(always)]
    fn load(src: &[f64]) -> Self {
        src[0]
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64]) {
        dst[0] = self;
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        if o > self {
            o
        } else {
            self
        }
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        if o < self {
            o
        } else {
            self
        }
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn eq(self, o: Self) -> bool {
        self == o
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn all(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn copysign(self, s: Self) -> Self {
        f64::copysign(self, s)
    }
    #[inline(always)]
    fn pow2_normalizer(self) -> Self {
        pow2_normalizer_scalar(self)
    }
}

/// `N` `f64` lanes. `FMA` selects fused multiply-add for [`Lane::mul_add`]
/// (only instantiate `FMA = true` inside code compiled with the `fma`
/// target feature, or `mul_add` becomes a slow library call).
///
/// `N = 4` fills one 256-bit register; `N = 8` keeps two independent chains
/// in flight, which hides the latency of divisions and square roots in
/// kernels whose steps depend on each other (Jacobi sweeps).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct Wide<const N: usize, const FMA: bool>(pub [f64; N]);

/// Four lanes.
pub type F64x4<const FMA: bool> = Wide<4, FMA>;
/// Eight lanes.
pub type F64x8<const FMA: bool> = Wide<8, FMA>;

/// Lane mask: all bits set (true) or clear (false) per lane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct WideMask<const N: usize>(pub [u64; N]);

macro_rules! lanewise {
    ($a:expr, $b:expr, |$x:ident, $y:ident| $e:expr) => {{
        let (a, b) = ($a, $b);
        let mut out = [0.0f64; N];
        for i in 0..N {
            let ($x, $y) = (a.0[i], b.0[i]);
            out[i] = $e;
        }
        Wide(out)
    }};
}

macro_rules! binop {
    ($tr:ident, $f:ident, $op:tt, $tra:ident, $fa:ident) => {
        impl<const N: usize, const FMA: bool> $tr for Wide<N, FMA> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                lanewise!(self, o, |x, y| x $op y)
            }
        }
        impl<const N: usize, const FMA: bool> $tra for Wide<N, FMA> {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    };
}
binop!(Add, add, +, AddAssign, add_assign);
binop!(Sub, sub, -, SubAssign, sub_assign);
binop!(Mul, mul, *, MulAssign, mul_assign);

impl<const N: usize, const FMA: bool> Div for Wide<N, FMA> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        lanewise!(self, o, |x, y| x / y)
    }
}

impl<const N: usize, const FMA: bool> Neg for Wide<N, FMA> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Wide(self.0.map(|x| -x))
    }
}

macro_rules! cmp {
    ($f:ident, $op:tt) => {
        #[inline(always)]
        fn $f(self, o: Self) -> WideMask<N> {
            let mut m = [0u64; N];
            for i in 0..N {
                m[i] = if self.0[i] $op o.0[i] { u64::MAX } else { 0 };
            }
            WideMask(m)
        }
    };
}

// Index loops over lanes are deliberate: they are what LLVM vectorises.
#[allow(clippy::needless_range_loop)]
impl<const N: usize, const FMA: bool> Lane for Wide<N, FMA> {
    type Mask = WideMask<N>;
    const LANES: usize = N;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Wide([x; N])
    }
    #[inline(always)]
    fn get(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, x: f64) {
        self.0[i] = x;
    }
    #[inline(always)]
    fn load(src: &[f64]) -> Self {
        let mut out = [0.0f64; N];
        out.copy_from_slice(&src[..N]);
        Wide(out)
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64]) {
        dst[..N].copy_from_slice(&self.0);
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        let mut out = [0.0f64; N];
        for i in 0..N {
            out[i] = if FMA {
                self.0[i].mul_add(a.0[i], b.0[i])
            } else {
                self.0[i] * a.0[i] + b.0[i]
            };
        }
        Wide(out)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Wide(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        let mut out = [0.0f64; N];
        for i in 0..N {
            out[i] = f64::from_bits(self.0[i].to_bits() & !(1u64 << 63));
        }
        Wide(out)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        lanewise!(self, o, |x, y| if y > x { y } else { x })
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        lanewise!(self, o, |x, y| if y < x { y } else { x })
    }
    cmp!(lt, <);
    cmp!(le, <=);
    cmp!(eq, ==);
    #[inline(always)]
    fn select(m: WideMask<N>, a: Self, b: Self) -> Self {
        let mut out = [0.0f64; N];
        for i in 0..N {
            out[i] = f64::from_bits((a.0[i].to_bits() & m.0[i]) | (b.0[i].to_bits() & !m.0[i]));
        }
        Wide(out)
    }
    #[inline(always)]
    fn all(m: WideMask<N>) -> bool {
        m.0.iter().fold(u64::MAX, |acc, &x| acc & x) == u64::MAX
    }
    #[inline(always)]
    fn copysign(self, s: Self) -> Self {
        let mut out = [0.0f64; N];
        for i in 0..N {
            let sign = s.0[i].to_bits() & (1u64 << 63);
            out[i] = f64::from_bits((self.0[i].to_bits() & !(1u64 << 63)) | sign);
        }
        Wide(out)
    }
    #[inline(always)]
    fn pow2_normalizer(self) -> Self {
        Wide(self.0.map(pow2_normalizer_scalar))
    }
}

/// Which vector unit the running CPU offers; chosen once per call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simd {
    /// x86-64 AVX2 with FMA: 4-lane kernels in 256-bit registers.
    Avx2Fma,
    /// Anything else: 4-lane kernels in whatever the baseline target offers.
    Baseline,
}

/// Detects the best [`Simd`] level of this CPU (cheap: cached by std).
#[inline]
pub fn dispatch() -> Simd {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            return Simd::Avx2Fma;
        }
    }
    Simd::Baseline
}

#[cfg(test)]
mod tests {
    use super::*;

    type V = F64x4<false>;

    #[test]
    fn pow2_normalizer_brings_magnitudes_into_one_two() {
        for &x in &[1.0, 1.5, 3.0, 1e-200, 1e200, -7.25, f64::MIN_POSITIVE] {
            let y = x.abs() * x.pow2_normalizer();
            assert!((1.0..2.0).contains(&y), "{x} -> {y}");
        }
        let y = f64::MAX * f64::MAX.pow2_normalizer();
        assert!((2.0..4.0).contains(&y), "MAX -> {y}");
        assert!(0.0f64.pow2_normalizer().is_finite());
        assert!(f64::NAN.pow2_normalizer().is_finite());
    }

    #[test]
    fn select_and_compare_agree_with_scalar() {
        let a = V::splat(1.0) * Wide([1.0, -2.0, 3.0, f64::NAN]);
        let b = Wide([0.5, 0.0, 3.0, 1.0]);
        let m = a.lt(b);
        let s = V::select(m, a, b);
        for i in 0..4 {
            let (x, y) = (a.get(i), b.get(i));
            let want = if x < y { x } else { y };
            assert!(s.get(i) == want || (s.get(i).is_nan() && want.is_nan()));
        }
        assert!(!V::all(m));
        assert!(V::all(b.le(V::splat(f64::INFINITY))));
        assert!(!V::all(a.le(V::splat(f64::INFINITY))), "NaN compares false");
    }

    #[test]
    fn copysign_and_abs() {
        let a = V::splat(2.0);
        let s = Wide([-1.0, 1.0, -0.0, 0.0]);
        assert_eq!(a.copysign(s).0, [-2.0, 2.0, -2.0, 2.0]);
        assert_eq!(Wide::<4, false>([-1.0, 2.0, -0.0, 3.0]).abs().0, [1.0, 2.0, 0.0, 3.0]);
    }
}
