//! [`Motion`]: the one thing every loader produces and every metric reads.
//!
//! A motion is T frames of V vertex positions of one triangle mesh (z up,
//! metres), its faces, the frame rate, optional joints, and a body-part
//! segmentation. Positions are stored as `f32`, frame-major and
//! vertex-interleaved — exactly numpy's C-ordered `(T, V, 3)` float32 layout —
//! and every computation on them runs in `f64`.

use std::sync::Arc;

use ndarray::ArrayView3;

use crate::mesh::Face;
use crate::segmentation::Segmentation;

/// What is wrong with the arrays handed to [`Motion::new`] and friends.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MotionError {
    /// The motion has no frames or no vertices.
    #[error("vertices: the motion is empty ({frames} frames x {vertices} vertices)")]
    Empty {
        /// Number of frames.
        frames: usize,
        /// Number of vertices per frame.
        vertices: usize,
    },
    /// The flat position buffer is not frames x vertices x 3 long.
    #[error("vertices: {len} values do not split into {frames} frames of (V, 3) positions")]
    VertexBufferLength {
        /// Length of the buffer.
        len: usize,
        /// Number of frames claimed.
        frames: usize,
    },
    /// An array has the wrong shape.
    #[error("{field}: shape {got:?}, expected {expected}")]
    Shape {
        /// The array's name (`vertices`, `faces`, `joints`, ...).
        field: &'static str,
        /// Its shape.
        got: Vec<usize>,
        /// What it should be, in words.
        expected: String,
    },
    /// A position is NaN or infinite.
    #[error("{field}: non-finite value (NaN or inf) at frame {frame}, index {index}")]
    NonFinite {
        /// `vertices` or `joints`.
        field: &'static str,
        /// Frame of the first bad value.
        frame: usize,
        /// Vertex or joint index of the first bad value.
        index: usize,
    },
    /// The mesh has no faces.
    #[error("faces: the mesh has no faces")]
    NoFaces,
    /// A face names a vertex that does not exist.
    #[error("faces: face {face} uses vertex {vertex}, but the mesh has {vertex_count} vertices")]
    FaceOutOfRange {
        /// Face index.
        face: usize,
        /// The vertex index it uses.
        vertex: i64,
        /// Number of vertices.
        vertex_count: usize,
    },
    /// The frame rate is not a positive finite number.
    #[error("fps: {fps} is not a positive, finite frame rate")]
    InvalidFps {
        /// The value given.
        fps: f64,
    },
    /// The joints do not have one position per frame.
    #[error("joints: {joint_frames} frames of joints for {frames} frames of vertices")]
    JointFrames {
        /// Frames of joint positions.
        joint_frames: usize,
        /// Frames of vertex positions.
        frames: usize,
    },
    /// The joint names do not match the joints.
    #[error("joint_names: {names} names for {joints} joints")]
    JointNames {
        /// Number of names.
        names: usize,
        /// Number of joints.
        joints: usize,
    },
    /// A foot-point index is out of range.
    #[error("foot points: joint {index} does not exist ({joints} joints)")]
    FootPointOutOfRange {
        /// The index.
        index: usize,
        /// Number of joints.
        joints: usize,
    },
    /// The segmentation was built for a different mesh.
    #[error(
        "segmentation: built for {segmentation_faces} faces and {segmentation_vertices} vertices, \
         the mesh has {mesh_faces} and {mesh_vertices}"
    )]
    SegmentationMismatch {
        /// Faces the segmentation covers.
        segmentation_faces: usize,
        /// Vertices the segmentation covers.
        segmentation_vertices: usize,
        /// Faces of the mesh.
        mesh_faces: usize,
        /// Vertices of the mesh.
        mesh_vertices: usize,
    },
}

/// Joint positions over time (z up, metres) with optional names.
#[derive(Debug, Clone, PartialEq)]
pub struct Joints {
    positions: Vec<f32>,
    frames: usize,
    names: Option<Vec<String>>,
}

impl Joints {
    /// Joints from a flat `(T, J, 3)` buffer.
    ///
    /// # Errors
    /// A buffer that does not split into `frames` frames, non-finite values,
    /// or a name list of the wrong length.
    pub fn new(
        positions: Vec<f32>,
        frames: usize,
        names: Option<Vec<String>>,
    ) -> Result<Self, MotionError> {
        if frames == 0 || !positions.len().is_multiple_of(frames * 3) {
            return Err(MotionError::Shape {
                field: "joints",
                got: vec![positions.len()],
                expected: format!("{frames} frames x J joints x 3"),
            });
        }
        let count = positions.len() / (frames * 3);
        check_finite("joints", &positions, count)?;
        if let Some(names) = &names
            && names.len() != count
        {
            return Err(MotionError::JointNames {
                names: names.len(),
                joints: count,
            });
        }
        Ok(Self {
            positions,
            frames,
            names,
        })
    }

    /// Number of joints J.
    pub fn count(&self) -> usize {
        self.positions.len() / (self.frames * 3)
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Joint names, when the source has them.
    pub fn names(&self) -> Option<&[String]> {
        self.names.as_deref()
    }

    /// Flat `(T, J, 3)` positions in metres.
    pub fn positions(&self) -> &[f32] {
        &self.positions
    }

    /// Position of joint `j` at frame `t` (metres, z up).
    pub fn position(&self, t: usize, j: usize) -> glam::DVec3 {
        crate::mesh::vertex(self.frame(t), j as u32)
    }

    /// The `(J, 3)` positions of frame `t`, flat.
    pub fn frame(&self, t: usize) -> &[f32] {
        let stride = self.count() * 3;
        &self.positions[t * stride..(t + 1) * stride]
    }
}

/// The four joints whose sliding is the skate metric (METRICS.md 7):
/// left ankle, left toe base, right ankle, right toe base — in that order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FootPoints(pub [usize; 4]);

/// Joint-name conventions tried, in order, to find the foot points:
/// (left ankle, left toe base, right ankle, right toe base).
const FOOT_NAME_CONVENTIONS: &[[&str; 4]] = &[
    // SMPL / SMPL-H / SMPL-X: joints 7, 10, 8, 11.
    ["left_ankle", "left_foot", "right_ankle", "right_foot"],
    // CMU BVH conversions and MotionBuilder rigs; Mixamo after its prefix.
    ["LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"],
    // MakeHuman default rig.
    ["foot.L", "toe1-1.L", "foot.R", "toe1-1.R"],
    // The Khronos glTF sample rig (RiggedFigure, CesiumMan): ankle, toe.
    [
        "leg_joint_L_3",
        "leg_joint_L_5",
        "leg_joint_R_3",
        "leg_joint_R_5",
    ],
    [
        "Skeleton_leg_joint_L_3",
        "Skeleton_leg_joint_L_5",
        "Skeleton_leg_joint_R_3",
        "Skeleton_leg_joint_R_5",
    ],
];

/// Indices of the SMPL foot joints, used when 22 or more joints have no names.
pub const SMPL_FOOT_INDICES: [usize; 4] = [7, 10, 8, 11];

impl FootPoints {
    /// Finds the foot points among `joints`: by name (SMPL, CMU/Mixamo or
    /// MakeHuman conventions, case-insensitive, ignoring a `prefix:`), or, for
    /// 22 or more unnamed joints, SMPL's indices 7, 10, 8, 11. `None` if neither
    /// applies.
    ///
    /// ```
    /// use humos_core::FootPoints;
    /// let names = ["pelvis", "left_ankle", "left_foot", "right_ankle", "right_foot"];
    /// let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    /// assert_eq!(FootPoints::find(Some(&names), 5), Some(FootPoints([1, 2, 3, 4])));
    /// assert_eq!(FootPoints::find(None, 24), Some(FootPoints([7, 10, 8, 11])));
    /// ```
    pub fn find(names: Option<&[String]>, joint_count: usize) -> Option<Self> {
        match names {
            Some(names) => {
                let bare: Vec<String> = names
                    .iter()
                    .map(|n| n.rsplit(':').next().unwrap_or(n).to_lowercase())
                    .collect();
                FOOT_NAME_CONVENTIONS.iter().find_map(|convention| {
                    let mut found = [0usize; 4];
                    for (slot, wanted) in found.iter_mut().zip(convention) {
                        *slot = bare.iter().position(|n| *n == wanted.to_lowercase())?;
                    }
                    Some(Self(found))
                })
            }
            None if joint_count >= 22 => Some(Self(SMPL_FOOT_INDICES)),
            None => None,
        }
    }
}

/// Per-frame vertex positions of one mesh, with everything the metrics need.
#[derive(Debug, Clone)]
pub struct Motion {
    /// `(T, V, 3)` positions followed by one padding float, so that every
    /// vertex of every frame can be read as a four-float SIMD row.
    padded_positions: Vec<f32>,
    frames: usize,
    vertex_count: usize,
    faces: Vec<Face>,
    fps: f64,
    joints: Option<Joints>,
    foot_points: Option<FootPoints>,
    segmentation: Option<Arc<Segmentation>>,
}

impl Motion {
    /// A motion from a flat `(T, V, 3)` position buffer (metres, z up), its
    /// faces and its frame rate.
    ///
    /// # Errors
    /// Empty input, a buffer that does not split into `frames` frames,
    /// NaN/inf positions, no faces, a face index out of range, or an fps that
    /// is not positive and finite.
    pub fn new(
        positions: Vec<f32>,
        frames: usize,
        faces: Vec<Face>,
        fps: f64,
    ) -> Result<Self, MotionError> {
        if frames == 0 || positions.is_empty() {
            return Err(MotionError::Empty {
                frames,
                vertices: positions.len() / (frames.max(1) * 3),
            });
        }
        if !positions.len().is_multiple_of(frames * 3) {
            return Err(MotionError::VertexBufferLength {
                len: positions.len(),
                frames,
            });
        }
        let vertex_count = positions.len() / (frames * 3);
        if !(fps.is_finite() && fps > 0.0) {
            return Err(MotionError::InvalidFps { fps });
        }
        if faces.is_empty() {
            return Err(MotionError::NoFaces);
        }
        if let Some((face, vertex)) = faces.iter().enumerate().find_map(|(i, f)| {
            f.iter()
                .find(|&&v| v as usize >= vertex_count)
                .map(|&v| (i, v))
        }) {
            return Err(MotionError::FaceOutOfRange {
                face,
                vertex: i64::from(vertex),
                vertex_count,
            });
        }
        check_finite("vertices", &positions, vertex_count)?;
        Ok(Self {
            padded_positions: padded(positions),
            frames,
            vertex_count,
            faces,
            fps,
            joints: None,
            foot_points: None,
            segmentation: None,
        })
    }

    /// A motion from an `(T, V, 3)` array view (any memory order), copied.
    ///
    /// # Errors
    /// As [`Motion::new`].
    pub fn from_array(
        vertices: ArrayView3<'_, f32>,
        faces: Vec<Face>,
        fps: f64,
    ) -> Result<Self, MotionError> {
        let (frames, _, dims) = vertices.dim();
        if dims != 3 {
            return Err(MotionError::Shape {
                field: "vertices",
                got: vertices.shape().to_vec(),
                expected: "(frames, vertices, 3)".into(),
            });
        }
        Self::new(vertices.iter().copied().collect(), frames, faces, fps)
    }

    /// Attaches joints (one position per frame) and looks up the foot points
    /// by name or index ([`FootPoints::find`]) unless they are already set.
    ///
    /// # Errors
    /// Joints with a different number of frames.
    pub fn with_joints(mut self, joints: Joints) -> Result<Self, MotionError> {
        if joints.frames() != self.frames {
            return Err(MotionError::JointFrames {
                joint_frames: joints.frames(),
                frames: self.frames,
            });
        }
        if self.foot_points.is_none() {
            self.foot_points = FootPoints::find(joints.names(), joints.count());
        }
        self.joints = Some(joints);
        Ok(self)
    }

    /// Sets the skate foot points explicitly (indices into the joints).
    ///
    /// # Errors
    /// No joints attached, or an index past the last joint.
    pub fn with_foot_points(mut self, feet: FootPoints) -> Result<Self, MotionError> {
        let joints = self.joints.as_ref().map_or(0, Joints::count);
        if let Some(&index) = feet.0.iter().find(|&&j| j >= joints) {
            return Err(MotionError::FootPointOutOfRange { index, joints });
        }
        self.foot_points = Some(feet);
        Ok(self)
    }

    /// Attaches the body-part segmentation of this mesh.
    ///
    /// # Errors
    /// A segmentation built for a different number of faces or vertices.
    pub fn with_segmentation(
        mut self,
        segmentation: impl Into<Arc<Segmentation>>,
    ) -> Result<Self, MotionError> {
        let segmentation = segmentation.into();
        if segmentation.face_count() != self.faces.len()
            || segmentation.vertex_count() != self.vertex_count
        {
            return Err(MotionError::SegmentationMismatch {
                segmentation_faces: segmentation.face_count(),
                segmentation_vertices: segmentation.vertex_count(),
                mesh_faces: self.faces.len(),
                mesh_vertices: self.vertex_count,
            });
        }
        self.segmentation = Some(segmentation);
        Ok(self)
    }

    /// Number of frames T.
    pub fn frame_count(&self) -> usize {
        self.frames
    }

    /// Number of mesh vertices V.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// Frame rate (frames per second).
    pub fn fps(&self) -> f64 {
        self.fps
    }

    /// Duration from the first to the last frame, in seconds.
    pub fn duration_secs(&self) -> f64 {
        (self.frames - 1) as f64 / self.fps
    }

    /// The mesh faces.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }

    /// All positions, flat `(T, V, 3)`, metres.
    pub fn positions(&self) -> &[f32] {
        &self.padded_positions[..self.padded_positions.len() - 1]
    }

    /// The `(V, 3)` positions of frame `t`, flat.
    pub fn frame(&self, t: usize) -> &[f32] {
        let stride = self.vertex_count * 3;
        &self.padded_positions[t * stride..(t + 1) * stride]
    }

    /// The `(V, 3)` positions of frame `t` and one float after them (the next
    /// frame's first, or padding): every vertex can be read as four floats.
    pub fn padded_frame(&self, t: usize) -> &[f32] {
        let stride = self.vertex_count * 3;
        &self.padded_positions[t * stride..(t + 1) * stride + 1]
    }

    /// The positions as a `(T, V, 3)` array view.
    pub fn vertices(&self) -> ArrayView3<'_, f32> {
        ArrayView3::from_shape((self.frames, self.vertex_count, 3), self.positions())
            .expect("invariant: the buffer holds frames x vertices x 3 values")
    }

    /// The joints, if any.
    pub fn joints(&self) -> Option<&Joints> {
        self.joints.as_ref()
    }

    /// The skate foot points, if the joints provide them.
    pub fn foot_points(&self) -> Option<FootPoints> {
        self.foot_points
    }

    /// The body-part segmentation, if any.
    pub fn segmentation(&self) -> Option<&Arc<Segmentation>> {
        self.segmentation.as_ref()
    }

    /// The same motion with other positions and frame rate (same mesh,
    /// segmentation and foot points); used by resampling and transforms.
    pub(crate) fn with_frames(
        &self,
        positions: Vec<f32>,
        frames: usize,
        joints: Option<Joints>,
        fps: f64,
    ) -> Self {
        Self {
            padded_positions: padded(positions),
            frames,
            vertex_count: self.vertex_count,
            faces: self.faces.clone(),
            fps,
            joints,
            foot_points: self.foot_points,
            segmentation: self.segmentation.clone(),
        }
    }

    /// Applies `f` to every vertex and joint position (metres), e.g. a rigid
    /// transform. Returns an error if `f` produces a non-finite value.
    ///
    /// # Errors
    /// Non-finite output positions.
    pub fn map_positions(&self, f: impl Fn([f32; 3]) -> [f32; 3]) -> Result<Self, MotionError> {
        self.map_frame_positions(|_, p| f(p))
    }

    /// Applies `f(frame, position)` to every vertex and joint position
    /// (metres), e.g. a translation that grows over time.
    ///
    /// # Errors
    /// Non-finite output positions.
    pub fn map_frame_positions(
        &self,
        f: impl Fn(usize, [f32; 3]) -> [f32; 3],
    ) -> Result<Self, MotionError> {
        let map = |flat: &[f32], per_frame: usize| -> Vec<f32> {
            flat.chunks_exact(3)
                .enumerate()
                .flat_map(|(i, p)| f(i / per_frame.max(1), [p[0], p[1], p[2]]))
                .collect()
        };
        let positions = map(self.positions(), self.vertex_count);
        check_finite("vertices", &positions, self.vertex_count)?;
        let joints = match &self.joints {
            Some(j) => Some(Joints::new(
                map(j.positions(), j.count()),
                j.frames(),
                j.names.clone(),
            )?),
            None => None,
        };
        Ok(self.with_frames(positions, self.frames, joints, self.fps))
    }
}

/// `positions` with one padding float appended.
fn padded(mut positions: Vec<f32>) -> Vec<f32> {
    positions.push(0.0);
    positions
}

/// The first non-finite value of a flat `(T, N, 3)` buffer, as an error.
fn check_finite(field: &'static str, flat: &[f32], per_frame: usize) -> Result<(), MotionError> {
    // A branch-free pass over blocks (it vectorises) before the search for
    // the first bad value, which only runs when there is one.
    let all_finite = flat
        .chunks(4096)
        .all(|block| block.iter().fold(true, |ok, x| ok & x.is_finite()));
    if all_finite {
        return Ok(());
    }
    match flat.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => {
            let point = i / 3;
            Err(MotionError::NonFinite {
                field,
                frame: point / per_frame.max(1),
                index: point % per_frame.max(1),
            })
        }
    }
}
