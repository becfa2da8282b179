//! A numeric table from the bytes of a delimited text file: a header line of
//! column names, then one row of numbers per line (the `csv` crate splits the
//! cells, quotes included; `fast-float2` parses the numbers).

use super::dialect::{Delimiter, Dialect};
use crate::{CoreError, Result};

/// A table of numbers with named columns.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    /// The column names of the header line, trimmed and unquoted (trailing
    /// empty names, left by delimiters at the ends of lines, dropped).
    pub header: Vec<String>,
    /// The values, row-major: `rows × header.len()`.
    pub values: Vec<f64>,
    /// Number of data rows (blank lines are skipped).
    pub rows: usize,
    /// The dialect the table was read with.
    pub dialect: Dialect,
}

impl CsvTable {
    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.header.len()
    }
}

/// Reads a table from the bytes of a file (a UTF-8 byte-order mark is skipped).
///
/// `delimiter`: `None` detects it ([`Dialect::detect`]). Every data row must
/// hold one number per column (extra empty cells at the end of a row are
/// allowed); a number is what Rust's `f64` parser accepts (`1`, `-2.5e-3`,
/// `nan`, `inf`) with ASCII whitespace around it, and with a decimal comma in
/// that dialect. Rows are counted from 0 at the line after the header, blank
/// lines included.
///
/// # Errors
/// [`CoreError::Data`] naming `header` (no header line, or one that is not
/// UTF-8), `row` (a row with the wrong number of cells, no data rows) or the
/// column of a cell that is not a number, with the row as its index.
pub fn parse_csv_table(bytes: &[u8], delimiter: Option<Delimiter>) -> Result<CsvTable> {
    let body = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let dialect = Dialect::detect(body, delimiter);
    match dialect.delimiter.byte() {
        Some(sep) => parse_separated(body, sep, dialect),
        None => parse_whitespace(body, dialect),
    }
}

/// Collects rows, checking their cell count and numbers.
struct Builder {
    header: Vec<String>,
    values: Vec<f64>,
    rows: usize,
    decimal_comma: bool,
}

impl Builder {
    fn new(names: Vec<&[u8]>, decimal_comma: bool, size_hint: usize) -> Result<Self> {
        let mut header = Vec::with_capacity(names.len());
        for name in names {
            let text = std::str::from_utf8(trim(name))
                .map_err(|_| CoreError::data("header", None, "the header line is not UTF-8 text"))?;
            header.push(text.to_string());
        }
        while header.last().is_some_and(|h| h.is_empty()) {
            header.pop();
        }
        if header.is_empty() {
            return Err(CoreError::data("header", None, "the header line names no column"));
        }
        let values = Vec::with_capacity(size_hint);
        Ok(Builder {
            header,
            values,
            rows: 0,
            decimal_comma,
        })
    }

    /// Appends the row of `cells` (`row` counts lines after the header, for errors).
    fn push<'a>(&mut self, cells: impl ExactSizeIterator<Item = &'a [u8]>, row: impl Fn() -> usize) -> Result<()> {
        let k = self.header.len();
        let n = cells.len();
        let start = self.values.len();
        for (c, cell) in cells.enumerate() {
            if c >= k {
                if trim(cell).is_empty() {
                    continue;
                }
                self.values.truncate(start);
                return Err(count_error(row(), n, k));
            }
            match parse_number(cell, self.decimal_comma) {
                Some(v) => self.values.push(v),
                None => {
                    self.values.truncate(start);
                    let shown = String::from_utf8_lossy(&cell[..cell.len().min(20)]).into_owned();
                    return Err(CoreError::data(
                        self.header[c].clone(),
                        Some(row()),
                        format!("not a number ({shown:?})"),
                    ));
                }
            }
        }
        if self.values.len() - start != k {
            self.values.truncate(start);
            return Err(count_error(row(), n, k));
        }
        self.rows += 1;
        Ok(())
    }

    fn finish(self, dialect: Dialect) -> Result<CsvTable> {
        if self.rows == 0 {
            return Err(CoreError::data("row", None, "no data rows"));
        }
        Ok(CsvTable {
            header: self.header,
            values: self.values,
            rows: self.rows,
            dialect,
        })
    }
}

fn count_error(row: usize, n: usize, k: usize) -> CoreError {
    CoreError::data("row", Some(row), format!("has {n} values, expected {k}"))
}

/// A `,` `;` or tab separated table, through the `csv` crate.
fn parse_separated(body: &[u8], sep: u8, dialect: Dialect) -> Result<CsvTable> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .delimiter(sep)
        .from_reader(body);
    let mut record = csv::ByteRecord::new();
    let csv_error = |e: csv::Error| CoreError::data("row", None, format!("unreadable CSV ({e})"));
    let blank = |r: &csv::ByteRecord| r.len() <= 1 && r.iter().all(|c| trim(c).is_empty());
    loop {
        if !reader.read_byte_record(&mut record).map_err(csv_error)? {
            return Err(CoreError::data("header", None, "empty file, expected a header line"));
        }
        if !blank(&record) {
            break;
        }
    }
    let header_end = record.position().map_or(0, |p| p.byte() as usize) + record.as_slice().len();
    let first_len = body[header_end.min(body.len())..]
        .iter()
        .skip_while(|b| b.is_ascii_whitespace())
        .take_while(|&&b| b != b'\n')
        .count();
    let names: Vec<&[u8]> = record.iter().collect();
    let hint = size_hint(body.len(), first_len, names.len());
    let mut b = Builder::new(names, dialect.decimal_comma, hint)?;
    let header_start = record.position().map_or(0, |p| p.byte() as usize);
    let header_row = line_index(body, header_start);
    while reader.read_byte_record(&mut record).map_err(csv_error)? {
        if blank(&record) {
            continue;
        }
        // A record's position may be that of blank lines before it.
        let at = record.position().map_or(0, |p| p.byte() as usize);
        b.push(record.iter(), || {
            let start = at
                + body[at.min(body.len())..]
                    .iter()
                    .take_while(|&&c| c == b'\n' || c == b'\r')
                    .count();
            line_index(body, start) - header_row - 1
        })?;
    }
    b.finish(dialect)
}

/// A table of whitespace-separated columns.
fn parse_whitespace(body: &[u8], dialect: Dialect) -> Result<CsvTable> {
    let mut lines = Lines::new(body).enumerate().filter(|(_, l)| !trim(l).is_empty());
    let Some((header_row, header)) = lines.next() else {
        return Err(CoreError::data("header", None, "empty file, expected a header line"));
    };
    let names = split_whitespace(header);
    let first_len = Lines::new(body).nth(header_row + 1).map_or(0, <[u8]>::len);
    let hint = size_hint(body.len(), first_len, names.len());
    let mut b = Builder::new(names, dialect.decimal_comma, hint)?;
    for (r, line) in lines {
        b.push(split_whitespace(line).into_iter(), || r - header_row - 1)?;
    }
    b.finish(dialect)
}

/// The cells of a whitespace-separated line.
fn split_whitespace(line: &[u8]) -> Vec<&[u8]> {
    line.split(|&b| b == b' ' || b == b'\t')
        .filter(|c| !c.is_empty())
        .collect()
}

/// Values to reserve: the number of lines the file would hold if every line
/// were as long as the first data line, times the columns (bounded, so that
/// a short first line cannot ask for more than one value per byte).
fn size_hint(total: usize, first_line: usize, cols: usize) -> usize {
    (total / (first_line + 1).max(2) + 1).saturating_mul(cols).min(total)
}

/// The lines of `bytes`, split at `\n`, `\r\n` and `\r` (without their ends).
struct Lines<'a> {
    rest: Option<&'a [u8]>,
}

impl<'a> Lines<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Lines {
            rest: (!bytes.is_empty()).then_some(bytes),
        }
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = &'a [u8];
    fn next(&mut self) -> Option<&'a [u8]> {
        let rest = self.rest?;
        match rest.iter().position(|&b| b == b'\n' || b == b'\r') {
            None => {
                self.rest = None;
                Some(rest)
            }
            Some(i) => {
                let skip = if rest[i] == b'\r' && rest.get(i + 1) == Some(&b'\n') {
                    2
                } else {
                    1
                };
                let tail = &rest[i + skip..];
                self.rest = (!tail.is_empty()).then_some(tail);
                Some(&rest[..i])
            }
        }
    }
}

/// The index of the line holding byte `offset` (lines as in [`Lines`]).
fn line_index(bytes: &[u8], offset: usize) -> usize {
    let head = &bytes[..offset.min(bytes.len())];
    let mut n = 0;
    let mut i = 0;
    while i < head.len() {
        match head[i] {
            b'\n' => n += 1,
            b'\r' if head.get(i + 1) != Some(&b'\n') => n += 1,
            _ => {}
        }
        i += 1;
    }
    n
}

fn trim(cell: &[u8]) -> &[u8] {
    cell.trim_ascii()
}

/// The number in `cell` (ASCII whitespace around it ignored; with
/// `decimal_comma`, a `,` is the decimal point), or `None`.
pub fn parse_number(cell: &[u8], decimal_comma: bool) -> Option<f64> {
    let s = trim(cell);
    if s.is_empty() {
        return None;
    }
    if decimal_comma && s.contains(&b',') {
        let dotted: Vec<u8> = s.iter().map(|&b| if b == b',' { b'.' } else { b }).collect();
        return fast_float2::parse(&dotted).ok();
    }
    fast_float2::parse(s).ok()
}
