//! Bringing a motion to the evaluation rate (METRICS.md 0).
//!
//! A source at k times the target rate (k a whole number) keeps every k-th
//! frame, starting with the first; any other rate is resampled by linear
//! interpolation of vertex and joint positions at times i / target_fps,
//! up to the source's last frame.

use std::borrow::Cow;

use crate::motion::{Joints, Motion};

/// How close to a whole number the rate ratio must be to decimate.
const INTEGER_RATIO_TOLERANCE: f64 = 1e-6;

/// The frames a resampling to `target_fps` reads: either every k-th source
/// frame, or interpolation between neighbours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ResamplePlan {
    /// Keep every `step`-th frame.
    Decimate {
        /// k = source fps / target fps.
        step: usize,
    },
    /// Linear interpolation at times i / target.
    Interpolate {
        /// Source frames advanced per target frame.
        ratio: f64,
    },
}

impl ResamplePlan {
    /// The plan from `source_fps` to `target_fps`.
    pub fn new(source_fps: f64, target_fps: f64) -> Self {
        let ratio = source_fps / target_fps;
        let whole = ratio.round();
        if whole >= 1.0 && (ratio - whole).abs() < INTEGER_RATIO_TOLERANCE {
            Self::Decimate {
                step: whole as usize,
            }
        } else {
            Self::Interpolate { ratio }
        }
    }

    /// Number of output frames for `source_frames` input frames.
    pub fn output_frames(&self, source_frames: usize) -> usize {
        let last = source_frames.saturating_sub(1);
        match *self {
            Self::Decimate { step } => last / step + 1,
            Self::Interpolate { ratio } => (last as f64 / ratio + 1e-9).floor() as usize + 1,
        }
    }

    /// Source frame index and interpolation weight of output frame `i`: the
    /// output is `(1 - w) * src[j] + w * src[j + 1]`.
    fn source_of(&self, i: usize, source_frames: usize) -> (usize, f64) {
        match *self {
            Self::Decimate { step } => (i * step, 0.0),
            Self::Interpolate { ratio } => {
                let s = i as f64 * ratio;
                let j = (s.floor() as usize).min(source_frames - 1);
                if j + 1 >= source_frames {
                    (source_frames - 1, 0.0)
                } else {
                    (j, s - j as f64)
                }
            }
        }
    }

    /// Resamples a flat `(T, N, 3)` buffer with `per_frame = N * 3` values a frame.
    fn apply(&self, flat: &[f32], per_frame: usize) -> Vec<f32> {
        let source_frames = flat.len() / per_frame;
        let frames = self.output_frames(source_frames);
        let mut out = Vec::with_capacity(frames * per_frame);
        for i in 0..frames {
            let (j, w) = self.source_of(i, source_frames);
            let a = &flat[j * per_frame..(j + 1) * per_frame];
            if w == 0.0 {
                out.extend_from_slice(a);
            } else {
                let b = &flat[(j + 1) * per_frame..(j + 2) * per_frame];
                out.extend(
                    a.iter()
                        .zip(b)
                        .map(|(&a, &b)| ((1.0 - w) * f64::from(a) + w * f64::from(b)) as f32),
                );
            }
        }
        out
    }
}

/// `motion` at `target_fps`; borrowed unchanged when the rate already matches.
pub fn resample(motion: &Motion, target_fps: f64) -> Cow<'_, Motion> {
    let plan = ResamplePlan::new(motion.fps(), target_fps);
    if plan == (ResamplePlan::Decimate { step: 1 }) {
        return Cow::Borrowed(motion);
    }
    let positions = plan.apply(motion.positions(), motion.vertex_count() * 3);
    let frames = plan.output_frames(motion.frame_count());
    let joints = motion.joints().map(|j| {
        Joints::new(
            plan.apply(j.positions(), j.count() * 3),
            frames,
            j.names().map(<[String]>::to_vec),
        )
        .expect("invariant: resampled joints keep their shape and finiteness")
    });
    Cow::Owned(motion.with_frames(positions, frames, joints, target_fps))
}
