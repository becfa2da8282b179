//! Budgets and counts of the fuzz targets (`tests/fuzz_*.rs`), shared with
//! `#[path = "support/fuzz.rs"] mod fuzz;`.
//!
//! A target runs its own small number of cases by default (CI sets
//! `PROPTEST_RNG_SEED`, so the cases are the same in every run). A long run
//! outside CI sets `SEGREPLAY_FUZZ_CASES=N`: each target then runs
//! `N × weight` cases (slow simulation targets have small weights), and
//! `SEGREPLAY_FUZZ_REPORT=FILE` appends `target count` lines to FILE
//! (`python benches/fuzz.py` sets both, in a release build).
//!
//! A target passes when no input panics: every entry point returns its
//! value or a [`segreplay::CoreError`] (proptest catches a panic and shrinks
//! the input that caused it).
#![allow(dead_code)]

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError, TestRunner};
use std::io::Write;
use std::sync::atomic::{AtomicU64, Ordering};

/// The number of cases of a target: `ci` unless `SEGREPLAY_FUZZ_CASES` is set.
pub fn cases(ci: u32, weight: f64) -> u32 {
    match std::env::var("SEGREPLAY_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
    {
        Some(n) => (n * weight).round().clamp(1.0, u32::MAX as f64) as u32,
        None => ci,
    }
}

/// Runs `test` on `cases(ci, weight)` inputs drawn from `strategy`, counts
/// them (`source` is the calling test's `file!()`, where proptest keeps the
/// failures it found), and fails (panics, for the test harness) on the first input whose
/// test fails or panics, after shrinking it.
pub fn fuzz<S: Strategy>(
    source: &'static str,
    name: &str,
    ci: u32,
    weight: f64,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let config = Config {
        cases: cases(ci, weight),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        max_shrink_iters: 4096,
        source_file: Some(source),
        ..Config::default()
    };
    let count = AtomicU64::new(0);
    let mut runner = TestRunner::new(config);
    let result = runner.run(&strategy, |value| {
        count.fetch_add(1, Ordering::Relaxed);
        test(value)
    });
    let n = count.load(Ordering::Relaxed);
    eprintln!("fuzz {name}: {n} inputs");
    if let Ok(path) = std::env::var("SEGREPLAY_FUZZ_REPORT") {
        if let Ok(mut fh) = std::fs::OpenOptions::new().create(true).append(true).open(path) {
            let _ = writeln!(fh, "{name} {n}");
        }
    }
    if let Err(e) = result {
        panic!("fuzz {name}: {e}");
    }
}

/// Floats a user might pass: any bit pattern, and the edge values.
pub fn hostile() -> impl Strategy<Value = f64> + Clone {
    use proptest::prelude::*;
    prop_oneof![
        3 => -10.0..10.0f64,
        2 => any::<f64>(),
        1 => prop::sample::select(vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-320,
            1e-9,
            1e300,
            -1e300,
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ]),
    ]
}

/// Sizes and counts a user might pass: small ones mostly, and huge ones.
pub fn count() -> impl Strategy<Value = usize> + Clone {
    use proptest::prelude::*;
    prop_oneof![
        4 => 0..12usize,
        1 => prop::sample::select(vec![100, 10_000, 1 << 40, usize::MAX / 2, usize::MAX]),
    ]
}
