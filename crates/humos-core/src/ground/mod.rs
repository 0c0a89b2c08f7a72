//! The ground the body stands on (METRICS.md 8): the plane z = H, or a static
//! triangle mesh (a scene: stairs, slopes, platforms).
//!
//! Every ground answers one question, [`Ground::height`]: the signed vertical
//! height of a point above the ground (metres, negative below it). Penetrate,
//! float, contact and skate use that height in place of z. ZMP, CoP and base
//! of support are computed in each frame's [`SupportPlane`], the
//! least-squares plane through the ground points under the frame's contact
//! vertices (see [`crate::evaluate`](mod@crate::evaluate)).
//!
//! The rules for scenes (where METRICS.md 8 leaves the details open) are on
//! [`SceneGround::height`].

mod plane;
mod scene;

use std::sync::Arc;

use glam::DVec3;

pub use plane::SupportPlane;
pub use scene::SceneGround;

/// Why a scene cannot serve as ground.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GroundError {
    /// The scene has no triangles at all.
    #[error("the scene has no triangles: give a mesh with at least one triangle facing up")]
    Empty,
    /// A triangle has a NaN or infinite coordinate.
    #[error("scene triangle {triangle} has a coordinate that is NaN or infinite")]
    NotFinite {
        /// Index of the triangle in the list given.
        triangle: usize,
    },
    /// Every triangle is vertical (or degenerate), so no vertical ray can
    /// hit the scene: there is nothing to stand on.
    #[error(
        "none of the scene's {triangles} triangles faces up or down (all are vertical or degenerate): there is nothing to stand on; is the scene's up axis right?"
    )]
    NoWalkableTriangles {
        /// Triangles in the scene.
        triangles: usize,
    },
    /// A height of the plane ground that is NaN or infinite.
    #[error("ground height {height_m} m is not finite")]
    PlaneHeight {
        /// The height given (m).
        height_m: f64,
    },
}

/// A point's height above the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundHeight {
    /// Signed vertical height (m): positive above the ground, negative below
    /// it (inside a closed scene mesh, or under a surface that faces up).
    pub height_m: f64,
    /// Whether the height is measured to a surface of the ground right above
    /// or below the point. `false` only for scenes, for points whose
    /// vertical line misses the scene: their height is measured to the
    /// scene's floor plane ([`SceneGround::floor_z_m`]), and they give no
    /// ground point to the support plane.
    pub on_scene: bool,
}

impl GroundHeight {
    /// The ground point the height is measured to, `point - h z`, when the
    /// point is over (or under) the ground itself.
    pub fn ground_point(&self, point: DVec3) -> Option<DVec3> {
        self.on_scene
            .then(|| DVec3::new(point.x, point.y, point.z - self.height_m))
    }
}

/// The ground: the horizontal plane z = `height_m` or a static scene mesh.
///
/// `Plane { height_m: 0.0 }` (the default) is the paper's ground and takes
/// the flat code path of [`crate::Evaluator`], bit for bit.
#[derive(Debug, Clone)]
pub enum Ground {
    /// The horizontal plane z = `height_m` (m).
    Plane {
        /// Height of the plane (m).
        height_m: f64,
    },
    /// A static triangle mesh under a BVH, shared (cheaply cloned) by every
    /// evaluation of a batch.
    Scene(Arc<SceneGround>),
}

impl Default for Ground {
    fn default() -> Self {
        Ground::FLAT
    }
}

impl Ground {
    /// The plane z = 0.
    pub const FLAT: Ground = Ground::Plane { height_m: 0.0 };

    /// A scene ground from triangles (z up, metres): builds its BVH once.
    ///
    /// # Errors
    /// See [`SceneGround::new`].
    pub fn scene(triangles: &[[DVec3; 3]]) -> Result<Self, GroundError> {
        Ok(Ground::Scene(Arc::new(SceneGround::new(triangles)?)))
    }

    /// Whether this is the plane z = 0 (the paper's ground, the flat path).
    pub fn is_flat(&self) -> bool {
        matches!(self, Ground::Plane { height_m } if *height_m == 0.0)
    }

    /// Checks a plane's height.
    ///
    /// # Errors
    /// [`GroundError::PlaneHeight`] for a NaN or infinite height.
    pub fn validate(&self) -> Result<(), GroundError> {
        match self {
            Ground::Plane { height_m } if !height_m.is_finite() => Err(GroundError::PlaneHeight {
                height_m: *height_m,
            }),
            _ => Ok(()),
        }
    }

    /// The height of `point` (z up, metres) above this ground.
    ///
    /// ```
    /// use glam::DVec3;
    /// use humos_core::ground::Ground;
    /// let step = Ground::Plane { height_m: 0.25 };
    /// assert_eq!(step.height(DVec3::new(3.0, 4.0, 0.75)).height_m, 0.5);
    /// ```
    #[inline]
    pub fn height(&self, point: DVec3) -> GroundHeight {
        match self {
            Ground::Plane { height_m } => GroundHeight {
                height_m: point.z - height_m,
                on_scene: true,
            },
            Ground::Scene(scene) => scene.height(point),
        }
    }

    /// The support plane of frames with no ground point under any contact
    /// vertex and no earlier frame to borrow one from: the plane itself for
    /// a plane ground, z = 0 for a scene (METRICS.md 8).
    pub fn fallback_plane(&self) -> SupportPlane {
        match self {
            Ground::Plane { height_m } => SupportPlane::horizontal(*height_m),
            Ground::Scene(_) => SupportPlane::FLAT,
        }
    }

    /// Number of triangles of a scene (0 for a plane).
    pub fn triangle_count(&self) -> usize {
        match self {
            Ground::Plane { .. } => 0,
            Ground::Scene(scene) => scene.triangle_count(),
        }
    }
}
