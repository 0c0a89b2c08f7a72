//! The printers: one module per output format, each writing a whole
//! [`Report`] to a writer. Adding a format (csv, HTML) is a module and a
//! match arm here.

mod json;
mod table;

use std::io::{self, Write};

use crate::args::OutputFormat;
use crate::report::Report;

/// Writes `report` to `out` in `format`.
///
/// # Errors
/// Whatever `out` returns (a closed pipe included).
pub fn write(report: &Report, format: OutputFormat, out: &mut dyn Write) -> io::Result<()> {
    match format {
        OutputFormat::Table => table::write(report, out),
        OutputFormat::Json => json::write(report, out),
    }
}

/// A number, or `None` if it is not finite: outputs show undefined values
/// as null or a dash, never as NaN.
fn finite(value: f64) -> Option<f64> {
    value.is_finite().then_some(value)
}
