//! A skinned body's rig: its kinematic tree and its bind pose.
//!
//! The bind pose is what the mesh's rest vertices were skinned in:
//! `rest_world[j]` is `world_from_joint` of joint `j` at rest (z up,
//! metres). A posed frame's skinning matrix is then
//! `S_j = world_from_joint_posed * rest_world[j]^-1` ([`Rig::skinning_matrices`]).

use glam::DAffine3;

use super::Skeleton;

/// Why a rig cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RigError {
    /// The bind pose does not hold one transform per joint.
    #[error("rig: {transforms} rest transforms for {joints} joints")]
    Lengths {
        /// Joints in the skeleton.
        joints: usize,
        /// Rest transforms given.
        transforms: usize,
    },
    /// A rest transform holds a NaN or an infinity, or cannot be inverted.
    #[error("rig: rest transform of joint {joint} ({name}) is not finite and invertible")]
    Degenerate {
        /// The joint.
        joint: usize,
        /// Its name.
        name: String,
    },
}

/// A target body's rig: a [`Skeleton`] and its bind pose (`world_from_joint`
/// at rest, z up, metres, one per joint in index order).
#[derive(Debug, Clone, PartialEq)]
pub struct Rig {
    skeleton: Skeleton,
    rest_world: Vec<DAffine3>,
}

impl Rig {
    /// A rig from its skeleton and bind pose.
    ///
    /// # Errors
    /// A bind pose of the wrong length, or a transform that is not finite or
    /// not invertible (zero determinant).
    pub fn new(skeleton: Skeleton, rest_world: Vec<DAffine3>) -> Result<Self, RigError> {
        if rest_world.len() != skeleton.len() {
            return Err(RigError::Lengths {
                joints: skeleton.len(),
                transforms: rest_world.len(),
            });
        }
        for (joint, t) in rest_world.iter().enumerate() {
            if !t.is_finite() || t.matrix3.determinant().abs() < 1e-12 {
                return Err(RigError::Degenerate {
                    joint,
                    name: skeleton.names()[joint].clone(),
                });
            }
        }
        Ok(Self {
            skeleton,
            rest_world,
        })
    }

    /// The kinematic tree.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// The bind pose: `world_from_joint` at rest (z up, metres).
    pub fn rest_world(&self) -> &[DAffine3] {
        &self.rest_world
    }

    /// The bind pose as local transforms (`parent_from_joint`; a root's is its
    /// world transform), so that `skeleton().forward_kinematics(&rest_local())`
    /// gives back [`Rig::rest_world`] (to rounding).
    pub fn rest_local(&self) -> Vec<DAffine3> {
        local_from_world(&self.skeleton, &self.rest_world)
    }

    /// Skinning matrices of one posed frame: `S_j = posed_world[j] *
    /// rest_world[j]^-1` (posed world from rest world), the input of
    /// [`super::skin_frame`]. The bind pose itself gives identities.
    ///
    /// # Panics
    /// If `posed_world` does not hold one transform per joint.
    pub fn skinning_matrices(&self, posed_world: &[DAffine3]) -> Vec<DAffine3> {
        skinning_matrices(posed_world, &self.rest_world)
    }
}

/// Skinning matrices `S_j = posed_world[j] * rest_world[j]^-1` (posed world
/// from rest world, z up, metres): a vertex skinned in the rest pose at
/// `x` moves to `S_j x` with joint `j`.
///
/// ```
/// use glam::{DAffine3, DVec3};
/// use humos_core::body::rig::skinning_matrices;
/// let rest = [DAffine3::from_translation(DVec3::new(0.0, 0.0, 1.0))];
/// let posed = [DAffine3::from_translation(DVec3::new(0.5, 0.0, 1.0))];
/// let s = skinning_matrices(&posed, &rest);
/// assert_eq!(s[0].transform_point3(DVec3::new(0.0, 0.0, 1.2)), DVec3::new(0.5, 0.0, 1.2));
/// ```
///
/// # Panics
/// If the two slices differ in length.
pub fn skinning_matrices(posed_world: &[DAffine3], rest_world: &[DAffine3]) -> Vec<DAffine3> {
    assert_eq!(
        posed_world.len(),
        rest_world.len(),
        "one posed transform per rest transform"
    );
    posed_world
        .iter()
        .zip(rest_world)
        .map(|(posed, rest)| *posed * rest.inverse())
        .collect()
}

/// Local transforms (`parent_from_joint = world[parent]^-1 * world[j]`; a
/// root's is its world transform) from world transforms: the inverse of
/// [`Skeleton::forward_kinematics`].
///
/// # Panics
/// If `world` does not hold one transform per joint.
pub fn local_from_world(skeleton: &Skeleton, world: &[DAffine3]) -> Vec<DAffine3> {
    assert_eq!(world.len(), skeleton.len(), "one world transform per joint");
    skeleton
        .parents()
        .iter()
        .zip(world)
        .map(|(parent, w)| match parent {
            Some(p) => world[*p].inverse() * *w,
            None => *w,
        })
        .collect()
}
