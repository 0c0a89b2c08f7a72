//! [`PlotSeries`]: the compact part of a [`SequenceResult`] that the report
//! plots, built before the full per-frame series is dropped.
//!
//! Memory is bounded per sequence whatever its length: the time series are
//! reduced to at most [`MAX_POINTS`] buckets of consecutive frames (each
//! keeping its lowest and highest value, so a one-frame spike still shows),
//! flags (outside the base of support, no hull, foot contact) are "any frame
//! of the bucket", the xy tracks keep one frame per bucket, and base-of-support
//! hulls are kept for at most [`MAX_HULLS`] frames spread over the sequence.
//! That is about 30 KB per sequence (f32 values).

use humos_core::SequenceResult;

/// Most buckets (points) per time plot.
pub const MAX_POINTS: usize = 400;

/// Most hull polygons kept for the top-down view.
pub const MAX_HULLS: usize = 12;

/// A value range within one bucket of frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Lowest value in the bucket.
    pub lo: f32,
    /// Highest value in the bucket.
    pub hi: f32,
}

/// One foot point's skate series.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FootSeries {
    /// Per bucket of frame pairs, the highest horizontal speed while in
    /// contact (cm/s); `None` when the point was in contact in no pair.
    pub contact_speed_cms: Vec<Option<f32>>,
    /// Per bucket, whether the point was in contact in some pair.
    pub in_contact: Vec<bool>,
}

/// The plotted series of one sequence (z up, centimetres for heights and
/// distances, metres for the top-down view).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotSeries {
    /// Evaluation rate (frames per second): bucket `i` starts at frame
    /// `i * bucket_frames`, at time `i * bucket_frames / fps` s.
    pub fps: f64,
    /// Evaluated frames.
    pub frames: usize,
    /// Frames (or frame pairs) per bucket, at least 1.
    pub bucket_frames: usize,
    /// z_min per bucket (cm).
    pub zmin_cm: Vec<Span>,
    /// The ZMP's signed distance to the base of support per bucket (cm,
    /// negative inside, 0 without hull).
    pub signed_distance_cm: Vec<Span>,
    /// Per bucket, whether the ZMP was outside the hull in some frame.
    pub outside: Vec<bool>,
    /// Per bucket, whether some frame had no hull.
    pub hull_less: Vec<bool>,
    /// Left ankle, left toe, right ankle, right toe; empty without foot
    /// points.
    pub feet: Vec<FootSeries>,
    /// CoM ground projection, one frame per bucket (m, world x, y).
    pub com_xy: Vec<[f32; 2]>,
    /// ZMP, one frame per bucket (m, world x, y).
    pub zmp_xy: Vec<[f32; 2]>,
    /// CoP, one frame per bucket (m, world x, y).
    pub cop_xy: Vec<[f32; 2]>,
    /// Base-of-support hulls of a few frames: (frame, CCW vertices in world
    /// x, y, m).
    pub hulls: Vec<(usize, Vec<[f32; 2]>)>,
}

impl PlotSeries {
    /// Reduces `result`'s per-frame series.
    pub fn from_result(result: &SequenceResult) -> Self {
        let series = &result.series;
        let frames = series.zmin_m.len();
        let bucket_frames = frames.div_ceil(MAX_POINTS).max(1);
        let spans = |values: &mut dyn Iterator<Item = f64>| -> Vec<Span> {
            let values: Vec<f64> = values.collect();
            values
                .chunks(bucket_frames)
                .map(|chunk| Span {
                    lo: chunk.iter().copied().fold(f64::INFINITY, f64::min) as f32,
                    hi: chunk.iter().copied().fold(f64::NEG_INFINITY, f64::max) as f32,
                })
                .collect()
        };
        let zmin_cm = spans(&mut series.zmin_m.iter().map(|z| 100.0 * z));
        let signed_distance_cm =
            spans(&mut series.hull_distance.iter().map(|d| 100.0 * d.signed_m));
        let outside = series
            .hull_distance
            .chunks(bucket_frames)
            .map(|c| c.iter().any(|d| d.outside_m > 0.0))
            .collect();
        let hull_less = series
            .hulls
            .chunks(bucket_frames)
            .map(|c| c.iter().any(Option::is_none))
            .collect();

        let feet = if series.foot_steps.is_empty() {
            Vec::new()
        } else {
            (0..4)
                .map(|point| {
                    let mut foot = FootSeries::default();
                    for chunk in series.foot_steps.chunks(bucket_frames) {
                        let contact = chunk.iter().map(|s| s[point]).filter(|s| s.in_contact);
                        let speed = contact
                            .map(|s| 100.0 * s.displacement_m * result.fps)
                            .fold(None, |best: Option<f64>, v| {
                                Some(best.map_or(v, |b| b.max(v)))
                            });
                        foot.contact_speed_cms.push(speed.map(|v| v as f32));
                        foot.in_contact.push(speed.is_some());
                    }
                    foot
                })
                .collect()
        };

        let xy = |x: f64, y: f64| [x as f32, y as f32];
        let com_xy = series
            .com_m
            .iter()
            .step_by(bucket_frames)
            .map(|c| xy(c.x, c.y))
            .collect();
        let zmp_xy = series
            .zmp_m
            .iter()
            .step_by(bucket_frames)
            .map(|p| xy(p.x, p.y))
            .collect();
        let cop_xy = series
            .cop_m
            .iter()
            .step_by(bucket_frames)
            .map(|p| xy(p.x, p.y))
            .collect();

        let with_hull: Vec<usize> = (0..series.hulls.len())
            .filter(|&t| series.hulls[t].is_some())
            .collect();
        let hulls = spread(&with_hull, MAX_HULLS)
            .into_iter()
            .filter_map(|t| {
                let hull = series.hulls[t].as_ref()?;
                // On uneven ground hulls are in the support plane's 2-D
                // coordinates; the map shows world x, y.
                let plane = series.support_planes.get(t);
                let vertices = hull
                    .vertices()
                    .iter()
                    .map(|&q| match plane {
                        Some(plane) => {
                            let p = plane.from_plane(q);
                            xy(p.x, p.y)
                        }
                        None => xy(q.x, q.y),
                    })
                    .collect();
                Some((t, vertices))
            })
            .collect::<Vec<(usize, Vec<[f32; 2]>)>>();
        // A foot planted for a while gives the same hull frame after
        // frame: draw it once.
        let mut hulls = hulls;
        hulls.dedup_by(|later, earlier| later.1 == earlier.1);

        Self {
            fps: result.fps,
            frames,
            bucket_frames,
            zmin_cm,
            signed_distance_cm,
            outside,
            hull_less,
            feet,
            com_xy,
            zmp_xy,
            cop_xy,
            hulls,
        }
    }

    /// Start time of bucket `i` (s).
    pub fn time_s(&self, bucket: usize) -> f64 {
        if self.fps > 0.0 {
            (bucket * self.bucket_frames) as f64 / self.fps
        } else {
            (bucket * self.bucket_frames) as f64
        }
    }

    /// Length of one bucket (s).
    pub fn bucket_s(&self) -> f64 {
        self.time_s(1)
    }
}

/// At most `count` items of `items`, evenly spread, first and last included.
fn spread(items: &[usize], count: usize) -> Vec<usize> {
    if items.len() <= count {
        return items.to_vec();
    }
    let mut picked: Vec<usize> = (0..count)
        .map(|i| items[i * (items.len() - 1) / (count - 1).max(1)])
        .collect();
    picked.dedup();
    picked
}

#[cfg(test)]
mod tests {
    use super::*;
    use humos_core::hull::ConvexHull2;
    use humos_core::metrics::FootStep;
    use humos_core::result::{FrameSeries, SequenceStats};
    use humos_core::segmentation::SegmentationSource;
    use humos_core::support::HullDistance;

    /// A `frames`-frame result at 20 fps: z_min 0 with a 3 cm spike at
    /// frame 77, the ZMP outside (by 2 cm) at frame 500 only, a unit-square
    /// hull on even frames, the left ankle sliding 1 mm a pair in contact.
    fn result(frames: usize) -> SequenceResult {
        let square = || {
            // glam is no dependency of the CLI: its vectors come from arrays.
            let mut corners = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]].map(Into::into);
            ConvexHull2::from_points(&mut corners)
        };
        let series = FrameSeries {
            com_m: vec![[0.5, 0.5, 0.9].into(); frames],
            zmp_m: vec![[0.5, 0.5].into(); frames],
            cop_m: vec![[0.5, 0.5].into(); frames],
            cop_from_pressure: vec![true; frames],
            hulls: (0..frames)
                .map(|t| if t % 2 == 0 { square() } else { None })
                .collect(),
            hull_distance: (0..frames)
                .map(|t| {
                    if t == 500 {
                        HullDistance {
                            signed_m: 0.02,
                            outside_m: 0.02,
                        }
                    } else {
                        HullDistance {
                            signed_m: -0.5,
                            outside_m: 0.0,
                        }
                    }
                })
                .collect(),
            zmin_m: (0..frames)
                .map(|t| if t == 77 { 0.03 } else { 0.0 })
                .collect(),
            contact_vertices: vec![4; frames],
            foot_steps: vec![
                [FootStep {
                    displacement_m: 0.001,
                    in_contact: true
                }; 4];
                frames.saturating_sub(1)
            ],
            support_planes: Vec::new(),
        };
        SequenceResult {
            frames,
            fps: 20.0,
            source_fps: 20.0,
            metrics: SequenceStats::default().metrics(),
            stats: SequenceStats::default(),
            series,
            part_volumes_m3: [0.0; 10],
            segmentation: SegmentationSource::FaceLabels,
            warnings: Vec::new(),
        }
    }

    #[test]
    fn a_long_sequence_is_reduced_and_keeps_its_spikes() {
        let plot = PlotSeries::from_result(&result(10_000));
        assert_eq!(plot.bucket_frames, 25);
        assert_eq!(plot.zmin_cm.len(), MAX_POINTS);
        // The one-frame spike survives in its bucket's high.
        assert_eq!(plot.zmin_cm[77 / 25].hi, 3.0);
        assert_eq!(plot.zmin_cm[77 / 25].lo, 0.0);
        assert!(plot.outside[500 / 25]);
        assert_eq!(plot.outside.iter().filter(|&&o| o).count(), 1);
        assert!(plot.hull_less.iter().all(|&h| h));
        assert_eq!(plot.feet.len(), 4);
        // 1 mm a pair at 20 fps is 2 cm/s.
        assert_eq!(plot.feet[0].contact_speed_cms[0], Some(2.0));
        assert_eq!(plot.com_xy.len(), MAX_POINTS);
        // The same square every other frame is drawn once.
        assert_eq!(plot.hulls.len(), 1);
        assert!((plot.time_s(1) - 1.25).abs() < 1e-12);
    }

    #[test]
    fn a_short_sequence_keeps_every_frame() {
        let plot = PlotSeries::from_result(&result(80));
        assert_eq!(plot.bucket_frames, 1);
        assert_eq!(plot.zmin_cm.len(), 80);
        assert_eq!(plot.feet[3].in_contact.len(), 79);
    }

    #[test]
    fn spread_keeps_the_ends_and_at_most_count() {
        let items: Vec<usize> = (0..100).collect();
        let picked = spread(&items, 12);
        assert_eq!(picked.len(), 12);
        assert_eq!(picked.first(), Some(&0));
        assert_eq!(picked.last(), Some(&99));
        assert_eq!(spread(&[3, 4], 12), vec![3, 4]);
    }
}
