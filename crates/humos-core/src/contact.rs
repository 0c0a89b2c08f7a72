//! Contact vertices of a frame (METRICS.md 6): low and nearly still.

use glam::{DVec2, DVec3};

use crate::ground::GroundHeight;

/// The contact rule's thresholds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactRule {
    /// A contact vertex is lower than this (m).
    pub height_m: f64,
    /// ... and moves less than this between adjacent evaluated frames (m).
    pub displacement_m: f64,
}

impl ContactRule {
    /// Appends to `out` the xy of every contact vertex of `frame` (flat
    /// `(V, 3)`, metres): z below `height_m` and 3-D distance to the same
    /// vertex in `neighbour` (the next frame; for the last frame, the one
    /// before) below `displacement_m`. Returns how many were appended.
    pub fn collect(&self, frame: &[f32], neighbour: &[f32], out: &mut Vec<DVec2>) -> usize {
        let before = out.len();
        for (p, q) in frame.chunks_exact(3).zip(neighbour.chunks_exact(3)) {
            let z = f64::from(p[2]);
            if z < self.height_m {
                let d = [0, 1, 2].map(|k| f64::from(q[k]) - f64::from(p[k]));
                if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() < self.displacement_m {
                    out.push(DVec2::new(f64::from(p[0]), f64::from(p[1])));
                }
            }
        }
        out.len() - before
    }

    /// The contact vertices of `frame` over uneven ground (METRICS.md 8):
    /// height above the ground `heights[v]` (one per vertex, see
    /// [`crate::ground::Ground::height`]) below `height_m`, and the same 3-D
    /// displacement rule as [`ContactRule::collect`]. Appends each contact
    /// vertex's world position to `contacts` and, when it is over (or under)
    /// the ground itself, its ground point `x - h z` to `ground_points`.
    /// Returns how many contact vertices there were.
    pub fn collect_on_ground(
        &self,
        frame: &[f32],
        neighbour: &[f32],
        heights: &[GroundHeight],
        contacts: &mut Vec<DVec3>,
        ground_points: &mut Vec<DVec3>,
    ) -> usize {
        let before = contacts.len();
        for ((p, q), h) in frame
            .chunks_exact(3)
            .zip(neighbour.chunks_exact(3))
            .zip(heights)
        {
            if h.height_m < self.height_m {
                let d = [0, 1, 2].map(|k| f64::from(q[k]) - f64::from(p[k]));
                if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() < self.displacement_m {
                    let x = DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
                    contacts.push(x);
                    ground_points.extend(h.ground_point(x));
                }
            }
        }
        contacts.len() - before
    }
}
