//! SMPL-family bodies (FORMATS.md): the forward pass against an independent
//! f64 reference and in closed form, model files in every layout, AMASS and
//! HUMOS-layout motions through `load_motion`, and every bad input of the
//! issue giving an error that names the file and the problem. Model files
//! are synthetic (`humos_tests::smpl_fixture`), written to a temp dir.

use std::path::{Path, PathBuf};

use humos_core::body::{Betas, SmplFamily, SmplModel};
use humos_core::{Protocol, evaluate};
use humos_io::{LoadOptions, load_motion, smpl_model};
use humos_tests::smpl_fixture::{
    self as fx, Amass, Family, Layout, Model, Rng, Sparse, reference_forward, walk_poses,
    write_amass, write_model,
};

/// Writes `model` to `dir/name` in `layout` and loads it with humos.
fn written(dir: &Path, name: &str, model: &Model, layout: Layout) -> SmplModel {
    let path = dir.join(name);
    write_model(model, layout, &[], &path).expect("write model");
    smpl_model::load(&path).expect("load model")
}

fn random(rng: &mut Rng, n: usize, scale: f64) -> Vec<f64> {
    (0..n).map(|_| scale * rng.uniform()).collect()
}

/// A `--body-models` folder with male, female and neutral SMPL-H models and
/// a neutral SMPL model; the female differs in shape so the tests can tell.
fn body_models_dir() -> (tempfile::TempDir, Model) {
    let dir = tempfile::tempdir().expect("temp dir");
    let smplh = fx::model(Family::SmplH, 10, 7);
    for g in ["MALE", "NEUTRAL"] {
        write_model(
            &smplh,
            Layout::default(),
            &[],
            &dir.path().join(format!("smplh/SMPLH_{g}.npz")),
        )
        .expect("write");
    }
    let female = fx::model(Family::SmplH, 10, 8);
    write_model(
        &female,
        Layout {
            posedirs_flat: true,
            sparse: Some(Sparse::CscInferred),
        },
        &[],
        &dir.path().join("smplh/SMPLH_FEMALE.npz"),
    )
    .expect("write");
    let smpl = fx::model(Family::Smpl, 10, 9);
    write_model(
        &smpl,
        Layout::default(),
        &[],
        &dir.path().join("smpl/SMPL_NEUTRAL.npz"),
    )
    .expect("write");
    (dir, smplh)
}

fn max_diff(got: &[f32], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    got.iter()
        .zip(want)
        .map(|(&g, &w)| (f64::from(g) - w).abs())
        .fold(0.0, f64::max)
}

// ---- the forward pass -------------------------------------------------------

#[test]
fn forward_matches_an_independent_f64_reference() {
    let dir = tempfile::tempdir().expect("temp dir");
    for (family, seed) in [(Family::Smpl, 1), (Family::SmplH, 2), (Family::SmplX, 3)] {
        let model = fx::model(family, 10, seed);
        let humos = written(
            dir.path(),
            &format!("{family:?}.npz"),
            &model,
            Layout::default(),
        );
        let j = model.joint_count();
        let frames = 11; // more than one rayon batch, and a partial one
        let mut rng = Rng::new(100 + seed);
        let betas = random(&mut rng, 10, 2.0);
        let poses = random(&mut rng, frames * 3 * j, 1.5);
        let trans = random(&mut rng, frames * 3, 1.0);
        let out = humos
            .forward(Betas::Shared(&betas), &poses, &trans)
            .expect("forward");
        let (want_v, want_j) = reference_forward(&model, &betas, &poses, &trans);
        assert_eq!(out.frames, frames);
        let dv = max_diff(&out.vertices, &want_v);
        let dj = max_diff(&out.joints, &want_j);
        assert!(dv < 1e-5, "{family:?} vertices differ by {dv} m");
        assert!(dj < 1e-5, "{family:?} joints differ by {dj} m");
        // Deterministic: the same call gives the same bits.
        let again = humos
            .forward(Betas::Shared(&betas), &poses, &trans)
            .expect("forward");
        assert_eq!(again, out);
    }
}

#[test]
fn zero_pose_and_zero_betas_give_the_template_exactly() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = fx::model(Family::Smpl, 10, 4);
    let humos = written(dir.path(), "smpl.npz", &model, Layout::default());
    let frames = 3;
    let out = humos
        .forward(
            Betas::Shared(&[0.0; 10]),
            &vec![0.0; frames * 72],
            &vec![0.0; frames * 3],
        )
        .expect("forward");
    let template: Vec<f32> = model.v_template.iter().map(|&x| x as f32).collect();
    for t in 0..frames {
        let v3 = template.len();
        assert_eq!(&out.vertices[t * v3..(t + 1) * v3], &template[..]);
    }
    // The joints are the regressed rest joints (box centres).
    let (_, want_j) = reference_forward(&model, &[], &vec![0.0; 72], &[0.0; 3]);
    assert!(max_diff(&out.joints[..72], &want_j) < 1e-7);
}

#[test]
fn a_90_degree_left_elbow_rotation_moves_only_its_skinned_vertices() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = fx::model(Family::Smpl, 10, 5);
    let humos = written(dir.path(), "smpl.npz", &model, Layout::default());
    let elbow = humos.skeleton().index_of("left_elbow").expect("left_elbow");
    assert_eq!(elbow, 18);
    let mut rng = Rng::new(55);
    let betas = random(&mut rng, 10, 1.0);
    let mut pose = random(&mut rng, 72, 0.4);
    let trans = [0.1, -0.2, 0.9];
    let before = humos
        .forward(Betas::Shared(&betas), &pose, &trans)
        .expect("forward");
    pose[3 * elbow..3 * elbow + 3].copy_from_slice(&[0.0, 0.0, std::f64::consts::FRAC_PI_2]);
    let after = humos
        .forward(Betas::Shared(&betas), &pose, &trans)
        .expect("forward");
    // The elbow and its descendants: left_wrist, left_hand.
    let parents = humos.skeleton().parents();
    let moved_joint = |mut j: usize| loop {
        if j == elbow {
            break true;
        }
        match parents[j] {
            Some(p) => j = p,
            None => break false,
        }
    };
    let j = model.joint_count();
    let (mut moved, mut still) = (0, 0);
    for v in 0..model.vertex_count() {
        let skinned = (0..j).any(|jj| model.weights[v * j + jj] != 0.0 && moved_joint(jj));
        let (a, b) = (
            &before.vertices[3 * v..3 * v + 3],
            &after.vertices[3 * v..3 * v + 3],
        );
        if skinned {
            moved += 1;
            assert_ne!(
                a, b,
                "vertex {v} is skinned to the elbow chain but did not move"
            );
        } else {
            still += 1;
            assert_eq!(
                a, b,
                "vertex {v} is not skinned to the elbow chain but moved"
            );
        }
    }
    assert!(moved >= 24 && still > moved, "moved {moved}, still {still}");
    // The joints: only the elbow's descendants move (the elbow turns in place).
    for jj in 0..j {
        let (a, b) = (
            &before.joints[3 * jj..3 * jj + 3],
            &after.joints[3 * jj..3 * jj + 3],
        );
        if moved_joint(jj) && jj != elbow {
            assert_ne!(a, b, "joint {jj}");
        } else {
            assert_eq!(a, b, "joint {jj}");
        }
    }
}

#[test]
fn translation_shifts_every_vertex_and_joint() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = fx::model(Family::SmplH, 10, 6);
    let humos = written(dir.path(), "smplh.npz", &model, Layout::default());
    let mut rng = Rng::new(66);
    let betas = random(&mut rng, 10, 1.0);
    let pose = random(&mut rng, 2 * 156, 0.5);
    let origin = humos
        .forward(Betas::Shared(&betas), &pose, &[0.0; 6])
        .expect("forward");
    let shift = [0.5, -1.25, 2.0, -3.0, 0.75, 0.125];
    let moved = humos
        .forward(Betas::Shared(&betas), &pose, &shift)
        .expect("forward");
    for (flat_a, flat_b, per_frame) in [
        (&origin.vertices, &moved.vertices, model.vertex_count() * 3),
        (&origin.joints, &moved.joints, 156),
    ] {
        for (k, (&a, &b)) in flat_a.iter().zip(flat_b.iter()).enumerate() {
            let t = k / per_frame;
            let want = f64::from(a) + shift[3 * t + k % 3];
            assert!((f64::from(b) - want).abs() < 1e-6, "{k}: {b} vs {want}");
        }
    }
}

#[test]
fn extra_betas_are_ignored_and_reported_missing_ones_are_zero() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = fx::model(Family::Smpl, 10, 10);
    let humos = written(dir.path(), "smpl.npz", &model, Layout::default());
    assert_eq!(humos.shape_dirs(), 10);
    let mut rng = Rng::new(77);
    let pose = random(&mut rng, 72, 0.5);
    let betas16 = random(&mut rng, 16, 1.0);
    let run = |b: &[f64]| {
        humos
            .forward(Betas::Shared(b), &pose, &[0.0; 3])
            .expect("forward")
    };
    let sixteen = run(&betas16);
    let ten = run(&betas16[..10]);
    assert_eq!(sixteen.betas_ignored, 6);
    assert_eq!(ten.betas_ignored, 0);
    assert_eq!(sixteen.vertices, ten.vertices);
    let mut padded = betas16[..4].to_vec();
    padded.resize(10, 0.0);
    assert_eq!(run(&betas16[..4]).vertices, run(&padded).vertices);
    assert_ne!(run(&betas16[..4]).vertices, ten.vertices);
}

#[test]
fn posedirs_layouts_and_dense_or_sparse_regressors_give_identical_bodies() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = fx::model(Family::SmplH, 10, 11);
    let layouts = [
        Layout::default(),
        Layout {
            posedirs_flat: true,
            sparse: None,
        },
        Layout {
            posedirs_flat: false,
            sparse: Some(Sparse::CsrWithFormat),
        },
        Layout {
            posedirs_flat: true,
            sparse: Some(Sparse::CscInferred),
        },
    ];
    let mut rng = Rng::new(88);
    let betas = random(&mut rng, 10, 1.0);
    let pose = random(&mut rng, 4 * 156, 0.7);
    let trans = random(&mut rng, 12, 1.0);
    let outputs: Vec<_> = layouts
        .iter()
        .enumerate()
        .map(|(i, &layout)| {
            written(dir.path(), &format!("m{i}.npz"), &model, layout)
                .forward(Betas::Shared(&betas), &pose, &trans)
                .expect("forward")
        })
        .collect();
    for (i, out) in outputs.iter().enumerate().skip(1) {
        assert_eq!(out, &outputs[0], "layout {:?}", layouts[i]);
    }
}

#[test]
fn per_frame_betas_pose_each_frame_with_its_shape() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = fx::model(Family::Smpl, 10, 12);
    let humos = written(dir.path(), "smpl.npz", &model, Layout::default());
    let mut rng = Rng::new(99);
    let betas = random(&mut rng, 3 * 10, 1.0);
    let pose = random(&mut rng, 3 * 72, 0.5);
    let trans = random(&mut rng, 9, 1.0);
    let all = humos
        .forward(
            Betas::PerFrame {
                values: &betas,
                per_frame: 10,
            },
            &pose,
            &trans,
        )
        .expect("forward");
    let v3 = model.vertex_count() * 3;
    for t in 0..3 {
        let one = humos
            .forward(
                Betas::Shared(&betas[10 * t..10 * t + 10]),
                &pose[72 * t..72 * t + 72],
                &trans[3 * t..3 * t + 3],
            )
            .expect("forward");
        assert_eq!(&all.vertices[t * v3..(t + 1) * v3], &one.vertices[..]);
    }
}

// ---- motions through load_motion --------------------------------------------

fn options(dir: &Path) -> LoadOptions {
    LoadOptions {
        body_models: Some(dir.to_path_buf()),
        ..LoadOptions::default()
    }
}

/// An AMASS SMPL-H file: poses 156 at 120 fps, 16 betas, gender as bytes.
fn amass_file(dir: &Path, name: &str, gender: Option<&str>, frames: usize) -> PathBuf {
    let poses = walk_poses(52, frames, 120.0);
    let trans: Vec<f64> = (0..frames)
        .flat_map(|t| [0.2 * t as f64 / 120.0, 0.0, 0.98])
        .collect();
    let mut rng = Rng::new(5);
    let betas = random(&mut rng, 16, 0.5);
    let path = dir.join(name);
    write_amass(
        &Amass {
            poses: &poses,
            width: 156,
            trans: &trans,
            betas: &betas,
            gender,
            gender_bytes: true,
            fps: 120.0,
        },
        &path,
    )
    .expect("write amass");
    path
}

#[test]
fn an_amass_file_is_posed_and_scored() {
    let (models, smplh) = body_models_dir();
    let motions = tempfile::tempdir().expect("temp dir");
    let path = amass_file(motions.path(), "walk.npz", Some("male"), 120);
    let loaded = load_motion(&path, &options(models.path())).expect("load");
    let motion = &loaded.motion;
    assert_eq!(motion.frame_count(), 120);
    assert_eq!(motion.fps(), 120.0);
    assert_eq!(motion.vertex_count(), smplh.vertex_count());
    let notes = loaded.notes.join("\n");
    assert!(notes.contains("SMPLH_MALE.npz"), "{notes}");
    let warnings = loaded.warnings.join("\n");
    assert!(warnings.contains("16 betas given"), "{warnings}");
    assert_eq!(loaded.source_fps, 120.0);
    assert!(
        notes.contains("derived from the SMPL-H model's skinning weights"),
        "{notes}"
    );
    let names = motion
        .joints()
        .and_then(|j| j.names())
        .expect("joint names");
    assert_eq!(names.len(), 52);
    assert_eq!(
        motion.foot_points(),
        Some(humos_core::FootPoints([7, 10, 8, 11]))
    );
    // z up already: the feet are near the ground, the head well above.
    let heights: Vec<f32> = motion.frame(0).chunks_exact(3).map(|p| p[2]).collect();
    let (lo, hi) = heights
        .iter()
        .fold((f32::MAX, f32::MIN), |(lo, hi), &z| (lo.min(z), hi.max(z)));
    assert!(lo.abs() < 0.1 && hi > 1.4, "z range {lo}..{hi}");

    let result = evaluate(motion, &Protocol::humos()).expect("evaluate");
    assert_eq!(result.frames, 20);
    let m = &result.metrics;
    for (key, value) in [
        ("penetrate_cm", Some(m.penetrate_cm)),
        ("float_cm", Some(m.float_cm)),
        ("dyn_stability_pct", Some(m.dyn_stability_pct)),
        ("skate_pct", m.skate_pct),
    ] {
        let value = value.unwrap_or_else(|| panic!("{key} undefined"));
        assert!(value.is_finite(), "{key} = {value}");
    }

    // Told the evaluation rate, the loader poses only every 6th frame, and
    // the scores are the same.
    let decimated = load_motion(
        &path,
        &LoadOptions {
            eval_fps: Some(20.0),
            ..options(models.path())
        },
    )
    .expect("load");
    assert_eq!(decimated.motion.frame_count(), 20);
    assert_eq!(decimated.motion.fps(), 20.0);
    let again = evaluate(&decimated.motion, &Protocol::humos()).expect("evaluate");
    assert_eq!(again.metrics, result.metrics);
}

#[test]
fn the_humos_layout_with_gender_minus_one_uses_the_female_model() {
    let (models, _) = body_models_dir();
    let motions = tempfile::tempdir().expect("temp dir");
    let frames = 30;
    let walk = walk_poses(52, frames, 30.0);
    let root: Vec<f64> = (0..frames)
        .flat_map(|t| walk[156 * t..156 * t + 3].to_vec())
        .collect();
    let body: Vec<f64> = (0..frames)
        .flat_map(|t| walk[156 * t + 3..156 * t + 66].to_vec())
        .collect();
    let trans: Vec<f64> = (0..frames).flat_map(|_| [0.0, 0.0, 0.98]).collect();
    let path = motions.path().join("humos.npz");
    let mut npz = fx::archive();
    fx::put_f64(&mut npz, "root_orient", &[frames as u64, 3], &root).expect("write");
    fx::put_f64(&mut npz, "pose_body", &[frames as u64, 63], &body).expect("write");
    fx::put_f64(&mut npz, "trans", &[frames as u64, 3], &trans).expect("write");
    // Per-frame betas, the same in every frame: one shape.
    fx::put_f64(
        &mut npz,
        "betas",
        &[frames as u64, 10],
        &vec![0.25; frames * 10],
    )
    .expect("write");
    fx::put_f64(&mut npz, "gender", &[], &[-1.0]).expect("write");
    fx::finish(npz, &path).expect("write");

    let opts = LoadOptions {
        input_fps: Some(30.0),
        ..options(models.path())
    };
    let loaded = load_motion(&path, &opts).expect("load");
    let notes = loaded.notes.join("\n");
    assert!(notes.contains("SMPLH_FEMALE.npz"), "{notes}");
    assert!(!notes.contains("betas vary"), "{notes}");
    assert_eq!(loaded.motion.frame_count(), frames);
    // The same as the AMASS layout with zero hands, posed by the female model.
    let female = smpl_model::load(&models.path().join("smplh/SMPLH_FEMALE.npz")).expect("load");
    let want = female
        .forward(Betas::Shared(&[0.25; 10]), &walk, &trans)
        .expect("forward");
    assert_eq!(loaded.motion.positions(), &want.vertices[..]);
    evaluate(&loaded.motion, &Protocol::humos()).expect("evaluate");

    // Without a frame rate in the file or --input-fps: a clear error.
    let err = load_motion(&path, &options(models.path()))
        .expect_err("no fps")
        .to_string();
    assert!(
        err.contains("humos.npz") && err.contains("--input-fps"),
        "{err}"
    );
}

#[test]
fn a_missing_gendered_model_falls_back_to_neutral_and_a_segmentation_file_is_used() {
    let (models, smpl) = {
        let (dir, _) = body_models_dir();
        let smpl = fx::model(Family::Smpl, 10, 9);
        (dir, smpl)
    };
    let motions = tempfile::tempdir().expect("temp dir");
    let frames = 12;
    let path = motions.path().join("smpl.npz");
    write_amass(
        &Amass {
            poses: &walk_poses(24, frames, 60.0),
            width: 72,
            trans: &vec![0.0; frames * 3],
            betas: &[0.0; 10],
            gender: Some("female"),
            gender_bytes: false,
            fps: 60.0,
        },
        &path,
    )
    .expect("write");
    // A segmentation JSON: every box of a joint to that joint's part.
    let names = SmplFamily::Smpl.joint_names();
    let mut parts: std::collections::BTreeMap<&str, Vec<usize>> = Default::default();
    for (j, name) in names.iter().enumerate() {
        let part = humos_core::segmentation::part_for_joint_name(name).expect("part");
        parts
            .entry(part.name())
            .or_default()
            .extend(8 * j..8 * j + 8);
    }
    let seg = motions.path().join("smpl_parts.json");
    std::fs::write(&seg, serde_json::to_string(&parts).expect("json")).expect("write");
    let loaded = load_motion(
        &path,
        &LoadOptions {
            segmentation: Some(seg.clone()),
            ..options(models.path())
        },
    )
    .expect("load");
    let notes = loaded.notes.join("\n");
    assert!(notes.contains("no female SMPL model"), "{notes}");
    assert!(notes.contains("SMPL_NEUTRAL.npz"), "{notes}");
    assert!(notes.contains("smpl_parts.json"), "{notes}");
    assert_eq!(loaded.motion.vertex_count(), smpl.vertex_count());
    assert_eq!(
        loaded.motion.segmentation().expect("segmentation").source(),
        humos_core::segmentation::SegmentationSource::VertexLists
    );
}

// ---- bad input ----------------------------------------------------------------

#[track_caller]
fn assert_mentions(err: &str, words: &[&str]) {
    for w in words {
        assert!(err.contains(w), "error {err:?} does not mention {w:?}");
    }
}

#[test]
fn model_files_with_a_missing_key_or_a_wrong_shape_are_named_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let model = fx::model(Family::Smpl, 10, 13);
    for key in [
        "v_template",
        "shapedirs",
        "posedirs",
        "J_regressor",
        "weights",
        "kintree_table",
        "f",
    ] {
        let path = dir.path().join(format!("no_{key}.npz"));
        write_model(&model, Layout::default(), &[key], &path).expect("write");
        let err = smpl_model::load(&path).expect_err(key).to_string();
        assert_mentions(&err, &[&format!("no_{key}.npz"), key, "missing"]);
    }
    // Wrong shapes: weights for too few joints, posedirs of the wrong width.
    let v = model.vertex_count() as u64;
    let path = dir.path().join("bad_weights.npz");
    write_with(
        &model,
        &path,
        "weights",
        &[v, 23],
        &model.weights[..model.vertex_count() * 23],
    );
    let err = smpl_model::load(&path).expect_err("weights").to_string();
    assert_mentions(&err, &["bad_weights.npz", "weights", "(V, J)", "23"]);

    let path = dir.path().join("bad_posedirs.npz");
    let short = &model.posedirs[..model.vertex_count() * 3 * 200];
    write_with(&model, &path, "posedirs", &[v, 3, 200], short);
    let err = smpl_model::load(&path).expect_err("posedirs").to_string();
    assert_mentions(&err, &["bad_posedirs.npz", "posedirs", "207"]);
}

/// Writes `model` with `key` replaced by an f64 array of `shape`.
fn write_with(model: &Model, path: &Path, key: &str, shape: &[u64], values: &[f64]) {
    fx::write_model_with(
        model,
        Layout::default(),
        &[key],
        &[(key, shape, values)],
        path,
    )
    .expect("write");
}

#[test]
fn bad_motions_are_named_errors() {
    let (models, _) = body_models_dir();
    let motions = tempfile::tempdir().expect("temp dir");
    let dir = motions.path();

    // Pose width 100 matches no model.
    let path = dir.join("width100.npz");
    write_amass(
        &Amass {
            poses: &vec![0.0; 4 * 100],
            width: 100,
            trans: &[0.0; 12],
            betas: &[0.0; 10],
            gender: Some("male"),
            gender_bytes: true,
            fps: 30.0,
        },
        &path,
    )
    .expect("write");
    let err = load_motion(&path, &options(models.path()))
        .expect_err("width")
        .to_string();
    assert_mentions(&err, &["width100.npz", "poses", "100", "156"]);

    // An unknown gender.
    let path = amass_file(dir, "robot.npz", Some("robot"), 10);
    let err = load_motion(&path, &options(models.path()))
        .expect_err("gender")
        .to_string();
    assert_mentions(&err, &["robot.npz", "gender", "\"robot\"", "male"]);

    // --body-model of the wrong family: an SMPL model for SMPL-H poses.
    let path = amass_file(dir, "walk.npz", Some("male"), 10);
    let smpl = models.path().join("smpl/SMPL_NEUTRAL.npz");
    let err = load_motion(
        &path,
        &LoadOptions {
            body_model: Some(smpl),
            ..LoadOptions::default()
        },
    )
    .expect_err("family")
    .to_string();
    assert_mentions(
        &err,
        &["walk.npz", "SMPL_NEUTRAL.npz", "SMPL-H", "an SMPL model"],
    );

    // No body model at all.
    let err = load_motion(&path, &LoadOptions::default())
        .expect_err("no model")
        .to_string();
    assert_mentions(
        &err,
        &[
            "walk.npz",
            "SMPL-family parameters need a body model: give --body-models DIR or --body-model FILE",
        ],
    );

    // A folder without the family's files.
    let empty = tempfile::tempdir().expect("temp dir");
    let err = load_motion(&path, &options(empty.path()))
        .expect_err("empty dir")
        .to_string();
    assert_mentions(&err, &["walk.npz", "SMPLH_MALE.npz", "SMPLH_NEUTRAL.npz"]);

    // A model file that is broken: named as the body model of the motion.
    let broken = tempfile::tempdir().expect("temp dir");
    let model = fx::model(Family::SmplH, 10, 3);
    write_model(
        &model,
        Layout::default(),
        &["posedirs"],
        &broken.path().join("smplh/SMPLH_MALE.npz"),
    )
    .expect("write");
    let err = load_motion(&path, &options(broken.path()))
        .expect_err("broken model")
        .to_string();
    assert_mentions(
        &err,
        &["walk.npz", "body model", "SMPLH_MALE.npz", "posedirs"],
    );
}
