//! A static triangle mesh as ground, under an obvhs BVH.

use std::time::Duration;

use glam::{DVec2, DVec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::aabb::Aabb;
use obvhs::bvh2::Bvh2;
use obvhs::bvh2::builder::build_bvh2;

use super::{GroundError, GroundHeight};

/// A triangle as the vertical line query needs it (f64, z up): its first
/// corner, its two edges and the inverse of its signed xy area (x2).
#[derive(Debug, Clone, Copy)]
struct ColumnTriangle {
    a: DVec3,
    e1: DVec3,
    e2: DVec3,
    inv_det: f64,
}

/// Barycentric slack (dimensionless) of the inside test, so that a vertical
/// line through a shared edge or corner hits at least one of its triangles
/// despite rounding (no cracks between neighbouring triangles).
const EDGE_SLACK: f64 = 1e-12;

/// Triangles whose xy projection is thinner than this fraction of their edge
/// lengths' product (steeper than about 89.99999 degrees) are walls: a
/// vertical line cannot hit them, so they stay out of the BVH.
const WALL_SINE: f64 = 1e-12;

impl ColumnTriangle {
    /// The triangle, or `None` for a wall or a degenerate triangle.
    fn new([a, b, c]: [DVec3; 3]) -> Option<Self> {
        let (e1, e2) = (b - a, c - a);
        let det = e1.truncate().perp_dot(e2.truncate());
        let scale = e1.length() * e2.length();
        (det.abs() > WALL_SINE * scale && scale > 0.0).then(|| Self {
            a,
            e1,
            e2,
            inv_det: 1.0 / det,
        })
    }

    /// Where the vertical line through `q` crosses the triangle: the surface
    /// height z (m) and whether the triangle faces up (counter-clockwise
    /// seen from above, outward normal with +z). `None` if it misses.
    #[inline]
    fn cross(&self, q: DVec2) -> Option<(f64, bool)> {
        let d = q - self.a.truncate();
        let s = d.perp_dot(self.e2.truncate()) * self.inv_det;
        let t = self.e1.truncate().perp_dot(d) * self.inv_det;
        if s >= -EDGE_SLACK && t >= -EDGE_SLACK && s + t <= 1.0 + EDGE_SLACK {
            Some((self.a.z + s * self.e1.z + t * self.e2.z, self.inv_det > 0.0))
        } else {
            None
        }
    }

    /// The padded f32 box the BVH holds: wide enough that rounding a query
    /// point to f32 never moves it out of a box its triangle can hit.
    fn aabb(&self) -> Aabb {
        let corners = [self.a, self.a + self.e1, self.a + self.e2];
        let lo = corners.iter().fold(DVec3::INFINITY, |m, c| m.min(*c));
        let hi = corners.iter().fold(DVec3::NEG_INFINITY, |m, c| m.max(*c));
        let pad = |x: DVec3| 1e-6 * (DVec3::ONE + x.abs());
        Aabb::new(
            (lo - pad(lo)).as_vec3().into(),
            (hi + pad(hi)).as_vec3().into(),
        )
    }
}

/// A static scene mesh as ground (z up, metres): its non-vertical triangles
/// under a BVH (obvhs, PLOC builder) built once in [`SceneGround::new`] and
/// only read afterwards, so one scene serves every thread and every file of
/// a batch (share it in an `Arc`, as [`super::Ground::Scene`] does).
///
/// The BVH boxes are f32 (padded); every intersection is computed in f64 on
/// the triangles as given, so a plane z = H given as a mesh yields heights
/// `z - H` exactly as the plane does.
#[derive(Clone)]
pub struct SceneGround {
    bvh: Bvh2,
    /// The BVH's triangles, in its primitive order.
    triangles: Vec<ColumnTriangle>,
    triangle_count: usize,
    floor_z_m: f64,
    min_m: DVec3,
    max_m: DVec3,
}

impl std::fmt::Debug for SceneGround {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneGround")
            .field("triangle_count", &self.triangle_count)
            .field("walkable_triangles", &self.triangles.len())
            .field("floor_z_m", &self.floor_z_m)
            .field("min_m", &self.min_m)
            .field("max_m", &self.max_m)
            .finish_non_exhaustive()
    }
}

impl SceneGround {
    /// The scene of `triangles` (each three corners, z up, metres; winding
    /// counter-clockwise seen from outside, as glTF and OBJ define front
    /// faces). Vertical and degenerate triangles are kept in the count but
    /// not in the BVH (no vertical line hits them).
    ///
    /// # Errors
    /// No triangles; a NaN or infinite coordinate; no triangle that is not
    /// vertical.
    pub fn new(triangles: &[[DVec3; 3]]) -> Result<Self, GroundError> {
        if triangles.is_empty() {
            return Err(GroundError::Empty);
        }
        let mut min_m = DVec3::INFINITY;
        let mut max_m = DVec3::NEG_INFINITY;
        let mut column = Vec::with_capacity(triangles.len());
        for (i, tri) in triangles.iter().enumerate() {
            if !tri.iter().all(|c| c.is_finite()) {
                return Err(GroundError::NotFinite { triangle: i });
            }
            for c in tri {
                min_m = min_m.min(*c);
                max_m = max_m.max(*c);
            }
            column.extend(ColumnTriangle::new(*tri));
        }
        if column.is_empty() {
            return Err(GroundError::NoWalkableTriangles {
                triangles: triangles.len(),
            });
        }
        let boxes: Vec<Aabb> = column.iter().map(ColumnTriangle::aabb).collect();
        let bvh = build_bvh2(
            &boxes,
            BvhBuildParams::medium_build(),
            &mut Duration::default(),
        );
        // Lay the triangles out in the BVH's order: leaves index them directly.
        let ordered = bvh
            .primitive_indices
            .iter()
            .map(|&i| column[i as usize])
            .collect();
        Ok(Self {
            bvh,
            triangles: ordered,
            triangle_count: triangles.len(),
            floor_z_m: min_m.z,
            min_m,
            max_m,
        })
    }

    /// Triangles given (vertical ones included).
    pub fn triangle_count(&self) -> usize {
        self.triangle_count
    }

    /// Triangles a vertical line can hit (those in the BVH).
    pub fn walkable_triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The scene's bounding box (min, max corners, m).
    pub fn bounds_m(&self) -> (DVec3, DVec3) {
        (self.min_m, self.max_m)
    }

    /// The height of the scene's lowest vertex (m): the floor plane that
    /// points off the scene (whose vertical line misses every triangle) are
    /// measured against.
    pub fn floor_z_m(&self) -> f64 {
        self.floor_z_m
    }

    /// The signed vertical height of `point` above the scene (METRICS.md 8),
    /// from the crossings of the vertical line through it with the scene
    /// (the ray down, -z, and the ray up, +z, cast in one BVH traversal):
    ///
    /// 1. **Inside.** If the nearest surface above the point (strictly above)
    ///    faces up — the point is on the inner side of a closed mesh, or
    ///    under a terrain — the point is below ground:
    ///    `h = -(distance up to that surface)`. Where several triangles
    ///    cross at that same height (a box resting on a floor), one facing
    ///    up is enough.
    /// 2. **Above.** Otherwise, with a surface below the point (or through
    ///    it), `h = distance down to the nearest one` (>= 0; 0 on the surface).
    /// 3. **Off the scene.** Otherwise (nothing below, and nothing or only a
    ///    downward-facing surface above), the height is measured to the
    ///    horizontal plane through the scene's lowest vertex,
    ///    `h = z - floor_z_m`, and [`GroundHeight::on_scene`] is `false`.
    ///
    /// Facing is the winding: counter-clockwise seen from above is facing up.
    ///
    /// ```
    /// use glam::DVec3;
    /// use humos_core::ground::SceneGround;
    /// // A 1 m square at z = 0.25, two triangles facing up.
    /// let (a, b, c, d) = (DVec3::new(0.0, 0.0, 0.25), DVec3::new(1.0, 0.0, 0.25),
    ///                     DVec3::new(1.0, 1.0, 0.25), DVec3::new(0.0, 1.0, 0.25));
    /// let scene = SceneGround::new(&[[a, b, c], [a, c, d]]).unwrap();
    /// assert_eq!(scene.height_above(DVec3::new(0.5, 0.5, 1.0)), Some(0.75));
    /// assert_eq!(scene.height_above(DVec3::new(0.5, 0.5, 0.125)), Some(-0.125)); // under it
    /// assert_eq!(scene.height_above(DVec3::new(5.0, 0.5, 1.0)), None); // off the scene
    /// assert_eq!(scene.height(DVec3::new(5.0, 0.5, 1.0)).height_m, 0.75); // to z = 0.25
    /// ```
    pub fn height(&self, point: DVec3) -> GroundHeight {
        let q = point.truncate();
        let z = point.z;
        let mut below = f64::NEG_INFINITY;
        let mut above = f64::INFINITY;
        let mut above_faces_up = false;
        let query = Aabb::new(
            Vec3A::new(q.x as f32, q.y as f32, f32::NEG_INFINITY),
            Vec3A::new(q.x as f32, q.y as f32, f32::INFINITY),
        );
        self.bvh.aabb_traverse(query, |bvh, node_index| {
            let node = &bvh.nodes[node_index as usize];
            let range = node.first_index as usize..(node.first_index + node.prim_count) as usize;
            for tri in &self.triangles[range] {
                if let Some((surface, faces_up)) = tri.cross(q) {
                    if surface <= z {
                        below = below.max(surface);
                    } else if surface < above {
                        above = surface;
                        above_faces_up = faces_up;
                    } else if surface == above {
                        above_faces_up |= faces_up;
                    }
                }
            }
            true
        });
        if above.is_finite() && above_faces_up {
            GroundHeight {
                height_m: z - above,
                on_scene: true,
            }
        } else if below.is_finite() {
            GroundHeight {
                height_m: z - below,
                on_scene: true,
            }
        } else {
            GroundHeight {
                height_m: z - self.floor_z_m,
                on_scene: false,
            }
        }
    }

    /// [`SceneGround::height`] in metres, or `None` off the scene (rule 3).
    pub fn height_above(&self, point: DVec3) -> Option<f64> {
        let h = self.height(point);
        h.on_scene.then_some(h.height_m)
    }

    /// The heights of every point of a flat `(N, 3)` buffer (z up, metres),
    /// appended to `out` in order: one frame's vertices in one call.
    pub fn heights(&self, positions: &[f32], out: &mut Vec<GroundHeight>) {
        out.extend(positions.chunks_exact(3).map(|p| {
            self.height(DVec3::new(
                f64::from(p[0]),
                f64::from(p[1]),
                f64::from(p[2]),
            ))
        }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed, outward-wound box from `lo` to `hi` (12 triangles).
    fn closed_box(lo: DVec3, hi: DVec3) -> Vec<[DVec3; 3]> {
        let c = |i: usize| {
            DVec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            )
        };
        let quads = [
            [0, 2, 3, 1], // bottom, facing down
            [4, 5, 7, 6], // top, facing up
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        quads
            .iter()
            .flat_map(|q| [[c(q[0]), c(q[1]), c(q[2])], [c(q[0]), c(q[2]), c(q[3])]])
            .collect()
    }

    #[test]
    fn a_closed_box_is_below_ground_inside_and_ground_on_top() {
        let scene =
            SceneGround::new(&closed_box(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.5))).expect("a box");
        assert_eq!(scene.walkable_triangle_count(), 4);
        assert_eq!(scene.height_above(DVec3::new(0.5, 0.5, 0.75)), Some(0.25));
        assert_eq!(scene.height_above(DVec3::new(0.5, 0.5, 0.5)), Some(0.0));
        assert_eq!(
            scene.height_above(DVec3::new(0.5, 0.5, 0.375)),
            Some(-0.125)
        );
        // On a shared diagonal and on a corner: still hit.
        assert_eq!(scene.height_above(DVec3::new(0.25, 0.25, 1.0)), Some(0.5));
        assert_eq!(scene.height_above(DVec3::new(1.0, 1.0, 1.0)), Some(0.5));
        // Under the box: the box's bottom faces down, nothing below: off scene.
        assert_eq!(scene.height_above(DVec3::new(0.5, 0.5, -1.0)), None);
        assert_eq!(scene.height(DVec3::new(0.5, 0.5, -1.0)).height_m, -1.0);
    }

    #[test]
    fn scenes_without_floor_are_errors() {
        assert_eq!(SceneGround::new(&[]).err(), Some(GroundError::Empty));
        let wall = [[DVec3::ZERO, DVec3::X, DVec3::new(0.0, 0.0, 1.0)]];
        assert_eq!(
            SceneGround::new(&wall).err(),
            Some(GroundError::NoWalkableTriangles { triangles: 1 })
        );
        let nan = [[DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 1.0, 0.0)]];
        assert_eq!(
            SceneGround::new(&nan).err(),
            Some(GroundError::NotFinite { triangle: 0 })
        );
    }
}
