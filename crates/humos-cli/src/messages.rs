//! Everything humos says on stderr, each line prefixed `humos: ` so that it
//! stands out among other tools' output. A failing stderr is ignored: there
//! is nowhere left to report it.

use std::fmt::Display;
use std::io::{self, Write};

/// Writes one line to stderr.
fn line(text: std::fmt::Arguments<'_>) {
    let _ = writeln!(io::stderr().lock(), "humos: {text}");
}

/// An error: `humos: <message>` (the message names the file it is about).
pub fn error(message: &dyn Display) {
    line(format_args!("{message}"));
}

/// A warning about one file: `humos: <file>: warning: <message>`.
pub fn warning(file: &str, message: &dyn Display) {
    line(format_args!("{file}: warning: {message}"));
}

/// A note about what was done to one file (e.g. an axis rotation):
/// `humos: <file>: note: <message>`.
pub fn note(file: &str, message: &dyn Display) {
    line(format_args!("{file}: note: {message}"));
}
