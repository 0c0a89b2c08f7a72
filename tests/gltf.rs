//! glTF: the Khronos sample models in `../shared/data/gltf/` (RiggedFigure,
//! CesiumMan, Fox) sampled at the evaluation rate, skinned, z up; the frame
//! count against the durations read from the files' accessors, sizes,
//! bind-pose skinning against the mesh, the walk's feet on the ground, the
//! unmapped-rig (solid CoM) path, a GLB and an external-buffer copy, errors.

use std::path::{Path, PathBuf};

use humos_core::segmentation::SegmentationSource;
use humos_core::{Protocol, evaluate};
use humos_io::{LoadOptions, LoadedMotion, gltf_motion, load_motion};
use humos_tests::{assert_close, at, shared_data};
use serde_json::Value;

fn sample(name: &str) -> PathBuf {
    shared_data(&format!("gltf/{name}.gltf"))
}

fn at_fps(fps: f64) -> LoadOptions {
    LoadOptions {
        eval_fps: Some(fps),
        ..LoadOptions::default()
    }
}

fn load(path: &Path, options: &LoadOptions) -> LoadedMotion {
    load_motion(path, options).unwrap_or_else(|e| panic!("{e}"))
}

/// The animation's time range from the input accessors' min/max, read with
/// the `gltf` crate alone (no buffers).
fn duration_s(path: &Path, animation: usize) -> f64 {
    let gltf = ::gltf::Gltf::open(path).expect("a valid sample file");
    let animation = gltf.animations().nth(animation).expect("the animation");
    let bound = |v: Option<Value>| {
        v.and_then(|v| v.as_array().and_then(|a| a.first().and_then(Value::as_f64)))
            .expect("input accessors carry min and max")
    };
    let (start, end) = animation
        .samplers()
        .fold((f64::MAX, f64::MIN), |(s, e), x| {
            (s.min(bound(x.input().min())), e.max(bound(x.input().max())))
        });
    end - start
}

fn bounds(flat: &[f32]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::MAX; 3];
    let mut hi = [f64::MIN; 3];
    for p in flat.chunks_exact(3) {
        for k in 0..3 {
            lo[k] = lo[k].min(f64::from(p[k]));
            hi[k] = hi[k].max(f64::from(p[k]));
        }
    }
    (lo, hi)
}

fn lowest_per_frame(loaded: &LoadedMotion) -> Vec<f64> {
    let m = &loaded.motion;
    (0..m.frame_count())
        .map(|t| bounds(m.frame(t)).0[2])
        .collect()
}

#[test]
fn frame_count_is_duration_times_fps_plus_one() {
    for (name, animation) in [
        ("RiggedFigure", 0),
        ("CesiumMan", 0),
        ("Fox", 0),
        ("Fox", 1),
        ("Fox", 2),
    ] {
        let path = sample(name);
        let duration = duration_s(&path, animation);
        for fps in [20.0, 24.0, 30.0] {
            let options = LoadOptions {
                animation: Some(animation.to_string()),
                ..at_fps(fps)
            };
            let loaded = load(&path, &options);
            let want = (duration * fps + gltf_motion::FRAME_TOLERANCE).floor() as usize + 1;
            assert_eq!(
                loaded.motion.frame_count(),
                want,
                "{name} animation {animation} ({duration} s) at {fps} fps"
            );
            assert_eq!(loaded.motion.fps(), fps);
        }
    }
    // Whole numbers of frames: exactly duration x fps + 1.
    assert_eq!(
        load(&sample("CesiumMan"), &at_fps(20.0))
            .motion
            .frame_count(),
        41
    ); // 2 s
    assert_eq!(
        load(&sample("RiggedFigure"), &at_fps(20.0))
            .motion
            .frame_count(),
        26
    ); // 1.25 s
    assert_eq!(load(&sample("Fox"), &at_fps(24.0)).motion.frame_count(), 83); // 3.41667 s, 82 + 1
}

#[test]
fn default_rate_is_30_fps_and_said_so() {
    let loaded = load(&sample("CesiumMan"), &LoadOptions::default());
    assert_eq!(loaded.motion.fps(), gltf_motion::DEFAULT_FPS);
    assert_eq!(loaded.motion.frame_count(), 61);
    assert!(
        loaded.notes.iter().any(|n| n.contains("30 fps")),
        "{:?}",
        loaded.notes
    );
    let given = LoadOptions {
        input_fps: Some(25.0),
        ..LoadOptions::default()
    };
    assert_eq!(load(&sample("CesiumMan"), &given).motion.frame_count(), 51);
}

#[test]
fn humanoids_stand_upright_on_z_and_the_fox_is_long() {
    // (file, frame-0 height range in metres): RiggedFigure 1.476 m, CesiumMan 1.450 m.
    for (name, lo_h, hi_h) in [("RiggedFigure", 1.40, 1.55), ("CesiumMan", 1.40, 1.55)] {
        let loaded = load(&sample(name), &at_fps(20.0));
        let (lo, hi) = bounds(loaded.motion.frame(0));
        let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        assert!(
            (lo_h..=hi_h).contains(&size[2]),
            "{name} is {size:?} m (x, y, z)"
        );
        assert!(size[2] > size[0] && size[2] > size[1], "{name}: {size:?}");
        // Feet at the bottom: the lowest point is within 3 cm of z = 0, the head at the top.
        assert!(lo[2].abs() < 0.03, "{name}: lowest z {}", lo[2]);
        assert!(loaded.warnings.iter().all(|w| !w.contains("tall")));
    }
    // The fox: a quadruped, longer (y) than tall (z), in the file's units
    // (about 141 x 75: authored in centimetres), which is warned about.
    let fox = load(&sample("Fox"), &at_fps(20.0));
    let (lo, hi) = bounds(fox.motion.frame(0));
    let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    assert!(size[1] > size[2] && size[2] > size[0], "{size:?}");
    assert!((130.0..150.0).contains(&size[1]), "{size:?}");
    assert!(
        fox.warnings
            .iter()
            .any(|w| w.contains("tall") && w.contains("metres"))
    );
}

#[test]
fn bind_pose_skinning_reproduces_the_mesh() {
    for name in ["RiggedFigure", "CesiumMan", "Fox"] {
        let path = sample(name);
        let (skinned, rigid) = gltf_motion::rest_pose_check(&path).expect("loads");
        let (lo, hi) = bounds(&rigid);
        let extent = (0..3).map(|k| hi[k] - lo[k]).fold(1.0, f64::max);
        let worst = skinned
            .iter()
            .zip(&rigid)
            .map(|(a, b)| f64::from((a - b).abs()))
            .fold(0.0, f64::max);
        assert!(worst <= 1e-5 * extent, "{name}: {worst} (extent {extent})");
    }
    // Independently: RiggedFigure's raw positions are z up under a Z_UP root,
    // so the root matrix followed by the y-up -> z-up rotation is the identity.
    let path = sample("RiggedFigure");
    let file = gltf_motion::open(&path).expect("loads");
    let mesh = file.document.meshes().next().expect("a mesh");
    let primitive = mesh.primitives().next().expect("a primitive");
    let raw: Vec<f32> = primitive
        .reader(|b| file.buffer(b))
        .read_positions()
        .expect("positions")
        .flatten()
        .collect();
    let (_, rigid) = gltf_motion::rest_pose_check(&path).expect("loads");
    assert_eq!(raw.len(), rigid.len());
    for (a, b) in raw.iter().zip(&rigid) {
        assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    }
}

#[test]
fn the_walking_man_keeps_a_foot_on_the_ground() {
    // CesiumMan walks in place for 2 s: some vertex (a foot) is at the
    // floor in every frame; the clip's lowest point is near z = 0.
    let loaded = load(&sample("CesiumMan"), &at_fps(20.0));
    let lowest = lowest_per_frame(&loaded);
    let min = lowest.iter().copied().fold(f64::MAX, f64::min);
    let max = lowest.iter().copied().fold(f64::MIN, f64::max);
    assert!(min.abs() < 0.03, "clip minimum {min}");
    assert!(max - min < 0.07, "per-frame lowest spans {min} .. {max}");
    // The feet move: the clip is not a static pose.
    let m = &loaded.motion;
    let moved = (0..m.vertex_count())
        .map(|v| (at(m.frame(10), v) - at(m.frame(0), v)).length())
        .fold(0.0, f64::max);
    assert!(moved > 0.1, "largest displacement {moved}");
    // RiggedFigure's animation is one interpolation between two keyframes in
    // which only the arms and the neck differ: the legs and root hold still,
    // and the figure stands with its soles at z = 0 in every frame while its
    // arms swing (the hands move by about a third of a metre).
    let figure = load(&sample("RiggedFigure"), &at_fps(20.0));
    for (t, z) in lowest_per_frame(&figure).iter().enumerate() {
        assert_close(&format!("RiggedFigure lowest z, frame {t}"), *z, 0.0, 1e-4);
    }
    let m = &figure.motion;
    let last = m.frame_count() - 1;
    let swing = (0..m.vertex_count())
        .map(|v| (at(m.frame(last), v) - at(m.frame(0), v)).length())
        .fold(0.0, f64::max);
    assert!((0.2..0.5).contains(&swing), "arm swing {swing}");
}

#[test]
fn rigged_figure_is_segmented_by_its_bone_names_and_scored() {
    let loaded = load(&sample("RiggedFigure"), &at_fps(20.0));
    let segmentation = loaded.motion.segmentation().expect("a segmentation");
    assert_eq!(segmentation.source(), SegmentationSource::SkinningWeights);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let names = loaded
        .motion
        .joints()
        .and_then(|j| j.names())
        .expect("named joints")
        .to_vec();
    assert_eq!(names.len(), 19);
    assert!(names.iter().any(|n| n == "leg_joint_L_5"));
    assert!(loaded.motion.foot_points().is_some());
    let result = evaluate(&loaded.motion, &Protocol::humos()).expect("scores");
    assert_eq!(result.frames, 26);
    // A pose standing on its soles: no penetration, no float, no skating.
    assert_eq!(result.metrics.penetrate_cm, 0.0);
    assert_eq!(result.metrics.float_cm, 0.0);
    assert_eq!(result.metrics.skate_pct, Some(0.0));
}

#[test]
fn unmapped_rigs_take_the_solid_centre_of_mass() {
    // The fox's tail bones map to no body part: listed, and the body is
    // weighed as a uniform solid.
    let fox = load(&sample("Fox"), &at_fps(20.0));
    let warning = fox
        .warnings
        .iter()
        .find(|w| w.contains("map to no body part"))
        .expect("a warning naming the unmapped bones");
    for bone in ["b_Tail01_012", "b_Tail02_013", "b_Tail03_014"] {
        assert!(warning.contains(bone), "{warning}");
    }
    let motion = &fox.motion;
    let segmentation = motion.segmentation().expect("a segmentation");
    assert_eq!(segmentation.source(), SegmentationSource::SolidBody);
    // The lumped masses give the exact solid centroid on frame 0.
    let mass = humos_core::mass::MassModel::new(
        motion.frame(0),
        segmentation,
        humos_core::volume::CapFan::OmitClosingTriangle,
        72.4,
    )
    .expect("a solid");
    let (volume, exact) =
        humos_core::solid::solid_centroid(motion.frame(0), motion.faces()).expect("a solid");
    assert_close("fox volume", mass.body_volume_m3(), volume, 1e-9 * volume);
    let lumped = mass.centre_of_mass(motion.frame(0));
    assert!(
        (lumped - exact).length() < 1e-9 * 150.0,
        "{lumped} vs {exact}"
    );
    // On later frames the frame-0 lumping stays close to the exact solid
    // centroid within 4 % of the body length (the fox deforms as it looks round;
    // measured: 4.26 units, 3.0 %, at its worst frame).
    let worst = (0..motion.frame_count())
        .map(|t| {
            let (_, exact) = humos_core::solid::solid_centroid(motion.frame(t), motion.faces())
                .expect("a solid");
            (mass.centre_of_mass(motion.frame(t)) - exact).length()
        })
        .fold(0.0, f64::max);
    println!(
        "fox: frame-0 lumped vs exact solid centroid, worst frame: {worst} (units of a 141-long fox)"
    );
    assert!(worst < 0.04 * 141.0, "worst frame {worst}");
    let result = evaluate(motion, &Protocol::humos()).expect("scores");
    assert_eq!(result.segmentation, SegmentationSource::SolidBody);
    assert!(result.metrics.penetrate_cm.is_finite());

    // CesiumMan's nodes are unnamed in this copy: every bone is unmapped,
    // the solid path too; a joint map names them and the parts come back.
    let man = load(&sample("CesiumMan"), &at_fps(20.0));
    assert!(
        man.warnings.iter().any(|w| w.contains("node2")),
        "{:?}",
        man.warnings
    );
    assert_eq!(
        man.motion.segmentation().map(|s| s.source()),
        Some(SegmentationSource::SolidBody)
    );
    evaluate(&man.motion, &Protocol::humos()).expect("scores");
    let dir = tempfile::tempdir().expect("a temp dir");
    let map = dir.path().join("cesium_man.json");
    // The node layout of RiggedFigure's named rig (same exporter).
    let parts = [
        (2, "torso"),
        (11, "torso"),
        (12, "torso"),
        (3, "rightThigh"),
        (4, "rightLowerLeg"),
        (5, "rightLowerLeg"),
        (6, "rightLowerLeg"),
        (7, "leftThigh"),
        (8, "leftLowerLeg"),
        (9, "leftLowerLeg"),
        (10, "leftLowerLeg"),
        (13, "rightBicep"),
        (14, "rightForeArm"),
        (15, "rightForeArm"),
        (16, "leftBicep"),
        (17, "leftForeArm"),
        (18, "leftForeArm"),
        (19, "head"),
        (20, "head"),
    ];
    let json: serde_json::Map<String, Value> = parts
        .iter()
        .map(|(n, p)| (format!("node{n}"), Value::from(*p)))
        .collect();
    std::fs::write(&map, Value::Object(json).to_string()).expect("writes");
    let mapped = load(
        &sample("CesiumMan"),
        &LoadOptions {
            joint_map: Some(map.clone()),
            ..at_fps(20.0)
        },
    );
    assert_eq!(
        mapped.motion.segmentation().map(|s| s.source()),
        Some(SegmentationSource::SkinningWeights)
    );
    let result = evaluate(&mapped.motion, &Protocol::humos()).expect("scores");
    assert!(
        result.part_volumes_m3.iter().all(|&v| v > 0.0),
        "{:?}",
        result.part_volumes_m3
    );
    // A bad part name in the map is an error naming the map.
    std::fs::write(&map, r#"{"node2": "tail"}"#).expect("writes");
    let err = load_motion(
        &sample("CesiumMan"),
        &LoadOptions {
            joint_map: Some(map),
            ..at_fps(20.0)
        },
    )
    .expect_err("tail is not a part")
    .to_string();
    assert!(err.contains("joint map") && err.contains("tail"), "{err}");
}

#[test]
fn animations_are_chosen_by_name_or_index() {
    let path = sample("Fox");
    let by = |a: &str| {
        load_motion(
            &path,
            &LoadOptions {
                animation: Some(a.into()),
                ..at_fps(24.0)
            },
        )
    };
    let walk = by("Walk").expect("Walk").motion;
    assert_eq!(walk.frame_count(), 18); // 0.70833 s x 24 = 17, + 1
    assert_eq!(by("1").expect("index 1").motion.frame(5), walk.frame(5));
    assert_eq!(by("Run").expect("Run").motion.frame_count(), 28); // 1.15833 x 24 = 27.8
    let err = by("Trot").expect_err("no such animation").to_string();
    assert!(
        err.contains("Fox.gltf") && err.contains("\"Trot\"") && err.contains("Survey"),
        "{err}"
    );
}

/// The sample file's JSON and its buffer 0 bytes.
fn json_and_bin(path: &Path) -> (Value, Vec<u8>) {
    let file = gltf_motion::open(path).expect("loads");
    let text = std::fs::read_to_string(path).expect("reads");
    (
        serde_json::from_str(&text).expect("JSON"),
        file.buffers[0].clone(),
    )
}

/// A GLB: 12-byte header, JSON chunk (space-padded), BIN chunk (zero-padded).
fn glb(json: &Value, bin: &[u8]) -> Vec<u8> {
    let mut json = json.to_string().into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

#[test]
fn glb_and_external_buffers_load_identically() {
    let dir = tempfile::tempdir().expect("a temp dir");
    for name in ["RiggedFigure", "CesiumMan", "Fox"] {
        let path = sample(name);
        let want = load(&path, &at_fps(20.0)).motion;
        let (mut json, bin) = json_and_bin(&path);
        // Images are not read; drop their embedded data in the copies.
        json.as_object_mut().map(|o| o.remove("images"));
        json.as_object_mut().map(|o| o.remove("textures"));
        if let Some(materials) = json["materials"].as_array_mut() {
            materials
                .iter_mut()
                .for_each(|m| *m = serde_json::json!({}));
        }
        json["buffers"][0]
            .as_object_mut()
            .expect("a buffer")
            .remove("uri");
        let glb_path = dir.path().join(format!("{name}.glb"));
        std::fs::write(&glb_path, glb(&json, &bin)).expect("writes");
        let got = load(&glb_path, &at_fps(20.0)).motion;
        assert_eq!(got.frame_count(), want.frame_count(), "{name}");
        for t in 0..want.frame_count() {
            assert_eq!(got.frame(t), want.frame(t), "{name} .glb frame {t}");
        }
        // External buffer beside the file, with a space in its name.
        json["buffers"][0]["uri"] = Value::from(format!("{name}%20data.bin"));
        let gltf_path = dir.path().join(format!("{name}.gltf"));
        std::fs::write(&gltf_path, json.to_string()).expect("writes");
        std::fs::write(dir.path().join(format!("{name} data.bin")), &bin).expect("writes");
        let external = load(&gltf_path, &at_fps(20.0)).motion;
        assert_eq!(external.frame(3), want.frame(3), "{name} external buffer");
        // Missing buffer file: named.
        std::fs::remove_file(dir.path().join(format!("{name} data.bin"))).expect("removes");
        let err = load_motion(&gltf_path, &at_fps(20.0))
            .expect_err("missing buffer")
            .to_string();
        assert!(
            err.contains("buffers[0]") && err.contains("data.bin"),
            "{err}"
        );
    }
}

#[test]
fn truncated_and_malformed_files_are_clear_errors() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let path = sample("RiggedFigure");
    let (mut json, bin) = json_and_bin(&path);
    json["buffers"][0]
        .as_object_mut()
        .expect("a buffer")
        .remove("uri");
    let whole = glb(&json, &bin);
    let err_of = |name: &str, bytes: &[u8]| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).expect("writes");
        load_motion(&p, &at_fps(20.0))
            .expect_err("must fail")
            .to_string()
    };
    // A GLB cut short.
    let err = err_of("cut.glb", &whole[..whole.len() / 2]);
    assert!(err.contains("cut.glb") && err.contains("glTF"), "{err}");
    // A GLB whose BIN chunk is shorter than the buffer it declares.
    let mut short = json.clone();
    short["buffers"][0]["byteLength"] = Value::from(bin.len() + 4096);
    let err = err_of("short.glb", &glb(&short, &bin));
    assert!(err.contains("short.glb"), "{err}");
    // Malformed JSON.
    let text = std::fs::read_to_string(&path).expect("reads");
    let err = err_of("broken.gltf", &text.as_bytes()[..text.len() / 3]);
    assert!(
        err.contains("broken.gltf") && err.contains("not a valid glTF"),
        "{err}"
    );
    // Not glTF at all.
    let err = err_of("garbage.glb", b"definitely not a model");
    assert!(err.contains("garbage.glb") && err.contains("glTF"), "{err}");
    // A base64 buffer cut short.
    let mut cut = json.clone();
    let uri = text_uri(&text);
    cut["buffers"][0]["uri"] = Value::from(&uri[..uri.len() / 2]);
    let err = err_of("cut.gltf", cut.to_string().as_bytes());
    assert!(
        err.contains("cut.gltf") && err.contains("truncated"),
        "{err}"
    );
    // No meshes.
    let mut empty =
        serde_json::json!({"asset": {"version": "2.0"}, "nodes": [{}], "scenes": [{"nodes": [0]}]});
    empty["scene"] = Value::from(0);
    let err = err_of("empty.gltf", empty.to_string().as_bytes());
    assert!(
        err.contains("empty.gltf") && err.contains("no triangle mesh"),
        "{err}"
    );
}

fn text_uri(text: &str) -> String {
    let json: Value = serde_json::from_str(text).expect("JSON");
    json["buffers"][0]["uri"]
        .as_str()
        .expect("an embedded buffer")
        .to_string()
}

#[test]
fn no_animation_or_no_skin_is_a_static_pose() {
    let dir = tempfile::tempdir().expect("a temp dir");
    let text = std::fs::read_to_string(sample("RiggedFigure")).expect("reads");
    let mut json: Value = serde_json::from_str(&text).expect("JSON");
    json.as_object_mut().map(|o| o.remove("animations"));
    let still = dir.path().join("still.gltf");
    std::fs::write(&still, json.to_string()).expect("writes");
    let loaded = load(&still, &at_fps(20.0));
    assert_eq!(loaded.motion.frame_count(), gltf_motion::STATIC_FRAMES);
    assert!(
        loaded
            .notes
            .iter()
            .any(|n| n.contains("static pose") && n.contains("no animation")),
        "{:?}",
        loaded.notes
    );
    let result = evaluate(&loaded.motion, &Protocol::humos()).expect("scores");
    assert_eq!(result.metrics.dyn_stability_pct, 100.0);
    // No skin either: the mesh node's transform places it, a solid body.
    json.as_object_mut().map(|o| o.remove("skins"));
    json["nodes"][1].as_object_mut().map(|o| o.remove("skin"));
    let mesh = json["meshes"][0]["primitives"][0]["attributes"]
        .as_object_mut()
        .expect("attributes");
    mesh.remove("JOINTS_0");
    mesh.remove("WEIGHTS_0");
    let unskinned = dir.path().join("unskinned.gltf");
    std::fs::write(&unskinned, json.to_string()).expect("writes");
    let loaded = load(&unskinned, &at_fps(20.0));
    assert!(
        loaded.notes.iter().any(|n| n.contains("no skin")),
        "{:?}",
        loaded.notes
    );
    assert_eq!(
        loaded.motion.segmentation().map(|s| s.source()),
        Some(SegmentationSource::SolidBody)
    );
    let (lo, hi) = bounds(loaded.motion.frame(0));
    assert!(hi[2] - lo[2] > 1.4, "still upright: {lo:?} {hi:?}");
    evaluate(&loaded.motion, &Protocol::humos()).expect("scores");
}
