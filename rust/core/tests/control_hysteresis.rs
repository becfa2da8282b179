//! The contact switch's truth table: on above `f_on`, off below `f_off`,
//! nothing inside the band, no switch before the minimum dwell in a mode
//! (counted with 1 ms samples, robust to the rounding of `Σ dt`), NaN and
//! bad `dt` handled, and the constructor's validation.

use segreplay::control::{ContactMode, Hysteresis};

const DT: f64 = 1e-3;

#[test]
fn truth_table_without_dwell() {
    let mut h = Hysteresis::try_new(5.0, 2.0, 0.0).unwrap();
    use ContactMode::*;
    // (force, expected mode after, expected switch)
    let table = [
        (0.0, Free, None),
        (4.9, Free, None),
        (5.0, Free, None), // strictly above f_on
        (5.1, Contact, Some(Contact)),
        (9.0, Contact, None),
        (3.0, Contact, None), // inside the band
        (2.0, Contact, None), // strictly below f_off
        (1.9, Free, Some(Free)),
        (3.0, Free, None), // inside the band, from below
        (f64::NAN, Free, None),
        (6.0, Contact, Some(Contact)),
        (f64::NAN, Contact, None),
        (-1.0, Free, Some(Free)),
    ];
    for (i, (force, mode, switch)) in table.into_iter().enumerate() {
        assert_eq!(h.update(DT, force), switch, "row {i}: force {force}");
        assert_eq!(h.mode(), mode, "row {i}");
    }
}

#[test]
fn dwell_holds_each_mode() {
    let dwell = 0.020; // 20 samples of 1 ms
    let mut h = Hysteresis::try_new(5.0, 2.0, dwell).unwrap();
    assert_eq!(
        h.update(DT, 6.0),
        Some(ContactMode::Contact),
        "free since forever: switches at once"
    );
    // A bounce: the force drops out right after the touch. It is held for
    // 19 more samples (time in mode 1..19 ms < 20 ms)...
    for k in 1..20 {
        assert_eq!(h.update(DT, 0.0), None, "sample {k}");
        assert_eq!(h.mode(), ContactMode::Contact);
    }
    // ... and released at the 20th (20 ms after the switch).
    assert_eq!(h.update(DT, 0.0), Some(ContactMode::Free));
    // Free now: a force spike inside the dwell is ignored, one after it is not.
    for _ in 1..20 {
        assert_eq!(h.update(DT, 100.0), None);
    }
    assert_eq!(h.update(DT, 100.0), Some(ContactMode::Contact));
    assert!(h.time_in_mode() == 0.0);
    // The dwell only delays: if the force is back in the band when it ends, no switch.
    for _ in 1..20 {
        h.update(DT, 0.0);
    }
    assert_eq!(h.update(DT, 3.0), None);
    assert_eq!(h.mode(), ContactMode::Contact);
}

#[test]
fn bad_dt_counts_as_zero_and_reset() {
    let mut h = Hysteresis::try_new(5.0, 2.0, 0.010).unwrap();
    h.update(DT, 6.0);
    for dt in [f64::NAN, -1.0, f64::INFINITY, 0.0] {
        assert_eq!(h.update(dt, 0.0), None);
    }
    assert_eq!(h.time_in_mode(), 0.0);
    h.reset(ContactMode::Free);
    assert_eq!(h.mode(), ContactMode::Free);
    assert_eq!(
        h.update(DT, 6.0),
        Some(ContactMode::Contact),
        "reset allows an immediate switch"
    );
    assert_eq!(h.thresholds(), (5.0, 2.0));
    assert_eq!(h.min_dwell(), 0.010);
}

#[test]
fn constructor_validates() {
    assert!(Hysteresis::try_new(2.0, 5.0, 0.0).is_err(), "f_off > f_on");
    assert!(Hysteresis::try_new(2.0, 2.0, 0.0).is_err(), "f_off = f_on");
    assert!(Hysteresis::try_new(f64::NAN, 1.0, 0.0).is_err());
    assert!(Hysteresis::try_new(f64::INFINITY, 1.0, 0.0).is_err());
    assert!(Hysteresis::try_new(5.0, 2.0, -0.1).is_err());
    assert!(Hysteresis::try_new(5.0, 2.0, f64::NAN).is_err());
    let err = Hysteresis::try_new(2.0, 5.0, 0.0).unwrap_err().to_string();
    assert!(err.contains("f_off < f_on"), "{err}");
}
