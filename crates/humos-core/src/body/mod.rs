//! Body models: the pieces that turn pose and shape parameters into a
//! [`crate::Motion`]'s vertices — kinematic trees, forward kinematics and
//! linear blend skinning, shared by every body the project drives (SMPL
//! family, the open default body, skinned glTF).
//!
//! Frames: each model works in its own canonical frame (SMPL: the model's
//! y-up template rotated by the root orientation into AMASS's z-up world);
//! loaders convert to z up, metres, before building a motion.

pub mod default_body;
pub mod makehuman;
pub mod retarget;
pub mod rig;
pub mod skeleton;
pub mod skinning;
pub mod smpl;

pub use default_body::{DefaultBody, DefaultBodyError, ShapedBody};
pub use rig::{Rig, RigError};
pub use skeleton::{Skeleton, SkeletonError};
pub use skinning::{SkinWeights, skin_frame};
pub use smpl::{
    Betas, JointRegressor, SmplError, SmplFamily, SmplModel, SmplModelData, SmplOutput,
};

/// Shape of the open default body (MakeHuman macro parameters), each in
/// [0, 1]: 0.5 is the average young adult. `gender` 0 is female, 1 male.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyShape {
    /// 0 female .. 1 male.
    pub gender: f64,
    /// 0 least .. 1 most muscular.
    pub muscle: f64,
    /// 0 lightest .. 1 heaviest.
    pub weight: f64,
    /// 0 shortest .. 1 tallest.
    pub height: f64,
}

impl Default for BodyShape {
    fn default() -> Self {
        Self {
            gender: 0.5,
            muscle: 0.5,
            weight: 0.5,
            height: 0.5,
        }
    }
}

impl BodyShape {
    /// The first parameter outside [0, 1], as `(name, value)`.
    pub fn out_of_range(&self) -> Option<(&'static str, f64)> {
        [
            ("gender", self.gender),
            ("muscle", self.muscle),
            ("weight", self.weight),
            ("height", self.height),
        ]
        .into_iter()
        .find(|(_, v)| !(0.0..=1.0).contains(v))
    }
}
