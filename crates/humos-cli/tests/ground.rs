//! `humos eval --ground`: the plane (z = 0 or `--ground-height`) and scene
//! meshes (.obj, .gltf) scoring the reference vectors; the JSON records the
//! ground; bad scenes and option mixes are clear errors.

mod util;

use std::path::Path;

use serde_json::Value;
use util::{assert_close, humos, number, reference_arg};

const FILES: [&str; 2] = ["ref_bounce.npz", "ref_shuffle.npz"];

/// `humos eval --format json <extra...>` on both reference files.
fn eval_json(extra: &[&str]) -> Value {
    let mut args = vec!["eval".to_string(), "--format".into(), "json".into()];
    args.extend(extra.iter().map(|s| s.to_string()));
    args.extend(FILES.iter().map(|f| reference_arg(f)));
    let run = humos(&args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    run.json()
}

/// A z-up OBJ of the square [-20, 20]^2 at z = `z`, cut into 3 x 3 quads.
fn write_plane_obj(path: &Path, z: f64) {
    let mut text = String::new();
    for j in 0..4 {
        for i in 0..4 {
            let (x, y) = (-20.0 + 40.0 * i as f64 / 3.0, -20.0 + 40.0 * j as f64 / 3.0);
            text.push_str(&format!("v {x} {y} {z}\n"));
        }
    }
    for j in 0..3 {
        for i in 0..3 {
            let v = |i: usize, j: usize| 1 + i + 4 * j;
            text.push_str(&format!(
                "f {} {} {} {}\n",
                v(i, j),
                v(i + 1, j),
                v(i + 1, j + 1),
                v(i, j + 1)
            ));
        }
    }
    std::fs::write(path, text).expect("write obj");
}

/// A y-up glTF of the square [-20, 20]^2 on the ground (y = 0), two
/// triangles facing +y, its buffer in a `.bin` beside it, under a node that
/// translates it by 0 (the identity, written out).
fn write_plane_gltf(dir: &Path) -> std::path::PathBuf {
    let positions: [[f32; 3]; 4] = [
        [-20.0, 0.0, 20.0],
        [20.0, 0.0, 20.0],
        [20.0, 0.0, -20.0],
        [-20.0, 0.0, -20.0],
    ];
    let indices: [u16; 6] = [0, 1, 2, 0, 2, 3];
    let mut bin = Vec::new();
    for p in positions {
        for c in p {
            bin.extend(c.to_le_bytes());
        }
    }
    for i in indices {
        bin.extend(i.to_le_bytes());
    }
    std::fs::write(dir.join("floor.bin"), &bin).expect("write bin");
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0, "translation": [0, 0, 0]}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
  "buffers": [{{"uri": "floor.bin", "byteLength": {len}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 48, "byteLength": 12}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
      "min": [-20, 0, -20], "max": [20, 0, 20]}},
    {{"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}}
  ]
}}"#,
        len = bin.len()
    );
    let path = dir.join("floor.gltf");
    std::fs::write(&path, json).expect("write gltf");
    path
}

/// Every sequence's metrics of `got` equal `want`'s to 1e-7 (cm: 1e-9 m).
#[track_caller]
fn assert_same_metrics(got: &Value, want: &Value) {
    for (g, w) in got["sequences"]
        .as_array()
        .expect("sequences")
        .iter()
        .zip(want["sequences"].as_array().expect("sequences"))
    {
        for (key, value) in w["metrics"].as_object().expect("metrics") {
            let other = &g["metrics"][key];
            if value.is_null() {
                assert!(other.is_null(), "{key}");
            } else {
                let tol = if key == "l_dyn" { 1e-12 } else { 1e-7 };
                assert_close(key, number(other, key), number(value, key), tol);
            }
        }
    }
}

#[test]
fn a_plane_scene_scores_the_reference_files_as_the_flat_ground() {
    let dir = tempfile::tempdir().expect("temp dir");
    let flat = eval_json(&[]);
    assert_eq!(flat["ground"]["kind"], "plane");
    assert_eq!(number(&flat["ground"]["height_m"], "height"), 0.0);

    let obj = dir.path().join("floor.obj");
    write_plane_obj(&obj, 0.0);
    let obj_arg = obj.display().to_string();
    let on_obj = eval_json(&["--ground", &obj_arg, "--ground-up", "z"]);
    assert_same_metrics(&on_obj, &flat);
    assert_eq!(on_obj["ground"]["kind"], "scene");
    assert_eq!(on_obj["ground"]["triangles"], 18);
    assert_eq!(on_obj["ground"]["up"], "z");
    assert_eq!(on_obj["ground"]["file"], obj_arg.as_str());

    let gltf = write_plane_gltf(dir.path());
    let on_gltf = eval_json(&["--ground", &gltf.display().to_string()]);
    assert_same_metrics(&on_gltf, &flat);
    assert_eq!(on_gltf["ground"]["up"], "y");
    assert_eq!(on_gltf["ground"]["triangles"], 2);
}

#[test]
fn a_raised_plane_moves_the_ground_under_the_body() {
    let flat = eval_json(&[]);
    let sunk = eval_json(&["--ground", "plane", "--ground-height", "0.1"]);
    assert_eq!(number(&sunk["ground"]["height_m"], "height"), 0.1);
    // The body is now 10 cm into the ground in every frame.
    for s in sunk["sequences"].as_array().expect("sequences") {
        assert!(number(&s["metrics"]["penetrate_cm"], "penetrate") > 5.0);
    }
    assert_ne!(sunk["sequences"], flat["sequences"]);
}

#[test]
fn a_scene_without_triangles_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("temp dir");
    let empty = dir.path().join("empty.obj");
    std::fs::write(&empty, "# nothing here\nv 0 0 0\n").expect("write");
    let run = humos([
        "eval",
        "--ground",
        &empty.display().to_string(),
        &reference_arg(FILES[0]),
    ]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr.contains("empty.obj") && run.stderr.contains("no triangles"),
        "{}",
        run.stderr
    );
    assert!(run.stdout.is_empty());
}

#[test]
fn ground_options_that_do_not_fit_are_usage_errors() {
    let run = humos([
        "eval",
        "--ground",
        "missing.glb",
        "--ground-height",
        "0.2",
        &reference_arg(FILES[0]),
    ]);
    assert_eq!(run.code, Some(2));
    assert!(run.stderr.contains("--ground-height"), "{}", run.stderr);
    let run = humos(["eval", "--ground", "missing.glb", &reference_arg(FILES[0])]);
    assert_eq!(run.code, Some(2));
    assert!(run.stderr.contains("missing.glb"), "{}", run.stderr);
}
