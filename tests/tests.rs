//! Workspace integration tests, one binary (ripgrep's layout). Helpers live in
//! the `humos_tests` library (`lib.rs`, synthetic bodies in `bodies.rs`, the
//! example files in `example_motions.rs`). Modules:
//! - `reference`: the METRICS.md reference vectors in `../shared/data/reference/`.
//! - `volume`: part volumes (METRICS.md 2): boxes, split boxes and split
//!   icospheres against the divergence theorem, the omitted cap triangle.
//! - `dynamics`: centre of mass (3) and ZMP (4): symmetric bodies, static
//!   bodies, constant acceleration in closed form under both protocols, and
//!   the pipeline's fused angular-momentum sum against the plain definition.
//! - `support`: the base-of-support hull and the signed distance (6).
//! - `table`: the table metrics (7) on sequences counted by hand.
//! - `resampling`: evaluation at 20 fps (0): decimation and interpolation.
//! - `invariance`: property tests: rotation about z, translation in xy and the
//!   thread count change no metric.
//! - `errors`: bad input is a typed error with a clear message; empty parts
//!   are a warning.
//! - `examples`: `examples/motions/` regenerates identically and scores as
//!   its README says.
//! - `segmentation`: labels per face or vertex, the authors' JSON, skinning
//!   weights with joint names (1).
//! - `default_body`: the open default body: shapes, volume and mass, its
//!   segmentation, the baked asset against a rebuild, the CMU BVH clips.
//! - `smpl`: SMPL-family bodies: the forward pass against an f64 reference
//!   and closed forms, model-file layouts, AMASS / HUMOS-layout motions, and
//!   named errors for bad models and motions (synthetic models in
//!   `smpl_fixture.rs`).
//! - `bvh`: the CMU BVH clips: sizes, skeleton, z-up metres, T-pose, CRLF,
//!   errors naming file and line; retargeting a clip onto a scaled skeleton.
//! - `ground`: uneven ground (8): scene meshes, heights, support planes.
//! - `gltf`: glTF animations: the Khronos samples sampled, skinned and scored;
//!   GLB and external buffers, the solid-CoM path of unmapped rigs, errors.

mod bvh;
mod default_body;
mod dynamics;
mod errors;
mod examples;
mod gltf;
mod ground;
mod invariance;
mod reference;
mod resampling;
mod segmentation;
mod smpl;
mod support;
mod table;
mod volume;
