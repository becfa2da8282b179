//! Invariant: a malformed table is an error naming what is wrong — the
//! column of a cell that is not a number, or the row whose cell count is
//! wrong — with the row counted from 0 at the line after the header (blank
//! lines included), never a wrong table; and the dialect is the header's.

use segreplay::io::{parse_csv_table, parse_number, Delimiter, Dialect};
use segreplay::CoreError;

fn err(bytes: &[u8]) -> (String, Option<usize>) {
    match parse_csv_table(bytes, None) {
        Err(CoreError::Data { field, index, .. }) => (field, index),
        other => panic!("expected a data error, got {other:?}"),
    }
}

#[test]
fn a_bad_cell_names_its_column_and_row() {
    assert_eq!(err(b"t,x,y\n0,1,2\n1,2,3\n2,abc,4\n"), ("x".into(), Some(2)));
    // Blank lines count as rows, CRLF and lone CR end lines too.
    assert_eq!(err(b"t,x\r\n0,1\r\n\r\n1,2\r\n2,?\r\n"), ("x".into(), Some(3)));
    assert_eq!(err(b"t,x\r0,1\r\r2,zz\r"), ("x".into(), Some(2)));
    assert_eq!(err(b"t;x\n0,5;1\n0,6;1.2.3\n"), ("x".into(), Some(1)));
    assert_eq!(err(b"t x\n0 1\n\n  1  nan?\n"), ("x".into(), Some(2)));
    // An empty cell is not a number.
    assert_eq!(err(b"t,x,y\n0,,2\n"), ("x".into(), Some(0)));
}

#[test]
fn a_short_or_long_row_names_the_row() {
    assert_eq!(err(b"t,x,y\n0,1,2\n1,2\n"), ("row".into(), Some(1)));
    assert_eq!(err(b"t,x,y\n0,1,2,3\n"), ("row".into(), Some(0)));
    assert_eq!(err(b"t x y\n0 1 2\n\n1 2 3 4\n"), ("row".into(), Some(2)));
}

#[test]
fn headers_and_empty_files() {
    assert_eq!(err(b""), ("header".into(), None));
    assert_eq!(err(b"\n  \n\n"), ("header".into(), None));
    assert_eq!(err(b"t,x\n"), ("row".into(), None));
    assert_eq!(err(b"t,\xff\n1,2\n"), ("header".into(), None));
    assert_eq!(err(b",,,\n1,2,3\n"), ("header".into(), None));
}

#[test]
fn trailing_delimiters_bom_quotes_and_spaces_are_read() {
    let t = parse_csv_table(b"\xef\xbb\xbf\"t\", x ,y,\n 0 ,\"1.5\",2,\n\n3,4,5,,\n", None).unwrap();
    assert_eq!(t.header, ["t", "x", "y"]);
    assert_eq!(t.values, [0.0, 1.5, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(t.rows, 2);
}

#[test]
fn dialects_follow_the_header() {
    let d = |b: &[u8]| Dialect::detect(b, None);
    assert_eq!(d(b"t,x,y\n1,2,3\n").delimiter, Delimiter::Comma);
    assert_eq!(
        d(b"t;x;y\n1,5;2;3\n"),
        Dialect {
            delimiter: Delimiter::Semicolon,
            decimal_comma: true
        }
    );
    assert_eq!(
        d(b"t;x;y\n1.5;2;3\n"),
        Dialect {
            delimiter: Delimiter::Semicolon,
            decimal_comma: false
        }
    );
    assert_eq!(d(b"t\tx\ty\n1\t2\t3\n").delimiter, Delimiter::Tab);
    assert_eq!(d(b"  t   x  y\n 1 2 3\n").delimiter, Delimiter::Whitespace);
    // A unit with a comma inside a ;-header: the most frequent one wins.
    assert_eq!(d(b"t [s];f (N, base);x\n1;2;3\n").delimiter, Delimiter::Semicolon);
    // Given, not detected.
    let forced = parse_csv_table(b"t;x\n1;2\n", Some(Delimiter::Comma));
    assert!(matches!(forced, Err(CoreError::Data { field, index: Some(0), .. }) if field == "t;x"));
    let forced = parse_csv_table(b"t x\n1 2\n", Some(Delimiter::Whitespace)).unwrap();
    assert_eq!(
        (forced.header, forced.values),
        (vec!["t".to_string(), "x".to_string()], vec![1.0, 2.0])
    );
}

#[test]
fn numbers_are_rusts_f64_grammar() {
    for (text, want) in [
        ("1", 1.0),
        (" -2.5e-3 ", -2.5e-3),
        ("+.5", 0.5),
        ("1.", 1.0),
        ("1E3", 1e3),
    ] {
        assert_eq!(parse_number(text.as_bytes(), false), Some(want), "{text}");
    }
    assert!(parse_number(b"nan", false).unwrap().is_nan());
    assert_eq!(parse_number(b"-inf", false), Some(f64::NEG_INFINITY));
    assert_eq!(parse_number(b"0,25", true), Some(0.25));
    for bad in ["", " ", "1e", "1,5", "0x10", "1 2", "--1", "1_000"] {
        assert_eq!(parse_number(bad.as_bytes(), false), None, "{bad}");
    }
}
