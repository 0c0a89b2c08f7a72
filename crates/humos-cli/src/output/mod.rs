//! The printers: one module per output format, each writing a whole
//! [`Report`] to a writer. Adding a format (csv, HTML) is a module and a
//! match arm here.

mod csv;
mod json;
mod table;

use std::io::{self, Write};

use crate::args::OutputFormat;
use crate::report::Report;

/// How the table is laid out.
#[derive(Debug, Clone, Copy, Default)]
pub struct TableOptions {
    /// Show one row per sequence however many there are (else only up to
    /// [`table::MAX_SEQUENCE_ROWS`]).
    pub per_sequence: bool,
}

/// Writes `report` to `out` in `format`.
///
/// # Errors
/// Whatever `out` returns (a closed pipe included).
pub fn write(
    report: &Report,
    format: OutputFormat,
    table: TableOptions,
    out: &mut dyn Write,
) -> io::Result<()> {
    match format {
        OutputFormat::Table => table::write(report, table, out),
        OutputFormat::Json => json::write(report, out),
        OutputFormat::Csv => csv::write(report, out),
    }
}

/// A number, or `None` if it is not finite: outputs show undefined values
/// as null or a dash, never as NaN.
fn finite(value: f64) -> Option<f64> {
    value.is_finite().then_some(value)
}
