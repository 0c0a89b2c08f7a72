//! The signed distance of the ZMP to the base of support (METRICS.md 6).

use glam::DVec2;

use crate::hull::ConvexHull2;

/// Distance of a point to a hull, as METRICS.md 6 defines it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullDistance {
    /// Signed distance (m): positive outside, negative inside, 0 on the
    /// boundary (and for frames without a hull).
    pub signed_m: f64,
    /// Distance when outside (m), 0 inside, on the boundary, or with no hull:
    /// `pos` of METRICS.md 6, averaged by the BoS-distance metric.
    pub outside_m: f64,
}

impl HullDistance {
    /// The distance of a frame with no hull: both zero (such frames count as
    /// unstable, since `signed` is not below 0).
    pub const NO_HULL: HullDistance = HullDistance {
        signed_m: 0.0,
        outside_m: 0.0,
    };
}

/// Signed distance of `point` to the CCW `hull`, edge by edge (METRICS.md 6):
/// for edge i the distance d_i to the segment and the sign s_i of
/// (point - closest) . n_i with the outward normal n_i; outside (any s_i > 0)
/// it is the smallest d_i among those edges, inside max_i(d_i s_i).
///
/// ```
/// use glam::DVec2;
/// use humos_core::hull::ConvexHull2;
/// use humos_core::support::signed_distance_to_hull;
/// let mut pts = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
/// let square = ConvexHull2::from_points(&mut pts).unwrap();
/// assert_eq!(signed_distance_to_hull(DVec2::new(0.5, 0.25), &square).signed_m, -0.25);
/// assert_eq!(signed_distance_to_hull(DVec2::new(1.5, 0.5), &square).outside_m, 0.5);
/// ```
pub fn signed_distance_to_hull(point: DVec2, hull: &ConvexHull2) -> HullDistance {
    let mut outside_min = f64::INFINITY;
    let mut inside_max = f64::NEG_INFINITY;
    for (a, b) in hull.edges() {
        let edge = b - a;
        let along = ((point - a).dot(edge) / edge.length_squared()).clamp(0.0, 1.0);
        let closest = a + along * edge;
        let d = point.distance(closest);
        let normal = DVec2::new(edge.y, -edge.x).normalize();
        let s = sign((point - closest).dot(normal));
        if s > 0.0 {
            outside_min = outside_min.min(d);
        }
        inside_max = inside_max.max(d * s);
    }
    if outside_min.is_finite() {
        HullDistance {
            signed_m: outside_min,
            outside_m: outside_min,
        }
    } else {
        HullDistance {
            signed_m: inside_max,
            outside_m: 0.0,
        }
    }
}

/// -1, 0 or 1 (unlike `f64::signum`, which is never 0).
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
