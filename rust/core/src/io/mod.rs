//! Reading recordings from the bytes of their files: numeric tables in
//! delimited text (CSV, `;`, tab or whitespace separated). The caller reads
//! the file (so that its I/O errors stay its own) and maps the columns.

pub mod csv_table;
pub mod dialect;

pub use csv_table::{parse_csv_table, parse_number, CsvTable};
pub use dialect::{Delimiter, Dialect};
