//! The solid-body fallback: a mesh of uniform density, for bodies whose
//! bones map to no body part (a quadruped, an unnamed rig).
//!
//! METRICS.md 1 needs the ten parts only to weigh the vertices; when the
//! parts cannot be known, the physically exact alternative is the centre of
//! mass of the solid the surface encloses, at uniform density. The surface
//! is first closed: vertices at the same position are welded (glTF and OBJ
//! exports split vertices at texture seams), and every boundary loop left
//! is capped with a complete fan to its centre (METRICS.md 2, complete fan).
//! The solid is then the signed sum of the tetrahedra (o, a, b, c) over the
//! closed triangles, o the mean of the vertices.
//!
//! **Lumped vertex masses.** Each tetrahedron's centroid is
//! (o + a + b + c) / 4, and o and the cap centres are means of vertices, so
//! the solid's centroid is a fixed linear combination of the vertex
//! positions: tetrahedron i (signed volume s_i) gives s_i / 4 to each of
//! a, b and c and s_i / 4 to o, spread evenly over all vertices (a cap
//! centre's share is spread over its loop). [`solid_vertex_weights`]
//! returns those weights, which sum to 1. Taken on frame 0 (as every mass
//! of METRICS.md 3 is), `sum w_v x_v` is the exact solid centroid on frame 0
//! and on any rigid motion of it; on a deforming mesh it follows the frame-0
//! lumping, and [`solid_centroid`] gives the exact value of any frame to
//! compare with. The same masses carry the ZMP's angular momentum
//! (METRICS.md 4). A weight can be negative where the surface folds inward;
//! the sums stay exact.

use std::collections::HashMap;

use glam::DVec3;

use crate::mesh::{Face, vertex};
use crate::volume::boundary_loops;

/// The closed surface of a mesh: its faces plus the cap fans of the loops
/// that remain open after welding coincident vertices.
struct ClosedSurface {
    /// Cap loops, in welded (representative) vertex ids.
    loops: Vec<Vec<u32>>,
}

impl ClosedSurface {
    fn new(positions: &[f32], faces: &[Face]) -> Self {
        let vertex_count = positions.len() / 3;
        let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(vertex_count);
        let representative: Vec<u32> = (0..vertex_count as u32)
            .map(|v| {
                let i = v as usize * 3;
                let key = [
                    positions[i].to_bits(),
                    positions[i + 1].to_bits(),
                    positions[i + 2].to_bits(),
                ];
                *first.entry(key).or_insert(v)
            })
            .collect();
        let welded: Vec<Face> = faces
            .iter()
            .map(|f| f.map(|v| representative[v as usize]))
            .filter(|[a, b, c]| a != b && b != c && a != c)
            .collect();
        Self {
            loops: boundary_loops(&welded),
        }
    }
}

/// Signed volume times 6 of the tetrahedron (o, a, b, c).
fn six_volume(o: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    (a - o).dot((b - o).cross(c - o))
}

/// Per-vertex weights whose weighted mean of the positions is the centroid
/// of the uniform solid enclosed by `faces` (module docs), and the solid's
/// volume (m^3, positive).
///
/// `positions` is flat `(V, 3)` (metres). Returns `None` when the enclosed
/// volume is zero (or not finite): a flat or empty surface has no solid.
///
/// ```
/// use humos_core::solid::solid_vertex_weights;
/// // A unit cube: volume 1 m^3; the weighted corners give its centre
/// // (0.5, 0.5, 0.5). (The weights themselves depend on how the square
/// // faces are split into triangles.)
/// let (positions, faces) = humos_core::mesh::unit_cube();
/// let (volume, weights) = solid_vertex_weights(&positions, &faces).unwrap();
/// assert!((volume - 1.0).abs() < 1e-12);
/// assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
/// let centre = weights.iter().enumerate().fold([0.0; 3], |mut c, (v, w)| {
///     (0..3).for_each(|k| c[k] += w * f64::from(positions[3 * v + k]));
///     c
/// });
/// assert!(centre.iter().all(|x| (x - 0.5).abs() < 1e-12));
/// ```
pub fn solid_vertex_weights(positions: &[f32], faces: &[Face]) -> Option<(f64, Vec<f64>)> {
    let vertex_count = positions.len() / 3;
    if vertex_count == 0 {
        return None;
    }
    let surface = ClosedSurface::new(positions, faces);
    let at = |v: u32| vertex(positions, v);
    let origin = (0..vertex_count as u32).map(at).sum::<DVec3>() / vertex_count as f64;
    let mut weights = vec![0.0f64; vertex_count];
    let mut origin_share = 0.0;
    let mut total = 0.0;
    for &[a, b, c] in faces {
        let s = six_volume(origin, at(a), at(b), at(c));
        total += s;
        origin_share += s;
        for v in [a, b, c] {
            weights[v as usize] += s;
        }
    }
    for ring in &surface.loops {
        let n = ring.len();
        let centre = ring.iter().map(|&v| at(v)).sum::<DVec3>() / n as f64;
        let mut centre_share = 0.0;
        for i in 0..n {
            let (b_i, b_next) = (ring[i], ring[(i + 1) % n]);
            let s = six_volume(origin, at(b_next), at(b_i), centre);
            total += s;
            origin_share += s;
            centre_share += s;
            weights[b_i as usize] += s;
            weights[b_next as usize] += s;
        }
        for &v in ring {
            weights[v as usize] += centre_share / n as f64;
        }
    }
    for w in &mut weights {
        *w += origin_share / vertex_count as f64;
    }
    // Each tetrahedron's four corners take a quarter each: sum s / (4 sum s).
    let scale = 1.0 / (4.0 * total);
    if !(total.abs() > 0.0 && scale.is_finite()) {
        return None;
    }
    weights.iter_mut().for_each(|w| *w *= scale);
    Some((total.abs() / 6.0, weights))
}

/// The exact centroid (metres) and volume (m^3) of the uniform solid
/// enclosed by `faces` at `positions` (flat `(V, 3)`), closed as the module
/// docs say. `None` for a surface that encloses no volume.
///
/// ```
/// use humos_core::solid::solid_centroid;
/// let (positions, faces) = humos_core::mesh::unit_cube();
/// let (volume, centroid) = solid_centroid(&positions, &faces).unwrap();
/// assert!((volume - 1.0).abs() < 1e-12);
/// assert!((centroid - glam::DVec3::splat(0.5)).length() < 1e-12);
/// ```
pub fn solid_centroid(positions: &[f32], faces: &[Face]) -> Option<(f64, DVec3)> {
    let vertex_count = positions.len() / 3;
    if vertex_count == 0 {
        return None;
    }
    let surface = ClosedSurface::new(positions, faces);
    let at = |v: u32| vertex(positions, v);
    let origin = (0..vertex_count as u32).map(at).sum::<DVec3>() / vertex_count as f64;
    let mut total = 0.0;
    let mut moment = DVec3::ZERO;
    let mut add = |a: DVec3, b: DVec3, c: DVec3| {
        let s = six_volume(origin, a, b, c);
        total += s;
        moment += s * (origin + a + b + c) / 4.0;
    };
    for &[a, b, c] in faces {
        add(at(a), at(b), at(c));
    }
    for ring in &surface.loops {
        let n = ring.len();
        let centre = ring.iter().map(|&v| at(v)).sum::<DVec3>() / n as f64;
        for i in 0..n {
            add(at(ring[(i + 1) % n]), at(ring[i]), centre);
        }
    }
    let centroid = moment / total;
    (total.abs() > 0.0 && centroid.is_finite()).then(|| (total.abs() / 6.0, centroid))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An open box (the cube without its top) is capped: same as the cube.
    #[test]
    fn open_box_is_capped_and_exact() {
        let (positions, faces) = crate::mesh::unit_cube();
        // Drop the two faces with all vertices at z = 1.
        let open: Vec<Face> = faces
            .iter()
            .copied()
            .filter(|f| !f.iter().all(|&v| positions[v as usize * 3 + 2] == 1.0))
            .collect();
        assert_eq!(open.len(), faces.len() - 2);
        let (volume, centroid) = solid_centroid(&positions, &open).expect("a solid");
        assert!((volume - 1.0).abs() < 1e-12, "{volume}");
        assert!((centroid - DVec3::splat(0.5)).length() < 1e-12);
        // Lumped weights give the same centroid, on a shifted, stretched box.
        let moved: Vec<f32> = positions
            .chunks_exact(3)
            .flat_map(|p| [p[0] * 2.0 + 3.0, p[1] - 1.0, p[2] * 0.5 + p[0]])
            .collect();
        let (_, weights) = solid_vertex_weights(&moved, &open).expect("a solid");
        let lumped: DVec3 = weights
            .iter()
            .enumerate()
            .map(|(v, w)| *w * vertex(&moved, v as u32))
            .sum();
        let (_, exact) = solid_centroid(&moved, &open).expect("a solid");
        assert!((lumped - exact).length() < 1e-12, "{lumped} vs {exact}");
        assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    /// A flat surface encloses nothing.
    #[test]
    fn flat_surface_has_no_solid() {
        let positions = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        assert!(solid_vertex_weights(&positions, &[[0, 1, 2]]).is_none());
    }
}
