//! The dialect of a delimited text table: what separates the cells (`,` `;`
//! tab or runs of whitespace) and which character is the decimal point, found
//! from the header line and the first data line.

use crate::{CoreError, Result};

/// What separates the cells of a row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Delimiter {
    /// `,`
    Comma,
    /// `;` (spreadsheets in locales whose decimal point is a comma)
    Semicolon,
    /// A tab.
    Tab,
    /// Runs of spaces and tabs (aligned columns); leading and trailing ones are ignored.
    Whitespace,
}

impl Delimiter {
    /// The delimiter as text: `","`, `";"`, `"\t"` or `" "` (whitespace).
    pub fn as_str(self) -> &'static str {
        match self {
            Delimiter::Comma => ",",
            Delimiter::Semicolon => ";",
            Delimiter::Tab => "\t",
            Delimiter::Whitespace => " ",
        }
    }

    /// The inverse of [`Delimiter::as_str`]; `"whitespace"` and `"tab"` are accepted too.
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "," => Ok(Delimiter::Comma),
            ";" => Ok(Delimiter::Semicolon),
            "\t" | "tab" => Ok(Delimiter::Tab),
            " " | "whitespace" => Ok(Delimiter::Whitespace),
            other => Err(CoreError::data(
                "delimiter",
                None,
                format!("expected \",\", \";\", \"tab\" or \"whitespace\", got {other:?}"),
            )),
        }
    }

    /// The single separator byte (`None` for [`Delimiter::Whitespace`]).
    pub fn byte(self) -> Option<u8> {
        match self {
            Delimiter::Comma => Some(b','),
            Delimiter::Semicolon => Some(b';'),
            Delimiter::Tab => Some(b'\t'),
            Delimiter::Whitespace => None,
        }
    }

    /// The delimiter of a table whose header line is `header`: the most
    /// frequent of `,` `;` and tab (ties in that order); whitespace when the
    /// line has none of them but spaces between names; a comma for a single
    /// name.
    pub fn detect(header: &[u8]) -> Self {
        let count = |c: u8| header.iter().filter(|&&b| b == c).count();
        let candidates = [
            (count(b','), Delimiter::Comma),
            (count(b';'), Delimiter::Semicolon),
            (count(b'\t'), Delimiter::Tab),
        ];
        let mut best = (0, Delimiter::Comma);
        for c in candidates {
            if c.0 > best.0 {
                best = c;
            }
        }
        // None of them: aligned columns, unless the line is a single name.
        if best.0 == 0 && header.trim_ascii().iter().any(|&b| b == b' ' || b == b'\t') {
            return Delimiter::Whitespace;
        }
        best.1
    }
}

/// How a table's cells are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dialect {
    /// What separates the cells of a row.
    pub delimiter: Delimiter,
    /// Numbers are written with a decimal comma (`0,25`). Only possible when
    /// the delimiter is not a comma.
    pub decimal_comma: bool,
}

impl Dialect {
    /// The dialect of `bytes` (a whole file, or at least its first two lines):
    /// the delimiter from the header line ([`Delimiter::detect`]) unless given,
    /// and a decimal comma when the delimiter is not a comma and the first data
    /// line holds a comma.
    pub fn detect(bytes: &[u8], delimiter: Option<Delimiter>) -> Self {
        let mut lines = bytes
            .split(|&b| b == b'\n' || b == b'\r')
            .filter(|l| l.iter().any(|b| !b.is_ascii_whitespace()));
        let header = lines.next().unwrap_or(&[]);
        let delimiter = delimiter.unwrap_or_else(|| Delimiter::detect(header));
        let decimal_comma = delimiter != Delimiter::Comma && lines.next().is_some_and(|l| l.contains(&b','));
        Dialect {
            delimiter,
            decimal_comma,
        }
    }
}
