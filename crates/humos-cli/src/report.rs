//! What a batch evaluation hands to the printers: per file either the
//! numbers or the error, in input order, and the pooled aggregate. Plain
//! data, independent of the output format.

use humos_core::result::SequenceStats;
use humos_core::{DatasetAggregate, Protocol, SequenceResult, TableMetrics};

use crate::html::PlotSeries;

/// The outcome of one batch.
#[derive(Debug)]
pub struct Report {
    /// The protocol every file was scored under (overrides applied).
    pub protocol: Protocol,
    /// One entry per input file, in the order given.
    pub files: Vec<FileReport>,
    /// The metrics pooled over every scored file's frames (METRICS.md 7);
    /// `None` when no file was scored.
    pub aggregate: Option<DatasetAggregate>,
    /// The ground every file was scored on.
    pub ground: GroundRecord,
    /// One entry per PATH of the command line, each pooled over its own
    /// scored files.
    pub groups: Vec<GroupReport>,
    /// `--input-fps`: the rate assumed for files that record none.
    pub input_fps: Option<f64>,
    /// Files in folders that were not taken (unsupported extension, or not
    /// matching `--glob`).
    pub skipped: usize,
    /// Inputs never attempted because `--fail-fast` stopped the batch.
    pub not_attempted: usize,
}

/// One PATH of the command line and its pooled metrics.
#[derive(Debug, Clone)]
pub struct GroupReport {
    /// The PATH as the user wrote it.
    pub path: String,
    /// Pooled over the scored files found under it; `None` when none was.
    pub aggregate: Option<DatasetAggregate>,
}

/// The ground of a batch, as the outputs record it.
#[derive(Debug, Clone, PartialEq)]
pub enum GroundRecord {
    /// The horizontal plane z = `height_m`.
    Plane {
        /// Its height (m).
        height_m: f64,
    },
    /// A scene mesh.
    Scene {
        /// The file as the user named it.
        file: String,
        /// Its triangles (vertical ones included).
        triangles: usize,
        /// The up axis it was read with (`y` or `z`).
        up: &'static str,
    },
}

impl GroundRecord {
    /// Whether this is the paper's ground, the plane z = 0.
    pub fn is_flat(&self) -> bool {
        *self == GroundRecord::Plane { height_m: 0.0 }
    }
}

/// One input file and what became of it.
#[derive(Debug)]
pub struct FileReport {
    /// The file as the user named it (or as found in a folder).
    pub file: String,
    /// Index of the PATH it came from in [`Report::groups`].
    pub group: usize,
    /// Its numbers, or why there are none.
    pub outcome: Result<Scored, Failure>,
}

/// The numbers of one scored file. The per-frame series are dropped early
/// (so a long batch holds only these) unless a report writer asked for
/// them.
#[derive(Debug, Clone)]
pub struct Scored {
    /// Evaluated frames T.
    pub frames: usize,
    /// Evaluation rate (frames per second).
    pub fps: f64,
    /// The file's own rate (frames per second).
    pub source_fps: f64,
    /// The table metrics.
    pub metrics: TableMetrics,
    /// The sums behind them, for the aggregate.
    pub stats: SequenceStats,
    /// Evaluation warnings (e.g. skate undefined without foot joints).
    pub warnings: Vec<String>,
    /// What the loader did (e.g. a y-up source rotated to z up).
    pub notes: Vec<String>,
    /// What the HTML report plots of the per-frame series, kept only when
    /// asked for (`keep_series`): a compact reduction, about 30 KB however
    /// long the sequence ([`PlotSeries`]).
    pub plot: Option<PlotSeries>,
}

impl Scored {
    /// Keeps what the outputs need from an evaluation of `loaded`: the
    /// file's own rate (the loader may already have kept only the evaluated
    /// frames), the loader's and the evaluation's warnings, the loader's notes.
    pub fn new(result: SequenceResult, loaded: humos_io::LoadedMotion, keep_series: bool) -> Self {
        let plot = keep_series.then(|| PlotSeries::from_result(&result));
        let warnings = loaded
            .warnings
            .into_iter()
            .chain(result.warnings.iter().map(ToString::to_string))
            .collect();
        Self {
            frames: result.frames,
            fps: result.fps,
            source_fps: loaded.source_fps,
            metrics: result.metrics,
            stats: result.stats,
            warnings,
            notes: loaded.notes,
            plot,
        }
    }
}

/// Why a file has no numbers.
#[derive(Debug)]
pub struct Failure {
    /// The error, with the file name as its outermost context.
    pub error: anyhow::Error,
}

impl Failure {
    /// The whole message, `<file>: <cause>` (anyhow's `{:#}`).
    pub fn message(&self) -> String {
        format!("{:#}", self.error)
    }

    /// The cause without the file name (for outputs that give the file
    /// beside it).
    pub fn cause(&self) -> String {
        let mut chain = self.error.chain();
        if self.error.chain().len() > 1 {
            chain.next();
        }
        chain
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join(": ")
    }
}

impl Report {
    /// Gathers the files' outcomes and pools the scored ones, overall and
    /// per group (`group_paths`: one label per PATH; every file's `group`
    /// indexes it).
    pub fn new(protocol: Protocol, files: Vec<FileReport>, group_paths: Vec<String>) -> Self {
        let mut aggregate: Option<DatasetAggregate> = None;
        let mut groups: Vec<GroupReport> = group_paths
            .into_iter()
            .map(|path| GroupReport {
                path,
                aggregate: None,
            })
            .collect();
        for file in &files {
            let Ok(scored) = &file.outcome else { continue };
            aggregate
                .get_or_insert_with(DatasetAggregate::default)
                .add_stats(&scored.stats, scored.frames);
            if let Some(group) = groups.get_mut(file.group) {
                group
                    .aggregate
                    .get_or_insert_with(DatasetAggregate::default)
                    .add_stats(&scored.stats, scored.frames);
            }
        }
        Self {
            protocol,
            files,
            aggregate,
            ground: GroundRecord::Plane { height_m: 0.0 },
            groups,
            input_fps: None,
            skipped: 0,
            not_attempted: 0,
        }
    }

    /// The label of the group a file came from (empty if out of range).
    pub fn group_path(&self, file: &FileReport) -> &str {
        self.groups.get(file.group).map_or("", |g| g.path.as_str())
    }

    /// The report with the batch's ground recorded.
    pub fn with_ground(mut self, ground: GroundRecord) -> Self {
        self.ground = ground;
        self
    }

    /// The scored files, in input order.
    pub fn scored(&self) -> impl Iterator<Item = (&str, &Scored)> {
        self.files
            .iter()
            .filter_map(|f| f.outcome.as_ref().ok().map(|s| (f.file.as_str(), s)))
    }

    /// The scored files with their group's label, in input order.
    pub fn scored_in_groups(&self) -> impl Iterator<Item = (&str, &str, &Scored)> {
        self.files.iter().filter_map(|f| {
            f.outcome
                .as_ref()
                .ok()
                .map(|s| (f.file.as_str(), self.group_path(f), s))
        })
    }

    /// The failed files, in input order.
    pub fn failed(&self) -> impl Iterator<Item = (&str, &Failure)> {
        self.files
            .iter()
            .filter_map(|f| f.outcome.as_ref().err().map(|e| (f.file.as_str(), e)))
    }
}
