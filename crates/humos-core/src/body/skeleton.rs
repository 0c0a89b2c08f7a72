//! Kinematic trees and forward kinematics.

use glam::DAffine3;

/// Why a skeleton cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SkeletonError {
    /// Names and parents differ in length.
    #[error("skeleton: {names} joint names for {parents} parent entries")]
    Lengths {
        /// Names given.
        names: usize,
        /// Parent entries given.
        parents: usize,
    },
    /// A joint's parent does not come before it (or does not exist).
    #[error("skeleton: joint {joint} ({name}) has parent {parent}, which does not come before it")]
    ParentOrder {
        /// The joint.
        joint: usize,
        /// Its name.
        name: String,
        /// The parent index given.
        parent: usize,
    },
}

/// A kinematic tree: joint names and parents, every parent before its
/// children (so one pass in index order is a valid traversal).
#[derive(Debug, Clone, PartialEq)]
pub struct Skeleton {
    names: Vec<String>,
    parents: Vec<Option<usize>>,
}

impl Skeleton {
    /// A skeleton from names and parents (`None` for roots).
    ///
    /// # Errors
    /// Different lengths, or a parent that does not precede its child.
    pub fn new(names: Vec<String>, parents: Vec<Option<usize>>) -> Result<Self, SkeletonError> {
        if names.len() != parents.len() {
            return Err(SkeletonError::Lengths {
                names: names.len(),
                parents: parents.len(),
            });
        }
        for (joint, parent) in parents.iter().enumerate() {
            if let Some(parent) = *parent
                && parent >= joint
            {
                return Err(SkeletonError::ParentOrder {
                    joint,
                    name: names[joint].clone(),
                    parent,
                });
            }
        }
        Ok(Self { names, parents })
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether the skeleton has no joints.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Joint names, in index order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Parent of each joint (`None` for a root).
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }

    /// Index of the joint called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// World transforms from per-joint local transforms (each relative to its
    /// parent; a root's is relative to the world): `world[j] = world[parent]
    /// * local[j]`.
    ///
    /// ```
    /// use glam::{DAffine3, DVec3};
    /// use humos_core::body::Skeleton;
    /// let chain = Skeleton::new(vec!["a".into(), "b".into()], vec![None, Some(0)]).unwrap();
    /// let local = [DAffine3::from_translation(DVec3::X), DAffine3::from_translation(DVec3::Y)];
    /// let world = chain.forward_kinematics(&local);
    /// assert_eq!(world[1].translation, DVec3::new(1.0, 1.0, 0.0));
    /// ```
    ///
    /// # Panics
    /// If `local` does not hold one transform per joint.
    pub fn forward_kinematics(&self, local: &[DAffine3]) -> Vec<DAffine3> {
        assert_eq!(local.len(), self.len(), "one local transform per joint");
        let mut world: Vec<DAffine3> = Vec::with_capacity(local.len());
        for (j, l) in local.iter().enumerate() {
            let w = match self.parents[j] {
                Some(parent) => world[parent] * *l,
                None => *l,
            };
            world.push(w);
        }
        world
    }
}
