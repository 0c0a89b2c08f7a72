//! The per-frame pass: everything that needs one frame's vertices (and its
//! neighbour's), in one sweep over them.
//!
//! The ZMP needs `sum m_v r_v x a_v` with `a_v = (r_{t+1} - 2 r_t + r_{t-1}) / h^2`.
//! Since `r_t x r_t = 0`, that sum is `(C_t - C_{t-1}) / h^2` with the pair sum
//! `C_t = sum m_v r_{v,t} x r_{v,t+1}`; so each frame computes `C_t` from
//! itself and the next frame, and no pass needs three frames at once. The
//! positions `r` are taken about a fixed horizontal origin (the rest frame's
//! mean xy) so that the products stay small for motions far from (0, 0).

use glam::{DVec2, DVec3};

use crate::contact::ContactRule;
use crate::hull::ConvexHull2;
use crate::motion::Motion;
use crate::pressure::{PressureField, PressureSurface};

/// What a frame's pass reads, shared by all frames.
pub(super) struct FrameInputs<'a> {
    pub motion: &'a Motion,
    pub vertex_mass_kg: &'a [f64],
    /// Horizontal origin of the pair sums (z = 0).
    pub origin: DVec3,
    pub contact: ContactRule,
    pub pressure: &'a PressureSurface,
    pub field: PressureField,
}

/// One frame's results.
pub(super) struct FramePass {
    /// `sum m_v r_v` (kg m), about the origin.
    pub mass_moment: DVec3,
    /// `C_t = sum m_v r_{v,t} x r_{v,t+1}` (kg m^2); zero for the last frame.
    pub pair_cross: DVec3,
    /// Lowest vertex height (m).
    pub zmin_m: f64,
    /// Base-of-support hull of the contact vertices.
    pub hull: Option<ConvexHull2>,
    /// Number of contact vertices.
    pub contact_vertices: u32,
    /// Pressure CoP, `None` without pressure.
    pub cop: Option<DVec2>,
}

impl FrameInputs<'_> {
    /// The pass of frame `t`; `scratch` holds contact points between calls.
    pub fn pass(&self, t: usize, scratch: &mut Vec<DVec2>) -> FramePass {
        let frames = self.motion.frame_count();
        let frame = self.motion.frame(t);
        let has_next = t + 1 < frames;
        // Contact of the last frame reuses the displacement of the one before.
        let neighbour = self.motion.frame(if has_next { t + 1 } else { t - 1 });
        let (mass_moment, pair_cross, zmin_m) = self.sums(frame, neighbour, has_next);
        scratch.clear();
        let contact_vertices = self.contact.collect(frame, neighbour, scratch) as u32;
        let hull = ConvexHull2::from_points(scratch);
        let cop = self.pressure.centre_of_pressure(frame, &self.field, zmin_m);
        FramePass {
            mass_moment,
            pair_cross,
            zmin_m,
            hull,
            contact_vertices,
            cop,
        }
    }

    /// Mass moment, pair sum (when `with_next`) and z_min of one frame.
    fn sums(&self, frame: &[f32], next: &[f32], with_next: bool) -> (DVec3, DVec3, f64) {
        let o = self.origin;
        let mut moment = DVec3::ZERO;
        let mut cross = DVec3::ZERO;
        let mut zmin = f64::INFINITY;
        let points = frame.chunks_exact(3).zip(next.chunks_exact(3));
        for ((p, q), &m) in points.zip(self.vertex_mass_kg) {
            let r = DVec3::new(
                f64::from(p[0]) - o.x,
                f64::from(p[1]) - o.y,
                f64::from(p[2]),
            );
            zmin = zmin.min(r.z);
            moment += m * r;
            if with_next {
                let s = DVec3::new(
                    f64::from(q[0]) - o.x,
                    f64::from(q[1]) - o.y,
                    f64::from(q[2]),
                );
                cross += m * r.cross(s);
            }
        }
        (moment, if with_next { cross } else { DVec3::ZERO }, zmin)
    }
}
