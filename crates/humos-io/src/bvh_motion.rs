//! BVH files as motions: a BVH has a skeleton but no skin, so it drives the
//! open default body ([`crate::default_body`]).
//!
//! 1. The clip is read into the canonical frame (z up, metres) by
//!    [`crate::bvh::load_skeletal`], which picks the unit scale and sets a
//!    leading T-pose frame apart as the reference pose (`--skip-tpose`).
//! 2. The default body is shaped ([`crate::LoadOptions::body_shape`]) and its
//!    CMU-named rig is driven by the clip, joint by joint by name
//!    ([`humos_core::body::retarget`]): each bone's world rotation change from
//!    the clip's reference pose is applied to the rig's own T-pose, so the
//!    rest-pose difference between the two skeletons (MakeHuman's A-pose
//!    bind pose, the BVH's T-pose, their different local axes) is handled,
//!    and the root moves by the clip's root displacement scaled by the hip
//!    height ratio (a shorter body takes shorter steps).
//! 3. Every frame is skinned with linear blend skinning, in parallel.
//! 4. **Grounding.** The retargeted body stands wherever the rig's origin
//!    is, so the motion is shifted along z once, by a constant: the lowest
//!    vertex z of each frame is taken, and the 10th percentile of those
//!    per-frame minima is put at z = 0 ([`GROUND_PERCENTILE`]). A walk or a
//!    run, whose feet reach the floor in most frames, ends with its contact
//!    frames on the ground; a jump's flight frames stay in the air (float)
//!    and a frame sunk below the others stays below (penetrate): the shift
//!    is one number for the whole clip, so it can hide neither.
//! 5. The joints are the bone heads with their CMU names, plus the four skate
//!    foot points: the ankle and toe-base joints (`LeftFoot`, `LeftToeBase`,
//!    `RightFoot`, `RightToeBase`) carried down to the sole, named
//!    `LeftFoot.sole`, ... (see `sole_points` for why); the segmentation is
//!    the default body's, shared.
//!
//! With [`crate::LoadOptions::eval_fps`] and a source at k times that rate,
//! only every k-th frame is retargeted and skinned (what the evaluation keeps).

use std::path::Path;

use glam::{DAffine3, DMat3, DQuat, DVec3};
use humos_core::body::retarget::{Retargeter, same_name_mapping};
use humos_core::body::skin_frame;
use humos_core::resample::ResamplePlan;
use humos_core::{FootPoints, Joints, Motion};
use rayon::prelude::*;

use crate::error::{LoadError, LoadErrorKind};
use crate::{LoadOptions, LoadedMotion, default_body};

/// The percentile (in %) of the per-frame lowest vertex z that grounding
/// puts at z = 0 (module docs, step 4).
pub const GROUND_PERCENTILE: f64 = 10.0;

/// Loads a BVH file as a motion of the default body.
///
/// # Errors
/// An unreadable or malformed BVH, a body shape outside [0, 1], or a clip
/// whose skeleton shares no joint name with the default body's CMU rig; the
/// error names the file.
pub fn load(path: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadError> {
    let text = std::fs::read_to_string(path).map_err(|e| LoadError::new(path, e.into()))?;
    load_str(&text, path, options)
}

/// Loads BVH text held in memory (e.g. a clip embedded in a binary) as a
/// motion of the default body, exactly as [`load`] loads a file; `name`
/// is only used in error messages.
///
/// # Errors
/// As [`load`], with errors naming `name`.
pub fn load_str(text: &str, name: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadError> {
    let path = name;
    let clip = crate::bvh::parse(text).map_err(|e| {
        LoadError::new(
            path,
            LoadErrorKind::Malformed {
                format: "BVH",
                detail: e.to_string(),
            },
        )
    })?;
    let clip = crate::bvh::SkeletalClip::new(clip, &crate::bvh::BvhOptions::from(options))
        .map_err(|k| LoadError::new(path, k))?;
    let at = |kind: LoadErrorKind| LoadError::new(path, kind);
    let shape = options.body_shape;
    if let Some((name, value)) = shape.out_of_range() {
        return Err(at(LoadErrorKind::BadField {
            field: format!("--{name}"),
            problem: format!("{value} is outside [0, 1] (the default body's shape parameters)"),
        }));
    }
    let body = default_body::shaped(&shape)?;
    let faces = default_body::default_body()?.faces().to_vec();
    let weights = default_body::default_body()?.weights();
    let segmentation = default_body::segmentation()?;

    let mapping = same_name_mapping(clip.skeleton(), body.rig.skeleton());
    if mapping.is_empty() {
        return Err(at(LoadErrorKind::BadField {
            field: "HIERARCHY".into(),
            problem: format!(
                "no joint name matches the default body's CMU rig ({}); humos retargets by name",
                body.rig.skeleton().names().join(", ")
            ),
        }));
    }
    let retarget_err = |e: humos_core::body::retarget::RetargetError| {
        at(LoadErrorKind::BadField {
            field: "MOTION".into(),
            problem: e.to_string(),
        })
    };
    let retargeter = Retargeter::new(
        clip.skeleton(),
        clip.reference_world(),
        &body.rig,
        &body.tpose_world,
        &mapping,
    )
    .map_err(retarget_err)?;

    let mut notes: Vec<String> = clip.notes().to_vec();
    let source_fps = clip.fps();
    let mut fps = source_fps;
    let mut step = 1;
    if let Some(eval_fps) = options.eval_fps
        && let ResamplePlan::Decimate { step: k } = ResamplePlan::new(source_fps, eval_fps)
        && k > 1
    {
        step = k;
        fps = source_fps / k as f64;
    }
    let keep: Vec<usize> = (0..clip.frame_count()).step_by(step).collect();
    if step > 1 {
        notes.push(format!(
            "posed every {step}th frame of the {source_fps:.6} fps clip ({} -> {} frames), as the evaluation keeps",
            clip.frame_count(),
            keep.len()
        ));
    }

    // The skate foot points: the ankle and toe-base joints carried down to
    // the sole (see `sole_points`).
    let soles = sole_points(&body).map_err(at)?;
    let joint_count = body.rig.skeleton().len() + soles.len();
    let frames: Vec<(Vec<f32>, Vec<f32>)> = keep
        .par_iter()
        .map(|&t| {
            let posed: Vec<DAffine3> = retargeter.frame(t, &clip.world_transforms(t))?;
            let skinning = body.rig.skinning_matrices(&posed);
            let mut vertices = Vec::with_capacity(body.vertices.len());
            skin_frame(&body.vertices, weights, &skinning, &mut vertices);
            let joints = posed
                .iter()
                .map(|w| w.translation)
                .chain(soles.iter().map(|&(j, p)| skinning[j].transform_point3(p)))
                .flat_map(|p| p.to_array().map(|x| x as f32))
                .collect();
            Ok((vertices, joints))
        })
        .collect::<Result<_, _>>()
        .map_err(retarget_err)?;

    let lowest: Vec<DVec3> = frames
        .iter()
        .map(|(v, _)| {
            v.chunks_exact(3)
                .map(|p| DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])))
                .fold(
                    DVec3::splat(f64::INFINITY),
                    |a, p| if p.z < a.z { p } else { a },
                )
        })
        .collect();
    let floor = Floor::fit(&lowest);
    let (rotation, shift) = (floor.rotation, floor.shift_m);
    let place = |out: &mut Vec<f32>, flat: &[f32]| {
        out.extend(flat.chunks_exact(3).flat_map(|p| {
            let q = rotation * DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]))
                + DVec3::new(0.0, 0.0, shift);
            [q.x as f32, q.y as f32, q.z as f32]
        }));
    };
    let mut vertices = Vec::with_capacity(frames.len() * body.vertices.len());
    let mut joints = Vec::with_capacity(frames.len() * joint_count * 3);
    for (v, j) in &frames {
        place(&mut vertices, v);
        place(&mut joints, j);
    }
    if floor.tilt_deg > 0.0 {
        notes.push(format!(
            "the clip's floor is tilted by {:.2} deg (the feet's lowest points lie on a slope): \
             levelled by rotating the whole motion about a horizontal axis",
            floor.tilt_deg
        ));
    }
    notes.push(format!(
        "BVH retargeted by joint name onto the default body (gender {}, muscle {}, weight {}, height {}; \
         {} of {} rig bones driven, root displacement x {:.3}); grounded: z shifted by {:+.3} m so that \
         the {GROUND_PERCENTILE}th percentile of the per-frame lowest vertex is at z = 0",
        shape.gender,
        shape.muscle,
        shape.weight,
        shape.height,
        mapping.len(),
        joint_count,
        retargeter.translation_scale(),
        shift
    ));

    let rig_names = body.rig.skeleton().names();
    let names: Vec<String> = rig_names
        .iter()
        .cloned()
        .chain(soles.iter().map(|&(j, _)| format!("{}.sole", rig_names[j])))
        .collect();
    let count = keep.len();
    let feet = FootPoints(std::array::from_fn(|i| rig_names.len() + i));
    let motion = Motion::new(vertices, count, faces, fps)
        .and_then(|m| m.with_joints(Joints::new(joints, count, Some(names))?))
        .and_then(|m| m.with_foot_points(feet))
        .and_then(|m| m.with_segmentation(segmentation))
        .map_err(|e| at(e.into()))?;
    Ok(LoadedMotion {
        motion,
        up: clip.up(),
        source_fps,
        notes,
        warnings: Vec::new(),
    })
}

/// The four skate foot points of the default body (METRICS.md 7: left
/// ankle, left toe base, right ankle, right toe base), as (rig joint, point
/// in the rest pose): each joint's rest position dropped vertically to the
/// sole (the rest mesh's lowest height), carried by that joint's skinning.
///
/// The rig's ankle (`LeftFoot`) sits 7 cm and its toe base (`LeftToeBase`)
/// 2.5 cm above the sole, while METRICS.md counts a foot point in contact
/// only below 1.5 cm: the joints themselves would never touch the ground
/// and skate would be 0 % for any clip. Their sole points are the parts of
/// the foot that do touch it — heel and ball — moving as the joints move.
fn sole_points(
    body: &humos_core::body::default_body::ShapedBody,
) -> Result<[(usize, DVec3); 4], LoadErrorKind> {
    let sole_z = body
        .vertices
        .chunks_exact(3)
        .map(|p| f64::from(p[2]))
        .fold(f64::INFINITY, f64::min);
    let skeleton = body.rig.skeleton();
    let mut soles = [(0, DVec3::ZERO); 4];
    for (slot, name) in
        soles
            .iter_mut()
            .zip(["LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"])
    {
        let j = skeleton
            .index_of(name)
            .ok_or_else(|| LoadErrorKind::BadField {
                field: "default body rig".into(),
                problem: format!("has no {name} joint"),
            })?;
        let rest = body.rig.rest_world()[j].translation;
        *slot = (j, DVec3::new(rest.x, rest.y, sole_z));
    }
    Ok(soles)
}

/// Largest floor tilt the grounding corrects (degrees): a capture floor
/// calibrated off level by a degree or so, not a slope walked up.
pub const MAX_FLOOR_TILT_DEG: f64 = 2.0;

/// The grounding of a retargeted clip (module docs, step 4).
struct Floor {
    /// Levels the floor plane (identity when it is level).
    rotation: DMat3,
    /// Added to z after the rotation (metres).
    shift_m: f64,
    /// The tilt removed (degrees).
    tilt_deg: f64,
}

impl Floor {
    /// Fits the floor to the per-frame lowest points (z up, metres).
    ///
    /// The plane `z = a + b x + c y` is fitted by least squares to the
    /// lowest points, then refitted twice to the lower half of the residuals
    /// (the contact frames: a jump's flight frames lie above and drop out).
    /// The slope is ridge-regularised at a 0.5 m horizontal scale, so a clip
    /// that hardly moves across the floor gets no tilt, and the tilt is
    /// capped at [`MAX_FLOOR_TILT_DEG`]. The motion is rotated so the plane
    /// is level, then shifted so the [`GROUND_PERCENTILE`]th percentile of
    /// the per-frame lowest z is 0.
    fn fit(lowest: &[DVec3]) -> Self {
        let mut keep: Vec<DVec3> = lowest.to_vec();
        let mut gradient = glam::DVec2::ZERO;
        for _ in 0..3 {
            if keep.len() < 3 {
                break;
            }
            let n = keep.len() as f64;
            let mean = keep.iter().copied().sum::<DVec3>() / n;
            let (mut sxx, mut sxy, mut syy, mut sxz, mut syz) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for p in &keep {
                let d = *p - mean;
                sxx += d.x * d.x;
                sxy += d.x * d.y;
                syy += d.y * d.y;
                sxz += d.x * d.z;
                syz += d.y * d.z;
            }
            let ridge = n * 0.5 * 0.5;
            let m = glam::DMat2::from_cols_array(&[sxx + ridge, sxy, sxy, syy + ridge]);
            gradient = m.inverse() * glam::DVec2::new(sxz, syz);
            let mut residuals: Vec<(f64, DVec3)> = lowest
                .iter()
                .map(|p| (p.z - mean.z - gradient.dot((*p - mean).truncate()), *p))
                .collect();
            residuals.sort_by(|a, b| a.0.total_cmp(&b.0));
            keep = residuals[..residuals.len().div_ceil(2)]
                .iter()
                .map(|r| r.1)
                .collect();
        }
        let max_slope = MAX_FLOOR_TILT_DEG.to_radians().tan();
        if gradient.length() > max_slope {
            gradient *= max_slope / gradient.length();
        }
        let tilt_deg = gradient.length().atan().to_degrees();
        let normal = DVec3::new(-gradient.x, -gradient.y, 1.0).normalize();
        let rotation = DMat3::from_quat(DQuat::from_rotation_arc(normal, DVec3::Z));
        let mut z: Vec<f64> = lowest.iter().map(|p| (rotation * *p).z).collect();
        z.sort_by(f64::total_cmp);
        let rank = ((GROUND_PERCENTILE / 100.0) * (z.len().max(1) - 1) as f64).round() as usize;
        let shift_m = -z.get(rank).copied().unwrap_or(0.0);
        Self {
            rotation,
            shift_m,
            tilt_deg: if tilt_deg < 0.01 { 0.0 } else { tilt_deg },
        }
    }
}
