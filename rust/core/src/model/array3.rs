//! Plain `[f64; 3]` vectors and row-major 3×3 matrices for the model's
//! kernels. The public API speaks nalgebra; inside the recursions these
//! small types keep unoptimised builds fast (nalgebra's generic layers cost
//! 15–40× per operation at `opt-level = 0`, which made the 10⁵-step
//! integrations of `cargo test` take minutes) and compile to the same code
//! when optimised.

use nalgebra::{Matrix3, Vector3};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 3-vector.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct V3(pub [f64; 3]);

/// A 3×3 matrix, row-major.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct M3(pub [[f64; 3]; 3]);

impl V3 {
    pub const ZERO: V3 = V3([0.0; 3]);

    #[inline]
    pub fn dot(self, o: V3) -> f64 {
        let (a, b) = (self.0, o.0);
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    #[inline]
    pub fn cross(self, o: V3) -> V3 {
        let (a, b) = (self.0, o.0);
        V3([
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ])
    }

    #[inline]
    pub fn norm_squared(self) -> f64 {
        self.dot(self)
    }

    #[inline]
    pub fn to_na(self) -> Vector3<f64> {
        Vector3::new(self.0[0], self.0[1], self.0[2])
    }

    #[inline]
    pub fn from_na(v: &Vector3<f64>) -> V3 {
        V3([v.x, v.y, v.z])
    }
}

impl Add for V3 {
    type Output = V3;
    #[inline]
    fn add(self, o: V3) -> V3 {
        V3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}

impl Sub for V3 {
    type Output = V3;
    #[inline]
    fn sub(self, o: V3) -> V3 {
        V3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}

impl Neg for V3 {
    type Output = V3;
    #[inline]
    fn neg(self) -> V3 {
        V3([-self.0[0], -self.0[1], -self.0[2]])
    }
}

impl Mul<f64> for V3 {
    type Output = V3;
    #[inline]
    fn mul(self, s: f64) -> V3 {
        V3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
}

impl AddAssign for V3 {
    #[inline]
    fn add_assign(&mut self, o: V3) {
        *self = *self + o;
    }
}

impl SubAssign for V3 {
    #[inline]
    fn sub_assign(&mut self, o: V3) {
        *self = *self - o;
    }
}

impl M3 {
    pub const ZERO: M3 = M3([[0.0; 3]; 3]);

    #[inline]
    pub fn transpose(&self) -> M3 {
        let a = &self.0;
        M3([
            [a[0][0], a[1][0], a[2][0]],
            [a[0][1], a[1][1], a[2][1]],
            [a[0][2], a[1][2], a[2][2]],
        ])
    }

    /// `self · b`.
    #[inline]
    pub fn mul_m(&self, b: &M3) -> M3 {
        let mut out = M3::ZERO;
        for i in 0..3 {
            let r = self.0[i];
            for j in 0..3 {
                out.0[i][j] = r[0] * b.0[0][j] + r[1] * b.0[1][j] + r[2] * b.0[2][j];
            }
        }
        out
    }

    /// `self · b · selfᵀ`: a body-frame inertia `b` in world axes.
    #[inline]
    pub fn congruence(&self, b: &M3) -> M3 {
        self.mul_m(&b.mul_m(&self.transpose()))
    }

    /// `m (|c|² 1 − c cᵀ)`: the parallel-axis term of a mass `m` at `c`.
    #[inline]
    pub fn parallel_axis(c: V3, m: f64) -> M3 {
        let (c, n2) = (c.0, c.norm_squared());
        let mut out = M3::ZERO;
        for i in 0..3 {
            for j in 0..3 {
                out.0[i][j] = m * (if i == j { n2 } else { 0.0 } - c[i] * c[j]);
            }
        }
        out
    }

    /// `[a]×` (so that `[a]× b = a × b`).
    #[inline]
    pub fn cross_matrix(a: V3) -> M3 {
        let [x, y, z] = a.0;
        M3([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    }

    #[inline]
    pub fn add_m(&self, b: &M3) -> M3 {
        let mut out = *self;
        for i in 0..3 {
            for j in 0..3 {
                out.0[i][j] += b.0[i][j];
            }
        }
        out
    }

    #[inline]
    pub fn to_na(self) -> Matrix3<f64> {
        let a = self.0;
        Matrix3::new(
            a[0][0], a[0][1], a[0][2], a[1][0], a[1][1], a[1][2], a[2][0], a[2][1], a[2][2],
        )
    }

    #[inline]
    pub fn from_na(m: &Matrix3<f64>) -> M3 {
        M3(std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])))
    }
}

impl Mul<V3> for M3 {
    type Output = V3;
    #[inline]
    fn mul(self, v: V3) -> V3 {
        let (a, v) = (&self.0, v.0);
        V3([
            a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
            a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
            a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
        ])
    }
}
