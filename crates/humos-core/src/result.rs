//! What an evaluation returns: the table metrics, the per-frame series behind
//! them, the sufficient statistics that pool into dataset aggregates, and
//! warnings.

use glam::{DVec2, DVec3};

use crate::ground::SupportPlane;
use crate::hull::ConvexHull2;
use crate::metrics::{DynamicsStats, FootStep, GroundStats, SkateStats, StabilityStats};
use crate::segmentation::{Part, SegmentationSource};
use crate::support::HullDistance;

/// The paper's table columns, plus L_dyn. `None` where a value is undefined
/// (reported as null, never as NaN).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableMetrics {
    /// Mean penetration depth of penetrating frames (cm).
    pub penetrate_cm: f64,
    /// Mean float height of floating frames (cm).
    pub float_cm: f64,
    /// Skating (pair, foot point) entries (%); `None` without foot points.
    pub skate_pct: Option<f64>,
    /// Mean contact sliding speed (cm/s); `None` without foot points.
    pub skate_speed_cms: Option<f64>,
    /// Frames with the ZMP strictly inside the base of support (%).
    pub dyn_stability_pct: f64,
    /// Mean ZMP distance outside the base of support, over frames outside
    /// (cm); `None` when no frame is outside.
    pub bos_dist_cm: Option<f64>,
    /// Mean Geman-McClure penalty of |CoP - ZMP| over centre frames (m^2).
    pub l_dyn: Option<f64>,
}

/// The sums and counts behind [`TableMetrics`]; they add across sequences.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SequenceStats {
    /// Penetrate and float.
    pub ground: GroundStats,
    /// Skate; `None` for motions without foot points.
    pub skate: Option<SkateStats>,
    /// Dynamic stability and BoS distance.
    pub stability: StabilityStats,
    /// L_dyn.
    pub dynamics: DynamicsStats,
}

impl SequenceStats {
    /// The table metrics these statistics give.
    pub fn metrics(&self) -> TableMetrics {
        TableMetrics {
            penetrate_cm: self.ground.penetrate_cm(),
            float_cm: self.ground.float_cm(),
            skate_pct: self.skate.and_then(|s| s.skate_pct()),
            skate_speed_cms: self.skate.and_then(|s| s.skate_speed_cms()),
            dyn_stability_pct: self.stability.dyn_stability_pct(),
            bos_dist_cm: self.stability.bos_dist_cm(),
            l_dyn: self.dynamics.l_dyn(),
        }
    }

    /// Adds another sequence's statistics (pooling frames and entries).
    pub fn merge(&mut self, other: &Self) {
        self.ground.merge(&other.ground);
        match (&mut self.skate, &other.skate) {
            (Some(mine), Some(theirs)) => mine.merge(theirs),
            (None, Some(theirs)) => self.skate = Some(*theirs),
            _ => {}
        }
        self.stability.merge(&other.stability);
        self.dynamics.merge(&other.dynamics);
    }
}

/// The per-frame quantities of one evaluated sequence (z up, metres; one
/// entry per evaluated frame unless said otherwise), for plots and checks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameSeries {
    /// Centre of mass G_t.
    pub com_m: Vec<DVec3>,
    /// Zero moment point on the ground (ends padded from their neighbours).
    pub zmp_m: Vec<DVec2>,
    /// Centre of pressure on the ground.
    pub cop_m: Vec<DVec2>,
    /// Whether the CoP came from pressure (`false`: no pressure, projected CoM).
    pub cop_from_pressure: Vec<bool>,
    /// Base-of-support hull (CCW), `None` with fewer than three
    /// non-collinear contact vertices.
    pub hulls: Vec<Option<ConvexHull2>>,
    /// Signed (negative inside) and outside distance of the ZMP to the hull.
    pub hull_distance: Vec<HullDistance>,
    /// Lowest vertex height z_min.
    pub zmin_m: Vec<f64>,
    /// Number of contact vertices.
    pub contact_vertices: Vec<u32>,
    /// Per adjacent frame pair (T - 1 entries), the four foot points (left
    /// ankle, left toe, right ankle, right toe); empty without foot points.
    pub foot_steps: Vec<[FootStep; 4]>,
    /// Uneven ground (METRICS.md 8): each frame's support plane, in which
    /// that frame's ZMP, CoP and base of support were computed. Empty on the
    /// plane z = 0. There, `zmp_m` and `cop_m` are the world (x, y) of those
    /// points of the support plane, `zmin_m` is the lowest height above the
    /// ground, and `hulls` are in the plane's 2-D coordinates
    /// ([`SupportPlane::to_plane`]; world x, y for a horizontal plane).
    pub support_planes: Vec<SupportPlane>,
}

/// Something the caller should know about an evaluation that still succeeded.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// Parts without faces (e.g. a legs-only mesh): their mass is zero.
    EmptyParts(Vec<Part>),
    /// Faces covered by no part's vertex list: they carry no volume.
    UnassignedFaces(usize),
    /// No foot points among the joints (or no joints): skate is undefined.
    NoFootPoints,
    /// Uneven ground: in this many frames some vertex was off the scene (its
    /// vertical line missed every triangle), so its height was measured to
    /// the scene's floor plane (METRICS.md 8, docs/metrics.md). Only
    /// vertices whose height matters are checked: those that could be in
    /// contact (within the contact height of the scene's top) or the lowest.
    OffScene {
        /// Frames with at least one vertex off the scene.
        frames: usize,
    },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::EmptyParts(parts) => {
                let names: Vec<&str> = parts.iter().map(|p| p.name()).collect();
                write!(f, "parts with no faces (mass zero): {}", names.join(", "))
            }
            Warning::UnassignedFaces(n) => {
                write!(f, "{n} faces belong to no part and carry no volume")
            }
            Warning::NoFootPoints => write!(
                f,
                "no foot joints (left/right ankle and toe) found: skate is undefined"
            ),
            Warning::OffScene { frames } => write!(
                f,
                "in {frames} frame(s) part of the body is off the scene mesh: heights there are measured to the plane through the scene's lowest point"
            ),
        }
    }
}

/// Everything an evaluation of one sequence produces.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceResult {
    /// Evaluated frames T (after resampling).
    pub frames: usize,
    /// Evaluation rate (frames per second).
    pub fps: f64,
    /// The source motion's rate (frames per second).
    pub source_fps: f64,
    /// The table metrics.
    pub metrics: TableMetrics,
    /// The sums and counts behind them.
    pub stats: SequenceStats,
    /// Per-frame series.
    pub series: FrameSeries,
    /// Volume of each part on frame 0 (m^3), in METRICS.md order.
    pub part_volumes_m3: [f64; 10],
    /// Where the segmentation came from.
    pub segmentation: SegmentationSource,
    /// Warnings.
    pub warnings: Vec<Warning>,
}

/// Dataset-level metrics pooled over many sequences (METRICS.md 7): frames
/// and entries of every sequence add up, so long sequences weigh more.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DatasetAggregate {
    /// Sequences added.
    pub sequences: usize,
    /// Evaluated frames added.
    pub frames: u64,
    /// Pooled statistics.
    pub stats: SequenceStats,
}

impl DatasetAggregate {
    /// Adds one sequence's result.
    pub fn add(&mut self, result: &SequenceResult) {
        self.add_stats(&result.stats, result.frames);
    }

    /// Adds one sequence's statistics (when the full result was not kept).
    pub fn add_stats(&mut self, stats: &SequenceStats, frames: usize) {
        self.sequences += 1;
        self.frames += frames as u64;
        self.stats.merge(stats);
    }

    /// Whether no sequence was added (its metrics would be zeros of nothing).
    pub fn is_empty(&self) -> bool {
        self.sequences == 0
    }

    /// The pooled table metrics.
    pub fn metrics(&self) -> TableMetrics {
        self.stats.metrics()
    }
}
