//! The motions `humos eval` scores when given no PATH: the default body
//! driven by one bundled CMU walk (`examples/mocap/cmu_07_01_walk.bvh`,
//! embedded in the binary), and three variants of it broken on purpose, so
//! that the table shows what each metric catches:
//!
//! | name | change | what shows |
//! |---|---|---|
//! | `bundled/walk` | none | the clean baseline |
//! | `bundled/walk-floating` | lifted [`FLOAT_M`] | float about 5 cm more |
//! | `bundled/walk-sinking` | lowered [`SINK_M`] | penetrate about 4 cm |
//! | `bundled/walk-sliding` | drifting along x at [`SLIDE_M_S`] | skate up (the stance feet slide) |
//!
//! The walk is loaded (parsed, retargeted, skinned) once per run and the
//! variants are made from it in memory.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::anyhow;
use humos_io::{LoadOptions, LoadedMotion};

/// The CMU walk (subject 07, trial 01), BVH text; licence and
/// acknowledgement in `examples/mocap/README.md`.
const WALK_BVH: &str = include_str!("../../../examples/mocap/cmu_07_01_walk.bvh");

/// The bundled motions' names, in the order they are scored.
pub const NAMES: [&str; 4] = [
    "bundled/walk",
    "bundled/walk-floating",
    "bundled/walk-sinking",
    "bundled/walk-sliding",
];

/// How far the floating variant is lifted (m).
pub const FLOAT_M: f32 = 0.05;
/// How far the sinking variant is lowered (m).
pub const SINK_M: f32 = 0.04;
/// The sliding variant's horizontal drift along +x (m/s), on top of the walk.
pub const SLIDE_M_S: f64 = 0.5;

/// Bundled motion `index` of [`NAMES`], loaded with `options` (the body
/// shape, T-pose rule and evaluation rate apply as to a BVH file).
///
/// # Errors
/// The walk failing to load (a bug: it is tested), or a variant that is
/// not a valid motion.
pub fn load(index: usize, options: &LoadOptions) -> anyhow::Result<LoadedMotion> {
    // Every bundled input of a run shares the options, so the walk is
    // loaded once, by whichever thread gets there first.
    static WALK: OnceLock<Result<LoadedMotion, String>> = OnceLock::new();
    let walk = WALK
        .get_or_init(|| {
            humos_io::bvh_motion::load_str(
                WALK_BVH,
                Path::new("examples/mocap/cmu_07_01_walk.bvh"),
                options,
            )
            .map_err(|e| e.to_string())
        })
        .as_ref()
        .map_err(|e| anyhow!("{e}"))?;
    let mut loaded = walk.clone();
    let fps = walk.motion.fps();
    let (motion, note) = match index {
        0 => return Ok(loaded),
        1 => (
            walk.motion.map_positions(|[x, y, z]| [x, y, z + FLOAT_M])?,
            format!("the bundled walk lifted {} cm", FLOAT_M * 100.0),
        ),
        2 => (
            walk.motion.map_positions(|[x, y, z]| [x, y, z - SINK_M])?,
            format!("the bundled walk lowered {} cm", SINK_M * 100.0),
        ),
        3 => (
            walk.motion.map_frame_positions(|t, [x, y, z]| {
                [x + (SLIDE_M_S * t as f64 / fps) as f32, y, z]
            })?,
            format!("the bundled walk drifting along +x at {SLIDE_M_S} m/s"),
        ),
        _ => return Err(anyhow!("no bundled motion {index}")),
    };
    loaded.motion = motion;
    loaded.notes.push(note);
    Ok(loaded)
}
