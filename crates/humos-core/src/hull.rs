//! The 2-D convex hull of the contact vertices: the base of support
//! (METRICS.md 6). Points are (x, y) in metres on the ground plane.
//!
//! Andrew's monotone chain, O(n log n). Written here rather than taken from
//! `geo` (which would bring its whole geometry stack for one function) or
//! `parry2d` (f32 by default, glam version pin): it is thirty lines, exact in
//! its predicates for our f32-derived coordinates, and tested below.

use glam::DVec2;

/// A convex polygon, counter-clockwise, at least three vertices, no three
/// consecutive vertices collinear.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexHull2 {
    vertices: Vec<DVec2>,
}

/// Twice the signed area of (o, a, b): positive when o -> a -> b turns left.
#[inline]
fn turn(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

impl ConvexHull2 {
    /// The convex hull of `points` (reordered in place), counter-clockwise,
    /// starting at the lowest-x (then lowest-y) point. `None` for fewer than
    /// three distinct points or all points collinear ("no hull").
    ///
    /// ```
    /// use glam::DVec2;
    /// use humos_core::hull::ConvexHull2;
    /// let mut square = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.5), (0.5, 0.0)]
    ///     .map(|(x, y)| DVec2::new(x, y));
    /// let hull = ConvexHull2::from_points(&mut square).unwrap();
    /// assert_eq!(hull.vertices().len(), 4);
    /// assert_eq!(hull.area(), 1.0);
    /// ```
    pub fn from_points(points: &mut [DVec2]) -> Option<Self> {
        if points.len() < 3 {
            return None;
        }
        points.sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        let mut hull: Vec<DVec2> = Vec::with_capacity(points.len() + 1);
        // Lower chain, then upper chain; `<= 0` drops collinear points.
        for &p in points.iter() {
            while hull.len() >= 2 && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        let lower_len = hull.len() + 1;
        for &p in points.iter().rev().skip(1) {
            while hull.len() >= lower_len
                && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop(); // the first point, reached again
        (hull.len() >= 3).then_some(Self { vertices: hull })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// Area (m^2, positive).
    pub fn area(&self) -> f64 {
        let n = self.vertices.len();
        (0..n)
            .map(|i| self.vertices[i].perp_dot(self.vertices[(i + 1) % n]))
            .sum::<f64>()
            / 2.0
    }

    /// The edges (h_i, h_{i+1}), wrapping around.
    pub fn edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hull_of(points: &[(f64, f64)]) -> Option<Vec<(f64, f64)>> {
        let mut p: Vec<DVec2> = points.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        ConvexHull2::from_points(&mut p).map(|h| h.vertices().iter().map(|v| (v.x, v.y)).collect())
    }

    #[test]
    fn square_with_inner_edge_and_duplicate_points_is_its_four_corners_ccw() {
        let pts = [
            (1.0, 1.0),
            (0.0, 0.0),
            (0.5, 0.5),
            (1.0, 0.0),
            (0.0, 1.0),
            (0.5, 0.0),
            (1.0, 0.5),
            (0.0, 0.0),
            (0.25, 0.75),
        ];
        assert_eq!(
            hull_of(&pts),
            Some(vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
        );
    }

    #[test]
    fn fewer_than_three_or_collinear_points_have_no_hull() {
        assert_eq!(hull_of(&[(0.0, 0.0), (1.0, 1.0)]), None);
        assert_eq!(
            hull_of(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (0.5, 0.5)]),
            None
        );
        assert_eq!(hull_of(&[(3.0, 3.0), (3.0, 3.0), (3.0, 3.0)]), None);
    }

    #[test]
    fn hull_contains_every_input_point() {
        // A deterministic pseudo-random cloud (LCG): every point is inside or
        // on the hull, i.e. to the left of or on every CCW edge.
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut pts: Vec<DVec2> = (0..500).map(|_| DVec2::new(next(), next())).collect();
        let copy = pts.clone();
        let hull = ConvexHull2::from_points(&mut pts).expect("a cloud has a hull");
        for p in copy {
            for (a, b) in hull.edges() {
                assert!(turn(a, b, p) >= -1e-15);
            }
        }
        assert!(hull.area() > 0.9 && hull.area() < 1.0);
    }
}
