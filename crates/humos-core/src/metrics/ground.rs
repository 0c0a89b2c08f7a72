//! Penetrate and float: the lowest vertex against the ground (METRICS.md 7).

use super::{CM_PER_M, mean};

/// Sums over frames of the lowest vertex height z_min.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GroundStats {
    /// Frames seen.
    pub frames: u64,
    /// Frames with z_min below -band (penetrating).
    pub penetrating_frames: u64,
    /// Sum of |z_min| over penetrating frames (m).
    pub penetration_sum_m: f64,
    /// Frames with z_min at or above +band (floating).
    pub floating_frames: u64,
    /// Sum of z_min over floating frames (m).
    pub float_sum_m: f64,
}

impl GroundStats {
    /// Statistics of a z_min series (m) with the tolerance band `band_m`:
    /// frames with z_min in (-band, band) count toward neither.
    ///
    /// ```
    /// use humos_core::metrics::GroundStats;
    /// let stats = GroundStats::from_zmin(&[-0.02, -0.004, 0.0, 0.005, 0.03], 0.005);
    /// assert_eq!(stats.penetrate_cm(), 2.0);
    /// assert!((stats.float_cm() - 1.75).abs() < 1e-12); // (0.5 cm + 3 cm) / 2
    /// ```
    pub fn from_zmin(zmin_m: &[f64], band_m: f64) -> Self {
        let mut stats = Self::default();
        for &z in zmin_m {
            stats.frames += 1;
            if z < -band_m {
                stats.penetrating_frames += 1;
                stats.penetration_sum_m += z.abs();
            } else if z >= band_m {
                stats.floating_frames += 1;
                stats.float_sum_m += z;
            }
        }
        stats
    }

    /// Adds another sequence's statistics (pooling frames).
    pub fn merge(&mut self, other: &Self) {
        self.frames += other.frames;
        self.penetrating_frames += other.penetrating_frames;
        self.penetration_sum_m += other.penetration_sum_m;
        self.floating_frames += other.floating_frames;
        self.float_sum_m += other.float_sum_m;
    }

    /// Mean penetration depth over penetrating frames (cm); 0 if none.
    pub fn penetrate_cm(&self) -> f64 {
        mean(self.penetration_sum_m, self.penetrating_frames).unwrap_or(0.0) * CM_PER_M
    }

    /// Mean float height over floating frames (cm); 0 if none.
    pub fn float_cm(&self) -> f64 {
        mean(self.float_sum_m, self.floating_frames).unwrap_or(0.0) * CM_PER_M
    }
}
