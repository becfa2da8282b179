//! AVX2 + FMA lanes in explicit 256-bit registers, and [`Pair`], which runs
//! two lane groups side by side.
//!
//! The portable [`Wide`](super::lanes::Wide) relies on LLVM's SLP vectoriser,
//! which scalarises long branch-free kernels (compare, select, sort network)
//! into `cmov`s and lane shuffles. These types use `std::arch` intrinsics
//! directly, so every [`Lane`] operation is one or two instructions.
//!
//! Safety model: the intrinsics need AVX2 and FMA at run time. The types are
//! only ever created inside functions marked
//! `#[target_feature(enable = "avx2,fma")]` that are called after
//! [`dispatch`](super::lanes::dispatch) has confirmed the CPU supports them;
//! every method is `#[inline(always)]` so it is compiled inside that
//! function (this is the pattern of the `pulp` crate). Constructing one
//! elsewhere is a bug, hence `pub(crate)`.
#![cfg(target_arch = "x86_64")]

use std::arch::x86_64::*;
use std::mem::MaybeUninit;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use super::lanes::Lane;

/// Four `f64` in one `__m256d`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2x4(__m256d);

/// Mask of [`Avx2x4`]: all bits set per true lane.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2Mask(__m256d);

macro_rules! avx_binop {
    ($tr:ident, $f:ident, $intr:ident, $tra:ident, $fa:ident) => {
        impl $tr for Avx2x4 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                // SAFETY: see the module documentation (AVX2 checked by dispatch).
                Avx2x4(unsafe { $intr(self.0, o.0) })
            }
        }
        impl $tra for Avx2x4 {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = $tr::$f(*self, o);
            }
        }
    };
}
avx_binop!(Add, add, _mm256_add_pd, AddAssign, add_assign);
avx_binop!(Sub, sub, _mm256_sub_pd, SubAssign, sub_assign);
avx_binop!(Mul, mul, _mm256_mul_pd, MulAssign, mul_assign);

impl Div for Avx2x4 {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        // SAFETY: see the module documentation.
        Avx2x4(unsafe { _mm256_div_pd(self.0, o.0) })
    }
}

impl Neg for Avx2x4 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        // SAFETY: see the module documentation.
        Avx2x4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

macro_rules! avx_cmp {
    ($f:ident, $pred:ident) => {
        #[inline(always)]
        fn $f(self, o: Self) -> Avx2Mask {
            // SAFETY: see the module documentation.
            Avx2Mask(unsafe { _mm256_cmp_pd::<$pred>(self.0, o.0) })
        }
    };
}

impl Lane for Avx2x4 {
    type Mask = Avx2Mask;
    const LANES: usize = 4;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        // SAFETY: see the module documentation.
        Avx2x4(unsafe { _mm256_set1_pd(x) })
    }
    #[inline(always)]
    fn get(self, i: usize) -> f64 {
        let mut a = [0.0f64; 4];
        self.store(&mut a);
        a[i]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, x: f64) {
        let mut a = [0.0f64; 4];
        self.store(&mut a);
        a[i] = x;
        *self = Self::load(&a);
    }
    #[inline(always)]
    fn load(src: &[f64]) -> Self {
        let src = &src[..4];
        // SAFETY: `src` holds 4 values (checked above); unaligned load.
        Avx2x4(unsafe { _mm256_loadu_pd(src.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64]) {
        let dst = &mut dst[..4];
        // SAFETY: `dst` holds 4 values (checked above); unaligned store.
        unsafe { _mm256_storeu_pd(dst.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn store_uninit(self, dst: &mut [MaybeUninit<f64>]) {
        let dst = &mut dst[..4];
        // SAFETY: `dst` holds 4 values (checked above), `MaybeUninit<f64>`
        // has the layout of `f64`; unaligned store.
        unsafe { _mm256_storeu_pd(dst.as_mut_ptr().cast::<f64>(), self.0) }
    }
    /// Four entries at a time by a 4×4 transpose of four unaligned loads;
    /// the last `E mod 4` entries lane by lane.
    #[inline(always)]
    fn load_records<const E: usize>(src: &[f64]) -> [Self; E] {
        let src = &src[..4 * E];
        let mut out = [Self::splat(0.0); E];
        let mut e0 = 0;
        while e0 + 4 <= E {
            let rows = std::array::from_fn(|l| Self::load(&src[l * E + e0..]));
            out[e0..e0 + 4].copy_from_slice(&Self::transpose4(rows));
            e0 += 4;
        }
        for (e, o) in out.iter_mut().enumerate().skip(e0) {
            // SAFETY: see the module documentation.
            o.0 = unsafe { _mm256_set_pd(src[3 * E + e], src[2 * E + e], src[E + e], src[e]) };
        }
        out
    }
    /// Four entries at a time by a 4×4 transpose and one unaligned store per
    /// record; the last `E mod 4` entries lane by lane.
    #[inline(always)]
    fn store_records<const E: usize>(v: &[Self; E], dst: &mut [MaybeUninit<f64>]) {
        let dst = &mut dst[..4 * E];
        let mut e0 = 0;
        while e0 + 4 <= E {
            let rows = Self::transpose4([v[e0], v[e0 + 1], v[e0 + 2], v[e0 + 3]]);
            for (l, r) in rows.iter().enumerate() {
                r.store_uninit(&mut dst[l * E + e0..]);
            }
            e0 += 4;
        }
        for (e, ve) in v.iter().enumerate().skip(e0) {
            let mut a = [0.0f64; 4];
            ve.store(&mut a);
            for (l, &x) in a.iter().enumerate() {
                dst[l * E + e].write(x);
            }
        }
    }
    #[inline(always)]
    fn transpose4(c: [Self; 4]) -> [Self; 4] {
        // SAFETY: see the module documentation (AVX2 checked by dispatch).
        unsafe {
            let t0 = _mm256_unpacklo_pd(c[0].0, c[1].0); // c0[0] c1[0] c0[2] c1[2]
            let t1 = _mm256_unpackhi_pd(c[0].0, c[1].0); // c0[1] c1[1] c0[3] c1[3]
            let t2 = _mm256_unpacklo_pd(c[2].0, c[3].0);
            let t3 = _mm256_unpackhi_pd(c[2].0, c[3].0);
            [
                Avx2x4(_mm256_permute2f128_pd(t0, t2, 0x20)),
                Avx2x4(_mm256_permute2f128_pd(t1, t3, 0x20)),
                Avx2x4(_mm256_permute2f128_pd(t0, t2, 0x31)),
                Avx2x4(_mm256_permute2f128_pd(t1, t3, 0x31)),
            ]
        }
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        // SAFETY: see the module documentation (FMA checked by dispatch).
        Avx2x4(unsafe { _mm256_fmadd_pd(self.0, a.0, b.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: see the module documentation.
        Avx2x4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: see the module documentation.
        Avx2x4(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // maxpd(x, y) = x > y ? x : y, so this is `if o > self { o } else { self }`.
        // SAFETY: see the module documentation.
        Avx2x4(unsafe { _mm256_max_pd(o.0, self.0) })
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        // SAFETY: see the module documentation.
        Avx2x4(unsafe { _mm256_min_pd(o.0, self.0) })
    }
    avx_cmp!(lt, _CMP_LT_OQ);
    avx_cmp!(le, _CMP_LE_OQ);
    avx_cmp!(eq, _CMP_EQ_OQ);
    #[inline(always)]
    fn select(m: Avx2Mask, a: Self, b: Self) -> Self {
        // SAFETY: see the module documentation.
        Avx2x4(unsafe { _mm256_blendv_pd(b.0, a.0, m.0) })
    }
    #[inline(always)]
    fn all(m: Avx2Mask) -> bool {
        // SAFETY: see the module documentation.
        unsafe { _mm256_movemask_pd(m.0) == 0b1111 }
    }
    #[inline(always)]
    fn copysign(self, s: Self) -> Self {
        // SAFETY: see the module documentation.
        unsafe {
            let sign = _mm256_set1_pd(-0.0);
            Avx2x4(_mm256_or_pd(_mm256_andnot_pd(sign, self.0), _mm256_and_pd(sign, s.0)))
        }
    }
    #[inline(always)]
    fn pow2_normalizer(self) -> Self {
        // Same bit recipe as the scalar version: 2^(1023 − e) from the
        // biased exponent e of |x|, clamped so that the result is finite.
        // SAFETY: see the module documentation.
        unsafe {
            let bits = _mm256_castpd_si256(self.0);
            let e = _mm256_and_si256(_mm256_srli_epi64::<52>(bits), _mm256_set1_epi64x(0x7ff));
            let cap = _mm256_set1_epi64x(2045);
            let e = _mm256_blendv_epi8(e, cap, _mm256_cmpgt_epi64(e, cap));
            let out = _mm256_slli_epi64::<52>(_mm256_sub_epi64(_mm256_set1_epi64x(2046), e));
            Avx2x4(_mm256_castsi256_pd(out))
        }
    }
}

/// Two lane groups processed side by side: twice the lanes, and two
/// independent dependency chains in flight, which hides the latency of
/// divisions and square roots in kernels whose steps depend on each other.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pair<L>(L, L);

macro_rules! pair_binop {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident) => {
        impl<L: Lane> $tr for Pair<L> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                Pair($tr::$f(self.0, o.0), $tr::$f(self.1, o.1))
            }
        }
        impl<L: Lane> $tra for Pair<L> {
            #[inline(always)]
            fn $fa(&mut self, o: Self) {
                *self = $tr::$f(*self, o);
            }
        }
    };
}
pair_binop!(Add, add, AddAssign, add_assign);
pair_binop!(Sub, sub, SubAssign, sub_assign);
pair_binop!(Mul, mul, MulAssign, mul_assign);

impl<L: Lane> Div for Pair<L> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        Pair(self.0 / o.0, self.1 / o.1)
    }
}

impl<L: Lane> Neg for Pair<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Pair(-self.0, -self.1)
    }
}

impl<L: Lane> Lane for Pair<L> {
    type Mask = (L::Mask, L::Mask);
    const LANES: usize = 2 * L::LANES;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Pair(L::splat(x), L::splat(x))
    }
    #[inline(always)]
    fn get(self, i: usize) -> f64 {
        if i < L::LANES {
            self.0.get(i)
        } else {
            self.1.get(i - L::LANES)
        }
    }
    #[inline(always)]
    fn set(&mut self, i: usize, x: f64) {
        if i < L::LANES {
            self.0.set(i, x)
        } else {
            self.1.set(i - L::LANES, x)
        }
    }
    #[inline(always)]
    fn load(src: &[f64]) -> Self {
        Pair(L::load(src), L::load(&src[L::LANES..]))
    }
    #[inline(always)]
    fn load_records<const E: usize>(src: &[f64]) -> [Self; E] {
        let (a, b) = (L::load_records::<E>(src), L::load_records::<E>(&src[L::LANES * E..]));
        std::array::from_fn(|e| Pair(a[e], b[e]))
    }
    #[inline(always)]
    fn store_records<const E: usize>(v: &[Self; E], dst: &mut [MaybeUninit<f64>]) {
        let (a, b): ([L; E], [L; E]) = (std::array::from_fn(|e| v[e].0), std::array::from_fn(|e| v[e].1));
        let (lo, hi) = dst.split_at_mut(L::LANES * E);
        L::store_records(&a, lo);
        L::store_records(&b, hi);
    }
    #[inline(always)]
    fn store(self, dst: &mut [f64]) {
        self.0.store(dst);
        self.1.store(&mut dst[L::LANES..]);
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        Pair(self.0.mul_add(a.0, b.0), self.1.mul_add(a.1, b.1))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Pair(self.0.sqrt(), self.1.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Pair(self.0.abs(), self.1.abs())
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Pair(self.0.max(o.0), self.1.max(o.1))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Pair(self.0.min(o.0), self.1.min(o.1))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self::Mask {
        (self.0.lt(o.0), self.1.lt(o.1))
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self::Mask {
        (self.0.le(o.0), self.1.le(o.1))
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Self::Mask {
        (self.0.eq(o.0), self.1.eq(o.1))
    }
    #[inline(always)]
    fn select(m: Self::Mask, a: Self, b: Self) -> Self {
        Pair(L::select(m.0, a.0, b.0), L::select(m.1, a.1, b.1))
    }
    #[inline(always)]
    fn all(m: Self::Mask) -> bool {
        L::all(m.0) && L::all(m.1)
    }
    #[inline(always)]
    fn copysign(self, s: Self) -> Self {
        Pair(self.0.copysign(s.0), self.1.copysign(s.1))
    }
    #[inline(always)]
    fn pow2_normalizer(self) -> Self {
        Pair(self.0.pow2_normalizer(), self.1.pow2_normalizer())
    }
}

#[cfg(test)]
mod tests {
    use super::super::lanes::{dispatch, Simd};
    use super::*;

    /// Every operation of the AVX2 lanes against the scalar `f64` lane.
    #[target_feature(enable = "avx2,fma")]
    unsafe fn check_against_scalar() {
        let xs = [1.5, -2.25, 0.0, f64::NAN, 1e-300, -1e300, 3.0, -0.0];
        let ys = [0.5, -2.25, -1.0, 1.0, 2.0, 5.0, f64::NAN, 0.0];
        type P = Pair<Avx2x4>;
        let (x, y) = (P::load(&xs), P::load(&ys));
        let same = |got: P, want: &dyn Fn(f64, f64) -> f64| {
            for i in 0..8 {
                let w = want(xs[i], ys[i]);
                let g = got.get(i);
                assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "lane {i}: {g} vs {w}"
                );
            }
        };
        same(x + y, &|a, b| a + b);
        same(x - y, &|a, b| a - b);
        same(x * y, &|a, b| a * b);
        same(x / y, &|a, b| a / b);
        same(-x, &|a, _| -a);
        same(x.mul_add(y, x), &|a, b| a.mul_add(b, a));
        same(x.abs().sqrt(), &|a, _| a.abs().sqrt());
        same(x.max(y), &|a, b| Lane::max(a, b));
        same(x.min(y), &|a, b| Lane::min(a, b));
        same(P::select(x.lt(y), x, y), &|a, b| if a < b { a } else { b });
        same(P::select(x.le(y), x, y), &|a, b| if a <= b { a } else { b });
        same(P::select(x.eq(y), x, y), &|a, b| if a == b { a } else { b });
        same(x.copysign(y), &|a, b| a.copysign(b));
        same(x.pow2_normalizer(), &|a, _| a.pow2_normalizer());
        assert!(!P::all(x.lt(y)));
        assert!(P::all(P::splat(1.0).le(P::splat(2.0))));
        let mut z = x;
        z.set(5, 42.0);
        assert_eq!(z.get(5), 42.0);
        let mut out = [0.0; 8];
        z.store(&mut out);
        assert_eq!(out[5], 42.0);
    }

    /// Records in and out of the lanes: the transposing AVX2 and Pair
    /// versions against the definition (lane l of entry e ↔ src[l·E + e]).
    fn records_round_trip<L: Lane, const E: usize>() {
        let src: Vec<f64> = (0..L::LANES * E).map(|i| i as f64 * 1.25 - 7.0).collect();
        let v = L::load_records::<E>(&src);
        for (e, ve) in v.iter().enumerate() {
            for l in 0..L::LANES {
                assert_eq!(ve.get(l), src[l * E + e], "E = {E}, entry {e}, lane {l}");
            }
        }
        let mut out = vec![MaybeUninit::new(f64::NAN); L::LANES * E + 1];
        L::store_records(&v, &mut out);
        // SAFETY: every element was initialised above.
        let out: Vec<f64> = out.iter().map(|x| unsafe { x.assume_init() }).collect();
        assert_eq!(&out[..L::LANES * E], &src[..], "E = {E}");
        assert!(out[L::LANES * E].is_nan(), "E = {E}: wrote past the records");
    }

    #[target_feature(enable = "avx2,fma")]
    unsafe fn check_records() {
        records_round_trip::<Avx2x4, 3>();
        records_round_trip::<Avx2x4, 4>();
        records_round_trip::<Avx2x4, 9>();
        records_round_trip::<Pair<Avx2x4>, 9>();
        records_round_trip::<Pair<Avx2x4>, 3>();
    }

    #[test]
    fn records_in_and_out_of_the_lanes() {
        records_round_trip::<f64, 9>();
        records_round_trip::<super::super::lanes::F64x4<false>, 9>();
        records_round_trip::<super::super::lanes::F64x4<false>, 3>();
        if dispatch() == Simd::Avx2Fma {
            // SAFETY: dispatch() confirmed AVX2 and FMA.
            unsafe { check_records() }
        }
    }

    #[test]
    fn avx2_lanes_match_scalar_lanes() {
        if dispatch() == Simd::Avx2Fma {
            // SAFETY: dispatch() confirmed AVX2 and FMA.
            unsafe { check_against_scalar() }
        }
    }
}
