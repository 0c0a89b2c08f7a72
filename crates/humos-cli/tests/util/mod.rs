//! Helpers of the CLI tests: where the reference data lives, running the
//! built `humos` binary, reading its JSON, writing test npz files.

#![allow(dead_code)] // each helper is used by some tests, not all

use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use npyz::WriterBuilder;
use npyz::npz::{NpzArchive, NpzWriter};
use serde_json::Value;

/// `../shared/data/reference/<name>` beside the repository.
pub fn reference(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/reference")
        .join(name)
}

/// The reference file `name` as a command-line argument.
pub fn reference_arg(name: &str) -> String {
    reference(name).display().to_string()
}

/// `expected.json` of the reference data.
pub fn expected() -> Value {
    let path = reference("expected.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    serde_json::from_str(&text).expect("expected.json is JSON")
}

/// The six table metrics `expected.json` holds.
pub const TABLE_KEYS: [&str; 6] = [
    "penetrate_cm",
    "float_cm",
    "skate_pct",
    "skate_speed_cms",
    "dyn_stability_pct",
    "bos_dist_cm",
];

/// What one run of the binary did.
#[derive(Debug)]
pub struct Run {
    /// The exit code (`None`: killed by a signal).
    pub code: Option<i32>,
    /// Everything on stdout.
    pub stdout: String,
    /// Everything on stderr.
    pub stderr: String,
}

impl Run {
    /// Stdout parsed as the JSON document.
    #[track_caller]
    pub fn json(&self) -> Value {
        serde_json::from_str(&self.stdout).unwrap_or_else(|e| {
            panic!(
                "stdout is not JSON ({e}):\n{}\nstderr:\n{}",
                self.stdout, self.stderr
            )
        })
    }
}

/// Runs `humos <args>` and collects its output.
pub fn humos<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let Output {
        status,
        stdout,
        stderr,
    } = Command::new(env!("CARGO_BIN_EXE_humos"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("the humos binary runs");
    Run {
        code: status.code(),
        stdout: String::from_utf8_lossy(&stdout).into_owned(),
        stderr: String::from_utf8_lossy(&stderr).into_owned(),
    }
}

/// Asserts `|got - want| <= tol`, printing both sides.
#[track_caller]
pub fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (diff {:e}, tol {tol:e})",
        got - want
    );
}

/// A JSON value that must be a number.
#[track_caller]
pub fn number(value: &Value, what: &str) -> f64 {
    value
        .as_f64()
        .unwrap_or_else(|| panic!("{what} is {value}, expected a number"))
}

/// Checks a `metrics` object against `expected.json`'s entry for `file`
/// under `protocol`, to 1e-6.
#[track_caller]
pub fn assert_reference_metrics(metrics: &Value, file: &str, protocol: &str) {
    let want = &expected()[file][protocol];
    for key in TABLE_KEYS {
        let what = format!("{file} {protocol} {key}");
        assert_close(
            &what,
            number(&metrics[key], &what),
            number(&want[key], &what),
            1e-6,
        );
    }
}

/// Writes a copy of the reference file `name` to `to` without the arrays
/// named in `drop` (e.g. `fps`, so the rate must come from `--input-fps`).
pub fn copy_reference_without(name: &str, to: &Path, drop: &[&str]) {
    let keep = |key: &str| !drop.contains(&key);
    let mut source = NpzArchive::open(reference(name)).expect("reference npz opens");
    let mut out = NpzWriter::create(to).expect("temp npz is writable");
    for key in ["vertices", "joints", "fps"]
        .into_iter()
        .filter(|k| keep(k))
    {
        let (shape, values) = read::<f32>(&mut source, key);
        put(&mut out, key, &shape, values);
    }
    for key in ["faces", "parts"].into_iter().filter(|k| keep(k)) {
        let (shape, values) = read::<i64>(&mut source, key);
        put(&mut out, key, &shape, values);
    }
    if keep("joint_names") {
        let (shape, names) = read::<String>(&mut source, "joint_names");
        let width = names.iter().map(|n| n.chars().count()).max().unwrap_or(1);
        let unicode: npyz::TypeStr = format!("<U{width}").parse().expect("type string");
        let mut writer = out
            .array::<str>("joint_names", Default::default())
            .expect("entry")
            .dtype(npyz::DType::Plain(unicode))
            .shape(&shape)
            .begin_nd()
            .expect("header");
        for name in &names {
            writer.push(name).expect("data");
        }
        writer.finish().expect("array written");
    }
    out.zip_writer().finish().expect("archive written");
}

/// Reads one array (shape and values) of an npz.
fn read<T: npyz::Deserialize>(
    source: &mut NpzArchive<BufReader<File>>,
    key: &str,
) -> (Vec<u64>, Vec<T>) {
    let array = source
        .by_name(key)
        .expect("readable")
        .unwrap_or_else(|| panic!("no {key}"));
    let shape = array.shape().to_vec();
    (
        shape,
        array.into_vec().expect("values of the expected type"),
    )
}

/// Writes one numeric array into an npz being built.
fn put<T: npyz::AutoSerialize>(
    out: &mut NpzWriter<BufWriter<File>>,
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
