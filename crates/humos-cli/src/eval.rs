//! `humos eval`: load and score every file in parallel, report each file's
//! warnings and errors on stderr, print the table or JSON on stdout.
//!
//! One bad file never stops the batch: its error is reported, the others
//! are scored, and the exit status says that something failed.

use std::io::{self, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use anyhow::{Context, anyhow};
use humos_core::Evaluator;
use humos_io::{LoadOptions, load_motion};
use rayon::prelude::*;

use crate::args::EvalArgs;
use crate::report::{Failure, FileReport, GroundRecord, Report, Scored};
use crate::{ExitStatus, messages, output, protocol};

/// Runs `humos eval`.
///
/// # Errors
/// A protocol parameter out of range, or stdout failing (a closed pipe
/// included; `main` treats that one as success). Per-file problems are not
/// errors here: they are reported and turn the status into
/// [`ExitStatus::SomeFilesFailed`].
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
    // `collect` on an indexed parallel iterator keeps the input order, so
    // the output does not depend on the thread count or scheduling.
    let files: Vec<FileReport> = args
        .files
        .par_iter()
        .map(|path| FileReport {
            file: path.display().to_string(),
            outcome: score_guarded(path, &options, &evaluator).map_err(|error| Failure { error }),
        })
        .collect();
    let report = Report::new(evaluator.protocol().clone(), files).with_ground(ground.record);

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

    let mut stdout = io::stdout().lock();
    output::write(&report, args.format, &mut stdout)?;
    stdout.flush()?;
    Ok(if report.failed().next().is_some() {
        ExitStatus::SomeFilesFailed
    } else {
        ExitStatus::Success
    })
}

/// [`score`], with a panic (a bug in humos, never the user's fault) turned
/// into that file's error so that it cannot take the batch down.
fn score_guarded(
    path: &Path,
    options: &LoadOptions,
    evaluator: &Evaluator,
) -> anyhow::Result<Scored> {
    catch_unwind(AssertUnwindSafe(|| score(path, options, evaluator)))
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
        .with_context(|| path.display().to_string())
}

/// Loads and scores one file. The error does not name the file yet
/// ([`score_guarded`] adds it).
fn score(path: &Path, options: &LoadOptions, evaluator: &Evaluator) -> anyhow::Result<Scored> {
    // `LoadError` displays as `<file>: <kind>`; keep only the kind, since
    // the file is added once, as context, for every error alike.
    let loaded = load_motion(path, options).map_err(|e| anyhow!("{}", e.kind))?;
    let result = evaluator.evaluate(&loaded.motion)?;
    Ok(Scored::new(result, loaded))
}
