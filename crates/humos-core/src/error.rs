//! The crate's error type: one enum per concept, gathered in [`Error`].
//!
//! Every message names the offending field, what it holds and what was
//! expected, so that a loader can prefix the file name and hand it to a user.

use crate::ground::GroundError;
use crate::motion::MotionError;
use crate::protocol::ProtocolError;
use crate::segmentation::SegmentationError;

/// Anything that can stop an evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The motion's arrays are inconsistent (shapes, indices, NaN/inf).
    #[error(transparent)]
    Motion(#[from] MotionError),
    /// The body-part segmentation cannot be built or does not fit the mesh.
    #[error(transparent)]
    Segmentation(#[from] SegmentationError),
    /// A protocol name or parameter is invalid.
    #[error(transparent)]
    Protocol(#[from] ProtocolError),
    /// The ground cannot be used (an empty scene, a non-finite height).
    #[error(transparent)]
    Ground(#[from] GroundError),
    /// The motion has too few frames for the ZMP (second differences need
    /// three frames).
    #[error(
        "the motion has {frames} evaluated frame(s); at least 3 are needed (the ZMP uses second differences)"
    )]
    TooFewFrames {
        /// Frames after resampling to the protocol's rate.
        frames: usize,
    },
    /// The motion carries no segmentation; see [`crate::Segmentation`].
    #[error(
        "the motion has no body-part segmentation: give per-face part labels, part vertex lists or skinning weights"
    )]
    MissingSegmentation,
    /// Every part is empty, so the body has no volume and no mass.
    #[error(
        "the segmentation gives every part zero volume: the body has no mass (is the mesh closed and in metres?)"
    )]
    ZeroMass,
    /// The mesh has no area to sample pressure points from.
    #[error("the mesh surface has zero area in the first frame: cannot sample pressure points")]
    ZeroArea,
    /// A user-supplied pressure sample does not fit the mesh.
    #[error("pressure sample {index}: {problem}")]
    PressureSample {
        /// Position of the sample in the supplied list.
        index: usize,
        /// What is wrong with it.
        problem: String,
    },
}
