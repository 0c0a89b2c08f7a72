//! The support plane of a frame: where its ZMP, CoP and base of support live.

use glam::{DVec2, DVec3};

/// A plane `normal . x = offset_m` with a unit `normal` pointing up
/// (`normal.z > 0`), and the orthonormal in-plane basis (u, v) its 2-D
/// coordinates use: `u = normalize(y x normal)`, `v = normal x u`. For the
/// horizontal plane, u = x and v = y exactly, so 2-D plane coordinates are
/// world (x, y) bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPlane {
    /// Unit normal, pointing up.
    pub normal: DVec3,
    /// Signed distance of the plane from the world origin along `normal` (m).
    pub offset_m: f64,
    u: DVec3,
    v: DVec3,
}

impl SupportPlane {
    /// The plane z = 0.
    pub const FLAT: SupportPlane = SupportPlane {
        normal: DVec3::Z,
        offset_m: 0.0,
        u: DVec3::X,
        v: DVec3::Y,
    };

    /// The horizontal plane z = `height_m`.
    pub fn horizontal(height_m: f64) -> Self {
        Self {
            offset_m: height_m,
            ..Self::FLAT
        }
    }

    /// The plane through `point` with normal `normal` (any length, flipped to
    /// point up). `None` for a zero, non-finite or horizontal normal
    /// (`normal.z == 0`: a vertical plane cannot support anything).
    pub fn through(point: DVec3, normal: DVec3) -> Option<Self> {
        let n = normal.try_normalize()?;
        let n = if n.z < 0.0 { -n } else { n };
        if n.z <= 0.0 {
            return None;
        }
        // `+ 0.0` turns -0.0 into 0.0, so that a horizontal fit is FLAT's basis.
        let n = DVec3::new(n.x + 0.0, n.y + 0.0, n.z);
        if n.x == 0.0 && n.y == 0.0 {
            return Some(Self::horizontal(point.z));
        }
        let u = DVec3::Y.cross(n).normalize();
        let v = n.cross(u);
        Some(Self {
            normal: n,
            offset_m: n.dot(point),
            u,
            v,
        })
    }

    /// The least-squares plane through `points` (m), minimising vertical
    /// residuals: `z = z0 + a (x - x0) + b (y - y0)` about the points' mean.
    /// Offsets are taken from the first point, so points that all share one
    /// height give the horizontal plane at exactly that height.
    ///
    /// Fewer than three points, or points whose horizontal spread is
    /// (nearly) a line, do not fix a tilt: they give the horizontal plane
    /// through their mean height. `None` without points (or non-finite ones).
    ///
    /// ```
    /// use glam::DVec3;
    /// use humos_core::ground::SupportPlane;
    /// // Three points on z = 0.5 x: a 26.6-degree slope rising along x.
    /// let pts = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.5), DVec3::new(0.0, 1.0, 0.0)];
    /// let plane = SupportPlane::fit(&pts).unwrap();
    /// let want = DVec3::new(-0.5, 0.0, 1.0).normalize();
    /// assert!((plane.normal - want).length() < 1e-15);
    /// assert!(plane.height_of(DVec3::new(2.0, 5.0, 1.0)).abs() < 1e-15);
    /// ```
    pub fn fit(points: &[DVec3]) -> Option<Self> {
        let first = *points.first()?;
        let n = points.len() as f64;
        let mean = points.iter().map(|p| *p - first).sum::<DVec3>() / n;
        let (mut sxx, mut sxy, mut syy, mut sxz, mut syz) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for p in points {
            let r = *p - first - mean;
            sxx += r.x * r.x;
            sxy += r.x * r.y;
            syy += r.y * r.y;
            sxz += r.x * r.z;
            syz += r.y * r.z;
        }
        let centre = first + mean;
        if !centre.is_finite() {
            return None;
        }
        let det = sxx * syy - sxy * sxy;
        let spread = sxx + syy;
        // (NaN-safe: a NaN spread also takes the level plane.)
        let tilted = det > 1e-12 * spread * spread;
        if points.len() < 3 || !tilted {
            return Some(Self::horizontal(centre.z));
        }
        let a = (sxz * syy - syz * sxy) / det;
        let b = (syz * sxx - sxz * sxy) / det;
        Self::through(centre, DVec3::new(-a, -b, 1.0))
    }

    /// Whether the plane is horizontal (normal exactly z).
    pub fn is_horizontal(&self) -> bool {
        self.normal.x == 0.0 && self.normal.y == 0.0
    }

    /// The in-plane basis (u, v).
    pub fn basis(&self) -> (DVec3, DVec3) {
        (self.u, self.v)
    }

    /// Signed height of `point` above the plane along its normal (m).
    #[inline]
    pub fn height_of(&self, point: DVec3) -> f64 {
        self.normal.dot(point) - self.offset_m
    }

    /// 2-D plane coordinates (u . p, v . p) of `point` (m); for a point off
    /// the plane, those of its projection along the normal.
    #[inline]
    pub fn to_plane(&self, point: DVec3) -> DVec2 {
        DVec2::new(self.u.dot(point), self.v.dot(point))
    }

    /// The world point of the plane with 2-D plane coordinates `q`.
    pub fn from_plane(&self, q: DVec2) -> DVec3 {
        q.x * self.u + q.y * self.v + self.offset_m * self.normal
    }

    /// The projection of `point` onto the plane along its normal.
    pub fn project(&self, point: DVec3) -> DVec3 {
        point - self.height_of(point) * self.normal
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horizontal_points_fit_the_horizontal_plane_exactly() {
        let pts: Vec<DVec3> = (0..7)
            .map(|i| DVec3::new(0.1 * i as f64, (i * i) as f64 * 0.03, 0.2))
            .collect();
        let plane = SupportPlane::fit(&pts).expect("points");
        assert_eq!(plane, SupportPlane::horizontal(0.2));
        assert_eq!(
            plane.to_plane(DVec3::new(0.3, -0.7, 5.0)),
            DVec2::new(0.3, -0.7)
        );
    }

    #[test]
    fn a_tilted_plane_round_trips_its_coordinates() {
        let plane = SupportPlane::through(DVec3::new(1.0, 2.0, 0.3), DVec3::new(0.2, -0.1, 1.0))
            .expect("tilted");
        let (u, v) = plane.basis();
        assert!(u.dot(v).abs() < 1e-15 && u.dot(plane.normal).abs() < 1e-15);
        let q = DVec2::new(0.7, -1.1);
        let p = plane.from_plane(q);
        assert!(plane.height_of(p).abs() < 1e-15);
        assert!((plane.to_plane(p) - q).length() < 1e-15);
    }

    #[test]
    fn collinear_points_give_the_level_plane_through_their_mean() {
        let pts = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.2),
            DVec3::new(2.0, 2.0, 0.4),
        ];
        let plane = SupportPlane::fit(&pts).expect("points");
        assert!(plane.is_horizontal());
        assert!((plane.offset_m - 0.2).abs() < 1e-15);
        assert_eq!(SupportPlane::fit(&[]), None);
    }
}
