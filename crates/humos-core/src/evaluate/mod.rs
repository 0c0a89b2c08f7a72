//! The pipeline: a [`Motion`] and a [`Protocol`] in, a [`SequenceResult`] out.
//!
//! 1. Resample to the protocol's rate (METRICS.md 0).
//! 2. On frame 0: part volumes and vertex masses (2, 3), pressure samples (5).
//! 3. One pass per frame, in parallel over frames ([`frame`]): the mass
//!    moment (CoM), the angular-momentum pair sum (ZMP), z_min, the contact
//!    hull (6) and the pressure CoP (5). Each frame's numbers depend on that
//!    frame alone, so any thread count gives the same bits.
//! 4. In frame order: CoM, ZMP with edge padding (4), hull distances (6),
//!    foot steps and the table metrics (7).
//!
//! On uneven ground (any ground but the plane z = 0, METRICS.md 8) step 3
//! also takes every vertex's height above the ground and fits the frame's
//! support plane, and ZMP, CoP and hull live in that plane
//! (`evaluate/uneven.rs`); the plane z = 0 keeps the code path above
//! unchanged.

mod frame;
mod uneven;

use std::sync::Arc;

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use crate::contact::ContactRule;
use crate::error::Error;
use crate::ground::Ground;
use crate::mass::MassModel;
use crate::metrics::{DynamicsStats, FootStep, GroundStats, SkateStats, StabilityStats};
use crate::motion::Motion;
use crate::pressure::{PressureField, PressureSurface};
use crate::protocol::Protocol;
use crate::resample::resample;
use crate::result::{FrameSeries, SequenceResult, SequenceStats, Warning};
use crate::sampling::{SurfaceSample, sample_surface, validate_samples};
use crate::support::{HullDistance, signed_distance_to_hull};
use crate::zmp::{second_difference, zero_moment_point};

use frame::{FrameInputs, FramePass};

/// Evaluates motions under one protocol. Cheap to clone and share across
/// threads; reuse one for a batch.
#[derive(Debug, Clone)]
pub struct Evaluator {
    protocol: Protocol,
    pressure_samples: Option<Arc<[SurfaceSample]>>,
    ground: Ground,
}

/// Evaluates `motion` under `protocol`: shorthand for
/// `Evaluator::new(protocol.clone())?.evaluate(motion)`.
///
/// # Errors
/// See [`Evaluator::evaluate`].
pub fn evaluate(motion: &Motion, protocol: &Protocol) -> Result<SequenceResult, Error> {
    Evaluator::new(protocol.clone())?.evaluate(motion)
}

impl Evaluator {
    /// An evaluator for `protocol`.
    ///
    /// # Errors
    /// A protocol parameter out of range.
    pub fn new(protocol: Protocol) -> Result<Self, Error> {
        protocol.validate()?;
        Ok(Self {
            protocol,
            pressure_samples: None,
            ground: Ground::FLAT,
        })
    }

    /// Evaluates on `ground` instead of the plane z = 0 (METRICS.md 8). A
    /// scene is shared, not copied: one [`Ground::Scene`] (and its BVH)
    /// serves every motion and thread.
    ///
    /// # Errors
    /// A plane height that is NaN or infinite.
    pub fn with_ground(mut self, ground: Ground) -> Result<Self, Error> {
        ground.validate()?;
        self.ground = ground;
        Ok(self)
    }

    /// The ground motions are evaluated on.
    pub fn ground(&self) -> &Ground {
        &self.ground
    }

    /// Uses these pressure points (face + barycentrics) instead of drawing
    /// `protocol.pressure_points` from the seed; they must fit every mesh
    /// evaluated.
    pub fn with_pressure_samples(mut self, samples: Vec<SurfaceSample>) -> Self {
        self.pressure_samples = Some(samples.into());
        self
    }

    /// The protocol.
    pub fn protocol(&self) -> &Protocol {
        &self.protocol
    }

    /// Evaluates one motion.
    ///
    /// # Errors
    /// Fewer than 3 frames at the evaluation rate, no segmentation, a body
    /// with no volume, a surface with no area, or pressure samples that do
    /// not fit the mesh.
    pub fn evaluate(&self, motion: &Motion) -> Result<SequenceResult, Error> {
        let p = &self.protocol;
        let source_fps = motion.fps();
        let motion = match p.eval_fps {
            Some(fps) => resample(motion, fps),
            None => std::borrow::Cow::Borrowed(motion),
        };
        let frames = motion.frame_count();
        if frames < 3 {
            return Err(Error::TooFewFrames { frames });
        }
        let segmentation = motion.segmentation().ok_or(Error::MissingSegmentation)?;
        let rest = motion.frame(0);
        // The two per-sequence set-ups are independent: run them side by side.
        let (mass, pressure) = rayon::join(
            || MassModel::new(rest, segmentation, p.cap_fan, p.mass_kg),
            || self.pressure_surface(&motion),
        );
        let (mass, pressure) = (mass?, pressure?);
        let field = PressureField {
            alpha: p.pressure_alpha,
            gamma: p.pressure_gamma,
            min_pressure: p.cop_min_pressure,
        };
        let inputs = FrameInputs {
            motion: &motion,
            vertex_mass_kg: mass.vertex_mass_kg(),
            origin: horizontal_centre(rest),
            contact: ContactRule {
                height_m: p.contact_height_m,
                displacement_m: p.contact_displacement_m,
            },
            pressure: &pressure,
            field,
        };
        if !self.ground.is_flat() {
            return self.evaluate_on_ground(&motion, &inputs, &mass, source_fps);
        }
        let passes: Vec<FramePass> = (0..frames)
            .into_par_iter()
            .map_init(Vec::new, |scratch, t| inputs.pass(t, scratch))
            .collect();

        let mut warnings = segmentation_warnings(segmentation);
        let foot_steps = foot_steps(&motion, p.foot_contact_height_m);
        if foot_steps.is_none() {
            warnings.push(Warning::NoFootPoints);
        }
        let series = self.series(passes, inputs.origin, motion.fps(), foot_steps);
        let stats = self.stats(&series, motion.fps());
        Ok(sequence_result(
            &motion,
            source_fps,
            stats,
            series,
            &mass,
            segmentation,
            warnings,
        ))
    }

    /// The pressure samples of `motion`: the user's, or drawn on frame 0.
    fn pressure_surface(&self, motion: &Motion) -> Result<PressureSurface, Error> {
        let p = &self.protocol;
        let drawn;
        let samples: &[SurfaceSample] = match &self.pressure_samples {
            Some(given) => {
                validate_samples(given, motion.faces().len())?;
                given
            }
            None => {
                drawn = sample_surface(
                    motion.frame(0),
                    motion.faces(),
                    p.pressure_points,
                    p.pressure_seed,
                )?;
                &drawn
            }
        };
        Ok(PressureSurface::new(
            samples,
            motion.faces(),
            motion.vertex_count(),
        ))
    }

    /// CoM, ZMP, CoP and hull distances from the per-frame passes (consumed).
    fn series(
        &self,
        passes: Vec<FramePass>,
        origin: DVec3,
        fps: f64,
        foot_steps: Option<Vec<[FootStep; 4]>>,
    ) -> FrameSeries {
        let p = &self.protocol;
        let frames = passes.len();
        let h = 1.0 / fps;
        // Relative to `origin` (see `FrameInputs::origin`).
        let com_rel: Vec<DVec3> = passes.iter().map(|f| f.mass_moment / p.mass_kg).collect();
        let mut zmp = vec![DVec2::ZERO; frames];
        for t in 1..frames - 1 {
            let accel = second_difference(com_rel[t - 1], com_rel[t], com_rel[t + 1], h);
            // Hdot = sum m_v r_v x a_v - m R x a_G, with
            // sum m_v r_v x a_v = (C_t - C_{t-1}) / h^2 (see `frame`).
            let hdot = (passes[t].pair_cross - passes[t - 1].pair_cross) / (h * h)
                - p.mass_kg * com_rel[t].cross(accel);
            let com = com_rel[t] + origin;
            zmp[t] = zero_moment_point(
                com,
                accel,
                hdot,
                p.mass_kg,
                p.gravity_m_s2,
                p.zmp_denominator,
            );
        }
        zmp[0] = zmp[1];
        zmp[frames - 1] = zmp[frames - 2];
        let com_m: Vec<DVec3> = com_rel.iter().map(|c| *c + origin).collect();
        let cop_m = passes
            .iter()
            .zip(&com_m)
            .map(|(f, g)| f.cop.unwrap_or(g.truncate()))
            .collect();
        let hull_distance = passes
            .iter()
            .zip(&zmp)
            .map(|(f, z)| {
                f.hull.as_ref().map_or(HullDistance::NO_HULL, |hull| {
                    signed_distance_to_hull(*z, hull)
                })
            })
            .collect();
        FrameSeries {
            com_m,
            zmp_m: zmp,
            cop_m,
            cop_from_pressure: passes.iter().map(|f| f.cop.is_some()).collect(),
            zmin_m: passes.iter().map(|f| f.zmin_m).collect(),
            contact_vertices: passes.iter().map(|f| f.contact_vertices).collect(),
            // The hulls move into the series (no copy of every polygon).
            hulls: passes.into_iter().map(|f| f.hull).collect(),
            hull_distance,
            foot_steps: foot_steps.unwrap_or_default(),
            support_planes: Vec::new(),
        }
    }

    fn stats(&self, series: &FrameSeries, fps: f64) -> SequenceStats {
        let frames = series.zmin_m.len();
        let residuals: Vec<f64> = (1..frames - 1)
            .map(|t| series.cop_m[t].distance(series.zmp_m[t]))
            .collect();
        self.stats_with_residuals(series, fps, &residuals)
    }

    /// The statistics of `series`, with the centre frames' |CoP - ZMP|
    /// `residuals` (m) given.
    fn stats_with_residuals(
        &self,
        series: &FrameSeries,
        fps: f64,
        residuals: &[f64],
    ) -> SequenceStats {
        let p = &self.protocol;
        let steps: Vec<FootStep> = series.foot_steps.iter().flatten().copied().collect();
        SequenceStats {
            ground: GroundStats::from_zmin(&series.zmin_m, p.ground_band_m),
            skate: (!series.foot_steps.is_empty()).then(|| SkateStats::from_steps(&steps, fps)),
            stability: StabilityStats::from_distances(&series.hull_distance),
            dynamics: DynamicsStats::from_residuals(residuals, p.gmof_rho),
        }
    }
}

/// The warnings a segmentation gives: empty parts, unassigned faces.
/// The result of one evaluated sequence, flat ground or scene: `motion` is
/// the evaluated (resampled) motion, `source_fps` the rate it came at.
fn sequence_result(
    motion: &Motion,
    source_fps: f64,
    stats: SequenceStats,
    series: FrameSeries,
    mass: &MassModel,
    segmentation: &crate::Segmentation,
    warnings: Vec<Warning>,
) -> SequenceResult {
    SequenceResult {
        frames: motion.frame_count(),
        fps: motion.fps(),
        source_fps,
        metrics: stats.metrics(),
        stats,
        series,
        part_volumes_m3: *mass.part_volumes_m3(),
        segmentation: segmentation.source(),
        warnings,
    }
}

fn segmentation_warnings(segmentation: &crate::Segmentation) -> Vec<Warning> {
    let mut warnings = Vec::new();
    let empty = segmentation.empty_parts();
    if !empty.is_empty() {
        warnings.push(Warning::EmptyParts(empty));
    }
    if segmentation.unassigned_faces() > 0 {
        warnings.push(Warning::UnassignedFaces(segmentation.unassigned_faces()));
    }
    warnings
}

/// Mean xy of a frame's vertices, at z = 0: the origin the per-frame sums are
/// taken about, which keeps them small for motions far from the world origin.
fn horizontal_centre(frame: &[f32]) -> DVec3 {
    let n = (frame.len() / 3).max(1) as f64;
    let (x, y) = frame.chunks_exact(3).fold((0.0, 0.0), |(x, y), p| {
        (x + f64::from(p[0]), y + f64::from(p[1]))
    });
    DVec3::new(x / n, y / n, 0.0)
}

/// The four foot points' steps over every adjacent frame pair, or `None`
/// without foot points.
fn foot_steps(motion: &Motion, contact_height_m: f64) -> Option<Vec<[FootStep; 4]>> {
    let joints = motion.joints()?;
    let feet = motion.foot_points()?;
    Some(
        (0..motion.frame_count() - 1)
            .map(|t| {
                feet.0.map(|j| {
                    FootStep::between(
                        joints.position(t, j).to_array(),
                        joints.position(t + 1, j).to_array(),
                        contact_height_m,
                    )
                })
            })
            .collect(),
    )
}
