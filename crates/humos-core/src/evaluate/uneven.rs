//! The pipeline on uneven ground (METRICS.md 8): any ground but the plane
//! z = 0 (which keeps the flat path of [`super`] bit for bit).
//!
//! 1. In parallel over frames: the same mass sums as the flat pass, every
//!    vertex's height above the ground, z_min (the lowest height), the
//!    contact vertices (height below the contact height, nearly still) and
//!    the least-squares support plane through their ground points.
//! 2. In frame order: frames without a ground point under any contact
//!    vertex take the previous frame's plane, the first ones the ground's
//!    fallback (z = 0 for scenes). Sequential, so the same for any thread
//!    count.
//! 3. In parallel over frames: the base-of-support hull in the plane's 2-D
//!    coordinates and the pressure CoP with heights above the plane (the
//!    frame is expressed in plane coordinates and handed to the unchanged
//!    pressure kernel).
//! 4. In frame order: ZMP in each frame's plane, hull distances, the CoP-ZMP
//!    residuals in plane coordinates, foot steps with heights above the
//!    ground, the table metrics.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use super::frame::FrameInputs;
use super::{Evaluator, segmentation_warnings, sequence_result};
use crate::error::Error;
use crate::ground::{Ground, GroundHeight, SupportPlane};
use crate::hull::ConvexHull2;
use crate::mass::MassModel;
use crate::metrics::FootStep;
use crate::motion::Motion;
use crate::result::{FrameSeries, SequenceResult, Warning};
use crate::support::{HullDistance, signed_distance_to_hull};
use crate::zmp::{second_difference, zero_moment_point, zero_moment_point_on_plane};

/// Step 1's results for one frame.
struct GroundPass {
    mass_moment: DVec3,
    pair_cross: DVec3,
    zmin_m: f64,
    /// World positions of the contact vertices.
    contacts: Vec<DVec3>,
    /// The frame's own support plane (`None`: no ground point under a
    /// contact vertex).
    plane: Option<SupportPlane>,
    /// Whether some vertex was off the scene.
    off_scene: bool,
}

/// Per-thread buffers of step 1.
#[derive(Default)]
struct Scratch {
    heights: Vec<GroundHeight>,
    ground_points: Vec<DVec3>,
}

/// Heights of a frame's vertices (flat `(V, 3)`) above `ground`, into `out`
/// (cleared), exact wherever the pass needs them: for every vertex that can
/// be a contact vertex (height below `contact_height_m`) or the lowest one.
///
/// On a scene no height is below `z - z_top` (z_top: the scene's highest
/// point), so a vertex higher than `z_top + contact_height_m` cannot be in
/// contact; it is queried only if that bound is below the lowest height
/// found among the others, and otherwise carries the bound (never a contact
/// and never the minimum). This skips most of a body over flat-ish terrain.
/// Returns whether a queried vertex was off the scene.
fn heights_of(
    ground: &Ground,
    positions: &[f32],
    contact_height_m: f64,
    out: &mut Vec<GroundHeight>,
) -> bool {
    out.clear();
    let point = |p: &[f32]| DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
    match ground {
        Ground::Plane { .. } => {
            out.extend(positions.chunks_exact(3).map(|p| ground.height(point(p))));
            false
        }
        Ground::Scene(scene) => {
            let top = scene.bounds_m().1.z;
            let mut off_scene = false;
            let mut lowest = f64::INFINITY;
            let mut deferred = false;
            for p in positions.chunks_exact(3) {
                let x = point(p);
                let bound = x.z - top;
                if bound >= contact_height_m {
                    deferred = true;
                    out.push(GroundHeight {
                        height_m: bound,
                        on_scene: true,
                    });
                } else {
                    let h = scene.height(x);
                    off_scene |= !h.on_scene;
                    lowest = lowest.min(h.height_m);
                    out.push(h);
                }
            }
            if deferred {
                for (p, h) in positions.chunks_exact(3).zip(out.iter_mut()) {
                    let x = point(p);
                    let bound = x.z - top;
                    if bound >= contact_height_m && bound < lowest {
                        *h = scene.height(x);
                        off_scene |= !h.on_scene;
                    }
                }
            }
            off_scene
        }
    }
}

impl FrameInputs<'_> {
    /// Step 1 for frame `t`.
    fn ground_pass(&self, t: usize, ground: &Ground, scratch: &mut Scratch) -> GroundPass {
        let frames = self.motion.frame_count();
        let frame = self.motion.frame(t);
        let has_next = t + 1 < frames;
        let neighbour = self.motion.frame(if has_next { t + 1 } else { t - 1 });
        let (mass_moment, pair_cross, _) = self.sums(frame, neighbour, has_next);
        let off_scene = heights_of(ground, frame, self.contact.height_m, &mut scratch.heights);
        let zmin_m = scratch
            .heights
            .iter()
            .fold(f64::INFINITY, |m, h| m.min(h.height_m));
        let mut contacts = Vec::new();
        scratch.ground_points.clear();
        self.contact.collect_on_ground(
            frame,
            neighbour,
            &scratch.heights,
            &mut contacts,
            &mut scratch.ground_points,
        );
        GroundPass {
            mass_moment,
            pair_cross,
            zmin_m,
            contacts,
            plane: SupportPlane::fit(&scratch.ground_points),
            off_scene,
        }
    }

    /// Step 3 for frame `t` on `plane`: the hull of `contacts` in plane
    /// coordinates and the pressure CoP in plane coordinates (`None`: no
    /// pressure). `buffer` holds the frame in plane coordinates.
    fn plane_pass(
        &self,
        t: usize,
        plane: &SupportPlane,
        contacts: &[DVec3],
        buffer: &mut Vec<f32>,
    ) -> (Option<ConvexHull2>, Option<DVec2>) {
        let mut points: Vec<DVec2> = contacts.iter().map(|p| plane.to_plane(*p)).collect();
        let hull = ConvexHull2::from_points(&mut points);
        let padded = self.motion.padded_frame(t);
        let frame = &padded[..padded.len() - 1];
        let cop = if *plane == SupportPlane::FLAT {
            let zmin = frame
                .chunks_exact(3)
                .fold(f64::INFINITY, |m, p| m.min(f64::from(p[2])));
            self.pressure.centre_of_pressure(padded, &self.field, zmin)
        } else {
            // Heights above the plane for the unchanged kernel: the frame in
            // the plane's coordinates (u . p, v . p, n . p - d), in f32 as the
            // kernel reads it.
            buffer.clear();
            let mut zmin = f64::INFINITY;
            for p in frame.chunks_exact(3) {
                let x = DVec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
                let q = plane.to_plane(x);
                let h = plane.height_of(x) as f32;
                zmin = zmin.min(f64::from(h));
                buffer.extend([q.x as f32, q.y as f32, h]);
            }
            buffer.push(0.0);
            self.pressure.centre_of_pressure(buffer, &self.field, zmin)
        };
        (hull, cop)
    }
}

impl Evaluator {
    /// Steps 1-4 of the module doc for `motion` (already resampled) on
    /// `self.ground`.
    pub(super) fn evaluate_on_ground(
        &self,
        motion: &Motion,
        inputs: &FrameInputs<'_>,
        mass: &MassModel,
        source_fps: f64,
    ) -> Result<SequenceResult, Error> {
        let p = &self.protocol;
        let ground = &self.ground;
        let frames = motion.frame_count();
        let segmentation = motion.segmentation().ok_or(Error::MissingSegmentation)?;

        // 1. Heights, contact, own planes.
        let passes: Vec<GroundPass> = (0..frames)
            .into_par_iter()
            .map_init(Scratch::default, |scratch, t| {
                inputs.ground_pass(t, ground, scratch)
            })
            .collect();

        // 2. Fallback planes, in frame order.
        let mut planes = Vec::with_capacity(frames);
        let mut previous = ground.fallback_plane();
        for pass in &passes {
            let plane = pass.plane.unwrap_or(previous);
            planes.push(plane);
            previous = plane;
        }

        // 3. Hulls and CoPs in each frame's plane.
        let supports: Vec<(Option<ConvexHull2>, Option<DVec2>)> = (0..frames)
            .into_par_iter()
            .map_init(Vec::new, |buffer, t| {
                inputs.plane_pass(t, &planes[t], &passes[t].contacts, buffer)
            })
            .collect();

        // 4. ZMP, distances, residuals.
        let h = 1.0 / motion.fps();
        let origin = inputs.origin;
        let com_rel: Vec<DVec3> = passes.iter().map(|f| f.mass_moment / p.mass_kg).collect();
        let com_m: Vec<DVec3> = com_rel.iter().map(|c| *c + origin).collect();
        let mut zmp_world = vec![DVec3::ZERO; frames];
        for t in 1..frames - 1 {
            let accel = second_difference(com_rel[t - 1], com_rel[t], com_rel[t + 1], h);
            // As on flat ground (see `frame`).
            let hdot = (passes[t].pair_cross - passes[t - 1].pair_cross) / (h * h)
                - p.mass_kg * com_rel[t].cross(accel);
            let com = com_m[t];
            let plane = &planes[t];
            zmp_world[t] = if plane.is_horizontal() {
                // The flat formula with the CoM's height above the plane: for
                // z = 0 the very same operations as the flat path.
                let level = DVec3::new(com.x, com.y, com.z - plane.offset_m);
                zero_moment_point(
                    level,
                    accel,
                    hdot,
                    p.mass_kg,
                    p.gravity_m_s2,
                    p.zmp_denominator,
                )
                .extend(plane.offset_m)
            } else {
                zero_moment_point_on_plane(
                    com,
                    accel,
                    hdot,
                    p.mass_kg,
                    p.gravity_m_s2,
                    p.zmp_denominator,
                    plane,
                )
            };
        }
        // Edge padding copies the neighbour's ZMP point (METRICS.md 4); the
        // end frames measure it in their own plane.
        zmp_world[0] = zmp_world[1];
        zmp_world[frames - 1] = zmp_world[frames - 2];
        let zmp_plane: Vec<DVec2> = zmp_world
            .iter()
            .zip(&planes)
            .map(|(z, plane)| plane.to_plane(*z))
            .collect();
        let cop_plane: Vec<DVec2> = supports
            .iter()
            .zip(&planes)
            .zip(&com_m)
            .map(|(((_, cop), plane), g)| cop.unwrap_or_else(|| plane.to_plane(plane.project(*g))))
            .collect();
        let hull_distance = supports
            .iter()
            .zip(&zmp_plane)
            .map(|((hull, _), z)| {
                hull.as_ref().map_or(HullDistance::NO_HULL, |hull| {
                    signed_distance_to_hull(*z, hull)
                })
            })
            .collect();
        let residuals: Vec<f64> = (1..frames - 1)
            .map(|t| cop_plane[t].distance(zmp_plane[t]))
            .collect();

        let mut warnings = segmentation_warnings(segmentation);
        let foot_steps = foot_steps_on_ground(motion, ground, p.foot_contact_height_m);
        if foot_steps.is_none() {
            warnings.push(Warning::NoFootPoints);
        }
        let off_scene = passes.iter().filter(|f| f.off_scene).count();
        if off_scene > 0 {
            warnings.push(Warning::OffScene { frames: off_scene });
        }
        let series = FrameSeries {
            com_m,
            zmp_m: zmp_world.iter().map(|z| z.truncate()).collect(),
            cop_m: cop_plane
                .iter()
                .zip(&planes)
                .map(|(c, plane)| plane.from_plane(*c).truncate())
                .collect(),
            cop_from_pressure: supports.iter().map(|(_, cop)| cop.is_some()).collect(),
            hull_distance,
            hulls: supports.into_iter().map(|(hull, _)| hull).collect(),
            zmin_m: passes.iter().map(|f| f.zmin_m).collect(),
            contact_vertices: passes.iter().map(|f| f.contacts.len() as u32).collect(),
            foot_steps: foot_steps.unwrap_or_default(),
            support_planes: planes,
        };
        let stats = self.stats_with_residuals(&series, motion.fps(), &residuals);
        Ok(sequence_result(
            motion,
            source_fps,
            stats,
            series,
            mass,
            segmentation,
            warnings,
        ))
    }
}

/// The four foot points' steps with their heights above `ground` in place
/// of z (METRICS.md 8), or `None` without foot points.
fn foot_steps_on_ground(
    motion: &Motion,
    ground: &Ground,
    contact_height_m: f64,
) -> Option<Vec<[FootStep; 4]>> {
    let joints = motion.joints()?;
    let feet = motion.foot_points()?;
    let lifted: Vec<[[f64; 3]; 4]> = (0..motion.frame_count())
        .map(|t| {
            feet.0.map(|j| {
                let x = joints.position(t, j);
                [x.x, x.y, ground.height(x).height_m]
            })
        })
        .collect();
    Some(
        lifted
            .windows(2)
            .map(|w| [0, 1, 2, 3].map(|k| FootStep::between(w[0][k], w[1][k], contact_height_m)))
            .collect(),
    )
}
