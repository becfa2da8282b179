//! Regression: settings of the analytic contact task that cannot make a
//! recording are errors naming the setting, not an abort. Before
//! `try_contact_task`, `strokes = 10⁹` asked for a 3·10¹² sample allocation
//! and two parallel planes gave a NaN recording.

use segreplay::datasets::{contact_task, try_contact_task, ContactTaskConfig, Plane};
use segreplay::CoreError;

fn field(cfg: &ContactTaskConfig) -> String {
    match try_contact_task(cfg) {
        Err(CoreError::Data { field, .. }) => field,
        other => panic!("expected a data error, got {:?}", other.map(|d| d.t.len())),
    }
}

#[test]
fn the_defaults_are_valid_and_unchanged() {
    let cfg = ContactTaskConfig::default();
    assert_eq!(try_contact_task(&cfg).unwrap(), contact_task(&cfg));
    let n = contact_task(&cfg).t.len();
    assert_eq!(n, (cfg.duration() * cfg.rate).round() as usize + 1);
}

#[test]
fn out_of_range_settings_name_themselves() {
    let base = ContactTaskConfig::default;
    assert_eq!(
        field(&ContactTaskConfig {
            strokes: 1_000_000_000,
            ..base()
        }),
        "rate"
    );
    assert_eq!(
        field(&ContactTaskConfig {
            contacts: usize::MAX,
            ..base()
        }),
        "rate"
    );
    assert_eq!(
        field(&ContactTaskConfig {
            rate: f64::NAN,
            ..base()
        }),
        "rate"
    );
    assert_eq!(
        field(&ContactTaskConfig {
            stroke_time: 0.0,
            ..base()
        }),
        "stroke_time"
    );
    assert_eq!(
        field(&ContactTaskConfig {
            force_range: [5.0, 1.0],
            ..base()
        }),
        "force_range"
    );
    assert_eq!(
        field(&ContactTaskConfig {
            surfaces: vec![],
            ..base()
        }),
        "surfaces"
    );
    let table = Plane::new([0.45, 0.0, 0.12], [0.0, 0.0, 1.0]);
    let mut tilted = table;
    tilted.normal = [0.0, 0.0, 2.0];
    assert_eq!(
        field(&ContactTaskConfig {
            surfaces: vec![tilted],
            ..base()
        }),
        "surfaces[0].normal"
    );
    let parallel = Plane::new([0.45, 0.0, 0.2], [0.0, 0.0, -1.0]);
    assert_eq!(
        field(&ContactTaskConfig {
            surfaces: vec![table, parallel],
            ..base()
        }),
        "surfaces"
    );
    let mut soft = table;
    soft.stiffness = -1.0;
    assert_eq!(
        field(&ContactTaskConfig {
            surfaces: vec![soft],
            ..base()
        }),
        "surfaces[0].stiffness"
    );
}
