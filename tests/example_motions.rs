//! The example motions of `examples/motions/` and the npz writer that makes
//! them (`cargo run -p humos-tests --bin make_examples`).
//!
//! Each file is the capped-tube humanoid ([`crate::bodies::humanoid`]) for
//! three seconds at 30 fps, in the npz vertex format of FORMATS.md:
//! `vertices` float32 (T, V, 3), `faces` int64 (F, 3), `parts` int64 (F,)
//! labels in METRICS.md order, `joints` float32 (T, 4, 3), `joint_names`
//! (`<U` strings: left_ankle, left_foot, right_ankle, right_foot) and `fps`
//! (float64 scalar). The archive entries are stored uncompressed with a fixed
//! timestamp, so that the bytes depend on the arrays alone and regenerating
//! gives identical files.

use std::io::{self, Cursor};
use std::path::PathBuf;

use npyz::WriterBuilder;
use npyz::zip::write::FileOptions;
use npyz::zip::{CompressionMethod, DateTime};

use crate::bodies::{Body, Track, humanoid, offset_vertically, sliding_feet, static_track};

/// Frame rate of the examples.
pub const FPS: f64 = 30.0;
/// Frames of each example (three seconds).
pub const FRAMES: usize = 90;
/// Height the `float` example hovers at (m).
pub const FLOAT_HEIGHT_M: f64 = 0.04;
/// Depth the `sink` example is sunk to (m).
pub const SINK_DEPTH_M: f64 = 0.03;
/// Amplitude of the `slide` example's foot sliding (m).
pub const SLIDE_AMPLITUDE_M: f64 = 0.05;

/// One example file.
#[derive(Debug, Clone)]
pub struct Example {
    /// File name in `examples/motions/`.
    pub file: &'static str,
    /// What it shows.
    pub about: &'static str,
    /// Its positions.
    pub track: Track,
}

/// `examples/motions/` in the repository.
pub fn motions_dir() -> PathBuf {
    crate::repo_root().join("examples").join("motions")
}

/// The body of every example and the examples.
pub fn examples() -> (Body, Vec<Example>) {
    let body = humanoid();
    let slide = |sign: f64| {
        move |t: usize| sign * SLIDE_AMPLITUDE_M * (std::f64::consts::TAU * t as f64 / FPS).sin()
    };
    let examples = vec![
        Example {
            file: "stand.npz",
            about: "standing still on both feet: stable, no penetration, float or skate",
            track: static_track(&body, FRAMES, FPS),
        },
        Example {
            file: "float.npz",
            about: "standing still, hovering 4 cm above the ground",
            track: offset_vertically(&body, FRAMES, FPS, FLOAT_HEIGHT_M),
        },
        Example {
            file: "sink.npz",
            about: "standing still, sunk 3 cm into the ground",
            track: offset_vertically(&body, FRAMES, FPS, -SINK_DEPTH_M),
        },
        Example {
            file: "slide.npz",
            about: "standing while both feet slide back and forth on the ground \
                    (5 cm, 1 Hz, opposite phase)",
            track: sliding_feet(&body, FRAMES, FPS, slide(1.0), slide(-1.0)),
        },
    ];
    (body, examples)
}

fn options() -> FileOptions {
    FileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .last_modified_time(DateTime::default())
}

/// The npz bytes of `track` of `body` (see the module docs for the layout).
///
/// # Errors
/// Only what the npz writer reports (it writes to memory).
pub fn vertex_npz_bytes(body: &Body, track: &Track) -> io::Result<Vec<u8>> {
    let mut npz = npyz::npz::NpzWriter::new(Cursor::new(Vec::new()));
    let frames = track.frames as u64;
    let vertices = body.vertex_count() as u64;
    let joints = body.joint_names.len() as u64;

    let mut w = npz
        .array::<f32>("vertices", options())?
        .default_dtype()
        .shape(&[frames, vertices, 3])
        .begin_nd()?;
    w.extend(track.positions.iter().copied())?;
    w.finish()?;

    let mut w = npz
        .array::<i64>("faces", options())?
        .default_dtype()
        .shape(&[body.faces.len() as u64, 3])
        .begin_nd()?;
    w.extend(body.faces.iter().flatten().map(|&v| i64::from(v)))?;
    w.finish()?;

    let mut w = npz
        .array::<i64>("parts", options())?
        .default_dtype()
        .shape(&[body.labels.len() as u64])
        .begin_nd()?;
    w.extend(body.labels.iter().map(|&l| i64::from(l)))?;
    w.finish()?;

    let mut w = npz
        .array::<f32>("joints", options())?
        .default_dtype()
        .shape(&[frames, joints, 3])
        .begin_nd()?;
    w.extend(track.joints.iter().copied())?;
    w.finish()?;

    let width = body
        .joint_names
        .iter()
        .map(|n| n.chars().count())
        .max()
        .unwrap_or(1);
    let dtype = npyz::DType::Plain(
        format!("<U{width}")
            .parse()
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidInput, format!("{e:?}")))?,
    );
    let mut w = npz
        .array::<str>("joint_names", options())?
        .dtype(dtype)
        .shape(&[joints])
        .begin_nd()?;
    for name in &body.joint_names {
        w.push(name.as_str())?;
    }
    w.finish()?;

    let mut w = npz
        .array::<f64>("fps", options())?
        .default_dtype()
        .shape(&[])
        .begin_nd()?;
    w.push(&track.fps)?;
    w.finish()?;

    let cursor = npz.zip_writer().finish().map_err(io::Error::from)?;
    Ok(cursor.into_inner())
}
