//! `humos`, the command line: parse, dispatch to a command, turn the
//! outcome into an exit code.
//!
//! Exit codes: 0 every file was scored; 1 at least one file failed (the
//! others were still scored and printed); 2 a usage error or a problem that
//! stopped the whole run (e.g. a protocol parameter out of range). A closed
//! stdout pipe (`humos eval ... | head`) is success, as in ripgrep.

mod args;
mod body;
mod bundled;
mod compare;
mod eval;
mod ground;
mod html;
mod inputs;
mod messages;
mod output;
mod protocol;
mod report;

use std::io;
use std::process::ExitCode;

use clap::Parser;

use crate::args::{Cli, Command};

/// How a command that ran to the end went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExitStatus {
    /// Every input was processed.
    Success,
    /// Some inputs failed; the rest were processed (exit code 1).
    SomeFilesFailed,
}

impl From<ExitStatus> for ExitCode {
    fn from(status: ExitStatus) -> Self {
        match status {
            ExitStatus::Success => ExitCode::SUCCESS,
            ExitStatus::SomeFilesFailed => ExitCode::from(1),
        }
    }
}

/// Exit code of a usage error or a failure that stopped the run.
const FATAL: u8 = 2;

fn main() -> ExitCode {
    install_panic_message();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            // clap formats usage errors itself (and `--help`, `--version`,
            // which exit with 0).
            let _ = err.print();
            return ExitCode::from(u8::try_from(err.exit_code()).unwrap_or(FATAL));
        }
    };
    let outcome = match &cli.command {
        Command::Eval(args) => eval::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Body(args) => body::run(args),
    };
    match outcome {
        Ok(status) => status.into(),
        Err(err) if is_broken_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            messages::error(&format_args!("{err:#}"));
            ExitCode::from(FATAL)
        }
    }
}

/// Whether the error is stdout's reader having gone away.
fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|cause| {
        cause
            .downcast_ref::<io::Error>()
            .is_some_and(|e| e.kind() == io::ErrorKind::BrokenPipe)
    })
}

/// Replaces Rust's panic report with one line that says it is a bug. A
/// panic while scoring a file also becomes that file's error (see `eval`),
/// so the batch goes on.
fn install_panic_message() {
    std::panic::set_hook(Box::new(|info| {
        let location = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let payload = info.payload();
        let what = payload
            .downcast_ref::<&str>()
            .copied()
            .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
            .unwrap_or("unknown panic");
        messages::error(&format_args!(
            "internal error{location}: {what} (this is a bug in humos; please report it)"
        ));
    }));
}
