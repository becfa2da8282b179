//! The shape of the surface as the tool feels it during a contact: an
//! exponentially forgetting least-squares fit of the constrained coordinates
//! of the tip against its free (tangential) coordinates. On a table that is
//! tilted (or gently curved) relative to the demonstration, the gradient says
//! how fast the surface rises along the path, so the velocity set-point along
//! the constrained directions can follow it and the contact damping does not
//! push against the slope. Allocation-free; a few flops per tick.

use nalgebra::{Matrix3, Vector3};

/// Slopes are clamped to this magnitude (tan 30°).
const MAX_SLOPE: f64 = 0.577;

/// A local plane fit `c_j ≈ a_j + g_j · u` over the recent contact (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceTracker {
    frame: Matrix3<f64>,
    free: usize,
    origin: Vector3<f64>,
    forget: f64,
    ridge: f64,
    /// Σ w φ φᵀ with φ = [1, u₀, u₁].
    s: Matrix3<f64>,
    /// Σ w φ c_j, one column per constrained coordinate (frame columns `free..3`).
    r: Matrix3<f64>,
}

impl SurfaceTracker {
    /// A tracker in `frame` (free columns first, `constrained` last ones
    /// constrained) with positions taken about `origin`, forgetting with
    /// time constant `memory` (s); slopes over a spread below `resolution`
    /// (m) are shrunk towards zero.
    pub fn new(frame: Matrix3<f64>, constrained: usize, origin: Vector3<f64>, memory: f64, resolution: f64) -> Self {
        SurfaceTracker {
            frame,
            free: 3 - constrained.min(3),
            origin,
            forget: memory.max(1e-3),
            ridge: resolution * resolution,
            s: Matrix3::zeros(),
            r: Matrix3::zeros(),
        }
    }

    fn regressor(&self, local: &Vector3<f64>) -> Vector3<f64> {
        let u = |i: usize| if i < self.free { local[i] } else { 0.0 };
        Vector3::new(1.0, u(0), u(1))
    }

    /// Adds the tip position `tip` after `dt` seconds.
    pub fn update(&mut self, dt: f64, tip: &Vector3<f64>) {
        let decay = (-dt / self.forget).exp();
        let local = self.frame.transpose() * (tip - self.origin);
        let phi = self.regressor(&local);
        self.s = self.s * decay + phi * phi.transpose();
        let mut c = Vector3::zeros();
        for j in self.free..3 {
            c[j] = local[j];
        }
        self.r = self.r * decay + phi * c.transpose();
    }

    /// The gradient: row `j` (a constrained frame column) gives `∂c_j/∂u_i`
    /// for the free columns `i`; zero until the tool has moved.
    pub fn gradient(&self) -> Matrix3<f64> {
        let weight = self.s[(0, 0)];
        let mut g = Matrix3::zeros();
        if weight <= 0.0 {
            return g;
        }
        let mut lhs = self.s;
        for i in 1..3 {
            lhs[(i, i)] += self.ridge * weight;
        }
        let Some(chol) = lhs.cholesky() else { return g };
        let coef = chol.solve(&self.r); // rows: [a; g_u0; g_u1], columns: c_j
        for j in self.free..3 {
            for i in 0..self.free.min(2) {
                g[(j, i)] = coef[(i + 1, j)].clamp(-MAX_SLOPE, MAX_SLOPE);
            }
        }
        g
    }

    /// The velocity along the constrained directions (base frame) that keeps
    /// the tool on the fitted surface while it moves at `velocity` along the free ones.
    pub fn follow(&self, velocity: &Vector3<f64>) -> Vector3<f64> {
        let local = self.frame.transpose() * velocity;
        let mut u = Vector3::zeros();
        for i in 0..self.free {
            u[i] = local[i];
        }
        self.frame * (self.gradient() * u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_the_slope_of_a_tilted_plane() {
        let frame = Matrix3::identity(); // x, y free; z constrained
        let mut t = SurfaceTracker::new(frame, 1, Vector3::zeros(), 1.0, 1e-3);
        let slope = 5f64.to_radians().tan();
        for k in 0..3000 {
            let x = 0.05 * (k as f64 * 2e-3).sin();
            t.update(1e-3, &Vector3::new(x, 0.0, 0.01 + slope * x));
        }
        let v = t.follow(&Vector3::new(0.1, 0.0, 0.0));
        assert!((v.z - 0.1 * slope).abs() < 1e-2 * 0.1 * slope, "{v}"); // the ridge shrinks by var/(var + res²)
        assert!(v.x.abs() < 1e-12 && v.y.abs() < 1e-9);
        // No motion: no slope.
        let still = SurfaceTracker::new(frame, 1, Vector3::zeros(), 1.0, 1e-3);
        assert_eq!(still.follow(&Vector3::new(0.1, 0.0, 0.0)), Vector3::zeros());
    }
}
