//! `humos body`: the open default body at a shape, written as an npz vertex
//! file (FORMATS.md) for inspection: one frame, or `--frames N` of it
//! standing still, which `humos eval` can score.

use std::fs::OpenOptions;

use anyhow::{Context, bail};

use crate::ExitStatus;
use crate::args::BodyArgs;

/// Frame rate recorded in the file (the body stands still; the value only
/// has to be valid for `humos eval`).
const FPS: f64 = 20.0;

/// Writes the body; refuses to overwrite an existing file without `--force`.
///
/// # Errors
/// An existing output without `--force`, or a file that cannot be written.
pub fn run(args: &BodyArgs) -> anyhow::Result<ExitStatus> {
    let shape = args.shape.to_shape();
    let motion = humos_io::default_body::rest_motion(&shape, args.frames as usize, FPS)
        .context("shaping the default body")?;
    if !args.force {
        // Create-new reserves the name atomically: no race with another writer.
        match OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&args.output)
        {
            Ok(_) => {}
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => bail!(
                "{}: exists; give --force to overwrite it",
                args.output.display()
            ),
            Err(e) => {
                return Err(e).with_context(|| format!("writing {}", args.output.display()));
            }
        }
    }
    humos_io::default_body::save_vertex_npz(&args.output, &motion)
        .with_context(|| format!("writing {}", args.output.display()))?;
    let body = humos_io::default_body::shaped(&shape)?;
    eprintln!(
        "humos: wrote {} (default body: gender {}, height {}, weight {}, muscle {}; {:.3} m tall, {} vertices, {} faces)",
        args.output.display(),
        shape.gender,
        shape.height,
        shape.weight,
        shape.muscle,
        body.height_m(),
        motion.vertex_count(),
        motion.faces().len()
    );
    Ok(ExitStatus::Success)
}
