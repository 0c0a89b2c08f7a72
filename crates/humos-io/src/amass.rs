//! SMPL-family motions as parameters (FORMATS.md): the AMASS layout
//! (`poses` (T, 72 | 156 | 165), `trans` (T, 3), `betas`, `gender`,
//! `mocap_framerate` or `mocap_frame_rate`) and the HUMOS feature layout
//! (`root_orient` (T, 3), `pose_body` (T, 63), optional `pose_hand` (T, 90),
//! `betas`, `trans`, `gender`), posed with a body model file.
//!
//! Conventions where the formats are loose:
//! - `gender`: a string (`male`, `female`, `neutral`; numpy unicode or bytes,
//!   0-d or 1-d) or a number, HUMOS's convention: +1 male, -1 female (0 is
//!   taken as neutral). Absent: neutral, with a note.
//! - `betas` (n,) is one body shape. `(T, n)` betas that are the same in
//!   every frame are that shape; if they vary, each frame is posed with its
//!   own shape (the data say the body changes; averaging or taking frame 0
//!   would score a body that is not in the file), with a note.
//! - The frame rate: `mocap_framerate`, `mocap_frame_rate` or `fps`, else
//!   `--input-fps`; never a silent default.
//! - The model: by pose width (72 SMPL, 156 SMPL-H, 165 SMPL-X; the HUMOS
//!   layout is SMPL-H, the model HUMOS scores) and gender from
//!   `--body-models DIR` (`DIR/smplh/SMPLH_MALE.npz`, ..., or AMASS's own
//!   `DIR/smplh/male/model.npz`), the neutral model only if the gendered one
//!   is missing (with a note); or `--body-model FILE`, whose family must match
//!   the pose width (the HUMOS layout fits any family: joints it does not
//!   give stay at rest).
//! - Axes: AMASS is z up already; `--up y` rotates.
//! - Segmentation: `--segmentation FILE` (the authors' JSON), else derived
//!   from the model's skinning weights; built once per model and shared.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use humos_core::body::{Betas, SmplFamily, SmplModel};
use humos_core::resample::ResamplePlan;
use humos_core::{Joints, Motion, Segmentation};

use crate::error::{LoadError, LoadErrorKind};
use crate::npy::{Npz, bad_field};
use crate::{LoadOptions, LoadedMotion, UpAxis, segmentation_json, smpl_model};

/// Loads an AMASS or HUMOS-layout parameter file and poses the body.
///
/// # Errors
/// A missing or malformed field, a pose width that matches no model, an
/// unknown gender, no body model given or found, a model file that cannot
/// be read (named), or a model of another family than the poses.
pub fn load(path: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadError> {
    read(path, options).map_err(|kind| LoadError::new(path, kind))
}

/// Gender of a motion's subject, picking the model file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Gender {
    Neutral,
    Male,
    Female,
}

impl Gender {
    fn upper(self) -> &'static str {
        match self {
            Gender::Neutral => "NEUTRAL",
            Gender::Male => "MALE",
            Gender::Female => "FEMALE",
        }
    }
}

/// The parameters of a motion, with the pose in the layout it came in.
struct Parameters {
    /// (T, width) axis-angle.
    poses: Vec<f64>,
    width: usize,
    /// The HUMOS layout: 22 body joints (and maybe hands), not one family's.
    humos_layout: bool,
    /// (T, 90) hand pose of the HUMOS layout, if given.
    pose_hand: Option<Vec<f64>>,
    trans: Vec<f64>,
    frames: usize,
    betas: Vec<f64>,
    /// Betas per frame if they vary over frames.
    betas_per_frame: Option<usize>,
    gender: Option<Gender>,
    fps: f64,
}

fn missing(field: &str, expected: &'static str) -> LoadErrorKind {
    LoadErrorKind::MissingField {
        field: field.into(),
        expected,
    }
}

fn two_d(
    npz: &mut Npz,
    key: &str,
    width: Option<usize>,
) -> Result<Option<(Vec<f64>, usize, usize)>, LoadErrorKind> {
    let Some(array) = npz.floats(key)? else {
        return Ok(None);
    };
    match (&array.shape[..], width) {
        (&[t, w], Some(want)) if w == want => Ok(Some((array.values, t, w))),
        (&[t, w], None) => Ok(Some((array.values, t, w))),
        _ => Err(bad_field(
            key,
            format!(
                "has shape {:?}, expected (T, {})",
                array.shape,
                width.map_or("n".to_string(), |w| w.to_string())
            ),
        )),
    }
}

fn read_parameters(npz: &mut Npz, options: &LoadOptions) -> Result<Parameters, LoadErrorKind> {
    let (poses, frames, width, humos_layout, pose_hand) = if npz.has("poses") {
        let (poses, t, w) = two_d(npz, "poses", None)?
            .ok_or_else(|| missing("poses", "float array (T, 72 | 156 | 165)"))?;
        if SmplFamily::from_pose_width(w).is_none() {
            return Err(bad_field(
                "poses",
                format!(
                    "is {w} values a frame, which matches no body model: SMPL poses are 72 \
                     (24 joints x 3), SMPL-H 156 (52 x 3), SMPL-X 165 (55 x 3)"
                ),
            ));
        }
        (poses, t, w, false, None)
    } else {
        let (root, t, _) = two_d(npz, "root_orient", Some(3))?
            .ok_or_else(|| missing("root_orient", "float array (T, 3), with pose_body (T, 63)"))?;
        let (body, tb, _) = two_d(npz, "pose_body", Some(63))?
            .ok_or_else(|| missing("pose_body", "float array (T, 63)"))?;
        if tb != t {
            return Err(bad_field(
                "pose_body",
                format!("has {tb} frames, root_orient has {t}"),
            ));
        }
        let hand = match two_d(npz, "pose_hand", Some(90))? {
            Some((hand, th, _)) if th == t => Some(hand),
            Some((_, th, _)) => {
                return Err(bad_field(
                    "pose_hand",
                    format!("has {th} frames, root_orient has {t}"),
                ));
            }
            None => None,
        };
        let poses: Vec<f64> = (0..t)
            .flat_map(|i| {
                root[3 * i..3 * i + 3]
                    .iter()
                    .chain(&body[63 * i..63 * i + 63])
                    .copied()
            })
            .collect();
        (poses, t, 66, true, hand)
    };
    if frames == 0 {
        return Err(bad_field("poses", "has no frames"));
    }
    let (trans, tt, _) = two_d(npz, "trans", Some(3))?
        .ok_or_else(|| missing("trans", "float array (T, 3): root translation, metres"))?;
    if tt != frames {
        return Err(bad_field(
            "trans",
            format!("has {tt} frames, the poses have {frames}"),
        ));
    }

    let betas = npz
        .floats("betas")?
        .ok_or_else(|| missing("betas", "float array (n,) or (T, n): body shape"))?;
    let (betas, betas_per_frame) = match betas.shape[..] {
        [_] => (betas.values, None),
        [t, n] if t == frames || t == 1 => {
            let first = betas.values[..n].to_vec();
            let varies = betas.values.chunks_exact(n.max(1)).any(|row| row != first);
            if varies {
                (betas.values, Some(n))
            } else {
                (first, None)
            }
        }
        _ => {
            return Err(bad_field(
                "betas",
                format!(
                    "has shape {:?}, expected (n,) or (T, n) with T = {frames}",
                    betas.shape
                ),
            ));
        }
    };

    let gender = read_gender(npz)?;

    let mut fps = None;
    for key in ["mocap_framerate", "mocap_frame_rate", "fps"] {
        if let Some(a) = npz.floats(key)? {
            match a.values[..] {
                [x] if x.is_finite() && x > 0.0 => {
                    fps = Some(x);
                    break;
                }
                _ => {
                    return Err(bad_field(
                        key,
                        format!(
                            "is {:?} (shape {:?}), expected one positive frame rate",
                            a.values, a.shape
                        ),
                    ));
                }
            }
        }
    }
    let fps = fps.or(options.input_fps).ok_or_else(|| {
        missing(
            "mocap_framerate",
            "the frame rate (mocap_framerate, mocap_frame_rate or fps); this file does not \
             record it, so give --input-fps",
        )
    })?;
    Ok(Parameters {
        poses,
        width,
        humos_layout,
        pose_hand,
        trans,
        frames,
        betas,
        betas_per_frame,
        gender,
        fps,
    })
}

fn read_gender(npz: &mut Npz) -> Result<Option<Gender>, LoadErrorKind> {
    if !npz.has("gender") {
        return Ok(None);
    }
    // A number (HUMOS: +1 male, -1 female) or a string.
    let text = match npz.floats("gender") {
        Ok(Some(a)) => match a.values[..] {
            [1.0] => return Ok(Some(Gender::Male)),
            [-1.0] => return Ok(Some(Gender::Female)),
            [0.0] => return Ok(Some(Gender::Neutral)),
            _ => format!("{:?}", a.values),
        },
        _ => {
            let strings = npz.strings("gender")?.unwrap_or_default();
            match strings.first() {
                Some(s) if strings.len() == 1 => s.clone(),
                _ => format!("{strings:?}"),
            }
        }
    };
    match text.trim().to_ascii_lowercase().as_str() {
        "male" | "m" => Ok(Some(Gender::Male)),
        "female" | "f" => Ok(Some(Gender::Female)),
        "neutral" | "n" => Ok(Some(Gender::Neutral)),
        _ => Err(bad_field(
            "gender",
            format!(
                "is {text:?}; expected \"male\", \"female\" or \"neutral\" (or HUMOS's +1 male, -1 female)"
            ),
        )),
    }
}

/// Picks the model file: the family, and the path.
fn pick_model(
    parameters: &Parameters,
    options: &LoadOptions,
    notes: &mut Vec<String>,
) -> Result<(Arc<SmplModel>, PathBuf), LoadErrorKind> {
    let wanted = if parameters.humos_layout {
        None
    } else {
        SmplFamily::from_pose_width(parameters.width)
    };
    let model_error = |model: &Path, e: LoadError| LoadErrorKind::OtherFile {
        role: "body model",
        file: model.to_path_buf(),
        kind: Box::new(e.kind),
    };
    if let Some(file) = &options.body_model {
        let model = smpl_model::load_cached(file).map_err(|e| model_error(file, e))?;
        if let Some(family) = wanted
            && model.family() != family
        {
            return Err(LoadErrorKind::NoBodyModel(format!(
                "the poses are {} values a frame ({family}), but --body-model {} is an {} model \
                 ({} values a frame); give a {family} model file",
                parameters.width,
                file.display(),
                model.family(),
                model.family().pose_width()
            )));
        }
        return Ok((model, file.clone()));
    }
    let Some(dir) = &options.body_models else {
        return Err(LoadErrorKind::NoBodyModel(
            "SMPL-family parameters need a body model: give --body-models DIR or --body-model FILE"
                .into(),
        ));
    };
    let family = wanted.unwrap_or(SmplFamily::SmplH);
    let gender = parameters.gender.unwrap_or(Gender::Neutral);
    if parameters.gender.is_none() {
        notes.push("no gender in the file: the neutral model is used".into());
    }
    let candidates = |g: Gender| -> [PathBuf; 2] {
        let folder = dir.join(family.folder());
        [
            folder.join(format!("{}_{}.npz", family.file_stem(), g.upper())),
            // AMASS / human_body_prior layout: DIR/smplh/male/model.npz.
            folder
                .join(g.upper().to_ascii_lowercase())
                .join("model.npz"),
        ]
    };
    let mut tried = Vec::new();
    let mut genders = vec![gender];
    if gender != Gender::Neutral {
        genders.push(Gender::Neutral);
    }
    for g in genders {
        for file in candidates(g) {
            if file.is_file() {
                if g != gender {
                    notes.push(format!(
                        "no {} {family} model in {}: the neutral model is used",
                        gender.upper().to_ascii_lowercase(),
                        dir.display()
                    ));
                }
                let model = smpl_model::load_cached(&file).map_err(|e| model_error(&file, e))?;
                if model.family() != family {
                    return Err(model_error(
                        &file,
                        LoadError::new(
                            &file,
                            LoadErrorKind::NoBodyModel(format!(
                                "is an {} model ({} joints), expected {family} for its folder",
                                model.family(),
                                model.joint_count()
                            )),
                        ),
                    ));
                }
                return Ok((model, file));
            }
            tried.push(file.display().to_string());
        }
    }
    Err(LoadErrorKind::NoBodyModel(format!(
        "no {family} model file for gender {} in --body-models {}: tried {} (npz files as the smplx package ships them)",
        gender.upper().to_ascii_lowercase(),
        dir.display(),
        tried.join(", ")
    )))
}

/// The segmentation of a model, once per (model, segmentation file).
fn segmentation(
    model: &SmplModel,
    model_path: &Path,
    options: &LoadOptions,
) -> Result<(Arc<Segmentation>, String), LoadErrorKind> {
    type Key = (PathBuf, Option<PathBuf>);
    static CACHE: OnceLock<Mutex<HashMap<Key, Arc<Segmentation>>>> = OnceLock::new();
    let canonical = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let key = (
        canonical(model_path),
        options.segmentation.as_deref().map(canonical),
    );
    let note = match &options.segmentation {
        Some(file) => format!(
            "segmentation: the part vertex ids of {} (--segmentation)",
            file.display()
        ),
        None => format!(
            "segmentation: derived from the {} model's skinning weights (METRICS.md 1)",
            model.family()
        ),
    };
    let cache = CACHE.get_or_init(Default::default);
    if let Some(found) = cache
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .get(&key)
    {
        return Ok((found.clone(), note));
    }
    let built =
        match &options.segmentation {
            Some(file) => segmentation_json::load(file, model.faces(), model.vertex_count())
                .map_err(|e| LoadErrorKind::OtherFile {
                    role: "segmentation",
                    file: e.path.clone(),
                    kind: Box::new(e.kind),
                })?,
            None => Segmentation::from_skinning_weights(
                model.dense_weights(),
                model.skeleton().names(),
                model.faces(),
                &[],
            )?,
        };
    let built = Arc::new(built);
    cache
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
        .insert(key, built.clone());
    Ok((built, note))
}

/// The poses in `family`'s joint layout: the AMASS layout as given, the
/// HUMOS layout's 22 body joints (and hands if given) in place, the rest 0.
fn poses_for(parameters: &Parameters, family: SmplFamily) -> Vec<f64> {
    if !parameters.humos_layout {
        return parameters.poses.clone();
    }
    let width = family.pose_width();
    let mut out = vec![0.0; parameters.frames * width];
    let hand_start = match family {
        SmplFamily::SmplH => Some(22),
        SmplFamily::SmplX => Some(25),
        _ => None,
    };
    for (t, row) in out.chunks_exact_mut(width).enumerate() {
        row[..66].copy_from_slice(&parameters.poses[66 * t..66 * t + 66]);
        if let (Some(start), Some(hand)) = (hand_start, &parameters.pose_hand) {
            row[3 * start..3 * start + 90].copy_from_slice(&hand[90 * t..90 * t + 90]);
        }
    }
    out
}

/// [`load`], with errors not yet naming `path` (the npz dispatcher adds it).
pub(crate) fn read(path: &Path, options: &LoadOptions) -> Result<LoadedMotion, LoadErrorKind> {
    let mut npz = Npz::open(path)?;
    let parameters = read_parameters(&mut npz, options)?;
    drop(npz);
    let mut notes = Vec::new();
    let (model, model_path) = pick_model(&parameters, options, &mut notes)?;
    let family = model.family();
    notes.push(format!(
        "body model: {} ({family}, {} vertices)",
        model_path.display(),
        model.vertex_count()
    ));
    if parameters.humos_layout && parameters.pose_hand.is_none() && family != SmplFamily::Smpl {
        notes.push("HUMOS layout without pose_hand: hands at rest".into());
    }
    let mut poses = poses_for(&parameters, family);
    let width = family.pose_width();
    let mut trans = parameters.trans.clone();
    let mut betas = parameters.betas.clone();
    let source_fps = parameters.fps;
    let mut fps = parameters.fps;
    let mut frames = parameters.frames;
    let mut warnings = Vec::new();

    // Pose only the frames the evaluation keeps (every k-th of a k x fps source).
    if let Some(eval_fps) = options.eval_fps
        && let ResamplePlan::Decimate { step } = ResamplePlan::new(fps, eval_fps)
        && step > 1
    {
        let keep: Vec<usize> = (0..frames).step_by(step).collect();
        let pick = |values: &[f64], n: usize| -> Vec<f64> {
            keep.iter()
                .flat_map(|&t| values[t * n..(t + 1) * n].iter().copied())
                .collect()
        };
        poses = pick(&poses, width);
        trans = pick(&trans, 3);
        if let Some(n) = parameters.betas_per_frame {
            betas = pick(&betas, n);
        }
        notes.push(format!(
            "posed every {step}th frame of the {fps} fps source ({frames} -> {} frames at {eval_fps} fps), as the evaluation keeps",
            keep.len()
        ));
        frames = keep.len();
        fps = eval_fps;
    }

    let betas_arg = match parameters.betas_per_frame {
        Some(per_frame) => {
            notes
                .push("betas vary over frames: each frame is posed with its own body shape".into());
            Betas::PerFrame {
                values: &betas,
                per_frame,
            }
        }
        None => Betas::Shared(&betas),
    };
    let posed = model.forward(betas_arg, &poses, &trans)?;
    let n_betas = parameters.betas_per_frame.unwrap_or(parameters.betas.len());
    if posed.betas_ignored > 0 {
        warnings.push(format!(
            "{n_betas} betas given, the model has {} shape directions: the last {} are ignored",
            model.shape_dirs(),
            posed.betas_ignored
        ));
    }

    let up = options.up.unwrap_or(UpAxis::Z);
    let rotate = |values: Vec<f32>| up.flat_to_z_up(values);
    if up == UpAxis::Y {
        notes.push("--up y: rotated to z-up: (x, y, z) -> (x, -z, y)".to_string());
    }
    let (segmentation, segmentation_note) = segmentation(&model, &model_path, options)?;
    notes.push(segmentation_note);
    let joints = Joints::new(
        rotate(posed.joints),
        frames,
        Some(model.skeleton().names().to_vec()),
    )?;
    let motion = Motion::new(rotate(posed.vertices), frames, model.faces().to_vec(), fps)?
        .with_joints(joints)?
        .with_segmentation(segmentation)?;
    Ok(LoadedMotion {
        motion,
        up,
        source_fps,
        notes,
        warnings,
    })
}
