//! The table metrics of METRICS.md 7, each as *sufficient statistics*: sums
//! and counts that add up across sequences, so that a dataset aggregate pools
//! frames (a long sequence weighs more than a short one) exactly as the paper
//! does, and per-sequence values come from the same code.

mod ground;
mod skate;
mod stability;

pub use ground::GroundStats;
pub use skate::{FootStep, SkateStats};
pub use stability::{DynamicsStats, StabilityStats};

/// Centimetres per metre.
pub(crate) const CM_PER_M: f64 = 100.0;

/// `sum / count`, or `None` for an empty count.
pub(crate) fn mean(sum: f64, count: u64) -> Option<f64> {
    (count > 0).then(|| sum / count as f64)
}
