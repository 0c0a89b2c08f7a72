//! The open default body, shipped inside the binary: a compact asset baked
//! from the CC0 MakeHuman base mesh (via MPFB2 and Anny, see
//! `assets/default_body/README.md`), with a CMU-named rig, its skinning
//! weights and the young-adult macro shape targets.
//!
//! The asset (`assets/default_body/default_body.npz`) is embedded with
//! `include_bytes!`, so a fresh clone needs no data folder. Rebuild it from
//! the source folder with
//!
//! ```text
//! cargo run -p humos-io --bin bake_default_body -- ../shared/data/anny assets/default_body/default_body.npz
//! ```
//!
//! [`default_body`] parses it once per process; [`segmentation`] derives
//! the ten-part segmentation once from the weights and bone names (it is
//! topology only, the same for every shape); [`rest_motion`] gives a shaped
//! body as a one-frame [`Motion`].

pub mod bake;

use std::io::Cursor;
use std::io::Write;
use std::path::Path;

use crate::npz_write::NpzOut;
use std::sync::{Arc, OnceLock};

use humos_core::body::default_body::{Bone, MacroTarget};
use humos_core::body::makehuman::MacroTargetKind;
use humos_core::body::{BodyShape, DefaultBody, ShapedBody, SkinWeights};
use humos_core::{Joints, Motion, Segmentation};
use npyz::npz::NpzArchive;

use crate::error::{LoadError, LoadErrorKind};

/// The baked asset's bytes (an npz; see [`bake`] for its arrays).
pub static ASSET: &[u8] = include_bytes!("../../../../assets/default_body/default_body.npz");

/// The name the embedded asset goes by in errors.
pub const ASSET_NAME: &str = "<embedded default body>";

fn bad(detail: impl ToString) -> LoadErrorKind {
    LoadErrorKind::Malformed {
        format: "default body asset",
        detail: detail.to_string(),
    }
}

struct Archive<'a> {
    npz: NpzArchive<Cursor<&'a [u8]>>,
}

impl Archive<'_> {
    fn get<T: npyz::Deserialize>(
        &mut self,
        name: &str,
    ) -> Result<(Vec<usize>, Vec<T>), LoadErrorKind> {
        let file = self
            .npz
            .by_name(name)
            .map_err(|e| bad(format!("{name}: {e}")))?
            .ok_or_else(|| bad(format!("no array {name:?}")))?;
        let shape = file.shape().iter().map(|&d| d as usize).collect();
        let values = file
            .into_vec::<T>()
            .map_err(|e| bad(format!("{name}: {e}")))?;
        Ok((shape, values))
    }

    fn strings(&mut self, name: &str) -> Result<Vec<String>, LoadErrorKind> {
        Ok(self.get::<String>(name)?.1)
    }
}

/// Parses a baked asset (the bytes of `default_body.npz`).
///
/// # Errors
/// Missing arrays or arrays that do not fit together.
pub fn parse_asset(bytes: &[u8]) -> Result<DefaultBody, LoadError> {
    parse(bytes).map_err(|kind| LoadError::new(Path::new(ASSET_NAME), kind))
}

fn parse(bytes: &[u8]) -> Result<DefaultBody, LoadErrorKind> {
    let mut a = Archive {
        npz: NpzArchive::new(Cursor::new(bytes)).map_err(bad)?,
    };
    let (_, vertices) = a.get::<f32>("vertices")?;
    let (_, faces) = a.get::<u32>("faces")?;
    let faces: Vec<[u32; 3]> = faces.chunks_exact(3).map(|f| [f[0], f[1], f[2]]).collect();
    let (_, anchors) = a.get::<f32>("anchors")?;
    let names = a.strings("bone_names")?;
    let (_, parents) = a.get::<i32>("bone_parents")?;
    let (_, heads) = a.get::<u32>("bone_head_anchor")?;
    let (_, tails) = a.get::<u32>("bone_tail_anchor")?;
    let (_, rolls) = a.get::<f32>("bone_roll_rad")?;
    let (_, euler) = a.get::<f32>("tpose_euler_xyz_rad")?;
    let j = names.len();
    if [
        parents.len(),
        heads.len(),
        tails.len(),
        rolls.len(),
        euler.len() / 3,
    ] != [j; 5]
    {
        return Err(bad("bone arrays differ in length"));
    }
    let bones = (0..j)
        .map(|b| Bone {
            name: names[b].clone(),
            parent: usize::try_from(parents[b]).ok(),
            head_anchor: heads[b] as usize,
            tail_anchor: tails[b] as usize,
            roll_rad: f64::from(rolls[b]),
            tpose_euler_xyz_rad: [0, 1, 2].map(|k| f64::from(euler[b * 3 + k])),
        })
        .collect();

    let (_, starts) = a.get::<u32>("weight_starts")?;
    let (_, weight_bones) = a.get::<u8>("weight_bones")?;
    let (_, weight_values) = a.get::<f32>("weight_values")?;
    let v = vertices.len() / 3;
    if starts.len() != v + 1
        || starts.windows(2).any(|w| w[0] > w[1])
        || starts.last().map(|&s| s as usize) != Some(weight_bones.len())
        || weight_bones.len() != weight_values.len()
    {
        return Err(bad("weight arrays do not form one row per vertex"));
    }
    let influences: Vec<Vec<(u32, f32)>> = starts
        .windows(2)
        .map(|w| {
            (w[0] as usize..w[1] as usize)
                .map(|i| (u32::from(weight_bones[i]), weight_values[i]))
                .collect()
        })
        .collect();
    let weights = SkinWeights::from_influences(&influences, j);

    let target_names = a.strings("target_names")?;
    let (_, target_starts) = a.get::<u32>("target_starts")?;
    let (_, points) = a.get::<u32>("target_points")?;
    let (_, deltas) = a.get::<i16>("target_deltas")?;
    let (_, unit) = a.get::<f64>("delta_unit_m")?;
    let unit = unit
        .first()
        .copied()
        .ok_or_else(|| bad("delta_unit_m is empty"))?;
    if target_starts.len() != target_names.len() + 1
        || target_starts.windows(2).any(|w| w[0] > w[1])
        || target_starts.last().map(|&s| s as usize) != Some(points.len())
        || deltas.len() != points.len() * 3
    {
        return Err(bad("target arrays do not fit together"));
    }
    let targets = target_names
        .iter()
        .enumerate()
        .map(|(t, name)| {
            let range = target_starts[t] as usize..target_starts[t + 1] as usize;
            Ok(MacroTarget {
                name: name.clone(),
                kind: MacroTargetKind::parse(name)
                    .ok_or_else(|| bad(format!("unknown target {name:?}")))?,
                points: points[range.clone()].to_vec(),
                deltas_m: range
                    .map(|i| [0, 1, 2].map(|k| (f64::from(deltas[i * 3 + k]) * unit) as f32))
                    .collect(),
            })
        })
        .collect::<Result<Vec<_>, LoadErrorKind>>()?;
    DefaultBody::new(vertices, faces, anchors, targets, bones, weights).map_err(bad)
}

/// The embedded default body, parsed once per process.
///
/// # Errors
/// Only if the embedded asset is corrupt (a build problem, not user data).
pub fn default_body() -> Result<&'static DefaultBody, LoadError> {
    static BODY: OnceLock<Result<DefaultBody, String>> = OnceLock::new();
    BODY.get_or_init(|| parse_asset(ASSET).map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| LoadError::new(Path::new(ASSET_NAME), bad(e)))
}

/// The default body's ten-part segmentation (METRICS.md 1), derived from its
/// skinning weights and CMU bone names (each face takes the bone with the
/// largest summed weight; bones map to parts by name). Built once and
/// shared: it is topology only, the same for every shape.
///
/// # Errors
/// Only if the embedded asset is corrupt.
pub fn segmentation() -> Result<Arc<Segmentation>, LoadError> {
    static SEGMENTATION: OnceLock<Result<Arc<Segmentation>, String>> = OnceLock::new();
    SEGMENTATION
        .get_or_init(|| {
            let body = default_body().map_err(|e| e.to_string())?;
            Segmentation::from_skinning_weights(
                &body.weights().to_dense(),
                body.skeleton().names(),
                body.faces(),
                &[],
            )
            .map(Arc::new)
            .map_err(|e| e.to_string())
        })
        .clone()
        .map_err(|e| LoadError::new(Path::new(ASSET_NAME), bad(e)))
}

/// The default body at `shape`.
///
/// # Errors
/// A shape parameter outside [0, 1] (the error names it), or a corrupt
/// embedded asset.
pub fn shaped(shape: &BodyShape) -> Result<ShapedBody, LoadError> {
    default_body()?
        .shaped(shape)
        .map_err(|e| LoadError::new(Path::new(ASSET_NAME), bad(e)))
}

/// The shaped body standing still in its rest pose for `frames` frames
/// (at least 1) at `fps`, grounded (lowest vertex at z = 0), with the
/// segmentation and the bone heads as joints named by their CMU names.
///
/// # Errors
/// As [`shaped`].
pub fn rest_motion(shape: &BodyShape, frames: usize, fps: f64) -> Result<Motion, LoadError> {
    let frames = frames.max(1);
    let body = shaped(shape)?;
    let err = |e: humos_core::motion::MotionError| LoadError::new(Path::new(ASSET_NAME), e.into());
    let z_min = body
        .vertices
        .chunks_exact(3)
        .map(|p| p[2])
        .fold(f32::INFINITY, f32::min);
    let ground = |flat: Vec<f32>| -> Vec<f32> {
        let one: Vec<f32> = flat
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2] - z_min])
            .collect();
        one.repeat(frames)
    };
    let joints: Vec<f32> = body
        .rig
        .rest_world()
        .iter()
        .flat_map(|t| {
            [
                t.translation.x as f32,
                t.translation.y as f32,
                t.translation.z as f32,
            ]
        })
        .collect();
    let names = body.rig.skeleton().names().to_vec();
    let faces = default_body()?.faces().to_vec();
    let segmentation = segmentation()?;
    Motion::new(ground(body.vertices), frames, faces, fps)
        .and_then(|m| m.with_joints(Joints::new(ground(joints), frames, Some(names))?))
        .and_then(|m| m.with_segmentation(segmentation))
        .map_err(err)
}

/// Writes `motion` as an npz vertex sequence (FORMATS.md): `vertices`
/// (T, V, 3) float32, `faces` (F, 3) int32, `parts` (F,) uint8 labels,
/// `joints` (T, J, 3) float32 and `joint_names` when present, `fps`
/// float64, `up` = "z". `humos eval` reads it back.
///
/// # Errors
/// The file cannot be written.
pub fn save_vertex_npz(path: &Path, motion: &Motion) -> std::io::Result<()> {
    let mut npz = NpzOut::new(std::io::BufWriter::new(std::fs::File::create(path)?));
    let t = motion.frame_count();
    npz.array(
        "vertices",
        &[t, motion.vertex_count(), 3],
        motion.positions(),
    )?;
    let faces: Vec<i32> = motion.faces().iter().flatten().map(|&i| i as i32).collect();
    npz.array("faces", &[motion.faces().len(), 3], &faces)?;
    if let Some(seg) = motion.segmentation() {
        let labels: Vec<u8> = (0..seg.face_count())
            .map(|f| seg.face_part(f).map_or(9, |p| p.index() as u8))
            .collect();
        npz.array("parts", &[labels.len()], &labels)?;
    }
    if let Some(joints) = motion.joints() {
        npz.array("joints", &[t, joints.count(), 3], joints.positions())?;
        if let Some(names) = joints.names() {
            npz.strings("joint_names", names)?;
        }
    }
    npz.array("fps", &[], &[motion.fps()])?;
    npz.strings("up", &["z".to_string()])?;
    npz.finish()?.flush()
}
