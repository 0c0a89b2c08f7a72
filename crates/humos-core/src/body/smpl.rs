//! The SMPL family of body models (SMPL, SMPL-H, SMPL-X) and their forward
//! pass, as the `smplx` Python package computes it (FORMATS.md, "Body model
//! files"):
//!
//! 1. shape blend: `v_shaped = v_template + shapedirs . betas`;
//! 2. joint regression from the *shaped* vertices: `J = J_regressor v_shaped`;
//! 3. pose blend: `v_posed = v_shaped + posedirs . f`, with `f` the entries of
//!    `R_j - I` (row-major) of every non-root joint, `R_j` the Rodrigues
//!    rotation of joint j's axis-angle;
//! 4. forward kinematics along the kintree: `G_j = G_parent [R_j | J_j - J_parent]`;
//! 5. linear blend skinning with `A_j = G_j translate(-J_j)`:
//!    `x_v = sum_j w_vj A_j v_posed + trans`.
//!
//! Frames and units: the model's own frame (y up for the SMPL templates; the
//! root orientation of AMASS poses carries it into AMASS's z-up world),
//! metres, axis-angle in radians. Everything is computed in f64; positions
//! come out as f32.

use glam::{DMat3, DQuat, DVec3};
use rayon::prelude::*;

use super::{Skeleton, SkeletonError, SkinWeights};
use crate::mesh::Face;

/// The 22 body joints every SMPL-family model starts with.
const BODY_JOINTS: [&str; 22] = [
    "pelvis",
    "left_hip",
    "right_hip",
    "spine1",
    "left_knee",
    "right_knee",
    "spine2",
    "left_ankle",
    "right_ankle",
    "spine3",
    "left_foot",
    "right_foot",
    "neck",
    "left_collar",
    "right_collar",
    "head",
    "left_shoulder",
    "right_shoulder",
    "left_elbow",
    "right_elbow",
    "left_wrist",
    "right_wrist",
];

/// The 15 finger joints of one hand, in SMPL-H / SMPL-X order.
const FINGERS: [&str; 15] = [
    "index1", "index2", "index3", "middle1", "middle2", "middle3", "pinky1", "pinky2", "pinky3",
    "ring1", "ring2", "ring3", "thumb1", "thumb2", "thumb3",
];

/// SMPL-X keeps its first 300 shape directions for identity; the next 100
/// are facial expression (the `smplx` package's `SHAPE_SPACE_DIM`).
pub const SMPLX_SHAPE_SPACE_DIM: usize = 300;

/// Which member of the SMPL family a model is, known from its joint count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SmplFamily {
    /// SMPL: 24 joints (22 body joints and two hand stubs), poses 72 wide.
    Smpl,
    /// SMPL-H: 52 joints (22 body, 15 per hand), poses 156 wide (AMASS).
    SmplH,
    /// SMPL-X: 55 joints (22 body, jaw, two eyes, 15 per hand), poses 165 wide.
    SmplX,
}

impl SmplFamily {
    /// Every family, in the order the pose widths grow.
    pub const ALL: [SmplFamily; 3] = [SmplFamily::Smpl, SmplFamily::SmplH, SmplFamily::SmplX];

    /// Number of joints J.
    pub fn joint_count(self) -> usize {
        match self {
            Self::Smpl => 24,
            Self::SmplH => 52,
            Self::SmplX => 55,
        }
    }

    /// Axis-angle values per frame, 3 J (72, 156, 165).
    pub fn pose_width(self) -> usize {
        3 * self.joint_count()
    }

    /// The family with `joints` joints.
    pub fn from_joint_count(joints: usize) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.joint_count() == joints)
    }

    /// The family whose poses are `width` values a frame.
    ///
    /// ```
    /// use humos_core::body::SmplFamily;
    /// assert_eq!(SmplFamily::from_pose_width(156), Some(SmplFamily::SmplH));
    /// assert_eq!(SmplFamily::from_pose_width(100), None);
    /// ```
    pub fn from_pose_width(width: usize) -> Option<Self> {
        Self::ALL.into_iter().find(|f| f.pose_width() == width)
    }

    /// Display name: `SMPL`, `SMPL-H`, `SMPL-X`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Smpl => "SMPL",
            Self::SmplH => "SMPL-H",
            Self::SmplX => "SMPL-X",
        }
    }

    /// The folder of a `smplx`-package model directory (`smpl`, `smplh`, `smplx`).
    pub fn folder(self) -> &'static str {
        match self {
            Self::Smpl => "smpl",
            Self::SmplH => "smplh",
            Self::SmplX => "smplx",
        }
    }

    /// The file-name stem before `_GENDER` (`SMPL`, `SMPLH`, `SMPLX`).
    pub fn file_stem(self) -> &'static str {
        match self {
            Self::Smpl => "SMPL",
            Self::SmplH => "SMPLH",
            Self::SmplX => "SMPLX",
        }
    }

    /// The joint names in the model's joint order (METRICS.md 1 maps them to
    /// parts). SMPL-H/X joints 7, 10, 8, 11 are the skate foot points.
    ///
    /// ```
    /// use humos_core::body::SmplFamily;
    /// let names = SmplFamily::SmplH.joint_names();
    /// assert_eq!(names.len(), 52);
    /// assert_eq!((names[7].as_str(), names[10].as_str()), ("left_ankle", "left_foot"));
    /// assert_eq!(names[22], "left_index1");
    /// assert_eq!(SmplFamily::SmplX.joint_names()[22], "jaw");
    /// ```
    pub fn joint_names(self) -> Vec<String> {
        let mut names: Vec<String> = BODY_JOINTS.iter().map(|s| s.to_string()).collect();
        let hands = |names: &mut Vec<String>| {
            for side in ["left", "right"] {
                names.extend(FINGERS.iter().map(|f| format!("{side}_{f}")));
            }
        };
        match self {
            Self::Smpl => names.extend(["left_hand".to_string(), "right_hand".to_string()]),
            Self::SmplH => hands(&mut names),
            Self::SmplX => {
                names.extend(["jaw", "left_eye_smplhf", "right_eye_smplhf"].map(String::from));
                hands(&mut names);
            }
        }
        names
    }
}

impl std::fmt::Display for SmplFamily {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a body model cannot be built, or a forward pass cannot run. Each
/// message names the field and the shape expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SmplError {
    /// An array has the wrong number of values for its expected shape.
    #[error("{field}: {len} values, expected shape {expected}")]
    Shape {
        /// The field (`v_template`, `shapedirs`, `posedirs`, `weights`, `poses`, ...).
        field: &'static str,
        /// Values given.
        len: usize,
        /// The shape expected, in words (e.g. `(V, 3, S) with V = 6890`).
        expected: String,
    },
    /// The joint count matches no family member.
    #[error(
        "the model has {joints} joints (kintree_table / J_regressor); SMPL has 24, SMPL-H 52, SMPL-X 55"
    )]
    JointCount {
        /// Joints found.
        joints: usize,
    },
    /// NaN or infinite values.
    #[error("{field}: value {index} is not finite")]
    NonFinite {
        /// The field.
        field: &'static str,
        /// Flat index of the first bad value.
        index: usize,
    },
    /// A joint-regressor entry refers to a vertex past the template.
    #[error(
        "J_regressor: joint {joint} uses vertex {vertex}, but the template has {vertices} vertices"
    )]
    RegressorVertex {
        /// The joint (row).
        joint: usize,
        /// The vertex (column).
        vertex: usize,
        /// Template vertices V.
        vertices: usize,
    },
    /// A vertex's skinning weights are negative or do not sum to 1.
    #[error("weights: vertex {vertex}'s weights sum to {sum} (expected 1, non-negative)")]
    WeightRow {
        /// The vertex.
        vertex: usize,
        /// The row sum.
        sum: f64,
    },
    /// A face uses a vertex past the template.
    #[error("f: face {face} uses vertex {vertex}, but the template has {vertices} vertices")]
    FaceVertex {
        /// The face.
        face: usize,
        /// The vertex index.
        vertex: u32,
        /// Template vertices V.
        vertices: usize,
    },
    /// The kintree does not form a tree with parents first.
    #[error("kintree_table: {0}")]
    Kintree(#[from] SkeletonError),
}

/// A sparse joint regressor: row j holds the (vertex, weight) pairs whose
/// weighted sum of shaped vertex positions is joint j's rest location.
#[derive(Debug, Clone, PartialEq)]
pub struct JointRegressor {
    /// Row starts (CSR): joint j's entries are `starts[j]..starts[j + 1]`.
    starts: Vec<usize>,
    vertices: Vec<usize>,
    weights: Vec<f64>,
}

impl JointRegressor {
    /// From a dense row-major `(J, V)` matrix, keeping the non-zero entries.
    pub fn from_dense(dense: &[f64], vertex_count: usize) -> Self {
        let mut starts = vec![0];
        let mut vertices = Vec::new();
        let mut weights = Vec::new();
        for row in dense.chunks(vertex_count.max(1)) {
            for (v, &w) in row.iter().enumerate() {
                if w != 0.0 {
                    vertices.push(v);
                    weights.push(w);
                }
            }
            starts.push(vertices.len());
        }
        Self {
            starts,
            vertices,
            weights,
        }
    }

    /// From `(joint, vertex, weight)` triplets in any order (e.g. a scipy CSC
    /// or COO matrix); entries of one row keep their given order, duplicate
    /// entries add.
    pub fn from_triplets(joints: usize, triplets: &[(usize, usize, f64)]) -> Self {
        let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); joints];
        for &(j, v, w) in triplets {
            if let Some(row) = rows.get_mut(j) {
                row.push((v, w));
            } else {
                // Rows past `joints` are kept so the constructor can report them.
                rows.resize(j + 1, Vec::new());
                rows[j].push((v, w));
            }
        }
        let mut starts = vec![0];
        let mut vertices = Vec::new();
        let mut weights = Vec::new();
        for row in rows {
            for (v, w) in row {
                vertices.push(v);
                weights.push(w);
            }
            starts.push(vertices.len());
        }
        Self {
            starts,
            vertices,
            weights,
        }
    }

    /// Number of rows (joints).
    pub fn joint_count(&self) -> usize {
        self.starts.len() - 1
    }

    /// The entries `(vertex, weight)` of joint `j`.
    pub fn row(&self, j: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.starts[j]..self.starts[j + 1];
        self.vertices[range.clone()]
            .iter()
            .copied()
            .zip(self.weights[range].iter().copied())
    }

    /// Joint locations `(J, 3)` of the flat `(V, 3)` positions.
    fn regress(&self, positions: &[f64]) -> Vec<DVec3> {
        (0..self.joint_count())
            .map(|j| {
                self.row(j).fold(DVec3::ZERO, |acc, (v, w)| {
                    acc + w * DVec3::from_slice(&positions[3 * v..3 * v + 3])
                })
            })
            .collect()
    }
}

/// The arrays of a model file, already in the layouts the forward pass uses
/// (the loader converts from the file's). V vertices, J joints, S shape
/// directions, P = 9 (J - 1) pose features.
#[derive(Debug, Clone)]
pub struct SmplModelData {
    /// Template vertices, row-major `(V, 3)`, metres.
    pub v_template: Vec<f64>,
    /// Shape directions, row-major `(V, 3, S)`, metres per unit beta.
    pub shapedirs: Vec<f32>,
    /// S, the number of shape directions stored (SMPL-X files store 300
    /// identity directions then 100 expression directions; only the first
    /// 300 are shape).
    pub shape_dirs: usize,
    /// Pose directions, row-major `(P, V * 3)` (the `smplx` package's layout
    /// after its transpose), metres per unit of `R - I`.
    pub posedirs: Vec<f32>,
    /// The joint regressor, J rows over V vertices.
    pub j_regressor: JointRegressor,
    /// Skinning weights, row-major `(V, J)`.
    pub weights: Vec<f64>,
    /// Parent of each joint (`None` for the root), from the kintree's first row.
    pub parents: Vec<Option<usize>>,
    /// Triangles `(F, 3)`.
    pub faces: Vec<Face>,
}

/// A validated SMPL, SMPL-H or SMPL-X model, ready for [`SmplModel::forward`].
#[derive(Debug, Clone)]
pub struct SmplModel {
    family: SmplFamily,
    v_template: Vec<f64>,
    shapedirs: Vec<f32>,
    stored_shape_dirs: usize,
    shape_dirs: usize,
    posedirs: Vec<f32>,
    j_regressor: JointRegressor,
    weights: SkinWeights,
    dense_weights: Vec<f32>,
    skeleton: Skeleton,
    faces: Vec<Face>,
}

/// Result of a forward pass over T frames.
#[derive(Debug, Clone, PartialEq)]
pub struct SmplOutput {
    /// Posed vertices, row-major `(T, V, 3)`, metres, the model's frame plus `trans`.
    pub vertices: Vec<f32>,
    /// Posed joints, row-major `(T, J, 3)`, same frame.
    pub joints: Vec<f32>,
    /// Frames T.
    pub frames: usize,
    /// Betas per frame beyond the model's shape directions, which were
    /// ignored (a caller should warn); 0 when all were used.
    pub betas_ignored: usize,
}

/// Betas for a forward pass: one shape for all frames, or one per frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Betas<'a> {
    /// One body shape, `n` betas (any n: missing ones are 0, extra ignored).
    Shared(&'a [f64]),
    /// One shape per frame: row-major `(T, n)`, n values a frame.
    PerFrame {
        /// The values.
        values: &'a [f64],
        /// Betas per frame, n.
        per_frame: usize,
    },
}

/// Frames a worker poses together, so each row of `posedirs` is read once
/// per batch while it is in cache.
const FRAME_BATCH: usize = 8;
/// Coordinates per tile of the pose blend (8 frames x 1024 f64 = 64 KiB).
const TILE: usize = 1024;

impl SmplModel {
    /// Validates `data` and builds the model; the family follows from the
    /// joint count (24, 52, 55).
    ///
    /// # Errors
    /// Any array of the wrong size (the error names the field and the shape
    /// expected), non-finite values, a regressor or face index out of range,
    /// skinning-weight rows that do not sum to 1 (within 1e-3), or a kintree
    /// whose parents do not precede their children.
    pub fn new(data: SmplModelData) -> Result<Self, SmplError> {
        let SmplModelData {
            v_template,
            shapedirs,
            shape_dirs,
            posedirs,
            j_regressor,
            weights,
            parents,
            faces,
        } = data;
        if v_template.is_empty() || !v_template.len().is_multiple_of(3) {
            return Err(SmplError::Shape {
                field: "v_template",
                len: v_template.len(),
                expected: "(V, 3) with V > 0".into(),
            });
        }
        let v = v_template.len() / 3;
        let joints = parents.len();
        let family =
            SmplFamily::from_joint_count(joints).ok_or(SmplError::JointCount { joints })?;
        check_finite("v_template", v_template.iter().copied())?;
        if shapedirs.len() != v * 3 * shape_dirs {
            return Err(SmplError::Shape {
                field: "shapedirs",
                len: shapedirs.len(),
                expected: format!("(V, 3, S) = ({v}, 3, {shape_dirs})"),
            });
        }
        check_finite("shapedirs", shapedirs.iter().map(|&x| f64::from(x)))?;
        let features = 9 * (joints - 1);
        if posedirs.len() != features * v * 3 {
            return Err(SmplError::Shape {
                field: "posedirs",
                len: posedirs.len(),
                expected: format!(
                    "(V, 3, P) = ({v}, 3, {features}) or (P, V*3) = ({features}, {}), P = 9 (J - 1)",
                    v * 3
                ),
            });
        }
        check_finite("posedirs", posedirs.iter().map(|&x| f64::from(x)))?;
        if j_regressor.joint_count() != joints {
            return Err(SmplError::Shape {
                field: "J_regressor",
                len: j_regressor.joint_count(),
                expected: format!("(J, V) = ({joints}, {v}): one row per kintree joint"),
            });
        }
        check_finite("J_regressor", j_regressor.weights.iter().copied())?;
        for joint in 0..joints {
            if let Some((vertex, _)) = j_regressor.row(joint).find(|&(vertex, _)| vertex >= v) {
                return Err(SmplError::RegressorVertex {
                    joint,
                    vertex,
                    vertices: v,
                });
            }
        }
        if weights.len() != v * joints {
            return Err(SmplError::Shape {
                field: "weights",
                len: weights.len(),
                expected: format!("(V, J) = ({v}, {joints})"),
            });
        }
        check_finite("weights", weights.iter().copied())?;
        for (vertex, row) in weights.chunks_exact(joints).enumerate() {
            let sum: f64 = row.iter().sum();
            if (sum - 1.0).abs() > 1e-3 || row.iter().any(|&w| w < 0.0) {
                return Err(SmplError::WeightRow { vertex, sum });
            }
        }
        if let Some((face, vertex)) = faces
            .iter()
            .enumerate()
            .find_map(|(i, f)| f.iter().find(|&&x| x as usize >= v).map(|&x| (i, x)))
        {
            return Err(SmplError::FaceVertex {
                face,
                vertex,
                vertices: v,
            });
        }
        let skeleton = Skeleton::new(family.joint_names(), parents)?;
        let dense_weights: Vec<f32> = weights.iter().map(|&w| w as f32).collect();
        let skin = SkinWeights::from_dense(&dense_weights, joints);
        let usable = match family {
            SmplFamily::SmplX => shape_dirs.min(SMPLX_SHAPE_SPACE_DIM),
            _ => shape_dirs,
        };
        Ok(Self {
            family,
            v_template,
            shapedirs,
            stored_shape_dirs: shape_dirs,
            shape_dirs: usable,
            posedirs,
            j_regressor,
            weights: skin,
            dense_weights,
            skeleton,
            faces,
        })
    }

    /// SMPL, SMPL-H or SMPL-X.
    pub fn family(&self) -> SmplFamily {
        self.family
    }

    /// Template vertex count V.
    pub fn vertex_count(&self) -> usize {
        self.v_template.len() / 3
    }

    /// Joint count J.
    pub fn joint_count(&self) -> usize {
        self.skeleton.len()
    }

    /// Shape directions betas can use (SMPL-X: at most 300; the expression
    /// directions after them are not shape).
    pub fn shape_dirs(&self) -> usize {
        self.shape_dirs
    }

    /// The kinematic tree, with the family's joint names.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// Skinning weights (sparse).
    pub fn skin_weights(&self) -> &SkinWeights {
        &self.weights
    }

    /// Skinning weights, dense row-major `(V, J)` (for
    /// [`crate::Segmentation::from_skinning_weights`]).
    pub fn dense_weights(&self) -> &[f32] {
        &self.dense_weights
    }

    /// Triangles.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }

    /// Template vertices, row-major `(V, 3)`, metres.
    pub fn template(&self) -> &[f64] {
        &self.v_template
    }

    /// Poses the body for T frames: `betas` (one shape or one per frame; betas
    /// beyond [`SmplModel::shape_dirs`] are ignored and counted in
    /// [`SmplOutput::betas_ignored`], missing ones are 0), `poses` row-major
    /// `(T, 3 J)` axis-angle in radians in the model's joint order, `trans`
    /// row-major `(T, 3)` metres, added to every vertex and joint.
    ///
    /// Frames are posed in parallel (rayon); the result does not depend on the
    /// thread count (every sum runs in a fixed order).
    ///
    /// # Errors
    /// `poses` or `trans` not a whole number of frames of the right width,
    /// per-frame betas for a different frame count, or non-finite inputs.
    pub fn forward(
        &self,
        betas: Betas<'_>,
        poses: &[f64],
        trans: &[f64],
    ) -> Result<SmplOutput, SmplError> {
        let j_count = self.joint_count();
        let width = 3 * j_count;
        if poses.is_empty() || !poses.len().is_multiple_of(width) {
            return Err(SmplError::Shape {
                field: "poses",
                len: poses.len(),
                expected: format!("(T, {width}) axis-angle for the {} model", self.family),
            });
        }
        let frames = poses.len() / width;
        if trans.len() != frames * 3 {
            return Err(SmplError::Shape {
                field: "trans",
                len: trans.len(),
                expected: format!("(T, 3) = ({frames}, 3)"),
            });
        }
        check_finite("poses", poses.iter().copied())?;
        check_finite("trans", trans.iter().copied())?;
        let betas_ignored = match betas {
            Betas::Shared(b) => {
                check_finite("betas", b.iter().copied())?;
                b.len().saturating_sub(self.shape_dirs)
            }
            Betas::PerFrame { values, per_frame } => {
                if values.len() != frames * per_frame {
                    return Err(SmplError::Shape {
                        field: "betas",
                        len: values.len(),
                        expected: format!("(T, n) = ({frames}, {per_frame})"),
                    });
                }
                check_finite("betas", values.iter().copied())?;
                per_frame.saturating_sub(self.shape_dirs)
            }
        };
        let shared = match betas {
            Betas::Shared(b) => Some(self.rest_shape(b)),
            Betas::PerFrame { .. } => None,
        };
        let v3 = self.vertex_count() * 3;
        let mut vertices = vec![0f32; frames * v3];
        let mut joints = vec![0f32; frames * width];
        vertices
            .par_chunks_mut(FRAME_BATCH * v3)
            .zip(joints.par_chunks_mut(FRAME_BATCH * width))
            .enumerate()
            .for_each(|(batch, (v_out, j_out))| {
                let first = batch * FRAME_BATCH;
                let count = v_out.len() / v3;
                let owned: Vec<(Vec<f64>, Vec<DVec3>)> = match betas {
                    Betas::PerFrame { values, per_frame } if shared.is_none() => (first
                        ..first + count)
                        .map(|t| self.rest_shape(&values[t * per_frame..(t + 1) * per_frame]))
                        .collect(),
                    _ => Vec::new(),
                };
                let shape_of = |i: usize| match &shared {
                    Some(shape) => shape,
                    None => &owned[i],
                };
                let rotations: Vec<Vec<DMat3>> = (first..first + count)
                    .map(|t| {
                        poses[t * width..(t + 1) * width]
                            .chunks_exact(3)
                            .map(|a| rotation(DVec3::new(a[0], a[1], a[2])))
                            .collect()
                    })
                    .collect();
                let mut posed: Vec<Vec<f64>> = (0..count).map(|i| shape_of(i).0.clone()).collect();
                self.pose_blend(&rotations, &mut posed);
                for i in 0..count {
                    let t = first + i;
                    let tr = DVec3::from_slice(&trans[3 * t..3 * t + 3]);
                    self.skin(
                        &rotations[i],
                        &shape_of(i).1,
                        &posed[i],
                        tr,
                        &mut v_out[i * v3..(i + 1) * v3],
                        &mut j_out[i * width..(i + 1) * width],
                    );
                }
            });
        Ok(SmplOutput {
            vertices,
            joints,
            frames,
            betas_ignored,
        })
    }

    /// Shaped vertices `(V, 3)` and rest joints for `betas`.
    fn rest_shape(&self, betas: &[f64]) -> (Vec<f64>, Vec<DVec3>) {
        let used = &betas[..betas.len().min(self.shape_dirs)];
        let s = self.stored_shape_dirs;
        let shaped: Vec<f64> = self
            .v_template
            .iter()
            .enumerate()
            .map(|(k, &x)| {
                let dirs = &self.shapedirs[k * s..k * s + used.len()];
                x + used
                    .iter()
                    .zip(dirs)
                    .map(|(&b, &d)| b * f64::from(d))
                    .sum::<f64>()
            })
            .collect();
        let rest_joints = self.j_regressor.regress(&shaped);
        (shaped, rest_joints)
    }

    /// Adds `posedirs . (R - I)` to each frame's shaped vertices, tile by
    /// tile so a tile of `posedirs` serves every frame of the batch. Each
    /// coordinate sums its features in index order, so the result does not
    /// depend on the batch; exactly-zero features (unrotated joints) are
    /// skipped, which adds nothing either way.
    fn pose_blend(&self, rotations: &[Vec<DMat3>], posed: &mut [Vec<f64>]) {
        let v3 = self.vertex_count() * 3;
        let features: Vec<Vec<f64>> = rotations.iter().map(|r| pose_features(r)).collect();
        let p_count = features.first().map_or(0, Vec::len);
        for tile_start in (0..v3).step_by(TILE) {
            let tile_end = (tile_start + TILE).min(v3);
            for p in 0..p_count {
                let row = &self.posedirs[p * v3 + tile_start..p * v3 + tile_end];
                for (f, out) in features.iter().zip(posed.iter_mut()) {
                    let fp = f[p];
                    if fp == 0.0 {
                        continue;
                    }
                    for (o, &d) in out[tile_start..tile_end].iter_mut().zip(row) {
                        *o += fp * f64::from(d);
                    }
                }
            }
        }
    }

    /// Forward kinematics and skinning of one frame into `v_out` `(V, 3)`
    /// and `j_out` `(J, 3)`.
    fn skin(
        &self,
        rotations: &[DMat3],
        rest_joints: &[DVec3],
        posed: &[f64],
        trans: DVec3,
        v_out: &mut [f32],
        j_out: &mut [f32],
    ) {
        // World rotation Rw_j and the translation a_j of A_j = G_j translate(-J_j),
        // by the recursion a_j = a_parent + (Rw_parent - Rw_j) J_j (the same
        // matrix as G_j translate(-J_j), written so that an unrotated chain
        // gives a_j = 0 exactly: the zero pose returns the template bit for bit).
        let mut world: Vec<DMat3> = Vec::with_capacity(rotations.len());
        let mut offset: Vec<DVec3> = Vec::with_capacity(rotations.len());
        for (j, (&r, &jj)) in rotations.iter().zip(rest_joints).enumerate() {
            let (w, a) = match self.skeleton.parents()[j] {
                Some(p) => {
                    let w = world[p] * r;
                    (w, offset[p] + (world[p] * jj - w * jj))
                }
                None => (r, jj - r * jj),
            };
            world.push(w);
            offset.push(a);
        }
        for (j, out) in j_out.chunks_exact_mut(3).enumerate() {
            let g = offset[j] + world[j] * rest_joints[j] + trans;
            out.copy_from_slice(&[g.x as f32, g.y as f32, g.z as f32]);
        }
        for (v, out) in v_out.chunks_exact_mut(3).enumerate() {
            let x = DVec3::from_slice(&posed[3 * v..3 * v + 3]);
            let mut m = DMat3::ZERO;
            let mut t = DVec3::ZERO;
            for (j, w) in self.weights.influences(v) {
                let w = f64::from(w);
                m += world[j] * w;
                t += offset[j] * w;
            }
            let p = m * x + t + trans;
            out.copy_from_slice(&[p.x as f32, p.y as f32, p.z as f32]);
        }
    }
}

/// Rodrigues' rotation of an axis-angle vector (radians); exactly the
/// identity for a zero vector.
fn rotation(axis_angle: DVec3) -> DMat3 {
    DMat3::from_quat(DQuat::from_scaled_axis(axis_angle))
}

/// The pose-blend features of one frame: `R_j - I` row-major for every
/// non-root joint (the `smplx` package's `pose_feature`).
fn pose_features(rotations: &[DMat3]) -> Vec<f64> {
    let mut f = Vec::with_capacity(9 * rotations.len().saturating_sub(1));
    for r in rotations.iter().skip(1) {
        for row in 0..3 {
            for col in 0..3 {
                let identity = if row == col { 1.0 } else { 0.0 };
                f.push(r.col(col)[row] - identity);
            }
        }
    }
    f
}

fn check_finite(field: &'static str, values: impl Iterator<Item = f64>) -> Result<(), SmplError> {
    let mut values = values;
    match values.position(|x| !x.is_finite()) {
        Some(index) => Err(SmplError::NonFinite { field, index }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joint_names_match_the_family_sizes() {
        for family in SmplFamily::ALL {
            assert_eq!(family.joint_names().len(), family.joint_count());
        }
        let x = SmplFamily::SmplX.joint_names();
        assert_eq!(x[25], "left_index1");
        assert_eq!(x[54], "right_thumb3");
        assert_eq!(SmplFamily::Smpl.joint_names()[23], "right_hand");
    }

    #[test]
    fn a_zero_rotation_has_zero_features() {
        let f = pose_features(&[DMat3::IDENTITY, rotation(DVec3::ZERO)]);
        assert_eq!(f, vec![0.0; 9]);
        let r = rotation(DVec3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
        let x = r * DVec3::X;
        assert!((x - DVec3::Y).length() < 1e-15);
    }
}
