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
