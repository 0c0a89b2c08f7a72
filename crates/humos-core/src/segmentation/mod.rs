//! The ten body parts of METRICS.md section 1 and the segmentation that maps
//! every face of a mesh to one of them.
//!
//! A segmentation is topology only (no positions): it can be built once for a
//! mesh topology (SMPL's, the default body's) and shared, behind an `Arc`, by
//! every motion on that mesh. Building it also finds each part's boundary
//! loops, which the volume computation closes (section 2).

mod names;

pub use names::part_for_joint_name;

use crate::mesh::Face;
use crate::volume::boundary_loops;

/// A body part, in the order of METRICS.md section 1. The order matters: a
/// boundary vertex takes its mass from the first part that holds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Part {
    /// Head and neck.
    Head = 0,
    /// Right upper arm.
    RightBicep = 1,
    /// Left upper arm.
    LeftBicep = 2,
    /// Right forearm and hand.
    RightForeArm = 3,
    /// Left forearm and hand.
    LeftForeArm = 4,
    /// Right shank and foot.
    RightLowerLeg = 5,
    /// Left shank and foot.
    LeftLowerLeg = 6,
    /// Right thigh.
    RightThigh = 7,
    /// Left thigh.
    LeftThigh = 8,
    /// Pelvis, abdomen, chest and collars.
    Torso = 9,
}

impl Part {
    /// All ten parts, in METRICS.md order.
    pub const ALL: [Part; 10] = [
        Part::Head,
        Part::RightBicep,
        Part::LeftBicep,
        Part::RightForeArm,
        Part::LeftForeArm,
        Part::RightLowerLeg,
        Part::LeftLowerLeg,
        Part::RightThigh,
        Part::LeftThigh,
        Part::Torso,
    ];

    /// The part's name as the HUMOS authors' files spell it (`rightBicep`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Part::Head => "head",
            Part::RightBicep => "rightBicep",
            Part::LeftBicep => "leftBicep",
            Part::RightForeArm => "rightForeArm",
            Part::LeftForeArm => "leftForeArm",
            Part::RightLowerLeg => "rightLowerLeg",
            Part::LeftLowerLeg => "leftLowerLeg",
            Part::RightThigh => "rightThigh",
            Part::LeftThigh => "leftThigh",
            Part::Torso => "torso",
        }
    }

    /// The part with this name (as [`Part::name`] spells it, any case).
    pub fn from_name(name: &str) -> Option<Part> {
        Part::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(name))
    }

    /// The part with label `label` (0..=9, METRICS.md order).
    pub fn from_label(label: u8) -> Option<Part> {
        Part::ALL.get(usize::from(label)).copied()
    }

    /// Position in METRICS.md order (0..=9).
    pub fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Part {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a segmentation cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SegmentationError {
    /// Label count matches neither faces nor vertices.
    #[error(
        "parts: {labels} labels, expected one per face ({faces}) or one per vertex ({vertices})"
    )]
    LabelCount {
        /// Labels given.
        labels: usize,
        /// Faces of the mesh.
        faces: usize,
        /// Vertices of the mesh.
        vertices: usize,
    },
    /// A label outside 0..=9.
    #[error("parts: label {label} at index {index} is not a part (0..=9 in METRICS.md order)")]
    BadLabel {
        /// Index of the label.
        index: usize,
        /// The label.
        label: i64,
    },
    /// A part vertex list names a vertex that does not exist.
    #[error(
        "segmentation: part {part} lists vertex {vertex}, but the mesh has {vertex_count} vertices"
    )]
    VertexOutOfRange {
        /// The part.
        part: Part,
        /// The vertex id.
        vertex: i64,
        /// Mesh vertex count.
        vertex_count: usize,
    },
    /// A face uses a vertex that does not exist.
    #[error("faces: face {face} uses vertex {vertex}, but the mesh has {vertex_count} vertices")]
    FaceOutOfRange {
        /// Face index.
        face: usize,
        /// Vertex id.
        vertex: u32,
        /// Mesh vertex count.
        vertex_count: usize,
    },
    /// Skinning weights are not a V x J matrix.
    #[error("weights: {len} values are not {vertices} vertices x {joints} joints")]
    WeightsShape {
        /// Values given.
        len: usize,
        /// Mesh vertices.
        vertices: usize,
        /// Joints (names given).
        joints: usize,
    },
    /// Some joints that dominate faces have names that map to no part.
    #[error("joint names map to no body part: {}; give a mapping file", names.join(", "))]
    UnmappedJoints {
        /// The unmapped joint names (only those that dominate a face).
        names: Vec<String>,
    },
}

/// Where a segmentation came from (reported beside the results).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SegmentationSource {
    /// One part label per face.
    FaceLabels,
    /// One part label per vertex (faces take their vertices' majority).
    VertexLabels,
    /// Part vertex-id lists, such as the HUMOS authors' JSON file.
    VertexLists,
    /// Derived from skinning weights and joint names.
    SkinningWeights,
    /// No parts could be known (bones that map to no body part): every face
    /// is torso and the mass is that of the uniform solid the closed mesh
    /// encloses ([`crate::solid`]), not the METRICS.md 3 part weights.
    SolidBody,
}

/// One part's topology: its faces, its vertices and its boundary loops.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PartTopology {
    /// The part's faces.
    pub faces: Vec<Face>,
    /// The part's vertices. From face labels: each vertex of its faces once,
    /// ascending. From vertex lists: the list as given, repeats kept
    /// (METRICS.md 2 counts a repeated vertex twice).
    pub vertices: Vec<u32>,
    /// Boundary loops to close (METRICS.md 2), each an ordered vertex cycle.
    pub loops: Vec<Vec<u32>>,
}

/// A mapping of every face to a body part, with each part's topology.
#[derive(Debug, Clone, PartialEq)]
pub struct Segmentation {
    face_parts: Vec<Option<Part>>,
    parts: Vec<PartTopology>,
    vertex_part: Vec<Option<Part>>,
    source: SegmentationSource,
}

impl Segmentation {
    /// From one label per face (0..=9 in METRICS.md order).
    ///
    /// # Errors
    /// Wrong label count, a label outside 0..=9, or a face index out of range.
    pub fn from_face_labels(
        labels: &[u8],
        faces: &[Face],
        vertex_count: usize,
    ) -> Result<Self, SegmentationError> {
        if labels.len() != faces.len() {
            return Err(SegmentationError::LabelCount {
                labels: labels.len(),
                faces: faces.len(),
                vertices: vertex_count,
            });
        }
        let face_parts = labels
            .iter()
            .enumerate()
            .map(|(index, &label)| {
                Part::from_label(label)
                    .map(Some)
                    .ok_or(SegmentationError::BadLabel {
                        index,
                        label: i64::from(label),
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::from_face_parts(
            face_parts,
            faces,
            vertex_count,
            SegmentationSource::FaceLabels,
        )
    }

    /// From labels given as wide integers (as npz files store them), one per
    /// face or one per vertex; a count equal to both is read per face.
    ///
    /// # Errors
    /// As [`Segmentation::from_face_labels`].
    pub fn from_labels(
        labels: &[i64],
        faces: &[Face],
        vertex_count: usize,
    ) -> Result<Self, SegmentationError> {
        let narrow = labels
            .iter()
            .enumerate()
            .map(|(index, &label)| {
                u8::try_from(label)
                    .ok()
                    .filter(|&l| l < 10)
                    .ok_or(SegmentationError::BadLabel { index, label })
            })
            .collect::<Result<Vec<u8>, _>>()?;
        if narrow.len() == faces.len() {
            Self::from_face_labels(&narrow, faces, vertex_count)
        } else if narrow.len() == vertex_count {
            Self::from_vertex_labels(&narrow, faces)
        } else {
            Err(SegmentationError::LabelCount {
                labels: labels.len(),
                faces: faces.len(),
                vertices: vertex_count,
            })
        }
    }

    /// From one label per vertex: each face takes the label most of its
    /// vertices carry (three different labels: the first part in METRICS.md
    /// order among them).
    ///
    /// # Errors
    /// A label outside 0..=9 or a face index out of range.
    pub fn from_vertex_labels(labels: &[u8], faces: &[Face]) -> Result<Self, SegmentationError> {
        if let Some((index, &label)) = labels.iter().enumerate().find(|(_, l)| **l >= 10) {
            return Err(SegmentationError::BadLabel {
                index,
                label: i64::from(label),
            });
        }
        check_faces(faces, labels.len())?;
        let face_parts = faces
            .iter()
            .map(|f| {
                let [a, b, c] = f.map(|v| labels[v as usize]);
                let label = if a == b || a == c {
                    a
                } else if b == c {
                    b
                } else {
                    a.min(b).min(c)
                };
                Part::from_label(label)
            })
            .collect();
        Self::from_face_parts(
            face_parts,
            faces,
            labels.len(),
            SegmentationSource::VertexLabels,
        )
    }

    /// From part vertex-id lists (the HUMOS authors' JSON `{part: [ids]}`).
    ///
    /// A face belongs to the first part (METRICS.md order) whose list holds all
    /// three of its vertices; faces no list covers belong to no part (see
    /// [`Segmentation::unassigned_faces`]). The lists are kept as given:
    /// a repeated id counts twice in the part's mean and vertex count.
    ///
    /// # Errors
    /// A vertex id or face index out of range.
    pub fn from_part_vertices(
        lists: &[(Part, Vec<u32>)],
        faces: &[Face],
        vertex_count: usize,
    ) -> Result<Self, SegmentationError> {
        check_faces(faces, vertex_count)?;
        let mut member = vec![0u16; vertex_count]; // bit p set: vertex in part p
        let mut listed: Vec<Vec<u32>> = vec![Vec::new(); Part::ALL.len()];
        for (part, ids) in lists {
            for &v in ids {
                if v as usize >= vertex_count {
                    return Err(SegmentationError::VertexOutOfRange {
                        part: *part,
                        vertex: i64::from(v),
                        vertex_count,
                    });
                }
                member[v as usize] |= 1 << part.index();
            }
            listed[part.index()].extend_from_slice(ids);
        }
        let face_parts = faces
            .iter()
            .map(|f| {
                let common = member[f[0] as usize] & member[f[1] as usize] & member[f[2] as usize];
                (common != 0).then(|| Part::ALL[common.trailing_zeros() as usize])
            })
            .collect();
        let mut segmentation = Self::from_face_parts(
            face_parts,
            faces,
            vertex_count,
            SegmentationSource::VertexLists,
        )?;
        for (topology, ids) in segmentation.parts.iter_mut().zip(listed) {
            topology.vertices = ids;
        }
        segmentation.vertex_part = first_part_of_vertices(&segmentation.parts, vertex_count);
        Ok(segmentation)
    }

    /// Derived from skinning weights (METRICS.md 1, source 2): each face takes
    /// the joint with the largest summed weight over its three vertices (ties:
    /// the lower joint index), and joints map to parts by name
    /// ([`part_for_joint_name`]); `overrides` (joint name -> part) win over the
    /// built-in names.
    ///
    /// `weights` is row-major `(V, J)` with `J = joint_names.len()`.
    ///
    /// # Errors
    /// A weight matrix of the wrong size, faces out of range, or joints that
    /// dominate some face but map to no part (all of them are named).
    pub fn from_skinning_weights(
        weights: &[f32],
        joint_names: &[String],
        faces: &[Face],
        overrides: &[(String, Part)],
    ) -> Result<Self, SegmentationError> {
        let joints = joint_names.len();
        if joints == 0 || !weights.len().is_multiple_of(joints) {
            return Err(SegmentationError::WeightsShape {
                len: weights.len(),
                vertices: weights.len() / joints.max(1),
                joints,
            });
        }
        let vertex_count = weights.len() / joints;
        check_faces(faces, vertex_count)?;
        let joint_part: Vec<Option<Part>> = joint_names
            .iter()
            .map(|name| {
                overrides
                    .iter()
                    .find(|(n, _)| n == name)
                    .map(|(_, p)| *p)
                    .or_else(|| part_for_joint_name(name))
            })
            .collect();
        let mut unmapped = vec![false; joints];
        let mut summed = vec![0f64; joints];
        let face_parts = faces
            .iter()
            .map(|f| {
                summed.iter_mut().for_each(|s| *s = 0.0);
                for &v in f {
                    let row = &weights[v as usize * joints..(v as usize + 1) * joints];
                    for (s, &w) in summed.iter_mut().zip(row) {
                        *s += f64::from(w);
                    }
                }
                // Largest summed weight; `>` keeps the lower index on ties.
                let mut best = 0;
                for (j, &s) in summed.iter().enumerate().skip(1) {
                    if s > summed[best] {
                        best = j;
                    }
                }
                if joint_part[best].is_none() {
                    unmapped[best] = true;
                }
                joint_part[best]
            })
            .collect();
        let names: Vec<String> = joint_names
            .iter()
            .zip(&unmapped)
            .filter(|(_, u)| **u)
            .map(|(n, _)| n.clone())
            .collect();
        if !names.is_empty() {
            return Err(SegmentationError::UnmappedJoints { names });
        }
        Self::from_face_parts(
            face_parts,
            faces,
            vertex_count,
            SegmentationSource::SkinningWeights,
        )
    }

    /// The solid-body fallback ([`SegmentationSource::SolidBody`]): every
    /// face in one part (torso), for a mesh whose bones cannot be mapped to
    /// parts. [`crate::mass::MassModel::new`] then weighs the vertices by the
    /// uniform solid the closed mesh encloses ([`crate::solid`]).
    ///
    /// # Errors
    /// A face index out of range.
    pub fn single_solid(faces: &[Face], vertex_count: usize) -> Result<Self, SegmentationError> {
        Self::from_face_parts(
            vec![Some(Part::Torso); faces.len()],
            faces,
            vertex_count,
            SegmentationSource::SolidBody,
        )
    }

    fn from_face_parts(
        face_parts: Vec<Option<Part>>,
        faces: &[Face],
        vertex_count: usize,
        source: SegmentationSource,
    ) -> Result<Self, SegmentationError> {
        check_faces(faces, vertex_count)?;
        let mut parts = vec![PartTopology::default(); Part::ALL.len()];
        for (face, part) in faces.iter().zip(&face_parts) {
            if let Some(part) = part {
                parts[part.index()].faces.push(*face);
            }
        }
        for topology in &mut parts {
            let mut vertices: Vec<u32> = topology.faces.iter().flatten().copied().collect();
            vertices.sort_unstable();
            vertices.dedup();
            topology.vertices = vertices;
            topology.loops = boundary_loops(&topology.faces);
        }
        let vertex_part = first_part_of_vertices(&parts, vertex_count);
        Ok(Self {
            face_parts,
            parts,
            vertex_part,
            source,
        })
    }

    /// Replaces a part's boundary loops with loops given in a file: their
    /// order (and so, under protocol `humos`, the omitted cap triangle) is kept.
    pub fn with_boundary_loops(mut self, part: Part, loops: Vec<Vec<u32>>) -> Self {
        self.parts[part.index()].loops = loops;
        self
    }

    /// Number of faces of the mesh this segmentation belongs to.
    pub fn face_count(&self) -> usize {
        self.face_parts.len()
    }

    /// Number of vertices of the mesh.
    pub fn vertex_count(&self) -> usize {
        self.vertex_part.len()
    }

    /// The part of face `f` (`None`: covered by no part list).
    pub fn face_part(&self, f: usize) -> Option<Part> {
        self.face_parts[f]
    }

    /// One part's faces, vertices and boundary loops.
    pub fn part(&self, part: Part) -> &PartTopology {
        &self.parts[part.index()]
    }

    /// p(v) of METRICS.md 3: the first part (in order) that holds vertex `v`.
    pub fn vertex_part(&self, v: usize) -> Option<Part> {
        self.vertex_part[v]
    }

    /// Where the segmentation came from.
    pub fn source(&self) -> SegmentationSource {
        self.source
    }

    /// Parts with no faces (a legs-only mesh has no head); their mass is zero.
    /// A [`SegmentationSource::SolidBody`] has no parts to miss: none.
    pub fn empty_parts(&self) -> Vec<Part> {
        if self.source == SegmentationSource::SolidBody {
            return Vec::new();
        }
        Part::ALL
            .into_iter()
            .filter(|p| self.parts[p.index()].faces.is_empty())
            .collect()
    }

    /// Number of faces that belong to no part (vertex-list sources only).
    pub fn unassigned_faces(&self) -> usize {
        self.face_parts.iter().filter(|p| p.is_none()).count()
    }
}

fn check_faces(faces: &[Face], vertex_count: usize) -> Result<(), SegmentationError> {
    for (face, f) in faces.iter().enumerate() {
        if let Some(&vertex) = f.iter().find(|&&v| v as usize >= vertex_count) {
            return Err(SegmentationError::FaceOutOfRange {
                face,
                vertex,
                vertex_count,
            });
        }
    }
    Ok(())
}

/// p(v): for each vertex the first part, in METRICS.md order, that holds it.
fn first_part_of_vertices(parts: &[PartTopology], vertex_count: usize) -> Vec<Option<Part>> {
    let mut first = vec![None; vertex_count];
    // Later parts first, so that earlier parts overwrite them.
    for (topology, part) in parts.iter().zip(Part::ALL).rev() {
        for &v in &topology.vertices {
            first[v as usize] = Some(part);
        }
    }
    first
}
