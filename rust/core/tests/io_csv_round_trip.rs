//! Invariant: a table of f64 written out in any dialect (`,` `;` tab or
//! aligned whitespace, decimal point or comma, Rust's shortest round-trip
//! formatting or 17 significant digits, optional quotes, CRLF or LF, blank
//! lines) reads back bit for bit, with the header's names.

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use segreplay::io::{parse_csv_table, Delimiter};

fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |v| v.is_finite()),
        -1e3..1e3f64,
        Just(0.0),
        Just(-0.0),
        Just(f64::MIN_POSITIVE / 8.0),
        Just(f64::MAX),
    ]
}

#[derive(Debug, Clone)]
struct Style {
    delimiter: Delimiter,
    decimal_comma: bool,
    seventeen: bool,
    quote: bool,
    crlf: bool,
    blank_every: usize,
}

fn style() -> impl Strategy<Value = Style> {
    (
        0..4usize,
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        0..5usize,
    )
        .prop_map(|(d, comma, seventeen, quote, crlf, blank_every)| {
            let delimiter = [
                Delimiter::Comma,
                Delimiter::Semicolon,
                Delimiter::Tab,
                Delimiter::Whitespace,
            ][d];
            Style {
                delimiter,
                decimal_comma: comma && delimiter != Delimiter::Comma,
                seventeen,
                // Quotes are a CSV thing; aligned columns have none.
                quote: quote && delimiter != Delimiter::Whitespace,
                crlf,
                blank_every,
            }
        })
}

fn write(header: &[String], rows: &[Vec<f64>], s: &Style) -> Vec<u8> {
    let sep = match s.delimiter {
        Delimiter::Whitespace => "   ",
        d => d.as_str(),
    };
    let end = if s.crlf { "\r\n" } else { "\n" };
    let cell = |v: f64| {
        let mut text = if s.seventeen {
            format!("{v:.16e}")
        } else {
            format!("{v:?}")
        };
        if s.decimal_comma {
            text = text.replace('.', ",");
        }
        if s.quote {
            format!("\"{text}\"")
        } else {
            text
        }
    };
    let mut out = header.join(sep) + end;
    for (i, r) in rows.iter().enumerate() {
        if s.blank_every > 0 && i % s.blank_every == 0 {
            out += end;
        }
        let cells: Vec<String> = r.iter().map(|&v| cell(v)).collect();
        out += &(cells.join(sep) + end);
    }
    out.into_bytes()
}

proptest! {
    #![proptest_config(ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        ..ProptestConfig::with_cases(64)
    })]
    #[test]
    fn tables_read_back_bit_for_bit(
        cols in 2..12usize,
        rows in prop::collection::vec(prop::collection::vec(finite(), 11), 1..20),
        s in style(),
    ) {
        let header: Vec<String> = (0..cols).map(|c| format!("c{c}")).collect();
        let rows: Vec<Vec<f64>> = rows.into_iter().map(|r| r[..cols].to_vec()).collect();
        let bytes = write(&header, &rows, &s);
        let table = parse_csv_table(&bytes, None).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&table.header, &header);
        prop_assert_eq!(table.rows, rows.len());
        prop_assert_eq!(table.dialect.delimiter, s.delimiter);
        let want: Vec<u64> = rows.iter().flatten().map(|v| v.to_bits()).collect();
        let got: Vec<u64> = table.values.iter().map(|v| v.to_bits()).collect();
        prop_assert_eq!(got, want);
    }
}
