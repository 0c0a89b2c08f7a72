//! Synthetic bodies for tests: shapes whose volumes, centres and contacts are
//! known in closed form, and motions of them whose metrics can be counted by
//! hand.
//!
//! - [`grid_box`]: an axis-aligned box whose sides are grids of triangles, so
//!   that it can be cut into slabs along x.
//! - [`humanoid`]: the capped-tube humanoid, ten closed octagonal tubes (one per
//!   part of METRICS.md 1, in that order) glued into one mesh, feet at z = 0,
//!   mirror-symmetric in x and in y, every rest coordinate on the 2^-10 m grid.
//! - [`Body::track`] and the builders below it: static, constant acceleration,
//!   vertical offset (sink / float), sliding feet, and a non-rigid sway.
//!
//! Frame and units: z up, metres, seconds. The humanoid faces +x; its left is +y.

use glam::DVec3;
use humos_core::mesh::Face;
use humos_core::{Joints, Motion, Part, Segmentation};

/// The grid every rest coordinate of [`humanoid`] lies on (m).
pub const REST_GRID_M: f64 = 1.0 / 1024.0;

/// The grid [`swaying`] snaps its positions to (m): fine enough to leave the
/// motion smooth, coarse enough that adding a translation that is a multiple
/// of 2^-10 m and below 4 m in size stays exact in f32 (|x| < 8 needs 23 bits).
pub const MOTION_GRID_M: f64 = 1.0 / 1_048_576.0;

/// Rounds `x` to the nearest multiple of `grid` (ties away from zero, so the
/// rounding is mirror-symmetric).
pub fn snap(x: f64, grid: f64) -> f64 {
    (x / grid).round() * grid
}

/// A mesh with a part label per face and, optionally, joints that move with
/// the part they belong to.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Rest positions, flat `(V, 3)`.
    pub positions: Vec<f32>,
    /// Faces, outward wound.
    pub faces: Vec<Face>,
    /// One label per face, 0..=9 in METRICS.md order.
    pub labels: Vec<u8>,
    /// Rest joint positions, flat `(J, 3)` (empty: no joints).
    pub joints: Vec<f32>,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// The part each joint moves with.
    pub joint_parts: Vec<Part>,
}

/// What a [`Body::track`] closure is moving.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Point {
    /// Vertex `index`, of `part` (the first part in METRICS.md order holding it).
    Vertex {
        /// Vertex index.
        index: usize,
        /// Its part.
        part: Part,
    },
    /// Joint `index`, moving with `part`.
    Joint {
        /// Joint index.
        index: usize,
        /// Its part.
        part: Part,
    },
}

impl Point {
    /// The part the point belongs to.
    pub fn part(self) -> Part {
        match self {
            Point::Vertex { part, .. } | Point::Joint { part, .. } => part,
        }
    }
}

/// Positions over time of a [`Body`]: what an npz file stores.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Flat `(T, V, 3)` vertex positions.
    pub positions: Vec<f32>,
    /// Flat `(T, J, 3)` joint positions (empty without joints).
    pub joints: Vec<f32>,
    /// Frames T.
    pub frames: usize,
    /// Frame rate.
    pub fps: f64,
}

fn point(flat: &[f32], i: usize) -> [f64; 3] {
    [0, 1, 2].map(|k| f64::from(flat[3 * i + k]))
}

impl Body {
    /// A body without joints.
    pub fn from_mesh(positions: Vec<f32>, faces: Vec<Face>, labels: Vec<u8>) -> Self {
        assert_eq!(faces.len(), labels.len(), "one label per face");
        Self {
            positions,
            faces,
            labels,
            joints: Vec::new(),
            joint_names: Vec::new(),
            joint_parts: Vec::new(),
        }
    }

    /// Number of vertices V.
    pub fn vertex_count(&self) -> usize {
        self.positions.len() / 3
    }

    /// The segmentation from the face labels.
    pub fn segmentation(&self) -> Segmentation {
        Segmentation::from_face_labels(&self.labels, &self.faces, self.vertex_count())
            .expect("test bodies have valid labels")
    }

    /// For every vertex, the first part (METRICS.md order) of a face using it;
    /// `None` for a vertex no face uses.
    pub fn vertex_parts(&self) -> Vec<Option<Part>> {
        let mut first: Vec<Option<u8>> = vec![None; self.vertex_count()];
        for (face, &label) in self.faces.iter().zip(&self.labels) {
            for &v in face {
                let slot = &mut first[v as usize];
                *slot = Some(slot.map_or(label, |l| l.min(label)));
            }
        }
        first
            .into_iter()
            .map(|l| l.and_then(Part::from_label))
            .collect()
    }

    /// Moves every vertex and joint: `f(frame, point, rest position)` gives
    /// the point's position in that frame (rounded to f32 once). A vertex no
    /// face uses moves as part of the torso.
    pub fn track(
        &self,
        frames: usize,
        fps: f64,
        f: impl Fn(usize, Point, [f64; 3]) -> [f64; 3],
    ) -> Track {
        let parts = self.vertex_parts();
        let mut positions = Vec::with_capacity(frames * self.positions.len());
        let mut joints = Vec::with_capacity(frames * self.joints.len());
        for t in 0..frames {
            for (index, part) in parts.iter().enumerate() {
                let part = part.unwrap_or(Part::Torso);
                let p = f(
                    t,
                    Point::Vertex { index, part },
                    point(&self.positions, index),
                );
                positions.extend(p.map(|x| x as f32));
            }
            for (index, &part) in self.joint_parts.iter().enumerate() {
                let p = f(t, Point::Joint { index, part }, point(&self.joints, index));
                joints.extend(p.map(|x| x as f32));
            }
        }
        Track {
            positions,
            joints,
            frames,
            fps,
        }
    }

    /// The motion of `track`, with this body's faces, segmentation and joints.
    pub fn motion(&self, track: &Track) -> Motion {
        let motion = Motion::new(
            track.positions.clone(),
            track.frames,
            self.faces.clone(),
            track.fps,
        )
        .expect("test tracks are valid motions")
        .with_segmentation(self.segmentation())
        .expect("segmentation of this mesh");
        if self.joint_names.is_empty() {
            return motion;
        }
        let joints = Joints::new(
            track.joints.clone(),
            track.frames,
            Some(self.joint_names.clone()),
        )
        .expect("test joints are valid");
        motion
            .with_joints(joints)
            .expect("one joint frame per frame")
    }

    /// The body with only the faces of `keep` (vertices renumbered, unused
    /// ones dropped; joints kept).
    pub fn only_parts(&self, keep: &[Part]) -> Self {
        let kept: Vec<usize> = (0..self.faces.len())
            .filter(|&f| {
                keep.iter()
                    .any(|p| p.index() == usize::from(self.labels[f]))
            })
            .collect();
        let mut new_index = vec![u32::MAX; self.vertex_count()];
        let mut positions = Vec::new();
        for &f in &kept {
            for &v in &self.faces[f] {
                if new_index[v as usize] == u32::MAX {
                    new_index[v as usize] = (positions.len() / 3) as u32;
                    positions
                        .extend_from_slice(&self.positions[3 * v as usize..3 * v as usize + 3]);
                }
            }
        }
        Self {
            positions,
            faces: kept
                .iter()
                .map(|&f| self.faces[f].map(|v| new_index[v as usize]))
                .collect(),
            labels: kept.iter().map(|&f| self.labels[f]).collect(),
            joints: self.joints.clone(),
            joint_names: self.joint_names.clone(),
            joint_parts: self.joint_parts.clone(),
        }
    }
}

/// An axis-aligned box from `min` to `max` whose six sides are grids of
/// `n = [nx, ny, nz]` cells (two triangles each), outward wound, vertices
/// shared between sides. Vertices lie on the lattice
/// `min + (i, j, k) * (max - min) / n`.
pub fn grid_box(min: [f64; 3], max: [f64; 3], n: [usize; 3]) -> (Vec<f32>, Vec<Face>) {
    let mut index = std::collections::HashMap::new();
    let mut positions: Vec<f32> = Vec::new();
    let mut id = |i: usize, j: usize, k: usize, positions: &mut Vec<f32>| -> u32 {
        *index.entry((i, j, k)).or_insert_with(|| {
            let lattice = [i, j, k];
            for a in 0..3 {
                let x = min[a] + (max[a] - min[a]) * lattice[a] as f64 / n[a] as f64;
                positions.push(x as f32);
            }
            (positions.len() / 3 - 1) as u32
        })
    };
    let centre = DVec3::from_array([0, 1, 2].map(|a| (min[a] + max[a]) / 2.0));
    let mut faces: Vec<Face> = Vec::new();
    // Each side: the fixed axis, its lattice value, and the two free axes.
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in [0, n[axis]] {
            for a in 0..n[u] {
                for b in 0..n[v] {
                    let mut corner = |da: usize, db: usize, positions: &mut Vec<f32>| {
                        let mut l = [0usize; 3];
                        l[axis] = side;
                        l[u] = a + da;
                        l[v] = b + db;
                        id(l[0], l[1], l[2], positions)
                    };
                    let q = [
                        corner(0, 0, &mut positions),
                        corner(1, 0, &mut positions),
                        corner(1, 1, &mut positions),
                        corner(0, 1, &mut positions),
                    ];
                    for tri in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                        faces.push(outward(&positions, tri, centre));
                    }
                }
            }
        }
    }
    (positions, faces)
}

/// `tri`, reversed if its normal points toward `inside`.
fn outward(positions: &[f32], tri: Face, inside: DVec3) -> Face {
    let p = tri.map(|v| DVec3::from_array(point(positions, v as usize)));
    let normal = (p[1] - p[0]).cross(p[2] - p[0]);
    if normal.dot(p[0] - inside) < 0.0 {
        [tri[0], tri[2], tri[1]]
    } else {
        tri
    }
}

/// A closed tube with an octagonal cross-section from `a` to `b` (along +y or
/// +z), radius `r`: two rings of eight vertices at angles 22.5 + 45 k degrees
/// and a centre vertex on each cap; 18 vertices, 32 outward faces. Every
/// coordinate is snapped to [`REST_GRID_M`]; the octagon is mirror-symmetric
/// about both axes of its plane.
fn tube(a: [f64; 3], b: [f64; 3], r: f64, positions: &mut Vec<f32>, faces: &mut Vec<Face>) {
    const SIDES: u32 = 8;
    let (a, b) = (DVec3::from_array(a), DVec3::from_array(b));
    let axis = (b - a).normalize();
    // (u, v, axis) right-handed: for +z, u = x, v = y; for +y, u = z, v = x.
    let (u, v) = if axis.z > 0.5 {
        (DVec3::X, DVec3::Y)
    } else {
        (DVec3::Z, DVec3::X)
    };
    let base = (positions.len() / 3) as u32;
    let mut push = |p: DVec3| positions.extend(p.to_array().map(|x| snap(x, REST_GRID_M) as f32));
    for end in [a, b] {
        for k in 0..SIDES {
            let theta = (f64::from(k) + 0.5) * std::f64::consts::TAU / f64::from(SIDES);
            push(end + r * (theta.cos() * u + theta.sin() * v));
        }
    }
    push(a);
    push(b);
    let bottom = |k: u32| base + k % SIDES;
    let top = |k: u32| base + SIDES + k % SIDES;
    let (cb, ct) = (base + 2 * SIDES, base + 2 * SIDES + 1);
    for k in 0..SIDES {
        faces.push([bottom(k), bottom(k + 1), top(k + 1)]);
        faces.push([bottom(k), top(k + 1), top(k)]);
        faces.push([cb, bottom(k + 1), bottom(k)]);
        faces.push([ct, top(k), top(k + 1)]);
    }
}

/// Names of the humanoid's four joints (SMPL names of the skate foot points).
pub const FOOT_JOINT_NAMES: [&str; 4] = ["left_ankle", "left_foot", "right_ankle", "right_foot"];

/// Height of the ankles (never in foot contact: above 0.015 m) (m).
pub const ANKLE_Z_M: f64 = 0.078125;
/// Height of the toe bases (in foot contact: below 0.015 m) (m).
pub const TOE_Z_M: f64 = 0.0078125;
/// |y| of the legs' axes (m).
pub const LEG_Y_M: f64 = 0.125;
/// Radius of the lower legs (m); their bottom caps are the feet.
pub const LOWER_LEG_RADIUS_M: f64 = 0.0625;

/// The capped-tube humanoid: ten closed octagonal tubes in METRICS.md part
/// order (`head, rightBicep, leftBicep, rightForeArm, leftForeArm,
/// rightLowerLeg, leftLowerLeg, rightThigh, leftThigh, torso`), 180 vertices,
/// 320 faces, standing on z = 0 with its arms out to the sides (T-pose),
/// facing +x. Mirror-symmetric under x -> -x and y -> -y (left and right parts
/// swap), so its centre of mass lies on the z axis. Joints: left ankle, left
/// toe base, right ankle, right toe base, moving with the lower legs.
pub fn humanoid() -> Body {
    let mut positions = Vec::new();
    let mut faces = Vec::new();
    let mut labels = Vec::new();
    let (arm_z, leg_y) = (1.375, LEG_Y_M);
    let tubes: [([f64; 3], [f64; 3], f64); 10] = [
        ([0.0, 0.0, 1.5], [0.0, 0.0, 1.75], 0.1),           // head
        ([0.0, -0.5, arm_z], [0.0, -0.21875, arm_z], 0.05), // right bicep
        ([0.0, 0.21875, arm_z], [0.0, 0.5, arm_z], 0.05),   // left bicep
        ([0.0, -0.78125, arm_z], [0.0, -0.5, arm_z], 0.04), // right forearm
        ([0.0, 0.5, arm_z], [0.0, 0.78125, arm_z], 0.04),   // left forearm
        (
            [0.0, -leg_y, 0.0],
            [0.0, -leg_y, 0.46875],
            LOWER_LEG_RADIUS_M,
        ), // right lower leg
        ([0.0, leg_y, 0.0], [0.0, leg_y, 0.46875], LOWER_LEG_RADIUS_M), // left lower leg
        ([0.0, -leg_y, 0.46875], [0.0, -leg_y, 0.9], 0.078125), // right thigh
        ([0.0, leg_y, 0.46875], [0.0, leg_y, 0.9], 0.078125), // left thigh
        ([0.0, 0.0, 0.9], [0.0, 0.0, 1.5], 0.1875),         // torso
    ];
    for (label, (a, b, r)) in tubes.into_iter().enumerate() {
        let before = faces.len();
        tube(a, b, r, &mut positions, &mut faces);
        labels.extend(std::iter::repeat_n(label as u8, faces.len() - before));
    }
    let joints = vec![
        0.0,
        leg_y as f32,
        ANKLE_Z_M as f32, // left ankle
        0.09375,
        leg_y as f32,
        TOE_Z_M as f32, // left toe base
        0.0,
        -leg_y as f32,
        ANKLE_Z_M as f32, // right ankle
        0.09375,
        -leg_y as f32,
        TOE_Z_M as f32, // right toe base
    ];
    Body {
        positions,
        faces,
        labels,
        joints,
        joint_names: FOOT_JOINT_NAMES.iter().map(|s| s.to_string()).collect(),
        joint_parts: vec![
            Part::LeftLowerLeg,
            Part::LeftLowerLeg,
            Part::RightLowerLeg,
            Part::RightLowerLeg,
        ],
    }
}

/// Adds `offset` to a position.
pub fn shifted(p: [f64; 3], offset: [f64; 3]) -> [f64; 3] {
    [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]]
}

/// The body standing still for `frames` frames.
pub fn static_track(body: &Body, frames: usize, fps: f64) -> Track {
    body.track(frames, fps, |_, _, p| p)
}

/// The body translating rigidly with constant acceleration `accel_m_s2` from
/// rest: `x(t) = x_0 + a t^2 / 2`, t = frame / fps. With fps = 20 and each
/// component of `a` a multiple of 800 * 2^-12 m/s^2, the offsets are whole
/// multiples of 2^-12 m and exact in f32.
pub fn accelerating(body: &Body, frames: usize, fps: f64, accel_m_s2: [f64; 3]) -> Track {
    body.track(frames, fps, |t, _, p| {
        let time = t as f64 / fps;
        shifted(p, accel_m_s2.map(|a| a * time * time / 2.0))
    })
}

/// The body raised by `dz_m` in every frame (negative: sunk into the ground).
pub fn offset_vertically(body: &Body, frames: usize, fps: f64, dz_m: f64) -> Track {
    body.track(frames, fps, |_, _, p| shifted(p, [0.0, 0.0, dz_m]))
}

/// The body raised by `dz_m[t]` in frame t (a z_min series by hand).
pub fn heights(body: &Body, fps: f64, dz_m: &[f64]) -> Track {
    body.track(dz_m.len(), fps, |t, _, p| shifted(p, [0.0, 0.0, dz_m[t]]))
}

/// The body standing while its lower legs (with the foot joints) slide along
/// x by `left_dx(t)` and `right_dx(t)` metres in frame t.
pub fn sliding_feet(
    body: &Body,
    frames: usize,
    fps: f64,
    left_dx: impl Fn(usize) -> f64,
    right_dx: impl Fn(usize) -> f64,
) -> Track {
    body.track(frames, fps, |t, point, p| match point.part() {
        Part::LeftLowerLeg => shifted(p, [left_dx(t), 0.0, 0.0]),
        Part::RightLowerLeg => shifted(p, [right_dx(t), 0.0, 0.0]),
        _ => p,
    })
}

/// A non-rigid motion with a bit of everything, for invariance tests: the
/// upper body (thighs and above) sways in x and y, the arms flap up and down,
/// the left lower leg slides back and forth, the right one stands, and the
/// whole body bobs vertically between about 1.1 cm below and 0.9 cm above
/// the ground (so some frames penetrate, some float, and the left toe leaves
/// foot contact now and then). `jitter_m` adds a deterministic pseudo-random
/// offset of up to that size to every vertex in every frame (not to joints).
/// Positions are snapped to [`MOTION_GRID_M`].
pub fn swaying(body: &Body, frames: usize, fps: f64, jitter_m: f64) -> Track {
    use std::f64::consts::TAU;
    body.track(frames, fps, |t, point, p| {
        let time = t as f64 / fps;
        let bob = 0.01 * (TAU * 0.6 * time).sin() - 0.001;
        let mut offset = [0.0, 0.0, bob];
        match point.part() {
            Part::LeftLowerLeg => offset[0] += 0.04 * (TAU * 0.5 * time).sin(),
            Part::RightLowerLeg => {}
            part => {
                offset[0] += 0.06 * (TAU * 0.5 * time + 0.4).sin();
                offset[1] += 0.1 * (TAU * 0.75 * time + 0.3).sin();
                if matches!(
                    part,
                    Part::RightBicep | Part::LeftBicep | Part::RightForeArm | Part::LeftForeArm
                ) {
                    offset[2] += 0.03 * (TAU * time).sin();
                }
            }
        }
        if let Point::Vertex { index, .. } = point {
            let noise = lcg_unit((t as u64) << 32 | index as u64);
            for (k, o) in offset.iter_mut().enumerate() {
                *o += jitter_m * (2.0 * noise[k] - 1.0);
            }
        }
        shifted(p, offset).map(|x| snap(x, MOTION_GRID_M))
    })
}

/// Three deterministic numbers in [0, 1) from `key` (a 64-bit LCG, mixed).
pub fn lcg_unit(key: u64) -> [f64; 3] {
    let mut state = key.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
    [0; 3].map(|_| {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    })
}
