//! # humos-core
//!
//! The physics of human-motion plausibility, as defined by the HUMOS paper
//! (ECCV 2024) and its peers. Every quantity follows `METRICS.md` (the
//! project's contract, mirrored in `docs/metrics.md`):
//!
//! | module | METRICS.md | what it computes |
//! |---|---|---|
//! | [`segmentation`] | 1 | the ten body parts, from labels, vertex lists or skinning weights |
//! | [`volume`] | 2 | close-translate-fill part volumes |
//! | [`mass`] | 3 | per-vertex mass and the centre of mass |
//! | [`solid`] | 3 | the uniform-solid mass of a body whose parts are unknown |
//! | [`zmp`] | 4 | the zero moment point |
//! | [`sampling`], [`pressure`] | 5 | surface samples and the pressure-field centre of pressure |
//! | [`contact`], [`hull`], [`support`] | 6 | contact vertices, the base-of-support hull, signed distance |
//! | [`metrics`] | 7 | penetrate, float, skate, dynamic stability, BoS distance |
//! | [`ground`] | 8 | the ground plane or a scene mesh (BVH height queries), support planes |
//! | [`evaluate`] | all | the pipeline: a [`Motion`] and a [`Protocol`] in, a [`SequenceResult`] out |
//!
//! Frame and units everywhere: right-handed, **z up**, metres, seconds,
//! kilograms. The crate never touches the file system: loaders live in
//! `humos-io`.
//!
//! ```
//! use humos_core::{Motion, Protocol, Segmentation, evaluate};
//! # fn main() -> Result<(), humos_core::Error> {
//! // A unit cube resting on the ground for three frames, all of it "torso".
//! let (positions, faces) = humos_core::mesh::unit_cube();
//! let frames: Vec<f32> = (0..3).flat_map(|_| positions.iter().copied()).collect();
//! let segmentation = Segmentation::from_face_labels(&vec![9u8; faces.len()], &faces, 8)?;
//! let motion = Motion::new(frames, 3, faces, 20.0)?.with_segmentation(segmentation)?;
//! let result = evaluate(&motion, &Protocol::humos())?;
//! // A static body stands on its base of support: stable in every frame.
//! assert_eq!(result.metrics.dyn_stability_pct, 100.0);
//! assert_eq!(result.metrics.penetrate_cm, 0.0);
//! # Ok(()) }
//! ```
#![deny(missing_docs)]

pub mod body;
pub mod contact;
pub mod error;
pub mod evaluate;
mod fast_exp;
pub mod ground;
pub mod hull;
pub mod mass;
pub mod mesh;
pub mod metrics;
pub mod motion;
pub mod pressure;
pub mod protocol;
pub mod resample;
pub mod result;
pub mod sampling;
pub mod segmentation;
pub mod solid;
pub mod support;
pub mod volume;
pub mod zmp;

pub use error::Error;
pub use evaluate::{Evaluator, evaluate};
pub use ground::Ground;
pub use motion::{FootPoints, Joints, Motion};
pub use protocol::Protocol;
pub use result::{DatasetAggregate, SequenceResult, TableMetrics, Warning};
pub use segmentation::{Part, Segmentation};
