//! BVH: the CMU clips in `../shared/data/bvh/` parse with their declared
//! sizes and the CMU skeleton, convert to z-up metres with the hips where a
//! person's are and the feet on one floor, the T-pose frame is detected,
//! CRLF reads as LF, and bad files give errors naming the file and the line
//! or frame. Also retargeting a real clip onto a scaled copy of its skeleton.

use std::path::{Path, PathBuf};

use glam::{DAffine3, DVec3};
use humos_core::body::Rig;
use humos_core::body::retarget::{Retargeter, same_name_mapping};
use humos_io::LoadOptions;
use humos_io::bvh::{self, SkeletalClip};
use humos_tests::shared_data;

/// Clip name and declared frame count (data README).
const CLIPS: [(&str, usize); 5] = [
    ("cmu_07_01_walk", 317),
    ("cmu_09_01_run", 149),
    ("cmu_02_03_run", 174),
    ("cmu_16_07_jump", 423),
    ("cmu_02_04_jump_balance", 484),
];

/// The 31 joints of the CMU MotionBuilder-friendly conversion, file order.
const CMU_JOINTS: [&str; 31] = [
    "Hips",
    "LHipJoint",
    "LeftUpLeg",
    "LeftLeg",
    "LeftFoot",
    "LeftToeBase",
    "RHipJoint",
    "RightUpLeg",
    "RightLeg",
    "RightFoot",
    "RightToeBase",
    "LowerBack",
    "Spine",
    "Spine1",
    "Neck",
    "Neck1",
    "Head",
    "LeftShoulder",
    "LeftArm",
    "LeftForeArm",
    "LeftHand",
    "LeftFingerBase",
    "LeftHandIndex1",
    "LThumb",
    "RightShoulder",
    "RightArm",
    "RightForeArm",
    "RightHand",
    "RightFingerBase",
    "RightHandIndex1",
    "RThumb",
];

fn clip_path(name: &str) -> PathBuf {
    shared_data(&format!("bvh/{name}.bvh"))
}

fn skeletal(name: &str) -> SkeletalClip {
    bvh::load_skeletal(&clip_path(name), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e:#}"))
}

/// Heights (m) of the two toe tips (the End Sites under LeftToeBase and
/// RightToeBase) in canonical world transforms `world`.
fn toe_tips(clip: &SkeletalClip, world: &[DAffine3]) -> [DVec3; 2] {
    let skeleton = clip.skeleton();
    let sites = clip.end_site_positions(world);
    let tip = |joint: &str| {
        let j = skeleton.index_of(joint).expect("CMU joint");
        let site = clip
            .clip()
            .end_sites()
            .iter()
            .position(|e| e.parent == j)
            .expect("toe end site");
        sites[site]
    };
    [tip("LeftToeBase"), tip("RightToeBase")]
}

#[test]
fn every_clip_parses_with_its_declared_size_and_the_cmu_skeleton() {
    for (name, frames) in CLIPS {
        let clip = bvh::load(&clip_path(name)).unwrap_or_else(|e| panic!("{e:#}"));
        assert_eq!(clip.frame_count(), frames, "{name}");
        assert!(
            (clip.frame_time_secs() - 1.0 / 120.0).abs() < 1e-6,
            "{name}: frame time {}",
            clip.frame_time_secs()
        );
        assert_eq!(clip.fps(), 120.0, "{name}");
        let names: Vec<&str> = clip.joints().iter().map(|j| j.name.as_str()).collect();
        assert_eq!(names, CMU_JOINTS, "{name}");
        // 6 root channels + 3 per other joint.
        assert_eq!(clip.channel_count(), 6 + 3 * 30, "{name}");
        assert_eq!(clip.values().len(), frames * clip.channel_count(), "{name}");
        assert_eq!(
            clip.end_sites().len(),
            7,
            "{name}: toes, head, index fingers, thumbs"
        );
    }
}

#[test]
fn every_clip_starts_with_a_detected_tpose() {
    for (name, frames) in CLIPS {
        let clip = skeletal(name);
        let [to_first, next] = clip.tpose_change_deg();
        println!(
            "{name}: frame 0->1 {to_first:.2} deg, 1->2 {next:.3} deg; hips {:.3} m, \
             stature {:.3} m, scale {}",
            clip.hips_height_m(),
            clip.stature_m(),
            clip.units_to_metres()
        );
        assert!(clip.tpose_skipped(), "{name}: {:?}", clip.notes());
        assert_eq!(clip.frame_count(), frames - 1, "{name}");
        assert_eq!(clip.first_frame(), 1, "{name}");
        assert_eq!(clip.units_to_metres(), bvh::CMU_UNITS_TO_METRES, "{name}");
    }
}

#[test]
fn the_tpose_choice_can_be_forced() {
    let path = clip_path("cmu_07_01_walk");
    for (skip, frames) in [(Some(false), 317), (Some(true), 316), (None, 316)] {
        let options = LoadOptions {
            skip_tpose: skip,
            ..LoadOptions::default()
        };
        let clip = bvh::load_skeletal(&path, &options).unwrap_or_else(|e| panic!("{e:#}"));
        assert_eq!(clip.frame_count(), frames, "skip_tpose {skip:?}");
    }
    // A clip without its T-pose (frame 0 cut away) is not mistaken for one:
    // the walk's frames 1 and 2 are 0.2 to 1 degree apart.
    let text = std::fs::read_to_string(&path).expect("walk");
    let dir = tempfile::tempdir().expect("temp dir");
    let cut = dir.path().join("walk_without_tpose.bvh");
    std::fs::write(&cut, drop_first_frame(&text)).expect("write");
    let clip =
        bvh::load_skeletal(&cut, &LoadOptions::default()).unwrap_or_else(|e| panic!("{e:#}"));
    assert!(!clip.tpose_skipped(), "{:?}", clip.tpose_change_deg());
    assert_eq!(clip.frame_count(), 316);
}

/// The clip with frame 0 removed (and `Frames:` lowered by one).
fn drop_first_frame(text: &str) -> String {
    let mut out = Vec::new();
    let mut after_time = false;
    let mut dropped = false;
    for line in text.lines() {
        if let Some(n) = line.strip_prefix("Frames: ") {
            let n: usize = n.trim().parse().expect("frame count");
            out.push(format!("Frames: {}", n - 1));
            continue;
        }
        if after_time && !dropped {
            dropped = true;
            continue;
        }
        if line.starts_with("Frame Time:") {
            after_time = true;
        }
        out.push(line.to_string());
    }
    out.join("\n") + "\n"
}

#[test]
fn the_walk_stands_like_a_person_in_z_up_metres() {
    let clip = skeletal("cmu_07_01_walk");
    // Data README: the hips stand about 16.5 units, 0.93 m, above the floor.
    // In the T-pose, above the lowest point (a toe tip), 0.8 to 1.0 m is an
    // adult's hip-joint height (about 0.53 of a 1.6 to 1.9 m stature).
    let hips = clip.hips_height_m();
    assert!((0.8..=1.0).contains(&hips), "hips {hips} m");
    // The skeleton's own height (toe tip to the head's End Site) is less
    // than a person's: this conversion's spine, Hips to Spine1, is 0.25 m
    // (a person's hip joints to shoulders are about 0.5 m), so the head tip
    // stands at about 1.45 m. 1.3 to 1.7 m brackets that without allowing
    // a unit error (a factor 2.2 for inches, 10 for decimetres).
    let stature = clip.stature_m();
    assert!((1.3..=1.7).contains(&stature), "stature {stature} m");
    // z is up: the head is above the hips, the hips above the feet.
    let reference = clip.reference_world();
    let skeleton = clip.skeleton();
    let z = |name: &str| {
        reference[skeleton.index_of(name).expect("joint")]
            .translation
            .z
    };
    assert!(z("Head") > z("Hips") + 0.4 && z("Hips") > z("LeftFoot") + 0.6);
    // The walk moves mostly horizontally: the hips travel more in xy than z.
    let first = clip.world_transforms(0)[0].translation;
    let last = clip.world_transforms(clip.frame_count() - 1)[0].translation;
    let travel = last - first;
    println!(
        "walk hips travel {travel:?} m over {} frames",
        clip.frame_count()
    );
    assert!(travel.truncate().length() > 1.0, "travel {travel:?}");
    assert!(travel.z.abs() < 0.1, "travel {travel:?}");
}

#[test]
fn the_walks_feet_stay_on_one_floor() {
    let clip = skeletal("cmu_07_01_walk");
    // Per frame, the lower of the two toe tips (the End Sites under
    // LeftToeBase and RightToeBase): the foot in stance, or the one pushing
    // off at heel strike.
    let lowest: Vec<DVec3> = clip
        .frames()
        .map(|world| {
            let [l, r] = toe_tips(&clip, &world);
            if l.z <= r.z { l } else { r }
        })
        .collect();
    let floor = lowest.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
    let highest = lowest.iter().map(|p| p.z).fold(f64::NEG_INFINITY, f64::max);
    // The capture floor is not quite level in this clip (the stance toe is
    // ~1 cm up in the first step, ~6 cm up 3.6 m later), so fit a line
    // z = a + b s along the walking direction s (the hips' travel in xy) to
    // the lowest tips and ask for a gentle slope and small residuals: the
    // feet stay on one floor, no frame floats or sinks. (Across the walk a
    // plane fit is ill-posed: left and right tips are only 0.2 m apart.)
    let travel = {
        let first = clip.world_transforms(0)[0].translation;
        let last = clip.world_transforms(clip.frame_count() - 1)[0].translation;
        (last - first).truncate().normalize()
    };
    let along: Vec<(f64, f64)> = lowest
        .iter()
        .map(|p| (p.truncate().dot(travel), p.z))
        .collect();
    let (a, b) = fit_line(&along);
    let residual = along
        .iter()
        .map(|(s, z)| (z - (a + b * s)).abs())
        .fold(0.0, f64::max);
    let tilt_deg = b.atan().to_degrees().abs();
    let max_lift = clip
        .frames()
        .flat_map(|world| toe_tips(&clip, &world).map(|p| p.z))
        .fold(0.0f64, f64::max)
        - floor;
    let reference_floor = toe_tips(&clip, clip.reference_world())
        .into_iter()
        .map(|p| p.z)
        .fold(f64::INFINITY, f64::min);
    println!(
        "walk toe tips: lowest per frame {floor:.4} to {highest:.4} m (T-pose {reference_floor:.4}); \
         floor slope along the walk {tilt_deg:.2} deg, max residual {residual:.4} m; a tip lifts up to {max_lift:.3} m"
    );
    assert!(
        highest - floor < 0.10,
        "lowest tip spans {floor}..{highest} m"
    );
    assert!(tilt_deg < 2.0, "floor tilt {tilt_deg} deg");
    assert!(
        residual < 0.04,
        "lowest toe tip {residual} m off the floor plane"
    );
    // The T-pose frame stands on the same floor to a few cm (its straight
    // legs reach lower than the walk's bent stance knee).
    assert!(
        (floor - reference_floor).abs() < 0.06,
        "{floor} vs {reference_floor}"
    );
    // And the feet do leave the floor: a walk, not a slide.
    assert!(max_lift > 0.1, "max lift {max_lift}");
}

/// Least-squares line `z = a + b s` through `(s, z)` points.
fn fit_line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (ms, mz) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (s, z)| (a + s / n, b + z / n));
    let (sz, ss) = points.iter().fold((0.0, 0.0), |(a, b), (s, z)| {
        (a + (s - ms) * (z - mz), b + (s - ms) * (s - ms))
    });
    let slope = sz / ss;
    (mz - slope * ms, slope)
}

#[test]
fn crlf_reads_as_lf() {
    let path = clip_path("cmu_07_01_walk");
    let text = std::fs::read_to_string(&path).expect("walk");
    assert!(!text.contains('\r'), "the shared copy is LF");
    let dir = tempfile::tempdir().expect("temp dir");
    let crlf = dir.path().join("walk_crlf.bvh");
    std::fs::write(&crlf, text.replace('\n', "\r\n")).expect("write");
    let a = bvh::load(&path).unwrap_or_else(|e| panic!("{e:#}"));
    let b = bvh::load(&crlf).unwrap_or_else(|e| panic!("{e:#}"));
    assert_eq!(a, b);
}

/// A small valid file: root with 6 channels, one joint with 3, two frames.
/// Lines: 9 is the joint's CHANNELS, 17 Frames, 18 Frame Time, 19-20 frames.
const SMALL: &str = "HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
\tJOINT Leg
\t{
\t\tOFFSET 0 -8 0
\t\tCHANNELS 3 Xrotation Yrotation Zrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 -8 0
\t\t}
\t}
}
MOTION
Frames: 2
Frame Time: 0.0083333
0 16 0 0 0 0 0 0 0
0.1 16 0 0 0 0 5 0 0
";

/// Writes `text` as `name` in `dir` and returns the load error's message.
fn load_error(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    match bvh::load(&path) {
        Ok(_) => panic!("{name} loaded"),
        Err(e) => format!("{e:#}"),
    }
}

#[test]
fn bad_files_name_the_file_and_the_line_or_frame() {
    let dir = tempfile::tempdir().expect("temp dir");
    bvh::load(&{
        let p = dir.path().join("good.bvh");
        std::fs::write(&p, SMALL).expect("write");
        p
    })
    .unwrap_or_else(|e| panic!("{e:#}"));
    let walk = std::fs::read_to_string(clip_path("cmu_07_01_walk")).expect("walk");
    let walk_truncated: String = {
        let lines: Vec<&str> = walk.lines().collect();
        lines[..lines.len() - 3].join("\n") + "\n"
    };
    let walk_cut_mid_line = {
        let end = walk.trim_end().len() - 200;
        walk[..end].to_string()
    };
    let cases: [(&str, String, &[&str]); 8] = [
        (
            "channel_count.bvh",
            SMALL.replace("CHANNELS 3 Xrotation", "CHANNELS 4 Xrotation"),
            &["line 9", "CHANNELS declares 4 channels but names 3"],
        ),
        (
            "unknown_channel.bvh",
            SMALL.replace("Yrotation Zrotation", "Yrotation Qrotation"),
            &["line 9", "unknown channel \"Qrotation\""],
        ),
        (
            "truncated_lines.bvh",
            walk_truncated,
            &[
                "truncated MOTION",
                "after 314 of 317 frames",
                "frame 314 missing",
                "found 0 values, expected 96",
            ],
        ),
        (
            "truncated_mid_line.bvh",
            walk_cut_mid_line,
            &["line 504", "truncated MOTION, frame 316", "expected 96"],
        ),
        (
            "no_frame_time.bvh",
            SMALL.replace("Frame Time: 0.0083333\n", ""),
            &["line 18", "missing \"Frame Time"],
        ),
        (
            "zero_frame_time.bvh",
            SMALL.replace("0.0083333", "0"),
            &["line 18", "Frame Time 0 s is not positive"],
        ),
        (
            "not_a_number.bvh",
            SMALL.replace("0.1 16 0 0 0 0 5", "0.1 16 0 0 0 0 5deg"),
            &["line 20", "frame 1 value 6", "\"5deg\" is not a number"],
        ),
        (
            "offset_not_a_number.bvh",
            SMALL.replace(
                "OFFSET 0 -8 0\n\t\tCHANNELS",
                "OFFSET 0 -eight 0\n\t\tCHANNELS",
            ),
            &["line 8", "OFFSET", "\"-eight\" is not a number"],
        ),
    ];
    for (name, text, wants) in cases {
        let message = load_error(dir.path(), name, &text);
        assert!(message.contains(name), "{name}: {message}");
        for want in wants {
            assert!(message.contains(want), "{name}: {message:?} lacks {want:?}");
        }
    }
    // No ROOT, unbalanced braces.
    let message = load_error(
        dir.path(),
        "no_root.bvh",
        "HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 0.01\n",
    );
    assert!(
        message.contains("no_root.bvh") && message.contains("no ROOT"),
        "{message}"
    );
    let message = load_error(
        dir.path(),
        "braces.bvh",
        &SMALL.replace("\t}\n}\nMOTION", "\t}\nMOTION"),
    );
    assert!(
        message.contains("braces.bvh") && message.contains("line 3: unbalanced braces"),
        "{message}"
    );
    // A missing file names itself too.
    let missing = dir.path().join("missing.bvh");
    let message = format!("{:#}", bvh::load(&missing).expect_err("missing"));
    assert!(message.contains("missing.bvh"), "{message}");
}

#[test]
fn the_walk_retargets_onto_a_scaled_copy_of_its_skeleton_as_the_scaled_walk() {
    // Target: the walk's own skeleton in its T-pose, shrunk by 0.9 about a
    // point on the floor under the hips. Retargeting must give the walk
    // shrunk the same way: rotations copied, bones 0.9 long, steps 0.9 long.
    let clip = skeletal("cmu_07_01_walk");
    let reference = clip.reference_world();
    let floor = toe_tips(&clip, reference)
        .into_iter()
        .map(|p| p.z)
        .fold(f64::INFINITY, f64::min);
    let origin = DVec3::new(
        reference[0].translation.x,
        reference[0].translation.y,
        floor,
    );
    let shrink = |t: &DAffine3| DAffine3 {
        matrix3: t.matrix3,
        translation: origin + 0.9 * (t.translation - origin),
    };
    let rest: Vec<DAffine3> = reference.iter().map(shrink).collect();
    let rig = Rig::new(clip.skeleton().clone(), rest.clone()).expect("rig");
    let mapping = same_name_mapping(clip.skeleton(), rig.skeleton());
    assert_eq!(mapping.len(), 31);
    let retargeter =
        Retargeter::new(clip.skeleton(), reference, &rig, &rest, &mapping).expect("retargeter");
    // Hip heights differ by the lowest *joint* only (toe tips are end sites,
    // not joints), which scales too: the ratio is exactly 0.9.
    assert!((retargeter.translation_scale() - 0.9).abs() < 1e-9);
    let mut worst = 0.0f64;
    for (t, source) in clip.frames().enumerate().step_by(7) {
        let target = retargeter.frame(t, &source).expect("frame");
        for (s, g) in source.iter().zip(&target) {
            let want = shrink(s);
            worst = worst.max((g.translation - want.translation).length());
            worst = worst.max(
                (g.matrix3 - want.matrix3)
                    .abs()
                    .to_cols_array()
                    .iter()
                    .fold(0.0, |a, b| a.max(*b)),
            );
        }
        // Skinning matrices of the posed target against its rest are rigid.
        for m in rig.skinning_matrices(&target) {
            assert!((m.matrix3.determinant() - 1.0).abs() < 1e-9);
        }
    }
    assert!(worst < 1e-9, "worst deviation {worst}");
}

#[test]
fn the_jumps_thumb_flip_is_read_as_recorded() {
    // Data README: the left thumb's rotation flips for two frames near frame
    // 259 of the forward jump. The parser reports the data as it is; the
    // flip is the only jump above 20 degrees between consecutive frames
    // after the T-pose.
    let clip = bvh::load(&clip_path("cmu_16_07_jump")).unwrap_or_else(|e| panic!("{e:#}"));
    let mut jumps = Vec::new();
    let mut previous = clip.local_rotations(1);
    for t in 2..clip.frame_count() {
        let current = clip.local_rotations(t);
        for (j, (a, b)) in previous.iter().zip(&current).enumerate() {
            let degrees = a.angle_between(*b).to_degrees();
            if degrees > 20.0 {
                jumps.push((t, clip.joints()[j].name.as_str(), degrees.round()));
            }
        }
        previous = current;
    }
    println!("jump: rotation changes above 20 deg: {jumps:?}");
    assert!(!jumps.is_empty());
    for (t, name, _) in &jumps {
        assert!((255..=263).contains(t), "{jumps:?}");
        assert!(["LThumb", "LeftFingerBase"].contains(name), "{jumps:?}");
    }
    assert!(
        jumps
            .iter()
            .any(|(_, name, d)| *name == "LThumb" && *d > 120.0)
    );
}
