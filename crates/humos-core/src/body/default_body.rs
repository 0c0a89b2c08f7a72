//! The open default body (MakeHuman base mesh, CC0): its data, its shape
//! blend ([`super::makehuman`]) and its CMU-named rig.
//!
//! Frame: z up, metres, the MakeHuman mesh's y-up decimetres rotated by
//! (x, y, z) -> (x, -z, y) and scaled by 0.1 (the axes MPFB2 uses in
//! Blender). The body faces -y, its left side is +x, and the origin is near
//! the pelvis (feet at about z = -0.82 m).
//!
//! # Joints
//! MakeHuman places each bone's head and tail at a *joint anchor*: the mean
//! of a small cube of helper vertices (`joint-*` groups of the base mesh) or
//! of a few listed skin vertices. The macro targets move those vertices too,
//! so the asset keeps each anchor as one extra point that the targets move
//! exactly like a vertex (the mean of its vertices' deltas): a shaped body's
//! joints are where MakeHuman would put them.
//!
//! # Bone frames
//! A bone's rest frame is Blender's: origin at the head, local y along
//! head -> tail, rotated by the bone's roll about it (`vec_roll_to_mat3`).
//! The rig's T-pose (the MPFB2 `t-pose.cmu_mb.json`) is a per-bone XYZ Euler
//! rotation in that local frame, posed as Blender does:
//! `pose[j] = pose[parent] * rest[parent]^-1 * rest[j] * R_xyz(euler[j])`.

use glam::{DAffine3, DMat3, DQuat, DVec3, EulerRot};

use super::makehuman::MacroTargetKind;
use super::{BodyShape, Rig, Skeleton, SkinWeights};
use crate::mesh::Face;

/// Why the default body cannot be built or shaped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DefaultBodyError {
    /// A shape parameter outside [0, 1].
    #[error(
        "body shape: {name} = {value} is outside [0, 1] (0.5 is the average young adult; gender 0 female, 1 male)"
    )]
    ShapeOutOfRange {
        /// The parameter (`gender`, `muscle`, `weight`, `height`).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The asset's arrays do not fit together.
    #[error("default body asset: {0}")]
    Invalid(String),
}

/// One macro shape target: sparse per-point offsets (metres, z up).
#[derive(Debug, Clone, PartialEq)]
pub struct MacroTarget {
    /// MakeHuman's name, e.g. `universal-female-young-maxmuscle-minweight`.
    pub name: String,
    /// Which classes it belongs to (parsed from the name).
    pub kind: MacroTargetKind,
    /// Points it moves: `p < V` is mesh vertex p, `p >= V` is joint anchor
    /// `p - V`.
    pub points: Vec<u32>,
    /// The offset of each point (metres, z up).
    pub deltas_m: Vec<[f32; 3]>,
}

/// One bone of the rig.
#[derive(Debug, Clone, PartialEq)]
pub struct Bone {
    /// CMU name (`Hips`, `LeftUpLeg`, ...).
    pub name: String,
    /// Parent bone (`None` for the root), always an earlier index.
    pub parent: Option<usize>,
    /// Anchor index of the head (the joint the bone rotates about).
    pub head_anchor: usize,
    /// Anchor index of the tail.
    pub tail_anchor: usize,
    /// Blender bone roll (radians) about head -> tail.
    pub roll_rad: f64,
    /// The rig's T-pose: XYZ Euler angles (radians) in the bone's rest frame.
    pub tpose_euler_xyz_rad: [f64; 3],
}

/// The default body's data: base mesh, anchors, targets, rig and weights.
#[derive(Debug, Clone)]
pub struct DefaultBody {
    base_vertices: Vec<f32>,
    faces: Vec<Face>,
    anchors: Vec<f32>,
    targets: Vec<MacroTarget>,
    bones: Vec<Bone>,
    skeleton: Skeleton,
    weights: SkinWeights,
}

/// A shaped default body in its rest pose (MakeHuman's A-pose), with the rig
/// placed on it.
#[derive(Debug, Clone)]
pub struct ShapedBody {
    /// Flat `(V, 3)` rest positions (metres, z up; origin near the pelvis).
    pub vertices: Vec<f32>,
    /// The rig on the shaped mesh: bone names, parents and rest frames
    /// (world from bone, Blender's convention) — the bind pose of
    /// [`ShapedBody::vertices`].
    pub rig: Rig,
    /// Per-bone frames in the rig's T-pose (world from bone).
    pub tpose_world: Vec<DAffine3>,
    /// Bone tails in the rest pose (metres).
    pub rest_tails: Vec<DVec3>,
}

impl ShapedBody {
    /// Standing height: highest minus lowest vertex z (metres).
    pub fn height_m(&self) -> f64 {
        let (lo, hi) = self
            .vertices
            .chunks_exact(3)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(f64::from(p[2])), hi.max(f64::from(p[2])))
            });
        hi - lo
    }

    /// The vertices skinned into the rig's T-pose (flat `(V, 3)`, metres).
    pub fn tpose_vertices(&self, weights: &SkinWeights) -> Vec<f32> {
        let skinning = self.rig.skinning_matrices(&self.tpose_world);
        let mut out = Vec::with_capacity(self.vertices.len());
        super::skin_frame(&self.vertices, weights, &skinning, &mut out);
        out
    }
}

/// Blender's `vec_roll_to_mat3`: the rotation taking +y to `direction` with
/// the minimal (swing) rotation, then rolled by `roll_rad` about it.
pub fn bone_rotation(direction: DVec3, roll_rad: f64) -> DMat3 {
    let n = direction.normalize_or(DVec3::Y);
    let (x, y, z) = (n.x, n.y, n.z);
    let theta = 1.0 + y;
    let swing = if theta > 1e-5 {
        DMat3::from_cols(
            DVec3::new(1.0 - x * x / theta, -x, -x * z / theta),
            DVec3::new(x, y, z),
            DVec3::new(-x * z / theta, -z, 1.0 - z * z / theta),
        )
    } else {
        // Pointing straight down -y: Blender's half turn about z.
        DMat3::from_diagonal(DVec3::new(-1.0, -1.0, 1.0))
    };
    DMat3::from_axis_angle(n, roll_rad) * swing
}

impl DefaultBody {
    /// Assembles the body from its parts (what the baked asset holds).
    ///
    /// `base_vertices` and `anchors` are flat `(V, 3)` / `(A, 3)` metres,
    /// z up; `weights` has one row per vertex and one column per bone.
    ///
    /// # Errors
    /// [`DefaultBodyError::Invalid`] when the pieces disagree (face, point,
    /// anchor or parent indices out of range, weight shape, a bad name).
    pub fn new(
        base_vertices: Vec<f32>,
        faces: Vec<Face>,
        anchors: Vec<f32>,
        targets: Vec<MacroTarget>,
        bones: Vec<Bone>,
        weights: SkinWeights,
    ) -> Result<Self, DefaultBodyError> {
        let invalid = |s: String| Err(DefaultBodyError::Invalid(s));
        if base_vertices.is_empty()
            || !base_vertices.len().is_multiple_of(3)
            || !anchors.len().is_multiple_of(3)
        {
            return invalid("vertices and anchors must be non-empty (N, 3) arrays".into());
        }
        let v = base_vertices.len() / 3;
        let a = anchors.len() / 3;
        if let Some(f) = faces.iter().find(|f| f.iter().any(|&i| i as usize >= v)) {
            return invalid(format!("face {f:?} is out of range for {v} vertices"));
        }
        for t in &targets {
            if t.points.len() != t.deltas_m.len() {
                return invalid(format!("target {}: points and deltas differ", t.name));
            }
            if let Some(p) = t.points.iter().find(|&&p| p as usize >= v + a) {
                return invalid(format!("target {}: point {p} out of range", t.name));
            }
        }
        for (j, b) in bones.iter().enumerate() {
            if b.head_anchor >= a || b.tail_anchor >= a {
                return invalid(format!(
                    "bone {}: anchor out of range ({a} anchors)",
                    b.name
                ));
            }
            if b.parent.is_some_and(|p| p >= j) {
                return invalid(format!("bone {}: parent must come before it", b.name));
            }
        }
        if weights.vertex_count() != v || weights.joint_count() != bones.len() {
            return invalid(format!(
                "weights are {} x {}, expected {v} vertices x {} bones",
                weights.vertex_count(),
                weights.joint_count(),
                bones.len()
            ));
        }
        let skeleton = Skeleton::new(
            bones.iter().map(|b| b.name.clone()).collect(),
            bones.iter().map(|b| b.parent).collect(),
        )
        .map_err(|e| DefaultBodyError::Invalid(e.to_string()))?;
        Ok(Self {
            base_vertices,
            faces,
            anchors,
            targets,
            bones,
            skeleton,
            weights,
        })
    }

    /// Number of mesh vertices V.
    pub fn vertex_count(&self) -> usize {
        self.base_vertices.len() / 3
    }

    /// The mesh triangles (outward winding).
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }

    /// The base (unshaped) mesh, flat `(V, 3)`, metres, z up.
    pub fn base_vertices(&self) -> &[f32] {
        &self.base_vertices
    }

    /// The macro targets.
    pub fn targets(&self) -> &[MacroTarget] {
        &self.targets
    }

    /// The rig's bones, parents first.
    pub fn bones(&self) -> &[Bone] {
        &self.bones
    }

    /// The rig's kinematic tree (bone names, parents).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// Skinning weights, one row per vertex, one column per bone.
    pub fn weights(&self) -> &SkinWeights {
        &self.weights
    }

    /// The body at `shape`: vertices and anchors moved by every macro
    /// target with its blend weight ([`super::makehuman`]), and the rig
    /// placed on the shaped anchors.
    ///
    /// # Errors
    /// [`DefaultBodyError::ShapeOutOfRange`] for a parameter outside [0, 1]
    /// (NaN included).
    pub fn shaped(&self, shape: &BodyShape) -> Result<ShapedBody, DefaultBodyError> {
        if let Some((name, value)) = shape.out_of_range() {
            return Err(DefaultBodyError::ShapeOutOfRange { name, value });
        }
        let v = self.vertex_count();
        let mut points: Vec<f64> = self
            .base_vertices
            .iter()
            .chain(&self.anchors)
            .map(|&x| f64::from(x))
            .collect();
        for target in &self.targets {
            let w = target.kind.weight(shape);
            if w == 0.0 {
                continue;
            }
            for (&p, d) in target.points.iter().zip(&target.deltas_m) {
                let p = p as usize * 3;
                for k in 0..3 {
                    points[p + k] += w * f64::from(d[k]);
                }
            }
        }
        let anchor = |a: usize| {
            let i = (v + a) * 3;
            DVec3::new(points[i], points[i + 1], points[i + 2])
        };
        let mut rest_world: Vec<DAffine3> = Vec::with_capacity(self.bones.len());
        let mut tpose_world: Vec<DAffine3> = Vec::with_capacity(self.bones.len());
        let mut rest_tails = Vec::with_capacity(self.bones.len());
        for bone in &self.bones {
            let head = anchor(bone.head_anchor);
            let tail = anchor(bone.tail_anchor);
            let rest =
                DAffine3::from_mat3_translation(bone_rotation(tail - head, bone.roll_rad), head);
            let [ex, ey, ez] = bone.tpose_euler_xyz_rad;
            // Blender's XYZ Euler: X first, then Y, then Z (R = Rz Ry Rx).
            let basis = DAffine3::from_quat(DQuat::from_euler(EulerRot::ZYX, ez, ey, ex));
            let pose = match bone.parent {
                Some(p) => tpose_world[p] * rest_world[p].inverse() * rest * basis,
                None => rest * basis,
            };
            rest_world.push(rest);
            tpose_world.push(pose);
            rest_tails.push(tail);
        }
        points.truncate(v * 3);
        let rig = Rig::new(self.skeleton.clone(), rest_world)
            .map_err(|e| DefaultBodyError::Invalid(e.to_string()))?;
        Ok(ShapedBody {
            vertices: points.into_iter().map(|x| x as f32).collect(),
            rig,
            tpose_world,
            rest_tails,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bone_rotation_maps_y_to_the_bone() {
        for d in [
            DVec3::X,
            DVec3::Z,
            DVec3::new(0.3, -0.2, -0.9),
            -DVec3::Y,
            DVec3::Y,
        ] {
            let r = bone_rotation(d, 0.4);
            assert!((r * DVec3::Y - d.normalize()).length() < 1e-9, "{d}");
            assert!((r.determinant() - 1.0).abs() < 1e-9);
        }
    }
}
