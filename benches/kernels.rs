//! Criterion benches of the core kernels (`cargo bench -p segreplay --bench kernels`).
//! Throughput is reported per sample (rolling WLS) or per matrix (svd3); compare
//! with `/work/shared/bench/numpy_reference.py` run on the same machine.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use segreplay::estimation::rolling_wls::{rolling_wls, rolling_wls_theta_kernel, Kernel, WlsConfig};
use segreplay::rng::Rng;
use std::hint::black_box;

fn bench_svd3(c: &mut Criterion) {
    let n = 300_000;
    let mut rng = Rng::new(1);
    let a: Vec<f64> = (0..9 * n).map(|_| rng.symmetric()).collect();
    let (mut u, mut s, mut vt) = (vec![0.0; 9 * n], vec![0.0; 3 * n], vec![0.0; 9 * n]);
    let mut g = c.benchmark_group("svd3");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("svd3_batch/300k", |b| {
        b.iter(|| segreplay::linalg::svd3_batch(black_box(&a), &mut u, &mut s, &mut vt).unwrap())
    });
    g.finish();
}

/// The regressor of `numpy_reference.py`: `φ = [1, p, p', p'']` (k = 10),
/// `f = K (p − p̄) + noise` (m = 3), uniform weights, W = 100.
fn bench_rolling_wls(c: &mut Criterion) {
    let (n, k, m, window, dt) = (60_000, 10, 3, 100, 1e-3);
    let mut rng = Rng::new(2);
    let mut p = vec![[0.0; 3]; n];
    for (i, pi) in p.iter_mut().enumerate() {
        let t = i as f64 * dt;
        *pi = [0.3 + 0.05 * t.sin(), 0.0, 0.2 + 1e-3 * (7.0 * t).sin()];
        pi.iter_mut().for_each(|x| *x += 1e-6 * rng.symmetric());
    }
    let grad = |x: &[[f64; 3]]| -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                std::array::from_fn(|j| (x[b][j] - x[a][j]) / ((b - a) as f64 * dt))
            })
            .collect()
    };
    let v = grad(&p);
    let acc = grad(&v);
    let mut phi = Vec::with_capacity(n * k);
    let mut f = Vec::with_capacity(n * m);
    for i in 0..n {
        phi.push(1.0);
        phi.extend(p[i].iter().chain(&v[i]).chain(&acc[i]));
        f.extend([0.0, 0.0, 2e4 * (p[i][2] - 0.2)].map(|x| x + 0.05 * rng.symmetric()));
    }
    let mut theta = vec![0.0; n * k * m];
    let mut g = c.benchmark_group("rolling_wls");
    g.throughput(Throughput::Elements(n as u64));
    for (name, ridge) in [("n60k_k10_m3_W100", 0.0), ("n60k_k10_m3_W100_ridge", 1e-9)] {
        g.bench_function(name, |b| {
            b.iter(|| rolling_wls(black_box(&phi), &f, n, k, m, None, window, &[ridge], &mut theta).unwrap())
        });
    }
    // θ only (what `segreplay.rolling_wls` and the NumPy reference return).
    let cfg = WlsConfig {
        ridge: vec![1e-9],
        ..WlsConfig::new(window)
    };
    g.bench_function("n60k_k10_m3_W100_ridge_theta_only", |b| {
        b.iter(|| rolling_wls_theta_kernel(black_box(&phi), &f, n, k, m, None, &cfg, &mut theta, Kernel::Auto).unwrap())
    });
    g.finish();
}

mod control_bench;

criterion_group!(benches, bench_svd3, bench_rolling_wls, control_bench::bench_controller);
criterion_main!(benches);
