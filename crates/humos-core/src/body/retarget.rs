//! Retargeting: drive a target [`Rig`] with a source skeleton's motion, joint
//! by joint by name, without assuming the two share rest poses or bone
//! lengths.
//!
//! Both sides give a *reference pose* in which they look alike (e.g. the
//! source's T-pose frame and the target rig's T-pose). For a mapped target
//! joint `k` driven by source joint `j`, the source's world rotation change
//! from its reference,
//!
//! `ΔR_j(t) = R_src_j(t) R_src_ref_j^-1`,
//!
//! is applied to the target's reference: `R_tgt_k(t) = ΔR_j(t) R_tgt_ref_k`.
//! So a bone that points along +x in both references points where the source
//! bone points at time `t`, whatever local axes either rig uses. An unmapped
//! target joint takes its parent's `ΔR` (it keeps its reference rotation
//! relative to its parent); an unmapped root takes the identity.
//!
//! Positions come from forward kinematics over the target's own reference
//! bones, `p_k = p_parent + ΔR_parent (p_ref_k - p_ref_parent)`, so the
//! target keeps its bone lengths. The roots translate by the source root's
//! displacement from its reference times [`Retargeter::translation_scale`]
//! (target hip height over source hip height), so a shorter body takes
//! shorter steps and its feet stay on the floor.
//!
//! Everything here is in the canonical frame, z up, metres; transforms are
//! `world_from_joint`. No I/O.

use glam::{DAffine3, DMat3, DVec3};

use super::{Rig, Skeleton};

pub use super::rig::skinning_matrices;

/// Why a retargeting cannot be set up or a frame cannot be retargeted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RetargetError {
    /// A mapping names a joint the source skeleton does not have.
    #[error("retarget: the source skeleton has no joint {name:?}")]
    UnknownSourceJoint {
        /// The name in the mapping.
        name: String,
    },
    /// A mapping names a joint the target rig does not have.
    #[error("retarget: the target rig has no joint {name:?}")]
    UnknownTargetJoint {
        /// The name in the mapping.
        name: String,
    },
    /// Two mapping pairs drive the same target joint.
    #[error("retarget: target joint {name:?} is mapped twice")]
    DuplicateTarget {
        /// The target joint's name.
        name: String,
    },
    /// A reference pose does not hold one transform per joint.
    #[error("retarget: {what} holds {got} transforms, expected {expected} (one per joint)")]
    ReferenceLength {
        /// Which pose ("source reference" or "target reference").
        what: &'static str,
        /// Transforms given.
        got: usize,
        /// Joints in the skeleton.
        expected: usize,
    },
    /// A source frame does not hold one transform per source joint.
    #[error("retarget: source frame {frame} holds {got} transforms, expected {expected}")]
    FrameLength {
        /// The frame index (0-based, in the order given).
        frame: usize,
        /// Transforms given.
        got: usize,
        /// Joints in the source skeleton.
        expected: usize,
    },
    /// A transform holds a NaN or infinity, or its rotation part cannot be
    /// inverted.
    #[error("retarget: {what}, joint {joint}: transform is not finite and invertible")]
    Degenerate {
        /// Which pose ("source reference", "target reference", "source frame N").
        what: String,
        /// The joint index.
        joint: usize,
    },
}

/// The `(source, target)` pairs of joints with the same name in both
/// skeletons, in target order: the mapping for two rigs that share a naming
/// convention (the CMU BVH skeleton and the default body's `cmu_mb` rig).
pub fn same_name_mapping(source: &Skeleton, target: &Skeleton) -> Vec<(String, String)> {
    target
        .names()
        .iter()
        .filter(|name| source.index_of(name).is_some())
        .map(|name| (name.clone(), name.clone()))
        .collect()
}

/// Hip height of a pose (m): how far `joint` stands above the lowest joint of
/// `world` along z. Zero for an empty pose.
///
/// ```
/// use glam::{DAffine3, DVec3};
/// use humos_core::body::retarget::hip_height;
/// let pose = [
///     DAffine3::from_translation(DVec3::new(0.0, 0.0, 1.0)),
///     DAffine3::from_translation(DVec3::new(0.1, 0.0, 0.1)),
/// ];
/// assert!((hip_height(&pose, 0) - 0.9).abs() < 1e-12);
/// ```
///
/// # Panics
/// If `joint` is out of range.
pub fn hip_height(world: &[DAffine3], joint: usize) -> f64 {
    let lowest = world
        .iter()
        .map(|t| t.translation.z)
        .fold(f64::INFINITY, f64::min);
    world[joint].translation.z - lowest
}

/// A prepared retargeting from one source skeleton onto one target rig:
/// resolve the mapping and the reference poses once, then retarget frames
/// with [`Retargeter::frame`].
#[derive(Debug, Clone)]
pub struct Retargeter {
    source_len: usize,
    target_parents: Vec<Option<usize>>,
    /// For each target joint: the source joint driving it.
    driver: Vec<Option<usize>>,
    /// Source reference rotation parts, inverted.
    source_ref_rot_inv: Vec<DMat3>,
    /// The source joint whose displacement moves the target roots.
    source_root: usize,
    source_root_ref: DVec3,
    target_ref: Vec<DAffine3>,
    translation_scale: f64,
}

fn check_pose(what: &'static str, pose: &[DAffine3], expected: usize) -> Result<(), RetargetError> {
    if pose.len() != expected {
        return Err(RetargetError::ReferenceLength {
            what,
            got: pose.len(),
            expected,
        });
    }
    if let Some(joint) = pose.iter().position(|t| !invertible(t)) {
        return Err(RetargetError::Degenerate {
            what: what.to_string(),
            joint,
        });
    }
    Ok(())
}

fn invertible(t: &DAffine3) -> bool {
    t.is_finite() && t.matrix3.determinant().abs() > 1e-12
}

impl Retargeter {
    /// Prepares a retargeting.
    ///
    /// - `source` and `source_reference_world`: the source skeleton and its
    ///   reference pose (`world_from_joint`, z up, metres), e.g. a BVH clip's
    ///   T-pose frame.
    /// - `target` and `target_reference_world`: the target rig and its pose
    ///   that matches the source reference (e.g. the rig's T-pose; its bind
    ///   pose if that is already a T-pose).
    /// - `mapping`: `(source joint, target joint)` name pairs; see
    ///   [`same_name_mapping`].
    ///
    /// The translation scale is the target's hip height over the source's
    /// ([`hip_height`] of the target joint driven by the source root, else
    /// the target's first root, and of the source root, each above its own
    /// lowest joint in its reference); 1 when either height is below 1 mm.
    ///
    /// # Errors
    /// A name the skeletons do not have, a target joint mapped twice, a
    /// reference pose of the wrong length or with a degenerate transform.
    pub fn new<S: AsRef<str>, T: AsRef<str>>(
        source: &Skeleton,
        source_reference_world: &[DAffine3],
        target: &Rig,
        target_reference_world: &[DAffine3],
        mapping: &[(S, T)],
    ) -> Result<Self, RetargetError> {
        let target_skeleton = target.skeleton();
        check_pose("source reference", source_reference_world, source.len())?;
        check_pose(
            "target reference",
            target_reference_world,
            target_skeleton.len(),
        )?;
        let mut driver = vec![None; target_skeleton.len()];
        for (s, t) in mapping {
            let (s, t) = (s.as_ref(), t.as_ref());
            let j = source
                .index_of(s)
                .ok_or_else(|| RetargetError::UnknownSourceJoint { name: s.into() })?;
            let k = target_skeleton
                .index_of(t)
                .ok_or_else(|| RetargetError::UnknownTargetJoint { name: t.into() })?;
            if driver[k].replace(j).is_some() {
                return Err(RetargetError::DuplicateTarget { name: t.into() });
            }
        }
        let source_root = source
            .parents()
            .iter()
            .position(Option::is_none)
            .unwrap_or(0);
        let target_root = driver
            .iter()
            .position(|d| *d == Some(source_root))
            .or_else(|| target_skeleton.parents().iter().position(Option::is_none))
            .unwrap_or(0);
        let source_height = if source.is_empty() {
            0.0
        } else {
            hip_height(source_reference_world, source_root)
        };
        let target_height = if target_skeleton.is_empty() {
            0.0
        } else {
            hip_height(target_reference_world, target_root)
        };
        let translation_scale = if source_height > 1e-3 && target_height > 1e-3 {
            target_height / source_height
        } else {
            1.0
        };
        Ok(Self {
            source_len: source.len(),
            target_parents: target_skeleton.parents().to_vec(),
            driver,
            source_ref_rot_inv: source_reference_world
                .iter()
                .map(|t| t.matrix3.inverse())
                .collect(),
            source_root,
            source_root_ref: source_reference_world
                .get(source_root)
                .map_or(DVec3::ZERO, |t| t.translation),
            target_ref: target_reference_world.to_vec(),
            translation_scale,
        })
    }

    /// The factor applied to the source root's displacement (target hip
    /// height over source hip height, dimensionless).
    pub fn translation_scale(&self) -> f64 {
        self.translation_scale
    }

    /// Overrides [`Retargeter::translation_scale`] (1 keeps the source's
    /// displacement as it is).
    pub fn with_translation_scale(mut self, scale: f64) -> Self {
        self.translation_scale = scale;
        self
    }

    /// Retargets one source frame (`world_from_joint` per source joint, z up,
    /// metres) into the target's `world_from_joint` per target joint.
    /// `frame` only labels errors.
    ///
    /// # Errors
    /// A frame of the wrong length or with a degenerate transform.
    pub fn frame(
        &self,
        frame: usize,
        source_world: &[DAffine3],
    ) -> Result<Vec<DAffine3>, RetargetError> {
        if source_world.len() != self.source_len {
            return Err(RetargetError::FrameLength {
                frame,
                got: source_world.len(),
                expected: self.source_len,
            });
        }
        if let Some(joint) = source_world.iter().position(|t| !invertible(t)) {
            return Err(RetargetError::Degenerate {
                what: format!("source frame {frame}"),
                joint,
            });
        }
        let root_shift = source_world.get(self.source_root).map_or(DVec3::ZERO, |t| {
            (t.translation - self.source_root_ref) * self.translation_scale
        });
        let mut delta: Vec<DMat3> = Vec::with_capacity(self.target_ref.len());
        let mut out: Vec<DAffine3> = Vec::with_capacity(self.target_ref.len());
        for (k, reference) in self.target_ref.iter().enumerate() {
            let parent = self.target_parents[k];
            let d = match (self.driver[k], parent) {
                (Some(j), _) => source_world[j].matrix3 * self.source_ref_rot_inv[j],
                (None, Some(p)) => delta[p],
                (None, None) => DMat3::IDENTITY,
            };
            let translation = match parent {
                Some(p) => {
                    out[p].translation
                        + delta[p] * (reference.translation - self.target_ref[p].translation)
                }
                None => reference.translation + root_shift,
            };
            out.push(DAffine3 {
                matrix3: d * reference.matrix3,
                translation,
            });
            delta.push(d);
        }
        Ok(out)
    }
}

/// Retargets a whole motion: per-frame source world transforms (z up,
/// metres) to per-frame target world transforms, by [`Retargeter`] (see the
/// module docs for the method). Compose with [`skinning_matrices`] against
/// the rig's bind pose to skin the target mesh.
///
/// # Errors
/// As [`Retargeter::new`] and [`Retargeter::frame`] (the first bad frame).
pub fn retarget<S: AsRef<str>, T: AsRef<str>>(
    source_skeleton: &Skeleton,
    source_reference_world: &[DAffine3],
    source_frames: impl IntoIterator<Item = Vec<DAffine3>>,
    target: &Rig,
    target_reference_world: &[DAffine3],
    mapping: &[(S, T)],
) -> Result<Vec<Vec<DAffine3>>, RetargetError> {
    let retargeter = Retargeter::new(
        source_skeleton,
        source_reference_world,
        target,
        target_reference_world,
        mapping,
    )?;
    source_frames
        .into_iter()
        .enumerate()
        .map(|(t, world)| retargeter.frame(t, &world))
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use glam::DQuat;

    use super::*;

    fn skeleton(names: &[&str], parents: &[Option<usize>]) -> Skeleton {
        Skeleton::new(
            names.iter().map(|n| (*n).to_string()).collect(),
            parents.to_vec(),
        )
        .unwrap()
    }

    fn at(x: f64, y: f64, z: f64) -> DAffine3 {
        DAffine3::from_translation(DVec3::new(x, y, z))
    }

    /// Source: hips 1 m up, a leg straight down to the floor, a spine, an
    /// arm along +x. Joint axes deliberately rotated (the source's local
    /// frames are not the target's).
    fn source() -> (Skeleton, Vec<DAffine3>) {
        let s = skeleton(
            &["Hips", "Knee", "Foot", "Spine", "Arm", "Hand"],
            &[None, Some(0), Some(1), Some(0), Some(3), Some(4)],
        );
        let twist = DAffine3::from_quat(DQuat::from_rotation_z(0.7));
        let world = vec![
            at(0.0, 0.0, 1.0) * twist,
            at(0.0, 0.0, 0.5) * twist,
            at(0.0, 0.0, 0.0) * twist,
            at(0.0, 0.0, 1.5) * twist,
            at(0.0, 0.0, 1.5) * twist,
            at(0.6, 0.0, 1.5) * twist,
        ];
        (s, world)
    }

    /// Target: shorter (hips 0.8 m), an extra unmapped toe under the foot,
    /// an unmapped wrist between arm and hand, identity joint axes.
    fn target() -> Rig {
        let s = skeleton(
            &[
                "Hips", "Knee", "Foot", "Toe", "Spine", "Arm", "Wrist", "Hand",
            ],
            &[
                None,
                Some(0),
                Some(1),
                Some(2),
                Some(0),
                Some(4),
                Some(5),
                Some(6),
            ],
        );
        let rest = vec![
            at(0.0, 0.0, 0.8),
            at(0.0, 0.0, 0.42),
            at(0.0, 0.0, 0.05),
            at(0.0, -0.1, 0.0),
            at(0.0, 0.0, 1.2),
            at(0.0, 0.0, 1.2),
            at(0.4, 0.0, 1.2),
            at(0.5, 0.0, 1.2),
        ];
        Rig::new(s, rest).unwrap()
    }

    fn mapping() -> Vec<(&'static str, &'static str)> {
        ["Hips", "Knee", "Foot", "Spine", "Arm", "Hand"]
            .into_iter()
            .map(|n| (n, n))
            .collect()
    }

    fn assert_affine_close(got: &DAffine3, want: &DAffine3, tol: f64, what: &str) {
        assert!(
            got.abs_diff_eq(*want, tol),
            "{what}: got {got:?}, want {want:?}"
        );
    }

    fn retarget_one(frame: Vec<DAffine3>) -> (Vec<DAffine3>, f64) {
        let (s, s_ref) = source();
        let rig = target();
        let r = Retargeter::new(&s, &s_ref, &rig, rig.rest_world(), &mapping()).unwrap();
        (r.frame(0, &frame).unwrap(), r.translation_scale())
    }

    #[test]
    fn identity_motion_gives_the_rest_pose() {
        let (s, s_ref) = source();
        let rig = target();
        let frames = vec![s_ref.clone(); 3];
        let out = retarget(&s, &s_ref, frames, &rig, rig.rest_world(), &mapping()).unwrap();
        assert_eq!(out.len(), 3);
        for frame in &out {
            for (k, (got, want)) in frame.iter().zip(rig.rest_world()).enumerate() {
                assert_affine_close(got, want, 1e-12, &format!("joint {k}"));
            }
            for s in rig.skinning_matrices(frame) {
                assert_affine_close(&s, &DAffine3::IDENTITY, 1e-12, "skinning");
            }
        }
    }

    #[test]
    fn root_translation_moves_every_joint_by_the_scaled_amount() {
        let (_, s_ref) = source();
        let shift = DVec3::new(0.3, -0.2, 0.1);
        let moved: Vec<_> = s_ref
            .iter()
            .map(|t| DAffine3::from_translation(shift) * *t)
            .collect();
        let (out, scale) = retarget_one(moved);
        // Hip heights: target 0.8 above its toe at 0, source 1.0 above its foot.
        assert!((scale - 0.8).abs() < 1e-12, "scale {scale}");
        for (k, (got, rest)) in out.iter().zip(target().rest_world()).enumerate() {
            let want = DAffine3::from_translation(shift * 0.8) * *rest;
            assert_affine_close(got, &want, 1e-12, &format!("joint {k}"));
        }
    }

    #[test]
    fn rotating_one_source_joint_rotates_only_the_target_subtree() {
        let (_, s_ref) = source();
        // Rotate the source arm (and so its hand) 90 degrees about y at the
        // shoulder: the arm now hangs down.
        let q = DAffine3::from_quat(DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2));
        let pivot = s_ref[4].translation;
        let about = DAffine3::from_translation(pivot) * q * DAffine3::from_translation(-pivot);
        let mut posed = s_ref.clone();
        for j in [4, 5] {
            posed[j] = about * s_ref[j];
        }
        let (out, _) = retarget_one(posed);
        let rest = target().rest_world().to_vec();
        for k in 0..5 {
            assert_affine_close(&out[k], &rest[k], 1e-12, &format!("joint {k} outside"));
        }
        let shoulder = rest[5].translation;
        for k in 5..8 {
            let want = DAffine3::from_translation(shoulder)
                * q
                * DAffine3::from_translation(-shoulder)
                * rest[k];
            assert_affine_close(&out[k], &want, 1e-12, &format!("joint {k} inside"));
        }
        // The target hand hangs 0.5 m below its shoulder (its own arm length).
        assert!((out[7].translation - (shoulder - DVec3::Z * 0.5)).length() < 1e-12);
    }

    #[test]
    fn different_bone_lengths_keep_the_targets_lengths() {
        let (_, s_ref) = source();
        // An arbitrary pose: every source joint rotated differently, bones
        // of the source's own lengths.
        let src = source().0;
        let local_ref = super::super::rig::local_from_world(&src, &s_ref);
        let local: Vec<_> = local_ref
            .iter()
            .enumerate()
            .map(|(j, l)| {
                *l * DAffine3::from_quat(DQuat::from_euler(
                    glam::EulerRot::ZYX,
                    0.3 * j as f64,
                    -0.2 + 0.1 * j as f64,
                    0.25,
                ))
            })
            .collect();
        let posed = src.forward_kinematics(&local);
        let (out, _) = retarget_one(posed);
        let rig = target();
        let rest = rig.rest_world();
        for (k, parent) in rig.skeleton().parents().iter().enumerate() {
            if let Some(p) = *parent {
                let want = (rest[k].translation - rest[p].translation).length();
                let got = (out[k].translation - out[p].translation).length();
                assert!((got - want).abs() < 1e-12, "bone {k}: {got} vs {want}");
            }
            // Rotations stay rotations.
            let m = out[k].matrix3;
            assert!((m.determinant() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn unmapped_joints_keep_their_reference_local_rotation() {
        let (_, s_ref) = source();
        let mut posed = s_ref.clone();
        posed[2] = s_ref[2] * DAffine3::from_quat(DQuat::from_rotation_x(0.5));
        let (out, _) = retarget_one(posed);
        let rig = target();
        let rest_local = rig.rest_local();
        let local = super::super::rig::local_from_world(rig.skeleton(), &out);
        // Toe (3) is unmapped: same local transform as at rest.
        assert_affine_close(&local[3], &rest_local[3], 1e-12, "toe");
        assert!(!local[2].abs_diff_eq(rest_local[2], 1e-3), "foot moved");
    }

    #[test]
    fn bad_mappings_and_frames_are_errors() {
        let (s, s_ref) = source();
        let rig = target();
        let err =
            Retargeter::new(&s, &s_ref, &rig, rig.rest_world(), &[("Nope", "Hips")]).unwrap_err();
        assert_eq!(
            err,
            RetargetError::UnknownSourceJoint {
                name: "Nope".into()
            }
        );
        let err = Retargeter::new(
            &s,
            &s_ref,
            &rig,
            rig.rest_world(),
            &[("Hips", "Hips"), ("Knee", "Hips")],
        )
        .unwrap_err();
        assert!(matches!(err, RetargetError::DuplicateTarget { .. }));
        let r = Retargeter::new(&s, &s_ref, &rig, rig.rest_world(), &mapping()).unwrap();
        let err = r.frame(7, &s_ref[..2]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "retarget: source frame 7 holds 2 transforms, expected 6"
        );
        assert_eq!(same_name_mapping(&s, rig.skeleton()).len(), 6);
    }
}
