//! Fuzz target of the CSV reader (`segreplay::io`): raw bytes, and
//! table-shaped text in every dialect with hostile cells. No input panics;
//! a table that reads has `rows × cols` values and a header.

#[path = "support/fuzz.rs"]
mod fuzz;

use proptest::prelude::*;
use segreplay::io::{parse_csv_table, Delimiter, Dialect};

fn check(bytes: &[u8], delimiter: Option<Delimiter>) -> Result<(), TestCaseError> {
    let _ = Dialect::detect(bytes, delimiter);
    if let Ok(t) = parse_csv_table(bytes, delimiter) {
        prop_assert_eq!(t.values.len(), t.rows * t.cols());
        prop_assert!(t.rows > 0 && t.cols() > 0);
    }
    Ok(())
}

fn delimiter() -> impl Strategy<Value = Option<Delimiter>> {
    prop::sample::select(vec![
        None,
        Some(Delimiter::Comma),
        Some(Delimiter::Semicolon),
        Some(Delimiter::Tab),
        Some(Delimiter::Whitespace),
    ])
}

#[test]
fn csv_bytes() {
    let s = (prop::collection::vec(any::<u8>(), 0..400), delimiter());
    fuzz::fuzz(file!(), "csv bytes", 1000, 1.0, s, |(bytes, d)| check(&bytes, d));
}

#[test]
fn csv_tables() {
    let cell = prop_oneof![
        any::<f64>().prop_map(|v| format!("{v:?}")),
        any::<i64>().prop_map(|v| v.to_string()),
        prop::sample::select(vec![
            "",
            " ",
            "nan",
            "-inf",
            "1e400",
            "1,5",
            "1.5.5",
            "\"2\"",
            "\"",
            "abc",
            "\u{feff}1"
        ])
        .prop_map(str::to_string),
        "[ -~]{0,6}",
    ];
    let name = prop::sample::select(vec![
        "t", "x", "y", "z", "fx", "fy", "fz", "q1", "tau1", "", "\"t\"", "a b",
    ]);
    let s = (
        prop::collection::vec(name, 1..12),
        prop::collection::vec(prop::collection::vec(cell, 0..13), 0..8),
        prop::sample::select(vec![",", ";", "\t", "  ", " ,"]),
        prop::sample::select(vec!["\n", "\r\n", "\r", ""]),
        any::<bool>(),
        delimiter(),
    );
    fuzz::fuzz(
        file!(),
        "csv tables",
        1000,
        1.0,
        s,
        |(header, rows, sep, end, bom, d)| {
            let mut text = String::from(if bom { "\u{feff}" } else { "" });
            text += &header.join(sep);
            for r in &rows {
                text += "\n";
                text += &r.join(sep);
            }
            text += end;
            check(text.as_bytes(), d)
        },
    );
}
