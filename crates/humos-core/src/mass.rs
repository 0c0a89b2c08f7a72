//! Per-vertex mass and the centre of mass (METRICS.md 3).
//!
//! Each vertex carries `w_v = vol[p(v)] / n[p(v)]`: its part's volume shared
//! among the part's vertices (the authors' code; the paper's equation 1 omits
//! the division). Scaled so the weights sum to the body mass m, they are the
//! point masses `m_v` of the ZMP's angular momentum.
//!
//! A [`SegmentationSource::SolidBody`] segmentation (a rig whose bones map to
//! no part) is weighed instead as the uniform solid the closed mesh encloses
//! ([`crate::solid`]): exact for the CoM on frame 0.

use glam::DVec3;

use crate::error::Error;
use crate::mesh::{Face, vertex};
use crate::segmentation::{Part, Segmentation, SegmentationSource};
use crate::volume::{CapFan, part_volume};

/// The body's mass distribution, fixed for a sequence from its frame 0.
#[derive(Debug, Clone, PartialEq)]
pub struct MassModel {
    part_volumes_m3: [f64; 10],
    vertex_mass_kg: Vec<f64>,
    mass_kg: f64,
}

impl MassModel {
    /// Part volumes from `rest_positions` (flat `(V, 3)`, metres: frame 0 of
    /// the sequence), closed with `fan`, and the vertex masses summing to
    /// `mass_kg`. A [`SegmentationSource::SolidBody`] segmentation is
    /// weighed by [`MassModel::solid`] instead (`fan` does not apply: the
    /// solid is closed with complete fans).
    ///
    /// # Errors
    /// [`Error::ZeroMass`] if every part has zero volume.
    pub fn new(
        rest_positions: &[f32],
        segmentation: &Segmentation,
        fan: CapFan,
        mass_kg: f64,
    ) -> Result<Self, Error> {
        if segmentation.source() == SegmentationSource::SolidBody {
            return Self::solid(
                rest_positions,
                &segmentation.part(Part::Torso).faces,
                mass_kg,
            );
        }
        let mut part_volumes_m3 = [0.0; 10];
        for part in Part::ALL {
            part_volumes_m3[part.index()] =
                part_volume(rest_positions, segmentation.part(part), fan);
        }
        let per_vertex: Vec<f64> = Part::ALL
            .iter()
            .map(|&p| {
                let n = segmentation.part(p).vertices.len();
                if n == 0 {
                    0.0
                } else {
                    part_volumes_m3[p.index()] / n as f64
                }
            })
            .collect();
        let weights: Vec<f64> = (0..segmentation.vertex_count())
            .map(|v| {
                segmentation
                    .vertex_part(v)
                    .map_or(0.0, |p| per_vertex[p.index()])
            })
            .collect();
        let total: f64 = weights.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            return Err(Error::ZeroMass);
        }
        let vertex_mass_kg = weights.iter().map(|w| w / total * mass_kg).collect();
        Ok(Self {
            part_volumes_m3,
            vertex_mass_kg,
            mass_kg,
        })
    }

    /// The uniform solid enclosed by `faces` at `rest_positions` (flat
    /// `(V, 3)`, metres: frame 0), its mass `mass_kg` lumped onto the
    /// vertices so that `sum m_v x_v / m` is the solid's exact centroid
    /// ([`crate::solid::solid_vertex_weights`]); the whole volume is
    /// reported as the torso's.
    ///
    /// # Errors
    /// [`Error::ZeroMass`] if the surface encloses no volume.
    pub fn solid(rest_positions: &[f32], faces: &[Face], mass_kg: f64) -> Result<Self, Error> {
        let (volume_m3, weights) =
            crate::solid::solid_vertex_weights(rest_positions, faces).ok_or(Error::ZeroMass)?;
        let mut part_volumes_m3 = [0.0; 10];
        part_volumes_m3[Part::Torso.index()] = volume_m3;
        Ok(Self {
            part_volumes_m3,
            vertex_mass_kg: weights.iter().map(|w| w * mass_kg).collect(),
            mass_kg,
        })
    }

    /// Volume of each part (m^3), indexed by [`Part::index`].
    pub fn part_volumes_m3(&self) -> &[f64; 10] {
        &self.part_volumes_m3
    }

    /// Sum of the part volumes (m^3).
    pub fn body_volume_m3(&self) -> f64 {
        self.part_volumes_m3.iter().sum()
    }

    /// Point mass of every vertex (kg); they sum to [`MassModel::mass_kg`].
    pub fn vertex_mass_kg(&self) -> &[f64] {
        &self.vertex_mass_kg
    }

    /// Total body mass m (kg).
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Centre of mass `G = sum m_v x_v / m` of one frame (flat `(V, 3)`,
    /// metres, z up). The evaluation pipeline computes the same sum fused with
    /// its other per-frame work; this is the plain definition.
    pub fn centre_of_mass(&self, positions: &[f32]) -> DVec3 {
        let moment: DVec3 = self
            .vertex_mass_kg
            .iter()
            .enumerate()
            .map(|(v, &m)| m * vertex(positions, v as u32))
            .sum();
        moment / self.mass_kg
    }
}
