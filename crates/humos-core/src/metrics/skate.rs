//! Foot skating (METRICS.md 7): foot points that slide while on the ground.

use super::{CM_PER_M, mean};

/// One foot point across one pair of adjacent frames.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FootStep {
    /// Horizontal (xy) displacement between the two frames (m).
    pub displacement_m: f64,
    /// Whether the point is below the contact height in both frames.
    pub in_contact: bool,
}

impl FootStep {
    /// The step of a foot point from `(x, y, z)` at frame t to frame t+1
    /// (metres), with contact below `contact_height_m` in both.
    pub fn between(from: [f64; 3], to: [f64; 3], contact_height_m: f64) -> Self {
        Self {
            displacement_m: (to[0] - from[0]).hypot(to[1] - from[1]),
            in_contact: from[2] < contact_height_m && to[2] < contact_height_m,
        }
    }
}

/// Sums over (frame pair, foot point) entries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SkateStats {
    /// Entries seen: (T - 1) x 4 per sequence.
    pub entries: u64,
    /// Entries in contact with a displacement above zero.
    pub skating_entries: u64,
    /// Sum over entries of displacement x contact x fps (m/s): kept separately
    /// so that sequences at different rates pool correctly.
    pub contact_speed_sum_m_s: f64,
}

impl SkateStats {
    /// Statistics of the steps of one sequence evaluated at `fps`.
    pub fn from_steps(steps: &[FootStep], fps: f64) -> Self {
        let mut stats = Self::default();
        for step in steps {
            stats.entries += 1;
            if step.in_contact {
                if step.displacement_m > 0.0 {
                    stats.skating_entries += 1;
                }
                stats.contact_speed_sum_m_s += step.displacement_m * fps;
            }
        }
        stats
    }

    /// Adds another sequence's statistics.
    pub fn merge(&mut self, other: &Self) {
        self.entries += other.entries;
        self.skating_entries += other.skating_entries;
        self.contact_speed_sum_m_s += other.contact_speed_sum_m_s;
    }

    /// Percentage of entries that skate (the paper's "Skate (%)"); `None`
    /// without entries.
    pub fn skate_pct(&self) -> Option<f64> {
        mean(self.skating_entries as f64, self.entries).map(|f| f * 100.0)
    }

    /// Mean over all entries of the contact sliding speed (cm/s); `None`
    /// without entries.
    pub fn skate_speed_cms(&self) -> Option<f64> {
        mean(self.contact_speed_sum_m_s, self.entries).map(|v| v * CM_PER_M)
    }
}
