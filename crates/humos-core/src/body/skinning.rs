//! Linear blend skinning: `x_v = sum_j w_vj S_j x_v^rest`, with the skinning
//! matrix `S_j = world_from_joint_posed * joint_from_world_rest` of each
//! joint (the posed world transform times the inverse bind transform), and
//! each vertex's weights normalised to sum to 1.

use glam::{DAffine3, DVec3};

use crate::mesh::vertex;

/// Sparse skinning weights: for every vertex, its (joint, weight) influences.
#[derive(Debug, Clone, PartialEq)]
pub struct SkinWeights {
    /// Row starts: vertex v's influences are `starts[v]..starts[v + 1]`.
    starts: Vec<u32>,
    joints: Vec<u32>,
    weights: Vec<f32>,
    joint_count: usize,
}

impl SkinWeights {
    /// From a dense row-major `(V, J)` matrix, keeping non-zero entries.
    pub fn from_dense(dense: &[f32], joint_count: usize) -> Self {
        let mut starts = vec![0u32];
        let mut joints = Vec::new();
        let mut weights = Vec::new();
        for row in dense.chunks_exact(joint_count.max(1)) {
            for (j, &w) in row.iter().enumerate() {
                if w != 0.0 {
                    joints.push(j as u32);
                    weights.push(w);
                }
            }
            starts.push(joints.len() as u32);
        }
        Self {
            starts,
            joints,
            weights,
            joint_count,
        }
    }

    /// From per-vertex influence lists `(joint, weight)`; each vertex's
    /// weights are scaled to sum to 1 (a vertex with none stays at its rest
    /// position in [`skin_frame`]).
    pub fn from_influences(influences: &[Vec<(u32, f32)>], joint_count: usize) -> Self {
        let mut starts = vec![0u32];
        let mut joints = Vec::new();
        let mut weights = Vec::new();
        for list in influences {
            let total: f32 = list.iter().map(|(_, w)| w).sum();
            for &(j, w) in list {
                if w != 0.0 && total > 0.0 {
                    joints.push(j);
                    weights.push(w / total);
                }
            }
            starts.push(joints.len() as u32);
        }
        Self {
            starts,
            joints,
            weights,
            joint_count,
        }
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.starts.len() - 1
    }

    /// Number of joints the indices refer to.
    pub fn joint_count(&self) -> usize {
        self.joint_count
    }

    /// The influences of vertex `v`.
    pub fn influences(&self, v: usize) -> impl Iterator<Item = (usize, f32)> + '_ {
        let range = self.starts[v] as usize..self.starts[v + 1] as usize;
        self.joints[range.clone()]
            .iter()
            .zip(&self.weights[range])
            .map(|(&j, &w)| (j as usize, w))
    }

    /// The dense row-major `(V, J)` matrix (for segmentation by weights).
    pub fn to_dense(&self) -> Vec<f32> {
        let mut dense = vec![0.0; self.vertex_count() * self.joint_count];
        for v in 0..self.vertex_count() {
            for (j, w) in self.influences(v) {
                dense[v * self.joint_count + j] += w;
            }
        }
        dense
    }
}

/// Skins one frame: appends to `out` the `(V, 3)` positions of `rest`
/// (flat, f32) under the per-joint skinning matrices `skinning` (posed world
/// from rest world). A vertex without influences keeps its rest position.
///
/// ```
/// use glam::{DAffine3, DVec3};
/// use humos_core::body::{SkinWeights, skin_frame};
/// // One vertex, half on a fixed joint, half on one moved 2 m up: it moves 1 m.
/// let weights = SkinWeights::from_dense(&[0.5, 0.5], 2);
/// let moves = [DAffine3::IDENTITY, DAffine3::from_translation(DVec3::new(0.0, 0.0, 2.0))];
/// let mut out = Vec::new();
/// skin_frame(&[0.0, 0.0, 0.0], &weights, &moves, &mut out);
/// assert_eq!(out, vec![0.0, 0.0, 1.0]);
/// ```
///
/// # Panics
/// If `rest` and `weights` disagree on the vertex count, or a joint index is
/// past `skinning`.
pub fn skin_frame(rest: &[f32], weights: &SkinWeights, skinning: &[DAffine3], out: &mut Vec<f32>) {
    assert_eq!(
        rest.len(),
        weights.vertex_count() * 3,
        "one weight row per vertex"
    );
    out.reserve(rest.len());
    for v in 0..weights.vertex_count() {
        let x = vertex(rest, v as u32);
        let mut blended = DVec3::ZERO;
        let mut total = 0.0;
        for (j, w) in weights.influences(v) {
            blended += f64::from(w) * skinning[j].transform_point3(x);
            total += f64::from(w);
        }
        let p = if total > 0.0 { blended / total } else { x };
        out.extend([p.x as f32, p.y as f32, p.z as f32]);
    }
}
