//! Invariant: a Savitzky–Golay filter of degree `order` reproduces every
//! polynomial of degree ≤ `order` exactly — value, first and second derivative,
//! edges included — and its weights equal the pseudo-inverse of the window's
//! Vandermonde matrix (computed independently with nalgebra); bad input errors.

use nalgebra::DMatrix;
use segreplay::estimation::savgol::{check_uniform, savgol, SavGol};
use segreplay::CoreError;

/// p(t) = Σ b_q t^q and its first two derivatives.
fn poly(b: &[f64], t: f64) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (q, &bq) in b.iter().enumerate() {
        let q = q as i32;
        out[0] += bq * t.powi(q);
        out[1] += if q >= 1 { bq * q as f64 * t.powi(q - 1) } else { 0.0 };
        out[2] += if q >= 2 {
            bq * (q * (q - 1)) as f64 * t.powi(q - 2)
        } else {
            0.0
        };
    }
    out
}

#[test]
fn polynomials_up_to_the_order_are_exact_everywhere() {
    for (h, order) in [(0, 0), (1, 1), (1, 2), (2, 2), (3, 3), (5, 2), (7, 4), (10, 6), (12, 8)] {
        let (n, dt, t0) = (4 * h + 9, 0.01, 0.3);
        let sg = SavGol::new(h, order).unwrap();
        // Two columns: a full-degree polynomial and a lower-degree one.
        let b1: Vec<f64> = (0..=order)
            .map(|q| 1.0 + 0.5 * q as f64 * (-1f64).powi(q as i32))
            .collect();
        let b2: Vec<f64> = (0..order.max(1)).map(|q| 2.0 - q as f64).collect();
        let t: Vec<f64> = (0..n).map(|i| t0 + i as f64 * dt).collect();
        let x: Vec<f64> = t.iter().flat_map(|&ti| [poly(&b1, ti)[0], poly(&b2, ti)[0]]).collect();
        for deriv in 0..=order.min(2) {
            let got = sg.apply(&x, n, 2, deriv, dt).unwrap();
            for i in 0..n {
                for (col, b) in [&b1, &b2].into_iter().enumerate() {
                    let want = poly(b, t[i])[deriv];
                    let scale = b.iter().map(|v| v.abs()).sum::<f64>() * [1.0, 10.0, 100.0][deriv];
                    let err = (got[i * 2 + col] - want).abs();
                    assert!(
                        err < 1e-9 * scale,
                        "h={h} order={order} d={deriv} i={i} col={col}: {err:e}"
                    );
                }
            }
        }
    }
}

/// Weights from nalgebra's pseudo-inverse of the integer-abscissa Vandermonde.
fn reference_weights(h: usize, order: usize, deriv: usize, at: isize) -> Vec<f64> {
    let len = 2 * h + 1;
    let v = DMatrix::from_fn(len, order + 1, |t, q| (t as f64 - h as f64).powi(q as i32));
    let pinv = v.pseudo_inverse(1e-14).unwrap();
    (0..len)
        .map(|t| {
            (deriv..=order)
                .map(|q| {
                    let falling: f64 = (q - deriv + 1..=q).map(|x| x as f64).product();
                    falling * (at as f64).powi((q - deriv) as i32) * pinv[(q, t)]
                })
                .sum()
        })
        .collect()
}

#[test]
fn weights_equal_the_vandermonde_pseudo_inverse() {
    for (h, order) in [(2, 2), (3, 3), (4, 2), (6, 5), (8, 4)] {
        let sg = SavGol::new(h, order).unwrap();
        for deriv in 0..=order {
            for at in -(h as isize)..=h as isize {
                let (got, want) = (sg.coeffs(deriv, at).unwrap(), reference_weights(h, order, deriv, at));
                for (g, w) in got.iter().zip(&want) {
                    assert!(
                        (g - w).abs() < 1e-10 * (1.0 + w.abs()),
                        "h={h} o={order} d={deriv} at={at}"
                    );
                }
            }
        }
    }
}

#[test]
fn closed_forms_of_the_classic_filters() {
    // Quadratic smoothing, centre (Savitzky & Golay 1964, derived from the
    // normal equations with Σt² = h(h+1)(2h+1)/3, Σt⁴ = h(h+1)(2h+1)(3h²+3h−1)/15):
    // c_t = (3(3h²+3h−1) − 15t²) / ((2h−1)(2h+1)(2h+3)).
    for h in 1..8usize {
        let c = SavGol::new(h, 2).unwrap().coeffs(0, 0).unwrap();
        let hf = h as f64;
        for (i, ci) in c.iter().enumerate() {
            let t = i as f64 - hf;
            let want = (3.0 * (3.0 * hf * hf + 3.0 * hf - 1.0) - 15.0 * t * t)
                / ((2.0 * hf - 1.0) * (2.0 * hf + 1.0) * (2.0 * hf + 3.0));
            assert!((ci - want).abs() < 1e-13, "h={h} t={t}");
        }
        // First derivative of a linear (or quadratic) fit: t / Σt².
        let d = SavGol::new(h, 1).unwrap().coeffs(1, 0).unwrap();
        for (i, di) in d.iter().enumerate() {
            let t = i as f64 - hf;
            assert!((di - 3.0 * t / (hf * (hf + 1.0) * (2.0 * hf + 1.0))).abs() < 1e-13);
        }
    }
}

#[test]
fn smoothing_is_a_projection_and_the_free_function_agrees() {
    for (h, order) in [(3, 2), (10, 3), (25, 4)] {
        let sg = SavGol::new(h, order).unwrap();
        let c = sg.coeffs(0, 0).unwrap();
        // Hat-matrix row: Σ c² = c_centre (= centre_gain), and Σ c = 1.
        assert!((c.iter().map(|v| v * v).sum::<f64>() - sg.centre_gain()).abs() < 1e-12);
        assert!((c.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(
            (sg.len(), sg.half_width(), sg.order(), sg.is_empty()),
            (2 * h + 1, h, order, false)
        );
        let n = 3 * sg.len();
        let x: Vec<f64> = (0..3 * n).map(|i| ((i * 7919) % 101) as f64 * 0.01).collect();
        let mut out = vec![0.0; 3 * n];
        savgol(&x, n, 3, h, order, 1, 0.002, &mut out).unwrap();
        assert_eq!(out, sg.apply(&x, n, 3, 1, 0.002).unwrap());
    }
}

fn field(e: CoreError) -> (String, Option<usize>) {
    match e {
        CoreError::Data { field, index, .. } => (field, index),
        CoreError::Shape { field, .. } => (field, None),
        CoreError::Unreachable { .. } => ("unreachable".into(), None),
    }
}

#[test]
fn every_bad_filter_or_input_is_an_error() {
    assert_eq!(field(SavGol::new(2, 5).unwrap_err()), ("order".into(), None));
    assert_eq!(field(SavGol::new(2, 5).unwrap_err()).0, "order");
    assert!(SavGol::new(2, 5)
        .unwrap_err()
        .to_string()
        .contains("needs at least 6 samples"));
    assert_eq!(field(SavGol::new(20, 17).unwrap_err()).0, "order");
    assert_eq!(field(SavGol::new(usize::MAX / 2, 2).unwrap_err()).0, "half_width");
    let sg = SavGol::new(3, 2).unwrap();
    assert_eq!(field(sg.coeffs(3, 0).unwrap_err()).0, "deriv");
    assert_eq!(field(sg.coeffs(0, 4).unwrap_err()).0, "at");
    let x = vec![1.0; 20 * 2];
    assert_eq!(field(sg.apply(&x, 20, 2, 3, 0.1).unwrap_err()).0, "deriv");
    assert_eq!(field(sg.apply(&x[..12], 6, 2, 0, 0.1).unwrap_err()).0, "x");
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(field(sg.apply(&x, 20, 2, 0, dt).unwrap_err()).0, "dt");
    }
    assert_eq!(
        sg.apply(&x[..39], 20, 2, 0, 0.1).unwrap_err().to_string(),
        "x: expected (N,cols) = (20,2), got 39 values"
    );
    let mut out = vec![0.0; 3];
    assert_eq!(field(sg.apply_into(&x, 20, 2, 0, 0.1, &mut out).unwrap_err()).0, "out");
    let mut bad = x.clone();
    bad[2 * 13 + 1] = f64::NAN;
    assert_eq!(
        field(sg.apply(&bad, 20, 2, 0, 0.1).unwrap_err()),
        ("x".into(), Some(13))
    );
    assert!(sg.apply(&[], usize::MAX, 2, 0, 0.1).is_err());
}

#[test]
fn uniform_time_stamps_give_their_step() {
    let t: Vec<f64> = (0..1000).map(|i| 12.5 + i as f64 * 1e-3).collect();
    assert!((check_uniform(&t, 1e-6).unwrap() - 1e-3).abs() < 1e-15);
    assert!((check_uniform(&[0.0, 0.5], 0.0).unwrap() - 0.5).abs() < 1e-15);
}

#[test]
fn bad_time_stamps_name_the_first_bad_index() {
    let good: Vec<f64> = (0..50).map(|i| i as f64 * 0.01).collect();
    assert_eq!(field(check_uniform(&good[..1], 1e-3).unwrap_err()), ("t".into(), None));
    assert_eq!(field(check_uniform(&good, -1.0).unwrap_err()).0, "tol_rel");
    assert_eq!(field(check_uniform(&good, f64::NAN).unwrap_err()).0, "tol_rel");
    let mut t = good.clone();
    t[9] = f64::INFINITY;
    assert_eq!(field(check_uniform(&t, 1e-3).unwrap_err()), ("t".into(), Some(9)));
    let mut t = good.clone();
    t[17] = t[16];
    let e = check_uniform(&t, 1e-3).unwrap_err();
    assert_eq!(
        e.to_string(),
        "t: not strictly increasing: t[17] = 0.16 ≤ t[16] = 0.16 (first bad index 17)"
    );
    let mut t = good.clone();
    t[30] += 0.004; // steps 0.014 then 0.006
    let e = check_uniform(&t, 1e-3).unwrap_err();
    assert!(e.to_string().contains("resample"), "{e}");
    assert_eq!(field(e), ("t".into(), Some(30)));
}
