//! Surface sample points for the pressure field (METRICS.md 5).
//!
//! A sample is a fixed barycentric combination of one face's vertices, drawn
//! once per sequence on frame 0 and carried along by the mesh. The default
//! draw is *stratified* area-weighted sampling: sample i falls in the face
//! whose slice of the cumulative surface area holds `(i + u_i) / N` of the
//! total, with a uniform point in the triangle. It is area-weighted like plain
//! sampling, has lower variance, needs no search, and comes out grouped by
//! face (cache-friendly). The random numbers are ChaCha8 from a fixed seed,
//! which is portable: the same seed gives the same sample on every machine.
//! Each sample takes two 64-bit draws: the first (53 bits) places it in its
//! stratum, the two 32-bit halves of the second give `(u, r)` and the
//! barycentrics `(1 - sqrt u, sqrt u (1 - r), sqrt u r)`.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

use crate::error::Error;
use crate::mesh::{Face, face_areas};

/// One pressure point: face `face` at barycentric weights `barycentric`
/// (non-negative, summing to 1, for the face's vertices in order).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSample {
    /// Face index.
    pub face: u32,
    /// Barycentric weights of the face's three vertices.
    pub barycentric: [f64; 3],
}

/// A uniform number in [0, 1) from 53 random bits.
fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Two uniform numbers in [0, 1) from the two 32-bit halves of `bits`.
fn unit_pair(bits: u64) -> (f64, f64) {
    let scale = 1.0 / (1u64 << 32) as f64;
    (
        (bits >> 32) as f64 * scale,
        (bits & 0xffff_ffff) as f64 * scale,
    )
}

/// `count` stratified, area-weighted surface samples of the mesh at
/// `positions` (flat `(V, 3)`), reproducible from `seed`.
///
/// # Errors
/// [`Error::ZeroArea`] if the surface has no area.
///
/// ```
/// let (positions, faces) = humos_core::mesh::unit_cube();
/// let samples = humos_core::sampling::sample_surface(&positions, &faces, 1200, 7).unwrap();
/// // Twelve triangles of equal area: a hundred samples each.
/// assert!(samples.iter().filter(|s| s.face == 0).count() == 100);
/// ```
pub fn sample_surface(
    positions: &[f32],
    faces: &[Face],
    count: usize,
    seed: u64,
) -> Result<Vec<SurfaceSample>, Error> {
    let areas = face_areas(positions, faces);
    let total: f64 = areas.iter().sum();
    if !(total > 0.0 && total.is_finite()) || faces.is_empty() {
        return Err(Error::ZeroArea);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut samples = Vec::with_capacity(count);
    let mut face = 0usize;
    let mut area_below = 0.0; // cumulative area of faces before `face`
    for i in 0..count {
        let target = (i as f64 + unit(rng.next_u64())) / count as f64 * total;
        while face + 1 < faces.len() && area_below + areas[face] <= target {
            area_below += areas[face];
            face += 1;
        }
        let (u, r) = unit_pair(rng.next_u64());
        let s = u.sqrt();
        samples.push(SurfaceSample {
            face: face as u32,
            barycentric: [1.0 - s, s * (1.0 - r), s * r],
        });
    }
    Ok(samples)
}

/// Checks user-supplied samples against a mesh with `face_count` faces.
///
/// # Errors
/// [`Error::PressureSample`] for a face out of range or barycentrics that are
/// negative, non-finite or do not sum to 1 (within 1e-6).
pub fn validate_samples(samples: &[SurfaceSample], face_count: usize) -> Result<(), Error> {
    for (index, s) in samples.iter().enumerate() {
        let problem = if s.face as usize >= face_count {
            Some(format!("face {} out of range ({face_count} faces)", s.face))
        } else if s.barycentric.iter().any(|b| !b.is_finite() || *b < -1e-9)
            || (s.barycentric.iter().sum::<f64>() - 1.0).abs() > 1e-6
        {
            Some(format!(
                "barycentrics {:?} are not non-negative weights summing to 1",
                s.barycentric
            ))
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(Error::PressureSample { index, problem });
        }
    }
    Ok(())
}
