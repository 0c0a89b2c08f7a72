//! # humos-io
//!
//! Loaders that turn files into [`humos_core::Motion`]s (FORMATS.md). Every
//! error names the file, the field and what was expected; nothing here
//! panics on user data, and no loader returns NaN-filled motions.
//!
//! | format | module |
//! |---|---|
//! | npz vertex sequences | [`vertex_npz`] |
//! | the HUMOS authors' part JSON `{part: [vertex ids]}` | [`segmentation_json`] |
//! | SMPL-family parameters (AMASS, HUMOS layout) in npz | [`amass`] |
//! | SMPL, SMPL-H, SMPL-X model files (`smplx` package npz) | [`smpl_model`] |
//! | BVH motion capture, driving the open default body | [`bvh_motion`] ([`bvh`], [`default_body`]) |
//! | glTF 2.0 skinned, animated meshes (.gltf, .glb) | [`gltf_motion`] |
//! | scene meshes for uneven ground (.obj, .gltf, .glb) | [`scene`] |
//!
//! ```no_run
//! let loaded = humos_io::load_motion("walk.npz".as_ref(), &humos_io::LoadOptions::default())?;
//! println!("{} frames at {} fps", loaded.motion.frame_count(), loaded.motion.fps());
//! # Ok::<(), humos_io::LoadError>(())
//! ```
#![deny(missing_docs)]

pub mod amass;
pub mod bvh;
pub mod bvh_motion;
pub mod default_body;
mod error;
pub mod gltf_motion;
mod npy;
mod npz_write;
pub mod scene;
pub mod segmentation_json;
pub mod smpl_model;
pub mod vertex_npz;

use std::path::{Path, PathBuf};

pub use error::{LoadError, LoadErrorKind};
use humos_core::Motion;

/// The vertical axis of a source.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UpAxis {
    /// Already z up (canonical).
    Z,
    /// y up: rotated into z up at load by +90 degrees about x,
    /// (x, y, z) -> (x, -z, y).
    Y,
}

impl UpAxis {
    /// Rotates one point of this axis convention into the canonical z-up frame.
    pub fn to_z_up(self, [x, y, z]: [f32; 3]) -> [f32; 3] {
        match self {
            UpAxis::Z => [x, y, z],
            UpAxis::Y => [x, -z, y],
        }
    }

    /// Rotates a flat `(N, 3)` buffer of this axis convention into z up
    /// (returned unchanged for z-up sources).
    pub fn flat_to_z_up(self, values: Vec<f32>) -> Vec<f32> {
        match self {
            UpAxis::Z => values,
            UpAxis::Y => values
                .chunks_exact(3)
                .flat_map(|p| self.to_z_up([p[0], p[1], p[2]]))
                .collect(),
        }
    }
}

/// What the user tells a loader.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadOptions {
    /// Frame rate of files that do not record one (frames per second).
    pub input_fps: Option<f64>,
    /// Overrides the file's up axis.
    pub up: Option<UpAxis>,
    /// `--body-models DIR`: SMPL-family model files laid out as the `smplx`
    /// package expects (`DIR/smplh/SMPLH_FEMALE.npz`, ...), picked by gender
    /// and pose width.
    pub body_models: Option<PathBuf>,
    /// `--body-model FILE`: one explicit SMPL-family model file.
    pub body_model: Option<PathBuf>,
    /// `--segmentation FILE`: the authors' part vertex-id JSON for the
    /// model's topology (else derived from skinning weights).
    pub segmentation: Option<PathBuf>,
    /// The rate the motion will be evaluated at (frames per second), if
    /// known. Loaders that pose a body from parameters (SMPL family) then
    /// pose only the frames a k x `eval_fps` source keeps (every k-th, as
    /// the evaluator would), and say so in the notes.
    pub eval_fps: Option<f64>,
    /// Shape of the open default body that BVH motions drive.
    pub body_shape: humos_core::body::BodyShape,
    /// BVH: whether frame 0 is a T-pose to drop (`None`: detect it).
    pub skip_tpose: Option<bool>,
    /// glTF: the animation to sample, by name or index (`None`: the first).
    pub animation: Option<String>,
    /// glTF: `--joint-map FILE`, a JSON `{bone name: part name}` that
    /// overrides the built-in bone-name mapping of the segmentation.
    pub joint_map: Option<PathBuf>,
}

/// A loaded motion with what the loader did to it.
#[derive(Debug, Clone)]
pub struct LoadedMotion {
    /// The motion, canonical frame (z up, metres).
    pub motion: Motion,
    /// The source's up axis (a y-up source was rotated at load).
    pub up: UpAxis,
    /// The file's own frame rate (frames per second). A loader that poses
    /// or skins only the frames the evaluation keeps (every k-th of a
    /// k x 20 fps source) returns a motion at the lower rate; this keeps the
    /// rate the file had.
    pub source_fps: f64,
    /// Things the user should know (e.g. a segmentation that was derived).
    pub notes: Vec<String>,
    /// Things that may be wrong with the input but did not stop the load
    /// (e.g. more betas than the model has shape directions).
    pub warnings: Vec<String>,
}

/// Loads any supported motion file, chosen by its extension.
///
/// # Errors
/// An unreadable file, an unknown extension, or content the format's loader
/// rejects; the error names the file.
pub fn load_motion(path: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("npz") => vertex_npz::load(path, options),
        Some("bvh") => bvh_motion::load(path, options),
        Some("gltf" | "glb") => gltf_motion::load(path, options),
        _ => Err(LoadError::new(
            path,
            LoadErrorKind::UnknownFormat {
                extension: extension.unwrap_or_default(),
            },
        )),
    }
}

/// The file extensions [`load_motion`] reads.
pub const SUPPORTED_EXTENSIONS: &[&str] = &["npz", "bvh", "gltf", "glb"];
