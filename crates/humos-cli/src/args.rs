//! The command line as clap sees it: one struct per command, with option
//! groups that later commands (`humos compare`, `humos body`) can flatten in
//! too. Parsing and range checks only; nothing here reads a file.

use std::path::PathBuf;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Parser, Subcommand, ValueEnum};
use humos_core::Protocol;

/// Scores the physical plausibility of human motion (HUMOS, ECCV 2024):
/// ground penetration, floating, foot skating, dynamic stability.
#[derive(Debug, Parser)]
#[command(name = "humos", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
// Parsed once per run: boxing the large variant would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Score motion files: penetrate, float, skate, dynamic stability, BoS
    /// distance and L_dyn per file, plus a pooled aggregate.
    Eval(EvalArgs),
    /// Print two `humos eval --format json` outputs side by side with the
    /// differences B - A ("did my change help?").
    Compare(CompareArgs),
    /// Write the open default body at a shape as a one-frame npz vertex file
    /// (for inspection; `humos eval` reads it back).
    Body(BodyArgs),
}

/// `humos eval PATH...`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Motion files and folders to score (npz, BVH, glTF .gltf/.glb).
    /// Folders are walked recursively (hidden files included, symlinks
    /// followed) and their files with a supported extension (or matching
    /// --glob) taken in sorted order. Files are scored in parallel and
    /// reported in that order. No PATH: the bundled example motions.
    #[arg(value_name = "PATH")]
    pub files: Vec<PathBuf>,

    /// Only take files in folders whose path relative to the folder matches
    /// PATTERN (globset syntax, e.g. `**/*_poses.npz`); repeatable
    /// [default: every supported extension]. Files named on the command
    /// line are always taken.
    #[arg(long, value_name = "PATTERN")]
    pub glob: Vec<String>,

    /// Output format: a table for people, one JSON document, or CSV (one
    /// row per sequence).
    #[arg(long, value_enum, default_value_t = OutputFormat::Table)]
    pub format: OutputFormat,

    /// Write the output to FILE instead of stdout (atomically: a temporary
    /// file renamed into place). An existing FILE is replaced; an input
    /// file is refused.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Also write a self-contained HTML report, DIR/index.html: the table
    /// (sortable), and per sequence plots of z_min, the ZMP's distance to
    /// the base of support, skate per foot point and a top-down map. DIR
    /// must be new, empty, or hold a previous report (a `.humos-report`
    /// file) [default without PATH: humos-report].
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,

    /// Table: show one row per sequence even for large batches [default:
    /// per-sequence rows up to 50 sequences, then only the aggregates].
    #[arg(long)]
    pub per_sequence: bool,

    /// No progress bar (it is shown only when stderr is a terminal).
    #[arg(long, short)]
    pub quiet: bool,

    /// Stop scheduling new files after the first failure (exit 1).
    #[arg(long, conflicts_with = "keep_going")]
    pub fail_fast: bool,

    /// Score every file whatever fails (the default; accepted for scripts).
    #[arg(long)]
    pub keep_going: bool,

    /// Frame rate of files that do not record one (frames per second).
    /// Files with an `fps` field keep their own.
    #[arg(long, value_name = "FPS", allow_negative_numbers = true, value_parser = positive_finite)]
    pub input_fps: Option<f64>,

    /// The metric protocol and its parameters.
    #[command(flatten)]
    pub protocol: ProtocolArgs,

    /// Body models for SMPL-family parameter files, segmentation, axes.
    #[command(flatten)]
    pub smpl: SmplArgs,

    /// The default body that BVH files drive.
    #[command(flatten)]
    pub bvh: BvhArgs,

    /// Which animation of a glTF file, and how its bones map to parts.
    #[command(flatten)]
    pub gltf: GltfArgs,

    /// The ground: the plane or a scene mesh.
    #[command(flatten)]
    pub ground: GroundArgs,
}

/// What the body stands on (METRICS.md 8).
#[derive(Debug, Args)]
#[command(next_help_heading = "Ground")]
pub struct GroundArgs {
    /// `plane`: the horizontal plane z = 0 (or z = --ground-height); or a
    /// static scene mesh (.obj, .gltf, .glb: stairs, slopes, platforms),
    /// loaded and put under a BVH once for the whole batch. Heights are
    /// then measured to the scene along vertical rays, and ZMP, CoP and base
    /// of support live in each frame's support plane. (A file called
    /// `plane`: write `./plane`.)
    #[arg(long, value_name = "plane|FILE", default_value = "plane", value_parser = ground_arg)]
    pub ground: GroundArg,

    /// Height of the plane ground, in metres [default: 0].
    #[arg(long, value_name = "M", allow_negative_numbers = true, value_parser = parse_f64)]
    pub ground_height: Option<f64>,

    /// Up axis of the scene file [default: y, as glTF defines it and most
    /// OBJ exporters write; y up is rotated to z up].
    #[arg(long, value_enum, value_name = "AXIS")]
    pub ground_up: Option<UpArg>,
}

/// What `--ground` accepts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GroundArg {
    /// The horizontal plane.
    Plane,
    /// A scene mesh file.
    Scene(PathBuf),
}

/// `plane` (any case) or a file.
fn ground_arg(text: &str) -> Result<GroundArg, String> {
    if text.eq_ignore_ascii_case("plane") {
        Ok(GroundArg::Plane)
    } else if text.is_empty() {
        Err("expected `plane` or a scene file".into())
    } else {
        Ok(GroundArg::Scene(PathBuf::from(text)))
    }
}

/// How glTF files are read.
#[derive(Debug, Args)]
#[command(next_help_heading = "glTF animations")]
pub struct GltfArgs {
    /// The animation to score, by name or index (default: the first).
    #[arg(long, value_name = "NAME|INDEX")]
    pub animation: Option<String>,

    /// JSON `{bone name: part name}` (parts as METRICS.md spells them:
    /// head, rightBicep, ..., torso) overriding the built-in bone names.
    #[arg(long, value_name = "FILE")]
    pub joint_map: Option<PathBuf>,
}

/// How BVH files are read and which default body they drive.
#[derive(Debug, Args)]
#[command(next_help_heading = "BVH motions (the default body)")]
pub struct BvhArgs {
    /// The default body's shape.
    #[command(flatten)]
    pub shape: ShapeArgs,

    /// Whether frame 0 is a T-pose to drop (the CMU conversions add one):
    /// `auto` detects it.
    #[arg(long, value_enum, default_value_t = SkipTpose::Auto, value_name = "WHEN")]
    pub skip_tpose: SkipTpose,
}

/// What `--skip-tpose` accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SkipTpose {
    /// Drop frame 0 when it looks like an added T-pose.
    Auto,
    /// Always drop frame 0.
    Yes,
    /// Never drop frame 0.
    No,
}

impl SkipTpose {
    /// As `LoadOptions::skip_tpose` takes it (`None`: detect).
    pub fn to_option(self) -> Option<bool> {
        match self {
            SkipTpose::Auto => None,
            SkipTpose::Yes => Some(true),
            SkipTpose::No => Some(false),
        }
    }
}

/// The default body's MakeHuman macro parameters, each in [0, 1]; 0.5 is
/// the average young adult.
#[derive(Debug, Clone, Copy, Args)]
pub struct ShapeArgs {
    /// 0 female .. 1 male.
    #[arg(long, value_name = "G", default_value_t = 0.5, value_parser = unit_interval)]
    pub gender: f64,
    /// 0 shortest .. 1 tallest (MakeHuman's range: about 1.3 to 2.4 m).
    #[arg(long, value_name = "H", default_value_t = 0.5, value_parser = unit_interval)]
    pub height: f64,
    /// 0 lightest .. 1 heaviest.
    #[arg(long, value_name = "W", default_value_t = 0.5, value_parser = unit_interval)]
    pub weight: f64,
    /// 0 least .. 1 most muscular.
    #[arg(long, value_name = "M", default_value_t = 0.5, value_parser = unit_interval)]
    pub muscle: f64,
}

impl ShapeArgs {
    /// The shape as the core takes it.
    pub fn to_shape(self) -> humos_core::body::BodyShape {
        humos_core::body::BodyShape {
            gender: self.gender,
            muscle: self.muscle,
            weight: self.weight,
            height: self.height,
        }
    }
}

/// `humos body --output FILE`.
#[derive(Debug, Args)]
pub struct BodyArgs {
    /// The body's shape.
    #[command(flatten)]
    pub shape: ShapeArgs,

    /// The npz file to write: `vertices` (1, V, 3) float32, `faces`,
    /// `parts`, `joints`, `joint_names`, `fps`.
    #[arg(long, short, value_name = "FILE")]
    pub output: PathBuf,

    /// Overwrite FILE if it exists.
    #[arg(long)]
    pub force: bool,

    /// Frames to write: the body standing still, repeated (`humos eval`
    /// needs at least 3 to score it).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub frames: u32,
}

/// A number in [0, 1].
fn unit_interval(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("{s:?} is not a number"))?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is outside [0, 1]"))
    }
}

/// Where SMPL-family parameter files (AMASS, HUMOS layout) find their body.
#[derive(Debug, Args)]
#[command(next_help_heading = "SMPL-family motions")]
pub struct SmplArgs {
    /// Folder of SMPL-family model files laid out as the `smplx` package
    /// expects (DIR/smpl/SMPL_NEUTRAL.npz, DIR/smplh/SMPLH_FEMALE.npz,
    /// DIR/smplx/SMPLX_MALE.npz, ...); the model is picked by pose width
    /// (72, 156, 165) and gender.
    #[arg(long, value_name = "DIR", conflicts_with = "body_model")]
    pub body_models: Option<PathBuf>,

    /// One explicit SMPL-family model file (npz); its family must match the
    /// poses' width.
    #[arg(long, value_name = "FILE")]
    pub body_model: Option<PathBuf>,

    /// Part segmentation of the model's mesh: the HUMOS authors' JSON
    /// {part: [vertex ids]} [default: derived from the skinning weights].
    #[arg(long, value_name = "FILE")]
    pub segmentation: Option<PathBuf>,

    /// Up axis of the input, overriding the file's (SMPL-family motions are
    /// z up unless told).
    #[arg(long, value_enum, value_name = "AXIS")]
    pub up: Option<UpArg>,
}

/// What `--up` accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum UpArg {
    /// y up: rotated to z up, (x, y, z) -> (x, -z, y).
    Y,
    /// z up (canonical).
    Z,
}

/// What `--format` accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OutputFormat {
    /// An aligned table, one row per file and an aggregate row.
    Table,
    /// One JSON document (schema in the README).
    Json,
    /// CSV, one row per scored sequence (columns in the README).
    Csv,
}

/// `humos compare A.json B.json`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The baseline: a `humos eval --format json` output.
    #[arg(value_name = "A.json")]
    pub a: PathBuf,
    /// The candidate, compared against A (differences are B - A).
    #[arg(value_name = "B.json")]
    pub b: PathBuf,
    /// Output: a table for people, or one JSON document.
    #[arg(long, value_enum, default_value_t = CompareFormat::Table)]
    pub format: CompareFormat,
}

/// What `humos compare --format` accepts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CompareFormat {
    /// Aligned tables.
    Table,
    /// One JSON document.
    Json,
}

/// A protocol preset and the parameter overrides a researcher reaches for.
/// Every override defaults to the preset's value (METRICS.md).
#[derive(Debug, Args)]
#[command(next_help_heading = "Protocol")]
pub struct ProtocolArgs {
    /// Metric protocol: `humos` reproduces the HUMOS authors' code (20 fps,
    /// ZMP denominator g - a_z + 1e-6, part caps one triangle short);
    /// `exact` fixes those quirks (source rate, g + a_z, closed caps).
    #[arg(
        long,
        value_name = "NAME",
        default_value = "humos",
        ignore_case = true,
        value_parser = protocol_preset()
    )]
    pub protocol: Protocol,

    /// Evaluate at this rate (frames per second) [default: 20 for humos,
    /// the source rate for exact]. A whole divisor of the source rate keeps
    /// every k-th frame; any other rate interpolates linearly.
    #[arg(long, value_name = "FPS", allow_negative_numbers = true, value_parser = positive_finite)]
    pub fps: Option<f64>,

    /// Total body mass m in kg [default: 72.4].
    #[arg(long, value_name = "KG", allow_negative_numbers = true, value_parser = positive_finite)]
    pub mass_kg: Option<f64>,

    /// Gravity g in m/s^2 [default: 9.8].
    #[arg(long, value_name = "M_S2", allow_negative_numbers = true, value_parser = positive_finite)]
    pub gravity: Option<f64>,

    /// Pressure slope below the ground, alpha, in 1/m [default: 100].
    #[arg(long, value_name = "PER_M", allow_negative_numbers = true, value_parser = non_negative_finite)]
    pub pressure_alpha: Option<f64>,

    /// Pressure decay above the ground, gamma, in 1/m [default: 30, the
    /// authors' code; IPMAN and the supplementary text use 10].
    #[arg(long, value_name = "PER_M", allow_negative_numbers = true, value_parser = positive_finite)]
    pub pressure_gamma: Option<f64>,

    /// Number of surface points of the pressure field, N_p [default: 20000].
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = at_least_one)]
    pub pressure_points: Option<usize>,

    /// Seed of the pressure-point sampling (ChaCha8) [default: 310668775251,
    /// "HUMOS" in ASCII]. Any fixed seed gives reproducible numbers.
    #[arg(long, value_name = "SEED", allow_negative_numbers = true)]
    pub seed: Option<u64>,
}

/// Accepts a preset name (`humos`, `exact`) and yields its [`Protocol`];
/// clap reports any other name, with the possible values, and exits with 2.
fn protocol_preset() -> impl TypedValueParser<Value = Protocol> {
    PossibleValuesParser::new(Protocol::PRESETS).try_map(|name| Protocol::from_name(&name))
}

/// A finite number greater than zero.
fn positive_finite(text: &str) -> Result<f64, String> {
    let value = parse_f64(text)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(format!("{text} is not greater than zero"))
    }
}

/// A finite number, zero or greater.
fn non_negative_finite(text: &str) -> Result<f64, String> {
    let value = parse_f64(text)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(format!("{text} is negative"))
    }
}

/// A finite floating-point number.
fn parse_f64(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("{text} is not finite"))
    }
}

/// A whole number of at least one.
fn at_least_one(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("{text:?} is not a whole number")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_line_is_well_formed() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }

    #[test]
    fn number_parsers_reject_what_the_physics_cannot_use() {
        assert_eq!(positive_finite("20"), Ok(20.0));
        assert!(positive_finite("0").is_err());
        assert!(positive_finite("-3").is_err());
        assert!(positive_finite("nan").is_err());
        assert!(positive_finite("inf").is_err());
        assert!(positive_finite("fast").is_err());
        assert_eq!(non_negative_finite("0"), Ok(0.0));
        assert!(non_negative_finite("-0.5").is_err());
        assert_eq!(at_least_one("5"), Ok(5));
        assert!(at_least_one("0").is_err());
        assert!(at_least_one("1.5").is_err());
    }

    #[test]
    fn the_seed_in_the_help_is_the_core_default() {
        assert_eq!(humos_core::protocol::DEFAULT_PRESSURE_SEED, 310_668_775_251);
    }
}
