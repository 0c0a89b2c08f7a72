//! The `humos` binary, run as a user runs it, on the reference vectors of
//! `../shared/data/reference/` (80 frames at 20 fps each; `expected.json`
//! holds their table metrics under both protocols).
//!
//! Sections: reference numbers (JSON and table), frame rates (`--fps`,
//! `--input-fps`), protocol options, bad files in a batch, output plumbing
//! (order, thread count, closed pipe). Helpers are in `util`.

mod util;

use std::io::Read;
use std::process::{Command, Stdio};

use serde_json::Value;
use util::{
    assert_close, assert_reference_metrics, copy_reference_without, humos, number, reference_arg,
};

const BOUNCE: &str = "ref_bounce.npz";
const SHUFFLE: &str = "ref_shuffle.npz";

/// `humos eval --format json --protocol <protocol> <extra...> <files...>`.
fn eval_json(protocol: &str, extra: &[&str], files: &[String]) -> (util::Run, Value) {
    let mut args = vec![
        "eval".to_string(),
        "--format".into(),
        "json".into(),
        "--protocol".into(),
        protocol.into(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    args.extend(files.iter().cloned());
    let run = humos(&args);
    let json = run.json();
    (run, json)
}

fn both_references() -> Vec<String> {
    vec![reference_arg(BOUNCE), reference_arg(SHUFFLE)]
}

// ---- reference numbers ----------------------------------------------------

fn check_reference(protocol: &str) {
    let (run, json) = eval_json(protocol, &[], &both_references());
    assert_eq!(run.code, Some(0), "stderr: {}", run.stderr);
    assert_eq!(json["protocol"]["name"], protocol);
    assert_eq!(json["humos_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(json["errors"], Value::Array(vec![]));
    let sequences = json["sequences"].as_array().expect("sequences array");
    assert_eq!(sequences.len(), 2);
    for (sequence, name) in sequences.iter().zip([BOUNCE, SHUFFLE]) {
        assert_eq!(sequence["file"], reference_arg(name));
        assert_eq!(sequence["frames"], 80);
        assert_eq!(number(&sequence["fps"], "fps"), 20.0);
        assert_eq!(number(&sequence["source_fps"], "source_fps"), 20.0);
        assert_reference_metrics(&sequence["metrics"], name, protocol);
        let l_dyn = number(&sequence["metrics"]["l_dyn"], "l_dyn");
        assert!(l_dyn > 0.0 && l_dyn < 1.0, "{name} l_dyn {l_dyn}");
        assert_eq!(sequence["warnings"], Value::Array(vec![]));
    }

    // The two files have equal frame and foot-entry counts, so pooling is
    // the plain mean where every frame counts (stability, skate), and the
    // bounce never floats, so the pooled float is the shuffle's.
    let expected = util::expected();
    let want = |file: &str, key: &str| number(&expected[file][protocol][key], key);
    let aggregate = &json["aggregate"];
    assert_eq!(aggregate["sequences"], 2);
    assert_eq!(aggregate["frames"], 160);
    for key in ["dyn_stability_pct", "skate_pct", "skate_speed_cms"] {
        assert_close(
            &format!("aggregate {key}"),
            number(&aggregate[key], key),
            (want(BOUNCE, key) + want(SHUFFLE, key)) / 2.0,
            1e-6,
        );
    }
    assert_close(
        "aggregate float_cm",
        number(&aggregate["float_cm"], "float_cm"),
        want(SHUFFLE, "float_cm"),
        1e-6,
    );
    // Pooled over frames outside, the BoS distance lies between the two.
    let bos = number(&aggregate["bos_dist_cm"], "bos_dist_cm");
    assert!(bos > want(BOUNCE, "bos_dist_cm") && bos < want(SHUFFLE, "bos_dist_cm"));
}

#[test]
fn json_matches_the_reference_vectors_under_humos() {
    check_reference("humos");
}

#[test]
fn json_matches_the_reference_vectors_under_exact() {
    check_reference("exact");
}

#[test]
fn json_records_every_protocol_parameter() {
    let (_, json) = eval_json("humos", &[], &[reference_arg(BOUNCE)]);
    let p = &json["protocol"];
    assert_eq!(number(&p["eval_fps"], "eval_fps"), 20.0);
    assert_eq!(number(&p["mass_kg"], "mass_kg"), 72.4);
    assert_eq!(number(&p["gravity_m_s2"], "gravity"), 9.8);
    assert_eq!(p["zmp_denominator"], "authors_code");
    assert_eq!(p["cap_fan"], "omit_closing_triangle");
    assert_eq!(p["pressure_points"], 20000);
    assert_eq!(number(&p["pressure_gamma"], "gamma"), 30.0);
    assert_eq!(number(&p["pressure_alpha"], "alpha"), 100.0);
    assert_eq!(
        p["pressure_seed"],
        humos_core::protocol::DEFAULT_PRESSURE_SEED
    );
    assert_eq!(p.as_object().map(|o| o.len()), Some(16), "{p}");

    let (_, json) = eval_json("exact", &[], &[reference_arg(BOUNCE)]);
    let p = &json["protocol"];
    assert_eq!(p["eval_fps"], Value::Null, "exact keeps the source rate");
    assert_eq!(p["zmp_denominator"], "textbook");
    assert_eq!(p["cap_fan"], "complete");
}

#[test]
fn table_shows_the_reference_numbers_and_the_aggregate() {
    let mut args = vec!["eval".to_string()];
    args.extend(both_references());
    let run = humos(&args);
    assert_eq!(run.code, Some(0), "stderr: {}", run.stderr);
    let out = &run.stdout;
    assert!(
        out.starts_with("protocol humos, evaluated at 20 fps"),
        "{out}"
    );
    for header in [
        "Penetrate (cm)",
        "Float (cm)",
        "Skate (%)",
        "Skate speed (cm/s)",
        "Dyn. stability (%)",
        "BoS dist (cm)",
        "L_dyn",
        "Frames",
        "fps",
    ] {
        assert!(out.contains(header), "no {header:?} in\n{out}");
    }
    let row = |needle: &str| -> Vec<String> {
        let line = out
            .lines()
            .find(|l| l.contains(needle))
            .unwrap_or_else(|| panic!("no row {needle:?} in\n{out}"));
        line.split('┆')
            .map(|cell| {
                cell.trim_matches(|c: char| c.is_whitespace() || c == '│')
                    .to_string()
            })
            .collect()
    };
    // Bounce (humos): stability 65.0 %, BoS dist 2.108... cm, 80 frames.
    let bounce = row(BOUNCE);
    assert_eq!(bounce[5..7], ["65.0", "2.11"], "{bounce:?}");
    assert_eq!(bounce[8..10], ["80", "20"], "{bounce:?}");
    // Shuffle: float 2.153..., skate 9.810... %, 17.949... cm/s, BoS 25.13.
    let shuffle = row(SHUFFLE);
    assert_eq!(
        shuffle[1..7],
        ["0.00", "2.15", "9.81", "17.95", "0.0", "25.13"]
    );
    let aggregate = row("aggregate");
    assert_eq!(aggregate[5], "32.5");
    assert_eq!(aggregate[8], "160");
    assert!(run.stderr.is_empty(), "stderr: {}", run.stderr);
}

// ---- frame rates ------------------------------------------------------------

#[test]
fn fps_changes_the_evaluated_frames() {
    // 80 frames at 20 fps: every 2nd frame at 10 fps.
    for protocol in ["exact", "humos"] {
        let (run, json) = eval_json(protocol, &["--fps", "10"], &[reference_arg(BOUNCE)]);
        assert_eq!(run.code, Some(0), "stderr: {}", run.stderr);
        let sequence = &json["sequences"][0];
        assert_eq!(sequence["frames"], 40, "{protocol}");
        assert_eq!(number(&sequence["fps"], "fps"), 10.0);
        assert_eq!(number(&sequence["source_fps"], "source_fps"), 20.0);
        assert_eq!(number(&json["protocol"]["eval_fps"], "eval_fps"), 10.0);
        let stability = number(&sequence["metrics"]["dyn_stability_pct"], "stability");
        // 40 frames: stability moves in steps of 2.5 %.
        assert_eq!((stability / 2.5).fract(), 0.0, "{stability}");
    }
    // Other rates interpolate up to the last source frame (3.95 s).
    let frames_at = |fps: &str| {
        let (_, json) = eval_json("exact", &["--fps", fps], &[reference_arg(BOUNCE)]);
        json["sequences"][0]["frames"].clone()
    };
    assert_eq!(frames_at("40"), 159);
    assert_eq!(frames_at("15"), 60);
    assert_eq!(frames_at("20"), 80);
}

#[test]
fn input_fps_is_needed_for_a_file_without_fps() {
    let dir = tempfile::tempdir().expect("temp dir");
    let no_fps = dir.path().join("no_fps.npz");
    copy_reference_without(BOUNCE, &no_fps, &["fps"]);
    let no_fps = no_fps.display().to_string();

    let (run, json) = eval_json("humos", &[], std::slice::from_ref(&no_fps));
    assert_eq!(run.code, Some(1));
    assert_eq!(json["sequences"], Value::Array(vec![]));
    assert_eq!(json["aggregate"], Value::Null);
    assert_eq!(json["errors"][0]["file"], no_fps.as_str());
    let error = json["errors"][0]["error"].as_str().unwrap_or_default();
    assert!(
        error.contains("fps") && error.contains("--input-fps"),
        "{error}"
    );
    assert!(
        run.stderr.contains(&format!("humos: {no_fps}: ")) && run.stderr.contains("--input-fps"),
        "stderr: {}",
        run.stderr
    );

    // Given the rate, the copy scores exactly like the original.
    let (run, json) = eval_json(
        "humos",
        &["--input-fps", "20"],
        std::slice::from_ref(&no_fps),
    );
    assert_eq!(run.code, Some(0), "stderr: {}", run.stderr);
    let sequence = &json["sequences"][0];
    assert_eq!(sequence["frames"], 80);
    assert_reference_metrics(&sequence["metrics"], BOUNCE, "humos");

    // A stated 40 fps source is decimated to humos's 20 fps: 40 frames.
    let (_, json) = eval_json("humos", &["--input-fps", "40"], &[no_fps]);
    let sequence = &json["sequences"][0];
    assert_eq!(sequence["frames"], 40);
    assert_eq!(number(&sequence["source_fps"], "source_fps"), 40.0);

    // A file that records its rate keeps it.
    let (_, json) = eval_json("humos", &["--input-fps", "40"], &[reference_arg(BOUNCE)]);
    assert_eq!(
        number(&json["sequences"][0]["source_fps"], "source_fps"),
        20.0
    );
}

#[test]
fn a_file_without_foot_joints_warns_and_leaves_skate_undefined() {
    let dir = tempfile::tempdir().expect("temp dir");
    let no_feet = dir.path().join("no_feet.npz");
    copy_reference_without(SHUFFLE, &no_feet, &["joints", "joint_names"]);
    let no_feet = no_feet.display().to_string();
    let files = [no_feet.clone(), reference_arg(SHUFFLE)];

    let (run, json) = eval_json("humos", &[], &files);
    assert_eq!(run.code, Some(0), "a warning is not a failure");
    assert_eq!(
        run.stderr.trim_end(),
        format!(
            "humos: {no_feet}: warning: no foot joints (left/right ankle and toe) found: skate is undefined"
        )
    );
    let sequence = &json["sequences"][0];
    assert_eq!(sequence["metrics"]["skate_pct"], Value::Null);
    assert_eq!(sequence["metrics"]["skate_speed_cms"], Value::Null);
    assert_eq!(sequence["warnings"].as_array().map(Vec::len), Some(1));
    // Everything but skate is the reference's.
    let want = &util::expected()[SHUFFLE]["humos"];
    for key in [
        "penetrate_cm",
        "float_cm",
        "dyn_stability_pct",
        "bos_dist_cm",
    ] {
        assert_close(
            key,
            number(&sequence["metrics"][key], key),
            number(&want[key], key),
            1e-6,
        );
    }
    // The aggregate pools skate over the files that have feet.
    assert_close(
        "aggregate skate_pct",
        number(&json["aggregate"]["skate_pct"], "skate_pct"),
        number(&want["skate_pct"], "skate_pct"),
        1e-6,
    );

    let run = humos(["eval", &no_feet]);
    let row = run
        .stdout
        .lines()
        .find(|l| l.contains("no_feet.npz"))
        .unwrap_or_default()
        .to_string();
    let cells: Vec<&str> = row.split('┆').map(str::trim).collect();
    assert_eq!(cells[3..5], ["–", "–"], "{row}");
}

// ---- protocol options ---------------------------------------------------------

#[test]
fn an_unknown_protocol_exits_2_naming_it() {
    let run = humos(["eval", "--protocol", "physdiff", &reference_arg(BOUNCE)]);
    assert_eq!(run.code, Some(2));
    assert!(run.stderr.contains("physdiff"), "stderr: {}", run.stderr);
    assert!(
        run.stderr.contains("humos, exact"),
        "stderr: {}",
        run.stderr
    );
    assert!(run.stdout.is_empty());
}

#[test]
fn out_of_range_parameters_are_usage_errors() {
    for (option, value) in [
        ("--fps", "0"),
        ("--fps", "nan"),
        ("--input-fps", "-20"),
        ("--mass-kg", "-1"),
        ("--gravity", "0"),
        ("--pressure-gamma", "inf"),
        ("--pressure-alpha", "-1"),
        ("--pressure-points", "0"),
        ("--seed", "-1"),
    ] {
        let run = humos(["eval", option, value, &reference_arg(BOUNCE)]);
        assert_eq!(run.code, Some(2), "{option} {value}: {}", run.stderr);
        assert!(run.stderr.contains(option), "{option}: {}", run.stderr);
    }
}

#[test]
fn overrides_are_applied_and_recorded() {
    let files = [reference_arg(BOUNCE)];
    let (_, base) = eval_json("exact", &[], &files);
    let (run, json) = eval_json(
        "exact",
        &[
            "--mass-kg",
            "80",
            "--pressure-points",
            "2000",
            "--seed",
            "7",
        ],
        &files,
    );
    assert_eq!(run.code, Some(0), "stderr: {}", run.stderr);
    let p = &json["protocol"];
    assert_eq!(p["name"], "exact");
    assert_eq!(number(&p["mass_kg"], "mass_kg"), 80.0);
    assert_eq!(p["pressure_points"], 2000);
    assert_eq!(p["pressure_seed"], 7);
    let got = &json["sequences"][0]["metrics"];
    // The exact ZMP does not depend on the mass (it cancels) nor on the
    // pressure sample: the table metrics stay the reference's ...
    assert_reference_metrics(got, BOUNCE, "exact");
    // ... while L_dyn, through the CoP, sees the smaller sample.
    let l_dyn = number(&got["l_dyn"], "l_dyn");
    let base_l_dyn = number(&base["sequences"][0]["metrics"]["l_dyn"], "l_dyn");
    assert!(
        l_dyn > 0.0 && l_dyn != base_l_dyn,
        "{l_dyn} vs {base_l_dyn}"
    );

    // Gravity enters the ZMP: a weak one moves it (and so BoS dist).
    let (_, json) = eval_json("exact", &["--gravity", "2"], &files);
    let bos = number(&json["sequences"][0]["metrics"]["bos_dist_cm"], "bos");
    let base_bos = number(&base["sequences"][0]["metrics"]["bos_dist_cm"], "bos");
    assert!((bos - base_bos).abs() > 1e-3, "{bos} vs {base_bos}");

    // The pressure field's gamma changes the CoP, hence L_dyn.
    let (_, json) = eval_json("exact", &["--pressure-gamma", "10"], &files);
    let l_dyn = number(&json["sequences"][0]["metrics"]["l_dyn"], "l_dyn");
    assert!((l_dyn - base_l_dyn).abs() > 1e-9, "{l_dyn} vs {base_l_dyn}");
}

// ---- bad files in a batch ------------------------------------------------------

#[test]
fn bad_files_are_reported_and_the_good_one_is_still_scored() {
    let dir = tempfile::tempdir().expect("temp dir");
    let corrupt = dir.path().join("corrupt.npz");
    std::fs::write(&corrupt, b"PK\x03\x04 this is not a zip archive \xff\xfe").expect("write");
    let empty = dir.path().join("empty.npz");
    std::fs::write(&empty, b"").expect("write");
    let missing = dir.path().join("missing.npz");
    let unknown = dir.path().join("motion.xyz");
    std::fs::write(&unknown, b"0 0 0\n").expect("write");
    let bad: Vec<String> = [&corrupt, &empty, &missing, &unknown]
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    let mut files = bad.clone();
    files.insert(2, reference_arg(SHUFFLE));

    let (run, json) = eval_json("humos", &[], &files);
    assert_eq!(run.code, Some(1), "stderr: {}", run.stderr);
    let sequences = json["sequences"].as_array().expect("array");
    assert_eq!(sequences.len(), 1);
    assert_eq!(sequences[0]["file"], reference_arg(SHUFFLE));
    assert_reference_metrics(&sequences[0]["metrics"], SHUFFLE, "humos");
    assert_eq!(json["aggregate"]["sequences"], 1);

    let errors = json["errors"].as_array().expect("array");
    let error_files: Vec<&str> = errors.iter().filter_map(|e| e["file"].as_str()).collect();
    assert_eq!(error_files, bad, "errors in input order");
    let causes: Vec<&str> = errors.iter().filter_map(|e| e["error"].as_str()).collect();
    assert!(causes[0].contains("not a valid npz"), "{}", causes[0]);
    assert!(causes[1].contains("not a valid npz"), "{}", causes[1]);
    assert!(causes[2].contains("cannot read"), "{}", causes[2]);
    assert!(causes[3].contains("unknown file type") && causes[3].contains("xyz"));

    // One stderr line per bad file, `humos: <file>: <error>`, then the
    // summary line, nothing else.
    let lines: Vec<&str> = run.stderr.lines().collect();
    assert_eq!(lines.len(), 5, "stderr: {}", run.stderr);
    for ((line, file), cause) in lines.iter().zip(&bad).zip(&causes) {
        assert_eq!(*line, format!("humos: {file}: {cause}"));
    }
    assert_eq!(lines[4], "humos: scored 1 of 5 files, 4 failed");

    // The table shows the good file too, and still exits 1.
    let mut args = vec!["eval".to_string()];
    args.extend(files);
    let run = humos(&args);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stdout.contains(&reference_arg(SHUFFLE)),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains("25.13"), "{}", run.stdout);
    assert_eq!(run.stderr.lines().count(), 5, "stderr: {}", run.stderr);
}

#[test]
fn a_batch_of_only_bad_files_has_no_aggregate() {
    let run = humos(["eval", "/nonexistent/a.npz"]);
    assert_eq!(run.code, Some(1));
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    assert!(
        run.stderr
            .starts_with("humos: /nonexistent/a.npz: cannot read"),
        "{}",
        run.stderr
    );
    let (_, json) = eval_json("humos", &[], &["/nonexistent/a.npz".into()]);
    assert_eq!(json["aggregate"], Value::Null);
    assert_eq!(json["sequences"], Value::Array(vec![]));
}

// ---- output plumbing ------------------------------------------------------------

#[test]
fn output_follows_input_order_at_any_thread_count() {
    let files = vec![
        reference_arg(SHUFFLE),
        reference_arg(BOUNCE),
        reference_arg(SHUFFLE),
    ];
    let run_with = |threads: &str| {
        let output = Command::new(env!("CARGO_BIN_EXE_humos"))
            .args(["eval", "--format", "json"])
            .args(&files)
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .expect("runs");
        assert!(output.status.success());
        String::from_utf8_lossy(&output.stdout).into_owned()
    };
    let one = run_with("1");
    assert_eq!(
        one,
        run_with("4"),
        "bit-identical JSON across thread counts"
    );
    let json: Value = serde_json::from_str(&one).expect("JSON");
    let order: Vec<&str> = json["sequences"]
        .as_array()
        .expect("array")
        .iter()
        .filter_map(|s| s["file"].as_str())
        .collect();
    assert_eq!(order, files);
}

#[test]
fn a_closed_stdout_is_success() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_humos"))
        .args(["eval", &reference_arg(BOUNCE), &reference_arg(SHUFFLE)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns");
    // Close the reading end before humos has scored anything (scoring takes
    // far longer than this), so its first write meets a broken pipe.
    drop(child.stdout.take());
    let mut stderr = String::new();
    if let Some(mut pipe) = child.stderr.take() {
        pipe.read_to_string(&mut stderr).expect("stderr");
    }
    let status = child.wait().expect("exits");
    assert_eq!(status.code(), Some(0), "stderr: {stderr}");
    assert!(stderr.is_empty(), "stderr: {stderr}");
}

#[test]
fn help_and_version_exit_0() {
    let run = humos(["eval", "--help"]);
    assert_eq!(run.code, Some(0));
    for option in [
        "--format",
        "--protocol",
        "--fps",
        "--input-fps",
        "--mass-kg",
        "--gravity",
        "--pressure-alpha",
        "--pressure-gamma",
        "--pressure-points",
        "--seed",
    ] {
        assert!(
            run.stdout.contains(option),
            "no {option} in\n{}",
            run.stdout
        );
    }
    let run = humos(["--version"]);
    assert_eq!(run.code, Some(0));
    assert_eq!(
        run.stdout.trim(),
        format!("humos {}", env!("CARGO_PKG_VERSION"))
    );
}

// `humos eval` without a PATH scores the bundled motions: tests/batch.rs.

// ---- SMPL-family motions ----------------------------------------------------

/// `humos eval --body-models DIR amass.npz --format json` poses an AMASS
/// SMPL-H file (120 fps, 16 betas, gender as bytes) with the synthetic
/// model of `humos_tests::smpl_fixture` and scores it at 20 fps.
#[test]
fn eval_scores_an_amass_file_with_body_models() {
    use humos_tests::smpl_fixture::{self as fx, Amass, Family, Layout};
    let dir = tempfile::tempdir().expect("temp dir");
    let models = dir.path().join("models");
    let model = fx::model(Family::SmplH, 10, 21);
    fx::write_model(
        &model,
        Layout::default(),
        &[],
        &models.join("smplh/SMPLH_MALE.npz"),
    )
    .expect("write model");
    let frames = 120;
    let trans: Vec<f64> = (0..frames)
        .flat_map(|t| [0.1 * t as f64 / 120.0, 0.0, 0.98])
        .collect();
    let amass = dir.path().join("amass.npz");
    fx::write_amass(
        &Amass {
            poses: &fx::walk_poses(52, frames, 120.0),
            width: 156,
            trans: &trans,
            betas: &[0.1; 16],
            gender: Some("male"),
            gender_bytes: true,
            fps: 120.0,
        },
        &amass,
    )
    .expect("write motion");

    let run = humos([
        "eval".to_string(),
        "--body-models".into(),
        models.display().to_string(),
        amass.display().to_string(),
        "--format".into(),
        "json".into(),
    ]);
    assert_eq!(run.code, Some(0), "stderr: {}", run.stderr);
    assert!(run.stderr.contains("SMPLH_MALE.npz"), "{}", run.stderr);
    let json = run.json();
    let sequence = &json["sequences"][0];
    assert_eq!(sequence["frames"], 20);
    assert_eq!(number(&sequence["fps"], "fps"), 20.0);
    for key in [
        "penetrate_cm",
        "float_cm",
        "skate_pct",
        "skate_speed_cms",
        "dyn_stability_pct",
    ] {
        let value = number(&sequence["metrics"][key], key);
        assert!(value.is_finite(), "{key} = {value}");
    }
    let notes = sequence["notes"].to_string();
    assert!(notes.contains("skinning weights"), "{notes}");

    // Without a body model: the file fails with the message, exit code 1.
    let run = humos(["eval".to_string(), amass.display().to_string()]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("amass.npz")
            && run
                .stderr
                .contains("give --body-models DIR or --body-model FILE"),
        "{}",
        run.stderr
    );
}
