//! Dynamic stability, BoS distance (METRICS.md 7) and the L_dyn loss (5).

use super::{CM_PER_M, mean};
use crate::support::HullDistance;

/// Sums over frames of the ZMP's signed distance to the base of support.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StabilityStats {
    /// Frames seen (padded ends included).
    pub frames: u64,
    /// Frames whose ZMP is strictly inside the hull (signed < 0).
    pub stable_frames: u64,
    /// Frames whose ZMP is outside the hull (pos > 0).
    pub outside_frames: u64,
    /// Sum of pos over the outside frames (m).
    pub outside_sum_m: f64,
}

impl StabilityStats {
    /// Statistics of the per-frame distances; hull-less frames carry
    /// [`HullDistance::NO_HULL`] and count as unstable.
    pub fn from_distances(distances: &[HullDistance]) -> Self {
        let mut stats = Self::default();
        for d in distances {
            stats.frames += 1;
            if d.signed_m < 0.0 {
                stats.stable_frames += 1;
            }
            if d.outside_m > 0.0 {
                stats.outside_frames += 1;
                stats.outside_sum_m += d.outside_m;
            }
        }
        stats
    }

    /// Adds another sequence's statistics.
    pub fn merge(&mut self, other: &Self) {
        self.frames += other.frames;
        self.stable_frames += other.stable_frames;
        self.outside_frames += other.outside_frames;
        self.outside_sum_m += other.outside_sum_m;
    }

    /// Percentage of frames with the ZMP strictly inside the BoS.
    pub fn dyn_stability_pct(&self) -> f64 {
        mean(self.stable_frames as f64, self.frames).unwrap_or(0.0) * 100.0
    }

    /// Mean distance outside the BoS over the frames outside it (cm);
    /// `None` (never NaN) when no frame is outside.
    pub fn bos_dist_cm(&self) -> Option<f64> {
        mean(self.outside_sum_m, self.outside_frames).map(|d| d * CM_PER_M)
    }
}

/// Sums over centre frames of the Geman-McClure penalty of |CoP - ZMP|.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DynamicsStats {
    /// Centre frames seen.
    pub frames: u64,
    /// Sum of GMoF(|CoP - ZMP|) (m^2).
    pub gmof_sum: f64,
}

impl DynamicsStats {
    /// GMoF with scale `rho`: `rho^2 r^2 / (r^2 + rho^2)`.
    ///
    /// ```
    /// assert_eq!(humos_core::metrics::DynamicsStats::gmof(3.0, 3.0), 4.5);
    /// ```
    pub fn gmof(residual_m: f64, rho: f64) -> f64 {
        let r2 = residual_m * residual_m;
        let rho2 = rho * rho;
        rho2 * r2 / (r2 + rho2)
    }

    /// Statistics of the centre-frame residuals |CoP - ZMP| (m).
    pub fn from_residuals(residuals_m: &[f64], rho: f64) -> Self {
        Self {
            frames: residuals_m.len() as u64,
            gmof_sum: residuals_m.iter().map(|&r| Self::gmof(r, rho)).sum(),
        }
    }

    /// Adds another sequence's statistics.
    pub fn merge(&mut self, other: &Self) {
        self.frames += other.frames;
        self.gmof_sum += other.gmof_sum;
    }

    /// L_dyn: the mean penalty (m^2); `None` without centre frames.
    pub fn l_dyn(&self) -> Option<f64> {
        mean(self.gmof_sum, self.frames)
    }
}
