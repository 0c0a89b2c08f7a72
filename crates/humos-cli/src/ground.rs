//! `--ground`: the plane, or a scene mesh loaded and put under its BVH once
//! for the whole batch (every file's evaluation shares it through an `Arc`).

use anyhow::{Context, bail};
use humos_core::Ground;
use humos_io::UpAxis;
use humos_io::scene::load_scene;

use crate::args::{GroundArg, GroundArgs, UpArg};
use crate::report::GroundRecord;

/// The batch's ground, what the outputs record of it, and the loader's notes.
pub struct BatchGround {
    /// The ground the evaluator uses.
    pub ground: Ground,
    /// What the outputs say about it.
    pub record: GroundRecord,
    /// What the scene loader did (shown once, as notes).
    pub notes: Vec<String>,
}

/// Builds the ground the options ask for.
///
/// # Errors
/// `--ground-height` with a scene or `--ground-up` with the plane (usage
/// errors), and a scene file that cannot be read or holds no triangles; the
/// message names the file.
pub fn from_args(args: &GroundArgs) -> anyhow::Result<BatchGround> {
    match &args.ground {
        GroundArg::Plane => {
            if args.ground_up.is_some() {
                bail!("--ground-up applies to a scene file (--ground FILE), not to --ground plane");
            }
            let height_m = args.ground_height.unwrap_or(0.0);
            Ok(BatchGround {
                ground: Ground::Plane { height_m },
                record: GroundRecord::Plane { height_m },
                notes: Vec::new(),
            })
        }
        GroundArg::Scene(path) => {
            if args.ground_height.is_some() {
                bail!(
                    "--ground-height applies to --ground plane; a scene file has its own heights"
                );
            }
            let up = args.ground_up.map(|up| match up {
                UpArg::Y => UpAxis::Y,
                UpArg::Z => UpAxis::Z,
            });
            // `LoadError` displays as `<file>: <what>`.
            let scene = load_scene(path, up).map_err(|e| anyhow::anyhow!("ground scene {e}"))?;
            let ground = Ground::scene(&scene.triangles)
                .with_context(|| format!("ground scene {}", path.display()))?;
            Ok(BatchGround {
                record: GroundRecord::Scene {
                    file: path.display().to_string(),
                    triangles: ground.triangle_count(),
                    up: match scene.up {
                        UpAxis::Y => "y",
                        UpAxis::Z => "z",
                    },
                },
                ground,
                notes: scene.notes,
            })
        }
    }
}
