//! `humos eval`: expand the PATHs (files, folders, `--glob`), load and score
//! every input in parallel (a progress bar on a terminal), report each
//! file's warnings and errors on stderr with a summary line, and write the
//! table, JSON or CSV to stdout or `--output FILE`.
//!
//! One bad file never stops the batch (unless `--fail-fast`): its error is
//! reported, the others are scored, and the exit status says that
//! something failed.

use std::io::{self, IsTerminal, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, anyhow, bail};
use humos_core::Evaluator;
use humos_io::{LoadOptions, load_motion};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::args::EvalArgs;
use crate::inputs::{Input, Inputs, Source};
use crate::report::{Failure, FileReport, GroundRecord, Report, Scored};
use crate::{ExitStatus, messages, output, protocol};

/// How a batch is run, apart from what each file needs.
#[derive(Debug, Clone, Copy)]
pub struct BatchSettings {
    /// Stop scheduling new inputs after the first failure.
    pub fail_fast: bool,
    /// Draw a progress bar on stderr.
    pub progress: bool,
    /// Keep each sequence's reduced plot series (`--report`).
    pub keep_series: bool,
}

/// Runs `humos eval`.
///
/// # Errors
/// A protocol parameter out of range, a bad `--glob`, `--output` naming an
/// input, or the output failing (a closed stdout included; `main` treats
/// that one as success). Per-file problems are not errors here: they are
/// reported and turn the status into [`ExitStatus::SomeFilesFailed`].
pub fn run(args: &EvalArgs) -> anyhow::Result<ExitStatus> {
    let evaluator =
        Evaluator::new(protocol::from_args(&args.protocol)).context("invalid protocol")?;
    // The scene (if any) is loaded and its BVH built once; every file's
    // evaluation shares it.
    let ground = crate::ground::from_args(&args.ground)?;
    let evaluator = evaluator
        .with_ground(ground.ground.clone())
        .context("invalid ground")?;
    if let GroundRecord::Scene { file, .. } = &ground.record {
        for note in &ground.notes {
            messages::note(file, note);
        }
    }
    let options = LoadOptions {
        input_fps: args.input_fps,
        body_models: args.smpl.body_models.clone(),
        body_model: args.smpl.body_model.clone(),
        segmentation: args.smpl.segmentation.clone(),
        up: args.smpl.up.map(|up| match up {
            crate::args::UpArg::Y => humos_io::UpAxis::Y,
            crate::args::UpArg::Z => humos_io::UpAxis::Z,
        }),
        eval_fps: evaluator.protocol().eval_fps,
        body_shape: args.bvh.shape.to_shape(),
        skip_tpose: args.bvh.skip_tpose.to_option(),
        animation: args.gltf.animation.clone(),
        joint_map: args.gltf.joint_map.clone(),
    };
    // No PATH: the bundled example motions (the README's first command).
    let inputs = if args.files.is_empty() {
        crate::inputs::bundled()
    } else {
        crate::inputs::collect(&args.files, &args.glob)?
    };
    if let Some(output) = &args.output {
        refuse_input_as_output(output, &inputs)?;
    }
    for (group, path) in inputs.groups.iter().enumerate() {
        if !inputs.items.iter().any(|i| i.group == group) {
            messages::warning(path, &"no motion files found here");
        }
    }
    // The report folder is checked before scoring, so that a refused
    // folder does not cost a whole batch.
    let report_dir = report_dir(args)?;
    let settings = BatchSettings {
        fail_fast: args.fail_fast,
        progress: !args.quiet && io::stderr().is_terminal(),
        // The HTML report needs each sequence's (reduced) series.
        keep_series: report_dir.is_some(),
    };
    let report = score_batch(&inputs, &options, &evaluator, settings).with_ground(ground.record);
    let report = Report {
        input_fps: args.input_fps,
        ..report
    };

    for file in &report.files {
        match &file.outcome {
            Ok(scored) => {
                for note in &scored.notes {
                    messages::note(&file.file, note);
                }
                for warning in &scored.warnings {
                    messages::warning(&file.file, warning);
                }
            }
            Err(failure) => messages::error(&failure.message()),
        }
    }
    // Silent when all went well (as ripgrep is): the table says how many
    // were scored.
    if report.failed().next().is_some() || report.skipped > 0 || report.not_attempted > 0 {
        messages::error(&summary(&report));
    }

    let table = output::TableOptions {
        per_sequence: args.per_sequence,
    };
    match &args.output {
        Some(path) => {
            write_atomically(path, |out| output::write(&report, args.format, table, out))?
        }
        None => {
            let mut stdout = io::stdout().lock();
            output::write(&report, args.format, table, &mut stdout)?;
            stdout.flush()?;
        }
    }
    if let Some(dir) = &report_dir {
        let data = crate::html::ReportData {
            report: &report,
            input_fps: args.input_fps,
        };
        let index = crate::html::write_report(dir, &data)?;
        messages::error(&format_args!("report written to {}", index.display()));
    }
    Ok(if report.failed().next().is_some() {
        ExitStatus::SomeFilesFailed
    } else {
        ExitStatus::Success
    })
}

/// The folder of the HTML report: `--report DIR` (refused if it holds
/// other files), or for the bundled run (no PATH) `humos-report`, skipped
/// with a warning if that folder holds other files.
fn report_dir(args: &EvalArgs) -> anyhow::Result<Option<PathBuf>> {
    match &args.report {
        Some(dir) => {
            crate::html::prepare_dir(dir)?;
            Ok(Some(dir.clone()))
        }
        None if args.files.is_empty() => {
            let dir = PathBuf::from(crate::html::DEFAULT_DIR);
            match crate::html::prepare_dir(&dir) {
                Ok(()) => Ok(Some(dir)),
                Err(err) => {
                    messages::warning(
                        crate::html::DEFAULT_DIR,
                        &format_args!("{err:#}; no report written (give --report DIR)"),
                    );
                    Ok(None)
                }
            }
        }
        None => Ok(None),
    }
}

/// Loads and scores every input in parallel; the report lists them in
/// input order whatever the thread count. With `fail_fast`, inputs not yet
/// started when the first one fails are left out (counted in
/// [`Report::not_attempted`]).
pub fn score_batch(
    inputs: &Inputs,
    options: &LoadOptions,
    evaluator: &Evaluator,
    settings: BatchSettings,
) -> Report {
    let bar = if settings.progress {
        let bar = ProgressBar::with_draw_target(
            Some(inputs.items.len() as u64),
            ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = ProgressStyle::with_template(
            "{bar:40} {pos}/{len} files, {elapsed} elapsed, about {eta} left",
        ) {
            bar.set_style(style);
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let stop = AtomicBool::new(false);
    // `collect` on an indexed parallel iterator keeps the input order, so
    // the output does not depend on the thread count or scheduling.
    let outcomes: Vec<Option<FileReport>> = inputs
        .items
        .par_iter()
        .map(|input| {
            if settings.fail_fast && stop.load(Ordering::Relaxed) {
                return None;
            }
            let outcome = score_input(input, options, evaluator, settings.keep_series)
                .map_err(|error| Failure { error });
            if outcome.is_err() {
                stop.store(true, Ordering::Relaxed);
            }
            bar.inc(1);
            Some(FileReport {
                file: input.file.clone(),
                group: input.group,
                outcome,
            })
        })
        .collect();
    bar.finish_and_clear();
    let not_attempted = outcomes.iter().filter(|o| o.is_none()).count();
    let files = outcomes.into_iter().flatten().collect();
    let mut report = Report::new(evaluator.protocol().clone(), files, inputs.groups.clone());
    report.skipped = inputs.skipped;
    report.not_attempted = not_attempted;
    report
}

/// The summary line on stderr, e.g. `scored 998 of 1000 files, 2 failed;
/// 3 other files skipped`.
fn summary(report: &Report) -> String {
    let failed = report.failed().count();
    let scored = report.scored().count();
    let total = report.files.len() + report.not_attempted;
    let mut text = format!("scored {scored} of {total} files, {failed} failed");
    if report.not_attempted > 0 {
        text.push_str(&format!(
            "; stopped at the first failure (--fail-fast), {} not attempted",
            report.not_attempted
        ));
    }
    if report.skipped > 0 {
        text.push_str(&format!(
            "; {} other files in the folders skipped (not a supported type or not matching --glob)",
            report.skipped
        ));
    }
    text
}

/// `--output` may not be one of the inputs: writing it would destroy data.
fn refuse_input_as_output(output: &Path, inputs: &Inputs) -> anyhow::Result<()> {
    let Ok(target) = output.canonicalize() else {
        // It does not exist yet, so it is no input.
        return Ok(());
    };
    for input in &inputs.items {
        if let Source::File(path) = &input.source
            && path.canonicalize().is_ok_and(|p| p == target)
        {
            bail!(
                "--output {} is one of the input files; refusing to overwrite it",
                output.display()
            );
        }
    }
    Ok(())
}

/// Writes through `write` into a temporary file beside `path`, then renames
/// it over `path`: a reader never sees half a file, and a failed run leaves
/// the old one.
fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let context = || format!("writing {}", path.display());
    let mut temp = tempfile::NamedTempFile::new_in(&dir).with_context(context)?;
    {
        let mut out = io::BufWriter::new(temp.as_file_mut());
        write(&mut out).with_context(context)?;
        out.flush().with_context(context)?;
    }
    temp.persist(path)
        .map_err(|e| e.error)
        .with_context(context)?;
    Ok(())
}

/// One input: a file, a bundled motion, or an entry found unreadable while
/// walking.
fn score_input(
    input: &Input,
    options: &LoadOptions,
    evaluator: &Evaluator,
    keep_series: bool,
) -> anyhow::Result<Scored> {
    match &input.source {
        Source::File(path) => score_guarded(path, options, evaluator, keep_series),
        Source::Bundled(index) => {
            let loaded = crate::bundled::load(*index, options)?;
            let result = evaluator.evaluate(&loaded.motion)?;
            Ok(Scored::new(result, loaded, keep_series))
        }
        Source::Invalid(message) => Err(anyhow!("{message}")),
    }
    .with_context(|| input.file.clone())
}

/// [`score`], with a panic (a bug in humos, never the user's fault) turned
/// into that file's error so that it cannot take the batch down.
fn score_guarded(
    path: &Path,
    options: &LoadOptions,
    evaluator: &Evaluator,
    keep_series: bool,
) -> anyhow::Result<Scored> {
    catch_unwind(AssertUnwindSafe(|| {
        score(path, options, evaluator, keep_series)
    }))
    .unwrap_or_else(|payload| {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        Err(anyhow!(
            "internal error (a bug in humos; please report it with this file): {what}"
        ))
    })
}

/// Loads and scores one file. The error does not name the file yet
/// ([`score_input`] adds it).
fn score(
    path: &Path,
    options: &LoadOptions,
    evaluator: &Evaluator,
    keep_series: bool,
) -> anyhow::Result<Scored> {
    // `LoadError` displays as `<file>: <kind>`; keep only the kind, since
    // the file is added once, as context, for every error alike.
    let loaded = load_motion(path, options).map_err(|e| anyhow!("{}", e.kind))?;
    let result = evaluator.evaluate(&loaded.motion)?;
    Ok(Scored::new(result, loaded, keep_series))
}
