//! Shared setup of the benchmarks: an SMPL-sized synthetic body walking.
//!
//! Ten open tubes (23 rings x 30 segments each: 6,900 vertices, 13,200
//! faces — SMPL has 6,890 and 13,776), one per body part, so that the part
//! volumes close real boundary loops. The legs swing alternately and the
//! body advances, so every frame has contact vertices, a hull and pressure
//! near the ground, as in a real walk.

use std::f64::consts::PI;

use humos_core::mesh::Face;
use humos_core::{Joints, Motion, Part, Segmentation};

const RINGS: usize = 23;
const SEGMENTS: usize = 30;

/// (part, radius, rest-pose bottom centre, rest-pose top centre), metres.
const TUBES: [(Part, f64, [f64; 3], [f64; 3]); 10] = [
    (Part::Head, 0.10, [0.0, 0.0, 1.50], [0.0, 0.0, 1.75]),
    (
        Part::RightBicep,
        0.05,
        [0.0, -0.22, 1.45],
        [0.0, -0.24, 1.15],
    ),
    (Part::LeftBicep, 0.05, [0.0, 0.22, 1.45], [0.0, 0.24, 1.15]),
    (
        Part::RightForeArm,
        0.04,
        [0.0, -0.24, 1.15],
        [0.0, -0.25, 0.85],
    ),
    (
        Part::LeftForeArm,
        0.04,
        [0.0, 0.24, 1.15],
        [0.0, 0.25, 0.85],
    ),
    (
        Part::RightLowerLeg,
        0.06,
        [0.0, -0.10, 0.0],
        [0.0, -0.10, 0.48],
    ),
    (
        Part::LeftLowerLeg,
        0.06,
        [0.0, 0.10, 0.0],
        [0.0, 0.10, 0.48],
    ),
    (
        Part::RightThigh,
        0.08,
        [0.0, -0.10, 0.48],
        [0.0, -0.10, 0.92],
    ),
    (Part::LeftThigh, 0.08, [0.0, 0.10, 0.48], [0.0, 0.10, 0.92]),
    (Part::Torso, 0.16, [0.0, 0.0, 0.90], [0.0, 0.0, 1.50]),
];

/// Rest-pose vertices (flat) and faces of the body, with per-face part labels.
fn body() -> (Vec<[f64; 3]>, Vec<Face>, Vec<u8>) {
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    let mut labels = Vec::new();
    for (part, radius, bottom, top) in TUBES {
        let base = vertices.len() as u32;
        for ring in 0..RINGS {
            let f = ring as f64 / (RINGS - 1) as f64;
            let centre = [0, 1, 2].map(|k| bottom[k] + f * (top[k] - bottom[k]));
            for seg in 0..SEGMENTS {
                let angle = 2.0 * PI * seg as f64 / SEGMENTS as f64;
                vertices.push([
                    centre[0] + radius * angle.cos(),
                    centre[1] + radius * angle.sin(),
                    centre[2],
                ]);
            }
        }
        let at = |ring: usize, seg: usize| base + (ring * SEGMENTS + seg % SEGMENTS) as u32;
        for ring in 0..RINGS - 1 {
            for seg in 0..SEGMENTS {
                let (a, b) = (at(ring, seg), at(ring, seg + 1));
                let (c, d) = (at(ring + 1, seg + 1), at(ring + 1, seg));
                faces.extend([[a, b, c], [a, c, d]]);
                labels.extend([part as u8, part as u8]);
            }
        }
    }
    (vertices, faces, labels)
}

/// `frames` frames of the body walking at `fps`: legs swinging by +-20
/// degrees about the hips, alternately, while the body advances at 1 m/s
/// and bobs by 2 cm.
pub fn walking_body(frames: usize, fps: f64) -> Motion {
    let (rest, faces, labels) = body();
    let per_part = RINGS * SEGMENTS;
    let mut positions = Vec::with_capacity(frames * rest.len() * 3);
    let mut joints = Vec::with_capacity(frames * 4 * 3);
    for t in 0..frames {
        let time = t as f64 / fps;
        let phase = 2.0 * PI * time;
        let advance = time;
        let bob = 0.02 * (2.0 * phase).sin().abs();
        for (v, p) in rest.iter().enumerate() {
            let part = TUBES[v / per_part].0;
            let swing = match part {
                Part::LeftLowerLeg | Part::LeftThigh => 0.35 * phase.sin(),
                Part::RightLowerLeg | Part::RightThigh => -0.35 * phase.sin(),
                _ => 0.0,
            };
            // Rotate about the hip axis (y) at height 0.92, lifting the foot
            // a little as it swings so the planted foot stays on the ground.
            let (dz, dx) = (p[2] - 0.92, p[0]);
            let (s, c) = swing.sin_cos();
            let x = c * dx - s * dz + advance;
            let z = s * dx + c * dz + 0.92 + bob - 0.92 * (1.0 - c);
            positions.extend([x as f32, p[1] as f32, z as f32]);
        }
        for (side, sign) in [(0.10, 1.0), (-0.10, -1.0)] {
            let swing = sign * 0.35 * phase.sin();
            let (s, c) = f64::sin_cos(swing);
            for height in [0.06, 0.0] {
                let dz = height - 0.92;
                let x = -s * dz + advance + if height == 0.0 { 0.12 } else { 0.0 };
                let z = c * dz + 0.92 + bob - 0.92 * (1.0 - c);
                joints.extend([x as f32, side as f32, z as f32]);
            }
        }
    }
    let names = ["left_ankle", "left_foot", "right_ankle", "right_foot"]
        .map(String::from)
        .to_vec();
    let segmentation =
        Segmentation::from_face_labels(&labels, &faces, rest.len()).expect("valid labels");
    Motion::new(positions, frames, faces, fps)
        .and_then(|m| m.with_joints(Joints::new(joints, frames, Some(names))?))
        .and_then(|m| m.with_segmentation(segmentation))
        .expect("a valid synthetic motion")
}
