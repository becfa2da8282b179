//! Savitzky–Golay smoothing and differentiation (Savitzky & Golay 1964), and
//! the uniform-sampling check they need.
//!
//! The value or derivative at a sample is that of the least-squares polynomial
//! of degree `order` through the `2·half_width + 1` samples around it. Near the
//! ends the polynomial is fitted to the first (last) `2·half_width + 1` samples
//! and evaluated at the edge sample (scipy's `mode = "interp"`), so polynomials
//! of degree ≤ `order` are reproduced exactly everywhere.
//!
//! The filter weights come from a thin QR factorisation (modified Gram–Schmidt,
//! applied twice: Giraud et al. 2005) of the Vandermonde matrix on the abscissae
//! `s = u / half_width ∈ [−1, 1]`, which keeps it well conditioned:
//! `V = QR`, `a = R⁻¹ Qᵀ x`, `p⁽ᵈ⁾(u) = h⁻ᵈ Σ_q q!/(q−d)! s^{q−d} a_q`.

use crate::error::{check_finite, CoreError, Result};

/// Largest supported `half_width` (a window of 2·10⁵ + 1 samples).
pub const MAX_HALF_WIDTH: usize = 100_000;
/// Largest supported polynomial order (beyond it the monomial basis is too
/// ill-conditioned for the weights to be exact to ~1e-10).
pub const MAX_ORDER: usize = 16;

/// A Savitzky–Golay filter: window `2·half_width + 1`, polynomial `order`.
#[derive(Clone, Debug, PartialEq)]
pub struct SavGol {
    half_width: usize,
    order: usize,
    /// `R⁻¹ Qᵀ`, (order + 1, 2·half_width + 1): polynomial coefficients in `s`.
    pinv: Vec<f64>,
}

impl SavGol {
    /// The filter of `2·half_width + 1` samples and degree `order`
    /// (`order < 2·half_width + 1`, `order ≤` [`MAX_ORDER`]).
    pub fn new(half_width: usize, order: usize) -> Result<Self> {
        if half_width > MAX_HALF_WIDTH {
            let why = format!("half_width = {half_width} exceeds the maximum {MAX_HALF_WIDTH}");
            return Err(CoreError::data("half_width", None, why));
        }
        let len = 2 * half_width + 1;
        if order >= len {
            let why = format!(
                "order = {order} needs at least {} samples, the window 2·half_width + 1 has {len}",
                order + 1
            );
            return Err(CoreError::data("order", None, why));
        }
        if order > MAX_ORDER {
            return Err(CoreError::data(
                "order",
                None,
                format!("order = {order} exceeds the maximum {MAX_ORDER}"),
            ));
        }
        let (p, h) = (order + 1, half_width.max(1) as f64);
        // Columns of V (s^q), orthonormalised in place into Q; R upper (p, p).
        let mut q: Vec<Vec<f64>> = (0..p)
            .map(|e| {
                (0..len)
                    .map(|t| ((t as f64 - half_width as f64) / h).powi(e as i32))
                    .collect()
            })
            .collect();
        let mut r = vec![0.0; p * p];
        for j in 0..p {
            for _pass in 0..2 {
                let (done, rest) = q.split_at_mut(j);
                for (i, qi) in done.iter().enumerate() {
                    let dot: f64 = qi.iter().zip(&rest[0]).map(|(a, b)| a * b).sum();
                    r[i * p + j] += dot;
                    rest[0].iter_mut().zip(qi).for_each(|(b, a)| *b -= dot * a);
                }
            }
            let norm = q[j].iter().map(|a| a * a).sum::<f64>().sqrt();
            r[j * p + j] = norm;
            q[j].iter_mut().for_each(|a| *a /= norm);
        }
        // pinv = R⁻¹ Qᵀ by back substitution, one sample (column) at a time.
        let mut pinv = vec![0.0; p * len];
        for t in 0..len {
            for i in (0..p).rev() {
                let s: f64 = (i + 1..p).map(|c| r[i * p + c] * pinv[c * len + t]).sum();
                pinv[i * len + t] = (q[i][t] - s) / r[i * p + i];
            }
        }
        Ok(SavGol {
            half_width,
            order,
            pinv,
        })
    }

    /// Half the window, in samples.
    pub fn half_width(&self) -> usize {
        self.half_width
    }

    /// Degree of the fitted polynomial.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Window length `2·half_width + 1`.
    pub fn len(&self) -> usize {
        2 * self.half_width + 1
    }

    /// Always false: a window holds at least one sample.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Weights `c` such that `Σ_t c[t] x[t]` is derivative `deriv` (per sample
    /// step, i.e. `dt = 1`) at offset `at ∈ [−half_width, half_width]` from the
    /// window centre of the polynomial fitted to the window `x[0..len]`.
    pub fn coeffs(&self, deriv: usize, at: isize) -> Result<Vec<f64>> {
        let h = self.half_width as isize;
        if deriv > self.order {
            let why = format!("deriv = {deriv} exceeds the polynomial order {}", self.order);
            return Err(CoreError::data("deriv", None, why));
        }
        if at < -h || at > h {
            return Err(CoreError::data(
                "at",
                None,
                format!("offset {at} is outside [−{h}, {h}]"),
            ));
        }
        let mut c = vec![0.0; self.len()];
        self.weights(deriv, at, &mut c);
        Ok(c)
    }

    /// Gain of the centre sample in the interior smoothing filter (`deriv = 0`).
    pub fn centre_gain(&self) -> f64 {
        self.pinv[self.half_width] // s = 0: only the constant term remains
    }

    fn weights(&self, deriv: usize, at: isize, c: &mut [f64]) {
        let (len, h) = (self.len(), self.half_width.max(1) as f64);
        let s = at as f64 / h;
        c.fill(0.0);
        for q in deriv..=self.order {
            // d^deriv/du^deriv of (u/h)^q at u = at.
            let falling: f64 = (q - deriv + 1..=q).map(|v| v as f64).product();
            let f = falling * s.powi((q - deriv) as i32) / h.powi(deriv as i32);
            c.iter_mut()
                .zip(&self.pinv[q * len..(q + 1) * len])
                .for_each(|(c, p)| *c += f * p);
        }
    }

    /// Smooths (`deriv = 0`) or differentiates `x`, row-major (n, cols), along
    /// its rows sampled every `dt`; returns (n, cols).
    pub fn apply(&self, x: &[f64], n: usize, cols: usize, deriv: usize, dt: f64) -> Result<Vec<f64>> {
        let mut out = vec![0.0; x.len()];
        self.apply_into(x, n, cols, deriv, dt, &mut out)?;
        Ok(out)
    }

    /// [`SavGol::apply`] into `out` (n, cols).
    pub fn apply_into(&self, x: &[f64], n: usize, cols: usize, deriv: usize, dt: f64, out: &mut [f64]) -> Result<()> {
        let len = self.len();
        let shape = |field: &str, got: usize| {
            let want = n.checked_mul(cols).filter(|&w| w == got);
            match want {
                Some(_) => Ok(()),
                None => Err(CoreError::shape(
                    field,
                    format!("(N,cols) = ({n},{cols})"),
                    format!("{got} values"),
                )),
            }
        };
        shape("x", x.len())?;
        shape("out", out.len())?;
        if deriv > self.order {
            let why = format!("deriv = {deriv} exceeds the polynomial order {}", self.order);
            return Err(CoreError::data("deriv", None, why));
        }
        if n < len {
            let why = format!("{n} samples are fewer than the window 2·half_width + 1 = {len}");
            return Err(CoreError::data("x", None, why));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(CoreError::data("dt", None, format!("must be finite and > 0, got {dt}")));
        }
        check_finite("x", x, cols)?;
        let scale = dt.powi(-(deriv as i32));
        let h = self.half_width;
        let mut c = vec![0.0; len];
        // Interior: one filter, applied as `len` shifted axpys over blocks of
        // the flattened rows (contiguous, vectorised, the block stays in L1).
        self.weights(deriv, 0, &mut c);
        c.iter_mut().for_each(|v| *v *= scale);
        let (lo, hi) = (h * cols, (n - h) * cols);
        const BLOCK: usize = 1024;
        for start in (lo..hi).step_by(BLOCK) {
            let end = (start + BLOCK).min(hi);
            let dst = &mut out[start..end];
            dst.fill(0.0);
            for (t, &ct) in c.iter().enumerate() {
                let src = &x[start + t * cols - lo..end + t * cols - lo];
                dst.iter_mut().zip(src).for_each(|(d, s)| *d += ct * s);
            }
        }
        // Edges: the polynomial of the first / last window, off centre.
        for e in 1..=h {
            for (row, first) in [(h - e, 0), (n - 1 - h + e, n - len)] {
                let at = if first == 0 { -(e as isize) } else { e as isize };
                self.weights(deriv, at, &mut c);
                for col in 0..cols {
                    let v: f64 = c
                        .iter()
                        .enumerate()
                        .map(|(t, ct)| ct * x[(first + t) * cols + col])
                        .sum();
                    out[row * cols + col] = v * scale;
                }
            }
        }
        Ok(())
    }
}

/// [`SavGol`] in one call: derivative `deriv` of `x` (n, cols) into `out`.
#[allow(clippy::too_many_arguments)]
pub fn savgol(
    x: &[f64],
    n: usize,
    cols: usize,
    half_width: usize,
    order: usize,
    deriv: usize,
    dt: f64,
    out: &mut [f64],
) -> Result<()> {
    SavGol::new(half_width, order)?.apply_into(x, n, cols, deriv, dt, out)
}

/// Checks that the time stamps `t` are finite, strictly increasing and uniform
/// (every step within `tol_rel` of the mean step) and returns the mean step
/// `(t[n−1] − t[0]) / (n − 1)`. Steps are differences of `t`, so with large
/// offsets (Unix time) `tol_rel` must allow for their rounding (`ε·|t| / dt`).
pub fn check_uniform(t: &[f64], tol_rel: f64) -> Result<f64> {
    if !(tol_rel.is_finite() && tol_rel >= 0.0) {
        return Err(CoreError::data(
            "tol_rel",
            None,
            format!("must be finite and ≥ 0, got {tol_rel}"),
        ));
    }
    if t.len() < 2 {
        return Err(CoreError::data(
            "t",
            None,
            format!("need at least 2 time stamps, got {}", t.len()),
        ));
    }
    check_finite("t", t, 1)?;
    if let Some(i) = (1..t.len()).find(|&i| t[i] <= t[i - 1]) {
        let why = format!(
            "not strictly increasing: t[{i}] = {} ≤ t[{}] = {}",
            t[i],
            i - 1,
            t[i - 1]
        );
        return Err(CoreError::data("t", Some(i), why));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if let Some(i) = (1..t.len()).find(|&i| ((t[i] - t[i - 1]) - dt).abs() > tol_rel * dt) {
        let step = t[i] - t[i - 1];
        let why = format!(
            "non-uniform sampling: step t[{i}] − t[{}] = {step:e} differs from the mean step {dt:e} by {:.2e} \
             (relative), more than tol_rel = {tol_rel:e}; resample to a uniform grid first",
            i - 1,
            (step - dt).abs() / dt
        );
        return Err(CoreError::data("t", Some(i), why));
    }
    Ok(dt)
}
