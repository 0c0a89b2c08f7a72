//! `humos eval` on folders and batches, and `humos compare`, run as a user
//! runs them.
//!
//! Sections: folder walk and `--glob`; the bad folder of the issue
//! (corrupt, empty, unknown type, NaN, dangling link); `--fail-fast`;
//! output formats (CSV against JSON, `--output`); per-PATH groups;
//! `humos compare`; the bundled default run and its determinism.

mod util;

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use npyz::WriterBuilder;
use npyz::npz::{NpzArchive, NpzWriter};
use serde_json::Value;
use util::{Run, assert_close, number};

/// `examples/motions/<name>.npz` of the repository.
fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/motions")
        .join(format!("{name}.npz"))
}

/// Runs `humos <args>` in `dir` with extra environment variables.
fn humos_in(dir: &Path, env: &[(&str, &str)], args: &[&str]) -> Run {
    let output = Command::new(env!("CARGO_BIN_EXE_humos"))
        .args(args)
        .current_dir(dir)
        .envs(env.iter().copied())
        .stdin(Stdio::null())
        .output()
        .expect("the humos binary runs");
    Run {
        code: output.status.code(),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// Copies example `name` to `dir/to`, creating folders.
fn put_example(name: &str, dir: &Path, to: &str) -> PathBuf {
    let path = dir.join(to);
    std::fs::create_dir_all(path.parent().expect("has a parent")).expect("mkdir");
    std::fs::copy(example(name), &path).expect("copy example");
    path
}

/// The files of the `sequences` list.
fn sequence_files(json: &Value) -> Vec<String> {
    json["sequences"]
        .as_array()
        .expect("sequences")
        .iter()
        .map(|s| s["file"].as_str().expect("file").to_string())
        .collect()
}

/// `errors` as (file, error) pairs.
fn errors(json: &Value) -> Vec<(String, String)> {
    json["errors"]
        .as_array()
        .expect("errors")
        .iter()
        .map(|e| {
            (
                e["file"].as_str().expect("file").to_string(),
                e["error"].as_str().expect("error").to_string(),
            )
        })
        .collect()
}

/// `stand.npz` with every vertex NaN (written with npyz, like a model
/// output gone wrong).
fn write_nan_npz(to: &Path) {
    let mut source = NpzArchive::open(example("stand")).expect("example opens");
    let vertices = source.by_name("vertices").expect("read").expect("vertices");
    let shape = vertices.shape().to_vec();
    let count = vertices.into_vec::<f32>().expect("f32").len();
    let faces = source.by_name("faces").expect("read").expect("faces");
    let face_shape = faces.shape().to_vec();
    let faces: Vec<i64> = faces.into_vec().expect("i64");
    let parts = source.by_name("parts").expect("read").expect("parts");
    let part_shape = parts.shape().to_vec();
    let parts: Vec<i64> = parts.into_vec().expect("i64");
    let mut out = NpzWriter::create(to).expect("writable");
    put(&mut out, "vertices", &shape, vec![f32::NAN; count]);
    put(&mut out, "faces", &face_shape, faces);
    put(&mut out, "parts", &part_shape, parts);
    put(&mut out, "fps", &[], vec![30.0_f64]);
    out.zip_writer().finish().expect("archive written");
}

fn put<T: npyz::AutoSerialize>(
    out: &mut NpzWriter<std::io::BufWriter<File>>,
    name: &str,
    shape: &[u64],
    data: Vec<T>,
) {
    let mut writer = out
        .array::<T>(name, Default::default())
        .expect("entry")
        .default_dtype()
        .shape(shape)
        .begin_nd()
        .expect("header");
    writer.extend(data).expect("data");
    writer.finish().expect("array written");
}

// ------------------------------------------------------- folder walk, --glob

#[test]
fn folders_are_walked_recursively_in_sorted_order_hidden_files_included() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    put_example("stand", root, "runs/b.npz");
    put_example("float", root, "runs/a/z.npz");
    put_example("sink", root, "runs/.hidden/s.NPZ");
    std::fs::write(root.join("runs/notes.txt"), "not a motion").expect("write");
    let run = humos_in(root, &[], &["eval", "runs", "--format", "json"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let json = run.json();
    assert_eq!(
        sequence_files(&json),
        ["runs/.hidden/s.NPZ", "runs/a/z.npz", "runs/b.npz"]
    );
    assert_eq!(json["skipped_files"], 1);
    assert!(
        run.stderr
            .contains("scored 3 of 3 files, 0 failed; 1 other files"),
        "{}",
        run.stderr
    );

    let run = humos_in(
        root,
        &[],
        &[
            "eval", "runs", "--glob", "a/*.npz", "--glob", "b*", "--format", "json",
        ],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let json = run.json();
    assert_eq!(sequence_files(&json), ["runs/a/z.npz", "runs/b.npz"]);
    assert_eq!(json["skipped_files"], 2);

    let run = humos_in(
        root,
        &[],
        &["eval", "runs", "--glob", "[", "--format", "json"],
    );
    assert_eq!(run.code, Some(2), "a malformed glob is a usage error");
    assert!(run.stderr.contains("--glob"), "{}", run.stderr);
}

// ------------------------------------------------------- the bad folder

#[cfg(unix)]
#[test]
fn a_folder_of_bad_files_reports_every_one_and_scores_the_rest() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    let dir = root.join("bad");
    put_example("stand", &dir, "good_stand.npz");
    put_example("float", &dir, "good_float.npz");
    std::fs::write(
        dir.join("corrupt.npz"),
        b"PK\x03\x04 this is not a zip archive",
    )
    .expect("w");
    std::fs::write(dir.join("empty.npz"), b"").expect("write");
    std::fs::write(dir.join("mystery.dat"), b"?").expect("write");
    write_nan_npz(&dir.join("nan.npz"));
    std::os::unix::fs::symlink(root.join("nowhere/gone.npz"), dir.join("link.npz"))
        .expect("symlink");

    // The unknown type is skipped in the folder; named explicitly it is an
    // error entry.
    let run = humos_in(
        root,
        &[],
        &["eval", "bad", "bad/mystery.dat", "--format", "json"],
    );
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    let json = run.json();
    assert_eq!(
        sequence_files(&json),
        ["bad/good_float.npz", "bad/good_stand.npz"]
    );
    let errors = errors(&json);
    let files: Vec<&str> = errors.iter().map(|(f, _)| f.as_str()).collect();
    assert_eq!(
        files,
        [
            "bad/corrupt.npz",
            "bad/empty.npz",
            "bad/link.npz",
            "bad/nan.npz",
            "bad/mystery.dat"
        ]
    );
    let message = |file: &str| {
        errors
            .iter()
            .find(|(f, _)| f == file)
            .map(|(_, e)| e.to_lowercase())
            .unwrap_or_default()
    };
    assert!(
        message("bad/corrupt.npz").contains("not a valid"),
        "{errors:?}"
    );
    assert!(!message("bad/empty.npz").is_empty(), "{errors:?}");
    assert!(
        message("bad/link.npz").contains("dangling symbolic link"),
        "{errors:?}"
    );
    assert!(
        message("bad/nan.npz").contains("finite") || message("bad/nan.npz").contains("nan"),
        "{errors:?}"
    );
    assert!(
        message("bad/mystery.dat").contains("unknown file type"),
        "{errors:?}"
    );
    assert_eq!(json["skipped_files"], 1);
    assert!(
        run.stderr
            .contains("scored 2 of 7 files, 5 failed; 1 other files"),
        "{}",
        run.stderr
    );
    for (file, _) in &errors {
        assert!(
            run.stderr.contains(&format!("humos: {file}: ")),
            "{}",
            run.stderr
        );
    }
}

#[test]
fn fail_fast_stops_scheduling_after_the_first_failure() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    std::fs::create_dir_all(root.join("d")).expect("mkdir");
    std::fs::write(root.join("d/a_corrupt.npz"), b"garbage").expect("write");
    for i in 0..8 {
        put_example("stand", root, &format!("d/b_{i}.npz"));
    }
    let env = [("RAYON_NUM_THREADS", "1")];
    let run = humos_in(
        root,
        &env,
        &["eval", "d", "--fail-fast", "--format", "json"],
    );
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    let json = run.json();
    assert_eq!(errors(&json).len(), 1);
    let attempted = json["sequences"].as_array().map_or(0, Vec::len) + 1;
    assert!(attempted < 9, "fail-fast attempted {attempted} of 9 files");
    assert!(json["not_attempted"].as_u64().unwrap_or(0) > 0);
    assert!(run.stderr.contains("--fail-fast"), "{}", run.stderr);

    // --keep-going (the default) scores them all.
    let run = humos_in(
        root,
        &env,
        &["eval", "d", "--keep-going", "--format", "json"],
    );
    assert_eq!(run.code, Some(1));
    assert_eq!(run.json()["sequences"].as_array().map(Vec::len), Some(8));
}

// ------------------------------------------------------- formats, --output

#[test]
fn csv_rows_carry_the_json_values() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    for name in ["stand", "float", "sink", "slide"] {
        put_example(name, root, &format!("m/{name}.npz"));
    }
    let json = humos_in(root, &[], &["eval", "m", "--format", "json"]).json();
    let run = humos_in(root, &[], &["eval", "m", "--format", "csv"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mut reader = csv::Reader::from_reader(run.stdout.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    assert_eq!(
        header,
        [
            "file",
            "group",
            "frames",
            "fps",
            "source_fps",
            "penetrate_cm",
            "float_cm",
            "skate_pct",
            "skate_speed_cms",
            "dyn_stability_pct",
            "bos_dist_cm",
            "l_dyn",
            "warnings",
            "protocol",
            "humos_version"
        ]
    );
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.expect("row")).collect();
    let sequences = json["sequences"].as_array().expect("sequences");
    assert_eq!(rows.len(), sequences.len());
    for (row, seq) in rows.iter().zip(sequences) {
        let cell = |name: &str| {
            let i = header.iter().position(|h| h == name).expect("column");
            row.get(i).expect("cell").to_string()
        };
        assert_eq!(cell("file"), seq["file"].as_str().expect("file"));
        assert_eq!(cell("group"), "m");
        assert_eq!(cell("frames"), seq["frames"].to_string());
        assert_eq!(cell("protocol"), "humos");
        assert_eq!(
            cell("humos_version"),
            json["humos_version"].as_str().expect("v")
        );
        for key in ["fps", "source_fps"] {
            assert_eq!(cell(key).parse::<f64>().ok(), seq[key].as_f64(), "{key}");
        }
        for key in [
            "penetrate_cm",
            "float_cm",
            "skate_pct",
            "skate_speed_cms",
            "dyn_stability_pct",
            "bos_dist_cm",
            "l_dyn",
        ] {
            let want = seq["metrics"][key].as_f64();
            let got = cell(key);
            match want {
                // serde_json's default parser may be one ulp off the
                // written (shortest round-trip) text; the CSV text is exact.
                Some(v) => {
                    assert_close(key, got.parse::<f64>().expect("number"), v, 1e-13 * v.abs())
                }
                None => assert_eq!(got, "", "{key}: null is an empty cell"),
            }
        }
    }
}

#[test]
fn output_writes_the_file_and_refuses_an_input() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    let input = put_example("stand", root, "stand.npz");
    std::fs::write(root.join("out.json"), "old output").expect("write");
    let run = humos_in(
        root,
        &[],
        &[
            "eval",
            "stand.npz",
            "--format",
            "json",
            "--output",
            "out.json",
        ],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert_eq!(run.stdout, "", "nothing on stdout with --output");
    let text = std::fs::read_to_string(root.join("out.json")).expect("written");
    let json: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(sequence_files(&json), ["stand.npz"]);

    let before = std::fs::read(&input).expect("read");
    let run = humos_in(root, &[], &["eval", "stand.npz", "--output", "./stand.npz"]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    assert!(
        run.stderr.contains("refusing to overwrite"),
        "{}",
        run.stderr
    );
    assert_eq!(
        std::fs::read(&input).expect("read"),
        before,
        "the input is untouched"
    );
}

// ------------------------------------------------------- groups

#[test]
fn every_path_gets_a_pooled_group_row() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    put_example("stand", root, "method_a/x.npz");
    put_example("float", root, "method_a/y.npz");
    put_example("sink", root, "method_b/x.npz");
    let run = humos_in(
        root,
        &[],
        &["eval", "method_a", "method_b", "--format", "json"],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let json = run.json();
    let groups = json["groups"].as_array().expect("groups");
    assert_eq!(groups.len(), 2);
    assert_eq!(groups[0]["path"], "method_a");
    assert_eq!(groups[1]["path"], "method_b");
    let frames_of = |group: &str| -> u64 {
        json["sequences"]
            .as_array()
            .expect("sequences")
            .iter()
            .filter(|s| s["group"] == group)
            .map(|s| s["frames"].as_u64().expect("frames"))
            .sum()
    };
    assert_eq!(groups[0]["aggregate"]["sequences"], 2);
    assert_eq!(
        groups[0]["aggregate"]["frames"].as_u64(),
        Some(frames_of("method_a"))
    );
    assert_eq!(
        groups[1]["aggregate"]["frames"].as_u64(),
        Some(frames_of("method_b"))
    );
    assert_eq!(
        json["aggregate"]["frames"].as_u64(),
        Some(frames_of("method_a") + frames_of("method_b"))
    );
    // One group of one file pools to that file's numbers.
    let b = &json["sequences"][2]["metrics"];
    for key in ["penetrate_cm", "float_cm", "dyn_stability_pct"] {
        assert_close(
            key,
            number(&groups[1]["aggregate"][key], key),
            number(&b[key], key),
            1e-9,
        );
    }
    // The float file lifts method_a's pooled float above method_b's.
    assert!(number(&groups[0]["aggregate"]["float_cm"], "a") > 1.0);

    let run = humos_in(root, &[], &["eval", "method_a", "method_b"]);
    assert!(
        run.stdout.contains("method_a (2 files, pooled)"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("method_b (1 files, pooled)"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("aggregate (3 files, pooled)"),
        "{}",
        run.stdout
    );
}

#[test]
fn large_batches_show_only_the_aggregates_unless_per_sequence() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    for i in 0..51 {
        put_example("stand", root, &format!("many/s{i:02}.npz"));
    }
    let run = humos_in(root, &[], &["eval", "many"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(!run.stdout.contains("many/s00.npz"), "{}", run.stdout);
    assert!(
        run.stdout.contains("aggregate (51 files, pooled)"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("51 per-sequence rows not shown"),
        "{}",
        run.stdout
    );
    let run = humos_in(root, &[], &["eval", "many", "--per-sequence"]);
    assert!(run.stdout.contains("many/s00.npz") && run.stdout.contains("many/s50.npz"));
}

// ------------------------------------------------------- compare

#[test]
fn compare_shows_the_differences_of_two_outputs() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    put_example("stand", root, "a/stand.npz");
    put_example("float", root, "a/pose.npz");
    put_example("stand", root, "b/stand.npz");
    put_example("sink", root, "b/pose.npz");
    for (dir, out) in [("a", "a.json"), ("b", "b.json")] {
        let run = humos_in(root, &[], &["eval", dir, "--format", "json", "-o", out]);
        assert_eq!(run.code, Some(0), "{}", run.stderr);
    }
    let run = humos_in(
        root,
        &[],
        &["compare", "a.json", "b.json", "--format", "json"],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let cmp = run.json();
    let a: Value = serde_json::from_str(&std::fs::read_to_string(root.join("a.json")).expect("a"))
        .expect("json");
    let b: Value = serde_json::from_str(&std::fs::read_to_string(root.join("b.json")).expect("b"))
        .expect("json");
    let float = &cmp["aggregate"]["float_cm"];
    assert_close(
        "float B - A",
        number(&float["b_minus_a"], "diff"),
        number(&b["aggregate"]["float_cm"], "b") - number(&a["aggregate"]["float_cm"], "a"),
        1e-12,
    );
    assert_eq!(float["verdict"], "better", "less float is better");
    assert_eq!(cmp["aggregate"]["penetrate_cm"]["verdict"], "worse");
    let names: Vec<&str> = cmp["sequences"]
        .as_array()
        .expect("sequences")
        .iter()
        .filter_map(|s| s["file"].as_str())
        .collect();
    assert_eq!(
        names,
        ["pose.npz", "stand.npz"],
        "matched by path within the group"
    );
    assert_eq!(
        cmp["sequences"][1]["metrics"]["float_cm"]["verdict"],
        "same"
    );
    assert_eq!(
        cmp["protocol_differences"].as_array().map(Vec::len),
        Some(0)
    );

    let run = humos_in(root, &[], &["compare", "a.json", "b.json"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stdout.contains("Float (cm)"), "{}", run.stdout);
    assert!(
        run.stdout.contains("better") && run.stdout.contains("worse"),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains("2 sequences in both"), "{}", run.stdout);

    // A different protocol is noted.
    let run = humos_in(
        root,
        &[],
        &[
            "eval",
            "b",
            "--protocol",
            "exact",
            "--format",
            "json",
            "-o",
            "c.json",
        ],
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let run = humos_in(root, &[], &["compare", "a.json", "c.json"]);
    assert!(run.stdout.contains("protocols differ"), "{}", run.stdout);
    assert!(
        run.stdout.contains("name: A \"humos\", B \"exact\""),
        "{}",
        run.stdout
    );

    let run = humos_in(root, &[], &["compare", "a.json", "missing.json"]);
    assert_eq!(run.code, Some(2));
    assert!(run.stderr.contains("missing.json"), "{}", run.stderr);
}

// ------------------------------------------------------- the bundled run

#[test]
fn eval_without_a_path_scores_the_bundled_walk_and_its_broken_variants() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let one = humos_in(
        tmp.path(),
        &[("RAYON_NUM_THREADS", "1")],
        &["eval", "--format", "json"],
    );
    assert_eq!(one.code, Some(0), "{}", one.stderr);
    let json = one.json();
    assert_eq!(
        sequence_files(&json),
        [
            "bundled/walk",
            "bundled/walk-floating",
            "bundled/walk-sinking",
            "bundled/walk-sliding"
        ]
    );
    let metric = |i: usize, key: &str| number(&json["sequences"][i]["metrics"][key], key);
    // Floating: every frame 5 cm higher; frames that touched the floor now
    // float too, so the mean rises by a little less than 5 cm.
    assert_close(
        "float_cm(floating) - float_cm(walk)",
        metric(1, "float_cm") - metric(0, "float_cm"),
        5.0,
        1.0,
    );
    assert_eq!(metric(1, "penetrate_cm"), 0.0);
    // Sinking 4 cm: the walk's stance frames go 4 cm deep, its swing frames
    // less, so the mean depth is somewhat under 4 cm.
    assert_close("penetrate_cm(sinking)", metric(2, "penetrate_cm"), 4.0, 1.5);
    assert!(metric(2, "penetrate_cm") > metric(0, "penetrate_cm") + 1.5);
    // Sliding at 0.5 m/s: the feet in contact slide.
    assert!(
        metric(3, "skate_speed_cms") > metric(0, "skate_speed_cms") + 1.0,
        "skate speed {} vs {}",
        metric(3, "skate_speed_cms"),
        metric(0, "skate_speed_cms")
    );
    assert!(metric(3, "skate_pct") >= metric(0, "skate_pct"));

    // Determinism: the same document with two threads.
    let two = humos_in(
        tmp.path(),
        &[("RAYON_NUM_THREADS", "2")],
        &["eval", "--format", "json"],
    );
    assert_eq!(two.code, Some(0), "{}", two.stderr);
    assert_eq!(one.stdout, two.stdout, "JSON depends on the thread count");
}
