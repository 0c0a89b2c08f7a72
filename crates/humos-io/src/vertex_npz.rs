//! npz vertex sequences (FORMATS.md): `vertices` (T, V, 3) float, `faces`
//! (F, 3) int, `fps` scalar (else `--input-fps`), optional `joints` (T, J, 3),
//! `joint_names` (J strings), `parts` (F or V labels 0..9, METRICS.md 1 order)
//! and `up` ("y" or "z").

use std::path::Path;

use humos_core::{Joints, Motion, Segmentation};

use crate::error::{LoadError, LoadErrorKind};
use crate::npy::{Npz, bad_field};
use crate::{LoadOptions, LoadedMotion, UpAxis};

/// Loads an npz vertex sequence.
///
/// # Errors
/// A missing or malformed field, an absent frame rate with no
/// `options.input_fps`, or arrays that do not form a valid motion; the error
/// names the file and the field.
pub fn load(path: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadError> {
    read(path, options).map_err(|kind| LoadError::new(path, kind))
}

fn missing(field: &str, expected: &'static str) -> LoadErrorKind {
    LoadErrorKind::MissingField {
        field: field.into(),
        expected,
    }
}

fn read(path: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadErrorKind> {
    let mut npz = Npz::open(path)?;
    if !npz.has("vertices") {
        if npz.has("poses") || npz.has("pose_body") {
            // SMPL-family parameters (AMASS or HUMOS layout): pose a body model.
            drop(npz);
            return crate::amass::read(path, options);
        }
        return Err(LoadErrorKind::MissingField {
            field: "vertices".into(),
            expected: "float array (T, V, 3) of vertex positions in metres",
        });
    }
    let vertices = npz
        .floats32("vertices")?
        .ok_or_else(|| missing("vertices", "float array (T, V, 3)"))?;
    let [frames, vertex_count, 3] = vertices.shape[..] else {
        return Err(bad_field(
            "vertices",
            format!("has shape {:?}, expected (T, V, 3)", vertices.shape),
        ));
    };
    let faces = npz
        .integers("faces")?
        .ok_or_else(|| missing("faces", "int array (F, 3) of vertex indices"))?;
    let [_, 3] = faces.shape[..] else {
        return Err(bad_field(
            "faces",
            format!("has shape {:?}, expected (F, 3)", faces.shape),
        ));
    };
    let faces = faces
        .values
        .chunks_exact(3)
        .enumerate()
        .map(|(i, f)| {
            let mut face = [0u32; 3];
            for (slot, &v) in face.iter_mut().zip(f) {
                *slot = u32::try_from(v)
                    .ok()
                    .filter(|&v| (v as usize) < vertex_count)
                    .ok_or_else(|| {
                        bad_field(
                            "faces",
                            format!(
                                "face {i} uses vertex {v}, but there are {vertex_count} vertices"
                            ),
                        )
                    })?;
            }
            Ok(face)
        })
        .collect::<Result<Vec<_>, LoadErrorKind>>()?;

    let fps = match npz.floats("fps")? {
        Some(a) if a.values.len() == 1 => a.values[0],
        Some(a) => {
            return Err(bad_field(
                "fps",
                format!("has shape {:?}, expected a scalar", a.shape),
            ));
        }
        None => options.input_fps.ok_or_else(|| {
            missing(
                "fps",
                "the frame rate; this file does not record it, so give --input-fps",
            )
        })?,
    };

    let up = match (options.up, npz.strings("up")?) {
        (Some(up), _) => up,
        (None, None) => UpAxis::Z,
        (None, Some(s)) => match s.first().map(|s| s.trim().to_ascii_lowercase()).as_deref() {
            Some("z") => UpAxis::Z,
            Some("y") => UpAxis::Y,
            other => {
                return Err(bad_field(
                    "up",
                    format!("is {other:?}, expected \"y\" or \"z\""),
                ));
            }
        },
    };
    let rotate = |values: Vec<f32>| up.flat_to_z_up(values);

    let mut motion = Motion::new(rotate(vertices.values), frames, faces, fps)?;
    let mut notes = Vec::new();
    if up == UpAxis::Y {
        notes.push("y-up source rotated to z-up: (x, y, z) -> (x, -z, y)".to_string());
    }
    if let Some(joints) = npz.floats32("joints")? {
        let [joint_frames, joint_count, 3] = joints.shape[..] else {
            return Err(bad_field(
                "joints",
                format!("has shape {:?}, expected (T, J, 3)", joints.shape),
            ));
        };
        if joint_frames != frames {
            return Err(bad_field(
                "joints",
                format!("has {joint_frames} frames, vertices have {frames}"),
            ));
        }
        let names = npz.strings("joint_names")?;
        if let Some(names) = &names
            && names.len() != joint_count
        {
            return Err(bad_field(
                "joint_names",
                format!("has {} names for {joint_count} joints", names.len()),
            ));
        }
        motion = motion.with_joints(Joints::new(rotate(joints.values), frames, names)?)?;
    }
    if let Some(parts) = npz.integers("parts")? {
        if parts.shape.len() != 1 {
            return Err(bad_field(
                "parts",
                format!("has shape {:?}, expected (F,) or (V,) labels", parts.shape),
            ));
        }
        let segmentation =
            Segmentation::from_labels(&parts.values, motion.faces(), motion.vertex_count())?;
        motion = motion.with_segmentation(segmentation)?;
    }
    Ok(LoadedMotion {
        source_fps: motion.fps(),
        motion,
        up,
        notes,
        warnings: Vec::new(),
    })
}
