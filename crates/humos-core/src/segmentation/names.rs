//! Joint (bone) names to body parts, for segmentations derived from skinning
//! weights (METRICS.md 1). Covers SMPL, SMPL-H and SMPL-X joint names, the
//! CMU BVH / MotionBuilder names, Mixamo (after its `mixamorig:` prefix) and
//! MakeHuman's default rig, the Cesium glTF sample rig (`leg_joint_L_1`, ...),
//! and, last, a generic reading of the words in a name (side + body word).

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
    exact
        .or_else(|| by_prefix(&lower))
        .or_else(|| cesium_rig(&lower))
        .or_else(|| generic(bare))
}

/// The rig of the Khronos glTF samples RiggedFigure and CesiumMan
/// (COLLADA2GLTF exports, sometimes with a `Skeleton_` prefix): each chain
/// is numbered from the body outwards, `leg_joint_L_1` the hip (it rotates
/// the thigh), `_2` the knee, `_3` the ankle and `_5` the toe;
/// `arm_joint_L_1` the shoulder, `_2` the elbow, `_3` the wrist.
fn cesium_rig(lower: &str) -> Option<Part> {
    let name = lower.strip_prefix("skeleton_").unwrap_or(lower);
    if name.starts_with("torso_joint_") {
        return Some(Part::Torso);
    }
    if name.starts_with("neck_joint_") || name.starts_with("head_joint_") {
        return Some(Part::Head);
    }
    let (limb, rest) = name.split_once("_joint_")?;
    let (side, segment) = rest.split_once('_')?;
    let left = match side {
        "l" => true,
        "r" => false,
        _ => return None,
    };
    let pick = |l: Part, r: Part| Some(if left { l } else { r });
    match (limb, segment) {
        ("leg", "1") => pick(Part::LeftThigh, Part::RightThigh),
        ("leg", _) => pick(Part::LeftLowerLeg, Part::RightLowerLeg),
        ("arm", "1") => pick(Part::LeftBicep, Part::RightBicep),
        ("arm", _) => pick(Part::LeftForeArm, Part::RightForeArm),
        _ => None,
    }
}

/// The words of a bone name: split at non-letters and at lower-to-upper
/// case changes (`b_LeftUpperArm_06` -> b, left, upper, arm), lowercase.
fn words(name: &str) -> Vec<String> {
    let mut words: Vec<String> = Vec::new();
    let mut current = String::new();
    let mut previous_lower = false;
    for c in name.chars() {
        if !c.is_ascii_alphabetic() {
            if !current.is_empty() {
                words.push(std::mem::take(&mut current));
            }
            previous_lower = false;
            continue;
        }
        if c.is_ascii_uppercase() && previous_lower && !current.is_empty() {
            words.push(std::mem::take(&mut current));
        }
        previous_lower = c.is_ascii_lowercase();
        current.push(c.to_ascii_lowercase());
    }
    if !current.is_empty() {
        words.push(current);
    }
    words
}

/// Generic rig names, read word by word ([`words`]): a side (`left`/`l`,
/// `right`/`r`, as a word, a `_L`/`.L` suffix or an `l_` prefix) and a body
/// word. Head words need no side; arm, hand, leg and foot words do (without
/// one the bone maps to nothing); spine, chest, pelvis, hip and collar words
/// are torso (`hip` with a side is the thigh, as SMPL's `left_hip`).
///
/// ```
/// use humos_core::segmentation::part_for_joint_name;
/// use humos_core::Part;
/// assert_eq!(part_for_joint_name("b_LeftUpperArm_09"), Some(Part::LeftBicep));
/// assert_eq!(part_for_joint_name("Bip01 R Calf"), Some(Part::RightLowerLeg));
/// assert_eq!(part_for_joint_name("thigh.L"), Some(Part::LeftThigh));
/// assert_eq!(part_for_joint_name("b_Tail01_012"), None);
/// ```
fn generic(name: &str) -> Option<Part> {
    let words = words(name);
    let has = |w: &str| words.iter().any(|x| x == w);
    let any = |list: &[&str]| list.iter().any(|w| has(w));
    let left = has("left") || has("l");
    let right = has("right") || has("r");
    let side = match (left, right) {
        (true, false) => Some(true),
        (false, true) => Some(false),
        _ => None,
    };
    let sided = |l: Part, r: Part| side.map(|left| if left { l } else { r });
    if any(&[
        "head", "neck", "jaw", "skull", "eye", "face", "nose", "chin",
    ]) {
        return Some(Part::Head);
    }
    let fore = any(&["fore", "lower", "lo"]);
    let upper = any(&["upper", "up"]);
    const HAND: &[&str] = &[
        "hand", "finger", "thumb", "index", "middle", "ring", "pinky", "little", "wrist", "palm",
        "elbow", "forearm", "lowerarm", "radius", "ulna",
    ];
    if any(HAND) || (has("arm") && fore) {
        return sided(Part::LeftForeArm, Part::RightForeArm);
    }
    if any(&["upperarm", "bicep", "humerus"]) || has("arm") {
        return sided(Part::LeftBicep, Part::RightBicep);
    }
    const THIGH: &[&str] = &["thigh", "upleg", "upperleg", "femur"];
    if any(THIGH) || (has("leg") && upper) || (has("hip") && side.is_some()) {
        return sided(Part::LeftThigh, Part::RightThigh);
    }
    const SHANK: &[&str] = &[
        "foot", "feet", "toe", "toes", "ankle", "heel", "shin", "calf", "knee", "lowerleg",
        "shank", "leg", "ball",
    ];
    if any(SHANK) {
        return sided(Part::LeftLowerLeg, Part::RightLowerLeg);
    }
    const TORSO: &[&str] = &[
        "spine", "chest", "torso", "pelvis", "hip", "hips", "abdomen", "belly", "waist", "back",
        "clavicle", "collar", "shoulder", "breast", "stomach", "ribs",
    ];
    if any(TORSO) {
        return Some(Part::Torso);
    }
    None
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
