//! The zero moment point (METRICS.md 4).
//!
//! For a centre frame t with CoM `G`, its acceleration `a_G` (central second
//! difference) and the rate of angular momentum about the CoM `Hdot`:
//!
//! `ZMP_x = G_x - (m G_z a_Gx + Hdot_y) / D`,
//! `ZMP_y = G_y - (m G_z a_Gy - Hdot_x) / D`, `ZMP_z = 0`,
//!
//! with `D = m (g - a_Gz) + 1e-6` in protocol `humos` (the authors' code) and
//! `D = m (g + a_Gz)` in `exact` (the textbook form). End frames copy their
//! neighbour's ZMP (edge padding), done by the pipeline.

use glam::{DVec2, DVec3};

use crate::ground::SupportPlane;
use crate::mesh::vertex;
use crate::protocol::ZmpDenominator;

/// The epsilon the authors' code adds to the ZMP denominator.
pub const AUTHORS_DENOMINATOR_EPSILON: f64 = 1e-6;

/// Central second difference `(next - 2 cur + prev) / h^2` (m/s^2 for
/// positions in metres and `h` in seconds).
#[inline]
pub fn second_difference(prev: DVec3, cur: DVec3, next: DVec3, h_secs: f64) -> DVec3 {
    (next - 2.0 * cur + prev) / (h_secs * h_secs)
}

/// The ZMP on the ground plane (metres, z up) from the CoM `com_m`, its
/// acceleration `com_accel_m_s2`, the rate of angular momentum about the CoM
/// `hdot_n_m` (N m), mass `mass_kg` and gravity `gravity_m_s2`.
///
/// A body at rest stands on its projected CoM:
/// ```
/// use glam::DVec3;
/// use humos_core::protocol::ZmpDenominator;
/// use humos_core::zmp::zero_moment_point;
/// let zmp = zero_moment_point(DVec3::new(0.1, 0.2, 1.0), DVec3::ZERO, DVec3::ZERO,
///                             72.4, 9.8, ZmpDenominator::Textbook);
/// assert_eq!(zmp.to_array(), [0.1, 0.2]);
/// // Accelerating forward at 1 m/s^2 moves it back by G_z a / g.
/// let zmp = zero_moment_point(DVec3::new(0.0, 0.0, 1.0), DVec3::X, DVec3::ZERO,
///                             72.4, 9.8, ZmpDenominator::Textbook);
/// assert!((zmp.x + 1.0 / 9.8).abs() < 1e-12);
/// ```
pub fn zero_moment_point(
    com_m: DVec3,
    com_accel_m_s2: DVec3,
    hdot_n_m: DVec3,
    mass_kg: f64,
    gravity_m_s2: f64,
    denominator: ZmpDenominator,
) -> DVec2 {
    let d = match denominator {
        ZmpDenominator::AuthorsCode => {
            mass_kg * (gravity_m_s2 - com_accel_m_s2.z) + AUTHORS_DENOMINATOR_EPSILON
        }
        ZmpDenominator::Textbook => mass_kg * (gravity_m_s2 + com_accel_m_s2.z),
    };
    DVec2::new(
        com_m.x - (mass_kg * com_m.z * com_accel_m_s2.x + hdot_n_m.y) / d,
        com_m.y - (mass_kg * com_m.z * com_accel_m_s2.y - hdot_n_m.x) / d,
    )
}

/// `Hdot = sum_v (x_v - G) x (m_v a_v)` (N m) for the centre frame `cur`,
/// straight from the definition: the reference the pipeline's fused form is
/// tested against.
pub fn angular_momentum_rate(
    vertex_mass_kg: &[f64],
    prev: &[f32],
    cur: &[f32],
    next: &[f32],
    com_m: DVec3,
    h_secs: f64,
) -> DVec3 {
    vertex_mass_kg
        .iter()
        .enumerate()
        .map(|(v, &m)| {
            let v = v as u32;
            let x = vertex(cur, v);
            let a = second_difference(vertex(prev, v), x, vertex(next, v), h_secs);
            (x - com_m).cross(m * a)
        })
        .sum()
}

/// The ZMP on a support plane (METRICS.md 4 and 8), as a world point of the
/// plane (metres, z up). Same inputs as [`zero_moment_point`], plus the plane
/// with unit normal n (pointing up) through the frame's ground points.
///
/// With P the projection of the CoM G onto the plane along n, s = (G - P) . n
/// the CoM's height above it, F = m (a_G - g_vec) the ground reaction force
/// (g_vec = (0, 0, -g)) and its in-plane part F_t = F - (F . n) n, the ZMP is
/// the point of the plane where the ground's moment has no in-plane part:
///
/// `ZMP = P + (n x Hdot - s F_t) / D`,
///
/// with `D = F . n = m (g n_z + a_G . n)` (`exact`) or, carrying the authors'
/// sign slip over (`humos`), `D = m (g n_z - a_G . n) + 1e-6`. For n = z
/// through the origin this is [`zero_moment_point`] (docs/metrics.md has the
/// derivation).
///
/// ```
/// use glam::DVec3;
/// use humos_core::ground::SupportPlane;
/// use humos_core::protocol::ZmpDenominator;
/// use humos_core::zmp::zero_moment_point_on_plane;
/// // At rest on a 30-degree slope, the ZMP is straight below the CoM (gravity
/// // alone: the reaction is vertical), not along the normal.
/// let n = DVec3::new(-0.5, 0.0, 3f64.sqrt() / 2.0);
/// let slope = SupportPlane::through(DVec3::ZERO, n).unwrap();
/// let zmp = zero_moment_point_on_plane(DVec3::new(1.0, 0.0, 1.5), DVec3::ZERO, DVec3::ZERO,
///                                      72.4, 9.8, ZmpDenominator::Textbook, &slope);
/// assert!((zmp - DVec3::new(1.0, 0.0, 1.0 / 3f64.sqrt())).length() < 1e-12);
/// ```
pub fn zero_moment_point_on_plane(
    com_m: DVec3,
    com_accel_m_s2: DVec3,
    hdot_n_m: DVec3,
    mass_kg: f64,
    gravity_m_s2: f64,
    denominator: ZmpDenominator,
    plane: &SupportPlane,
) -> DVec3 {
    let n = plane.normal;
    let s = plane.height_of(com_m);
    let p = com_m - s * n;
    let force = mass_kg * (com_accel_m_s2 + DVec3::new(0.0, 0.0, gravity_m_s2));
    let tangential = force - force.dot(n) * n;
    let d = match denominator {
        ZmpDenominator::AuthorsCode => {
            mass_kg * (gravity_m_s2 * n.z - com_accel_m_s2.dot(n)) + AUTHORS_DENOMINATOR_EPSILON
        }
        ZmpDenominator::Textbook => force.dot(n),
    };
    p + (n.cross(hdot_n_m) - s * tangential) / d
}
