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
        let cop =
            self.pressure
                .centre_of_pressure(self.motion.padded_frame(t), &self.field, zmin_m);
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
    pub(super) fn sums(&self, frame: &[f32], next: &[f32], with_next: bool) -> (DVec3, DVec3, f64) {
        let lanes = vertex_sums(
            frame,
            next,
            self.vertex_mass_kg,
            [self.origin.x, self.origin.y],
        );
        let total = |l: [f64; LANES]| (l[0] + l[1]) + (l[2] + l[3]);
        let moment = DVec3::new(
            total(lanes.moment[0]),
            total(lanes.moment[1]),
            total(lanes.moment[2]),
        );
        let cross = if with_next {
            DVec3::new(
                total(lanes.cross[0]),
                total(lanes.cross[1]),
                total(lanes.cross[2]),
            )
        } else {
            DVec3::ZERO
        };
        let zmin = lanes.zmin.iter().fold(f64::INFINITY, |m, &z| m.min(z));
        (moment, cross, zmin)
    }
}

/// Lanes of the vertex sums: vertex v goes to lane v % LANES.
const LANES: usize = 4;

/// Per-lane sums over the vertices of one frame (f64).
struct VertexLanes {
    /// `sum m_v r_v`, per axis.
    moment: [[f64; LANES]; 3],
    /// `sum m_v r_v x s_v` (s: the next frame), per axis.
    cross: [[f64; LANES]; 3],
    /// Lowest z.
    zmin: [f64; LANES],
}

/// The vertex loop, compiled for AVX2 too and picked at run time: the same
/// IEEE operations in the same order on every target, so the result does not
/// depend on the CPU. Positions are taken about `origin` (x, y).
#[multiversion::multiversion(targets("x86_64+avx2"))]
fn vertex_sums(frame: &[f32], next: &[f32], mass_kg: &[f64], origin: [f64; 2]) -> VertexLanes {
    let mut out = VertexLanes {
        moment: [[0.0; LANES]; 3],
        cross: [[0.0; LANES]; 3],
        zmin: [f64::INFINITY; LANES],
    };
    let r_of = |p: &[f32]| {
        [
            f64::from(p[0]) - origin[0],
            f64::from(p[1]) - origin[1],
            f64::from(p[2]),
        ]
    };
    let whole = mass_kg.len() / LANES * LANES;
    let groups = frame[..whole * 3]
        .chunks_exact(3 * LANES)
        .zip(next[..whole * 3].chunks_exact(3 * LANES))
        .zip(mass_kg[..whole].chunks_exact(LANES));
    for ((p, q), m) in groups {
        for lane in 0..LANES {
            let r = r_of(&p[3 * lane..3 * lane + 3]);
            let s = r_of(&q[3 * lane..3 * lane + 3]);
            add_vertex(&mut out, lane, m[lane], r, s);
        }
    }
    for v in whole..mass_kg.len() {
        let r = r_of(&frame[3 * v..3 * v + 3]);
        let s = r_of(&next[3 * v..3 * v + 3]);
        add_vertex(&mut out, v % LANES, mass_kg[v], r, s);
    }
    out
}

#[inline(always)]
fn add_vertex(out: &mut VertexLanes, lane: usize, m: f64, r: [f64; 3], s: [f64; 3]) {
    out.zmin[lane] = out.zmin[lane].min(r[2]);
    for (sum, r) in out.moment.iter_mut().zip(r) {
        sum[lane] += m * r;
    }
    let cross = [
        r[1] * s[2] - r[2] * s[1],
        r[2] * s[0] - r[0] * s[2],
        r[0] * s[1] - r[1] * s[0],
    ];
    for (sum, c) in out.cross.iter_mut().zip(cross) {
        sum[lane] += m * c;
    }
}
