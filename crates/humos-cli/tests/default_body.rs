//! `humos body` and BVH files in `humos eval` (the open default body).

mod util;

use std::path::PathBuf;

use util::{humos, number};

fn bvh(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/bvh")
        .join(name)
}

#[test]
fn body_writes_a_file_that_eval_scores_and_never_overwrites_without_force() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("body.npz");
    let out_arg = out.to_string_lossy().to_string();
    let shape = [
        "--gender", "1", "--height", "0.8", "--weight", "0.3", "--muscle", "0.6",
    ];
    let mut args = vec!["body".to_string()];
    args.extend(shape.iter().map(|s| s.to_string()));
    args.extend([
        "--frames".into(),
        "3".into(),
        "--output".into(),
        out_arg.clone(),
    ]);
    let run = humos(&args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(out.exists());

    let again = humos(&args);
    assert_ne!(again.code, Some(0));
    assert!(again.stderr.contains("--force"), "{}", again.stderr);
    args.push("--force".into());
    assert_eq!(humos(&args).code, Some(0));

    let eval = humos(["eval", "--format", "json", out_arg.as_str()]);
    assert_eq!(eval.code, Some(0), "{}", eval.stderr);
    let json = eval.json();
    let metrics = &json["sequences"][0]["metrics"];
    // Standing still on the ground, feet flat: no float, no penetration.
    assert_eq!(number(&metrics["float_cm"], "float"), 0.0);
    assert_eq!(number(&metrics["penetrate_cm"], "penetrate"), 0.0);
    assert_eq!(number(&metrics["dyn_stability_pct"], "stability"), 100.0);
}

#[test]
fn body_rejects_a_shape_outside_the_unit_interval() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("body.npz");
    let run = humos([
        "body",
        "--height",
        "1.5",
        "--output",
        &out.to_string_lossy(),
    ]);
    assert_eq!(run.code, Some(2));
    assert!(run.stderr.contains("outside [0, 1]"), "{}", run.stderr);
    assert!(!out.exists());
}

#[test]
fn eval_scores_a_bvh_clip_on_the_default_body() {
    let walk = bvh("cmu_07_01_walk.bvh");
    assert!(
        walk.exists(),
        "{} is missing: the tests read ../shared beside the repository",
        walk.display()
    );
    let walk = walk.to_string_lossy().to_string();
    let run = humos([
        "eval",
        "--format",
        "json",
        "--gender",
        "0",
        "--height",
        "0.3",
        walk.as_str(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let json = run.json();
    let seq = &json["sequences"][0];
    assert_eq!(number(&seq["frames"], "frames"), 53.0);
    assert!(number(&seq["metrics"]["float_cm"], "float") < 3.0);
    let notes = seq["notes"].to_string();
    assert!(
        notes.contains("T-pose") && notes.contains("default body"),
        "{notes}"
    );
    let kept = humos([
        "eval",
        "--format",
        "json",
        "--skip-tpose",
        "no",
        walk.as_str(),
    ]);
    assert_eq!(kept.code, Some(0), "{}", kept.stderr);
    let notes = kept.json()["sequences"][0]["notes"].to_string();
    assert!(!notes.contains("dropped as a T-pose"), "{notes}");
}
