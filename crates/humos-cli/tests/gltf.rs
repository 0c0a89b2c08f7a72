//! glTF files in `humos eval`: the Khronos samples scored with their notes,
//! `--animation` and `--joint-map`, and bad files reported per file.

mod util;

use std::path::PathBuf;

use util::{humos, number};

fn sample(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/gltf")
        .join(format!("{name}.gltf"))
        .to_string_lossy()
        .into_owned()
}

#[test]
fn eval_scores_the_three_samples() {
    let files = [sample("RiggedFigure"), sample("CesiumMan"), sample("Fox")];
    let mut args = vec!["eval".to_string(), "--format".into(), "json".into()];
    args.extend(files.iter().cloned());
    let run = humos(&args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let json = run.json();
    let sequences = json["sequences"].as_array().expect("sequences");
    let frames: Vec<f64> = sequences
        .iter()
        .map(|s| number(&s["frames"], "frames"))
        .collect();
    assert_eq!(frames, [26.0, 41.0, 69.0]);
    // RiggedFigure stands on its soles; the others take the solid path.
    let figure = &sequences[0]["metrics"];
    assert_eq!(number(&figure["penetrate_cm"], "penetrate"), 0.0);
    assert_eq!(number(&figure["dyn_stability_pct"], "stability"), 100.0);
    assert!(run.stderr.contains("b_Tail01_012"), "{}", run.stderr);
    assert!(run.stderr.contains("sampled at 20 fps"), "{}", run.stderr);
    assert!(
        !run.stderr.contains("parts with no faces"),
        "{}",
        run.stderr
    );
}

#[test]
fn animation_and_joint_map_are_options() {
    let run = humos([
        "eval",
        "--format",
        "json",
        "--animation",
        "Walk",
        &sample("Fox"),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert_eq!(
        number(&run.json()["sequences"][0]["frames"], "frames"),
        15.0
    ); // 0.7083 s x 20 + 1
    let missing = humos(["eval", "--animation", "Trot", &sample("Fox")]);
    assert_eq!(missing.code, Some(1));
    assert!(
        missing.stderr.contains("Fox.gltf") && missing.stderr.contains("Survey"),
        "{}",
        missing.stderr
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let map = dir.path().join("map.json");
    std::fs::write(&map, r#"{"b_Tail01_012": "torso"}"#).expect("writes");
    let run = humos([
        "eval",
        "--joint-map",
        &map.to_string_lossy(),
        &sample("Fox"),
    ]);
    // The first tail bone is named; the other two are still listed.
    assert!(!run.stderr.contains("b_Tail01_012,"), "{}", run.stderr);
    assert!(run.stderr.contains("b_Tail02_013"), "{}", run.stderr);
}

#[test]
fn a_broken_gltf_is_reported_and_the_batch_goes_on() {
    let dir = tempfile::tempdir().expect("temp dir");
    let broken = dir.path().join("broken.glb");
    std::fs::write(&broken, b"glTF\x02\x00\x00\x00").expect("writes");
    let run = humos(["eval", &broken.to_string_lossy(), &sample("RiggedFigure")]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr.contains("broken.glb") && run.stderr.contains("glTF"),
        "{}",
        run.stderr
    );
    assert!(run.stdout.contains("RiggedFigure"), "{}", run.stdout);
}
