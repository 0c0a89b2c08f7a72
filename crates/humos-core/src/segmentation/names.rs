//! Joint (bone) names to body parts, for segmentations derived from skinning
//! weights (METRICS.md 1). Covers SMPL, SMPL-H and SMPL-X joint names, the
//! CMU BVH / MotionBuilder names, Mixamo (after its `mixamorig:` prefix) and
//! MakeHuman's default rig.

use super::Part;

/// The body part a joint's skin belongs to, by the joint's name; `None` for
/// a name no convention here knows.
///
/// A joint here is the bone it rotates: SMPL's `left_hip` and CMU's
/// `LeftUpLeg` both move the thigh; SMPL's `left_collar` and CMU's
/// `LeftShoulder` (the clavicle) are torso.
///
/// ```
/// use humos_core::segmentation::part_for_joint_name;
/// use humos_core::Part;
/// assert_eq!(part_for_joint_name("left_hip"), Some(Part::LeftThigh));
/// assert_eq!(part_for_joint_name("mixamorig:RightForeArm"), Some(Part::RightForeArm));
/// assert_eq!(part_for_joint_name("tail_03"), None);
/// ```
pub fn part_for_joint_name(name: &str) -> Option<Part> {
    let bare = name.rsplit(':').next().unwrap_or(name);
    let lower = bare.to_ascii_lowercase();
    let exact = match lower.as_str() {
        // SMPL family.
        "pelvis" | "spine1" | "spine2" | "spine3" | "left_collar" | "right_collar" => {
            Some(Part::Torso)
        }
        "neck" | "head" | "jaw" | "left_eye_smplhf" | "right_eye_smplhf" | "left_eye"
        | "right_eye" => Some(Part::Head),
        "left_shoulder" => Some(Part::LeftBicep),
        "right_shoulder" => Some(Part::RightBicep),
        "left_elbow" | "left_wrist" | "left_hand" => Some(Part::LeftForeArm),
        "right_elbow" | "right_wrist" | "right_hand" => Some(Part::RightForeArm),
        "left_hip" => Some(Part::LeftThigh),
        "right_hip" => Some(Part::RightThigh),
        "left_knee" | "left_ankle" | "left_foot" => Some(Part::LeftLowerLeg),
        "right_knee" | "right_ankle" | "right_foot" => Some(Part::RightLowerLeg),
        // CMU BVH, MotionBuilder and Mixamo.
        "hips" | "lowerback" | "spine" | "spine_1" | "lhipjoint" | "rhipjoint" | "leftshoulder"
        | "rightshoulder" | "chest" | "upperchest" => Some(Part::Torso),
        "neck1" | "headtop_end" | "head_end" => Some(Part::Head),
        "leftarm" => Some(Part::LeftBicep),
        "rightarm" => Some(Part::RightBicep),
        "leftforearm" | "lthumb" => Some(Part::LeftForeArm),
        "rightforearm" | "rthumb" => Some(Part::RightForeArm),
        "leftupleg" => Some(Part::LeftThigh),
        "rightupleg" => Some(Part::RightThigh),
        "leftleg" | "leftfoot" | "lefttoebase" | "lefttoe_end" => Some(Part::LeftLowerLeg),
        "rightleg" | "rightfoot" | "righttoebase" | "righttoe_end" => Some(Part::RightLowerLeg),
        // MakeHuman default rig.
        "root" | "spine05" | "spine04" | "spine03" | "spine02" | "spine01" | "clavicle.l"
        | "clavicle.r" | "pelvis.l" | "pelvis.r" | "breast.l" | "breast.r" => Some(Part::Torso),
        "neck01" | "neck02" | "neck03" | "head.001" => Some(Part::Head),
        "upperarm01.l" | "upperarm02.l" | "shoulder01.l" => Some(Part::LeftBicep),
        "upperarm01.r" | "upperarm02.r" | "shoulder01.r" => Some(Part::RightBicep),
        "upperleg01.l" | "upperleg02.l" => Some(Part::LeftThigh),
        "upperleg01.r" | "upperleg02.r" => Some(Part::RightThigh),
        _ => None,
    };
    exact.or_else(|| by_prefix(&lower))
}

/// Finger, toe and numbered-segment joints, recognised by their stem.
fn by_prefix(lower: &str) -> Option<Part> {
    const FINGERS: [&str; 5] = ["index", "middle", "ring", "pinky", "thumb"];
    for (side, forearm, lower_leg) in [
        ("left", Part::LeftForeArm, Part::LeftLowerLeg),
        ("right", Part::RightForeArm, Part::RightLowerLeg),
    ] {
        // SMPL-H/X fingers: left_index1 ... left_thumb3.
        if let Some(rest) = lower.strip_prefix(&format!("{side}_"))
            && FINGERS.iter().any(|f| rest.starts_with(f))
        {
            return Some(forearm);
        }
        // CMU / Mixamo hands and feet: LeftHandIndex1, LeftFingerBase, LeftToe_End.
        if let Some(rest) = lower.strip_prefix(side) {
            if rest.starts_with("hand") || rest.starts_with("finger") {
                return Some(forearm);
            }
            if rest.starts_with("toe") || rest.starts_with("foot") {
                return Some(lower_leg);
            }
        }
    }
    // MakeHuman: lowerarm01.L, wrist.R, finger1-2.L, lowerleg02.L, foot.R, toe3-1.L.
    let (stem, side) = lower.rsplit_once('.')?;
    let left = match side {
        "l" => true,
        "r" => false,
        _ => return None,
    };
    let pick = |l: Part, r: Part| if left { l } else { r };
    if ["lowerarm", "wrist", "finger", "metacarpal", "hand"]
        .iter()
        .any(|s| stem.starts_with(s))
    {
        return Some(pick(Part::LeftForeArm, Part::RightForeArm));
    }
    if ["lowerleg", "foot", "toe"]
        .iter()
        .any(|s| stem.starts_with(s))
    {
        return Some(pick(Part::LeftLowerLeg, Part::RightLowerLeg));
    }
    None
}
