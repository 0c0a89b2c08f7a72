//! `--format json`: one JSON document with stable key names (the schema is
//! in the README). Undefined values are `null`, never NaN.

use std::io::{self, Write};

use humos_core::protocol::ZmpDenominator;
use humos_core::volume::CapFan;
use humos_core::{Protocol, TableMetrics};
use serde::Serialize;

use super::finite;
use crate::report::{GroundRecord, Report, Scored};

/// Writes the document, pretty-printed, and a final newline.
pub fn write(report: &Report, out: &mut dyn Write) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, &Document::new(report))?;
    writeln!(out)
}

/// The whole document.
#[derive(Debug, Serialize)]
struct Document<'a> {
    humos_version: &'static str,
    protocol: ProtocolJson,
    /// `--input-fps`: the rate assumed for files that record none (each
    /// sequence's own rate is its `source_fps`).
    input_fps: Option<f64>,
    /// What the body stood on (METRICS.md 8).
    ground: GroundJson,
    sequences: Vec<SequenceJson<'a>>,
    /// `null` when no file was scored.
    aggregate: Option<AggregateJson>,
    /// One per PATH, pooled over its files.
    groups: Vec<GroupJson<'a>>,
    errors: Vec<ErrorJson<'a>>,
    /// Files in folders that were not taken.
    skipped_files: usize,
    /// Inputs `--fail-fast` left unattempted.
    not_attempted: usize,
}

/// One PATH of the command line.
#[derive(Debug, Serialize)]
struct GroupJson<'a> {
    path: &'a str,
    aggregate: Option<AggregateJson>,
}

impl AggregateJson {
    fn new(a: &humos_core::DatasetAggregate) -> Self {
        Self {
            sequences: a.sequences,
            frames: a.frames,
            metrics: MetricsJson::new(&a.metrics()),
        }
    }
}

impl<'a> Document<'a> {
    fn new(report: &'a Report) -> Self {
        Self {
            humos_version: env!("CARGO_PKG_VERSION"),
            protocol: ProtocolJson::new(&report.protocol),
            input_fps: report.input_fps,
            ground: GroundJson::new(&report.ground),
            sequences: report
                .scored_in_groups()
                .map(|(file, group, scored)| SequenceJson::new(file, group, scored))
                .collect(),
            aggregate: report.aggregate.as_ref().map(AggregateJson::new),
            groups: report
                .groups
                .iter()
                .map(|g| GroupJson {
                    path: &g.path,
                    aggregate: g.aggregate.as_ref().map(AggregateJson::new),
                })
                .collect(),
            skipped_files: report.skipped,
            not_attempted: report.not_attempted,
            errors: report
                .failed()
                .map(|(file, failure)| ErrorJson {
                    file,
                    error: failure.cause(),
                })
                .collect(),
        }
    }
}

/// Every parameter of [`Protocol`], under its field name.
#[derive(Debug, Serialize)]
struct ProtocolJson {
    name: &'static str,
    /// `null`: the source rate.
    eval_fps: Option<f64>,
    mass_kg: f64,
    gravity_m_s2: f64,
    /// `authors_code` (m (g - a_z) + 1e-6) or `textbook` (m (g + a_z)).
    zmp_denominator: &'static str,
    /// `omit_closing_triangle` (the authors' code) or `complete`.
    cap_fan: &'static str,
    ground_band_m: f64,
    contact_height_m: f64,
    contact_displacement_m: f64,
    foot_contact_height_m: f64,
    pressure_points: usize,
    pressure_seed: u64,
    pressure_alpha: f64,
    pressure_gamma: f64,
    cop_min_pressure: f64,
    gmof_rho: f64,
}

/// `{"kind": "plane", "height_m"}` or `{"kind": "scene", "file",
/// "triangles", "up"}`.
#[derive(Debug, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
enum GroundJson {
    Plane {
        height_m: f64,
    },
    Scene {
        file: String,
        triangles: usize,
        up: &'static str,
    },
}

impl GroundJson {
    fn new(ground: &GroundRecord) -> Self {
        match ground {
            GroundRecord::Plane { height_m } => GroundJson::Plane {
                height_m: *height_m,
            },
            GroundRecord::Scene {
                file,
                triangles,
                up,
            } => GroundJson::Scene {
                file: file.clone(),
                triangles: *triangles,
                up,
            },
        }
    }
}

impl ProtocolJson {
    fn new(protocol: &Protocol) -> Self {
        // Destructured without `..`: a parameter added to core does not
        // compile here until it is in the output too.
        let &Protocol {
            name,
            eval_fps,
            mass_kg,
            gravity_m_s2,
            zmp_denominator,
            cap_fan,
            ground_band_m,
            contact_height_m,
            contact_displacement_m,
            foot_contact_height_m,
            pressure_points,
            pressure_seed,
            pressure_alpha,
            pressure_gamma,
            cop_min_pressure,
            gmof_rho,
        } = protocol;
        Self {
            name,
            eval_fps,
            mass_kg,
            gravity_m_s2,
            zmp_denominator: match zmp_denominator {
                ZmpDenominator::AuthorsCode => "authors_code",
                ZmpDenominator::Textbook => "textbook",
            },
            cap_fan: match cap_fan {
                CapFan::OmitClosingTriangle => "omit_closing_triangle",
                CapFan::Complete => "complete",
            },
            ground_band_m,
            contact_height_m,
            contact_displacement_m,
            foot_contact_height_m,
            pressure_points,
            pressure_seed,
            pressure_alpha,
            pressure_gamma,
            cop_min_pressure,
            gmof_rho,
        }
    }
}

/// One scored file.
#[derive(Debug, Serialize)]
struct SequenceJson<'a> {
    file: &'a str,
    /// The PATH it came from.
    group: &'a str,
    frames: usize,
    fps: Option<f64>,
    source_fps: Option<f64>,
    metrics: MetricsJson,
    warnings: &'a [String],
    notes: &'a [String],
}

impl<'a> SequenceJson<'a> {
    fn new(file: &'a str, group: &'a str, scored: &'a Scored) -> Self {
        Self {
            file,
            group,
            frames: scored.frames,
            fps: finite(scored.fps),
            source_fps: finite(scored.source_fps),
            metrics: MetricsJson::new(&scored.metrics),
            warnings: &scored.warnings,
            notes: &scored.notes,
        }
    }
}

/// The pooled metrics, with how much was pooled.
#[derive(Debug, Serialize)]
struct AggregateJson {
    sequences: usize,
    frames: u64,
    #[serde(flatten)]
    metrics: MetricsJson,
}

/// The table metrics under stable keys (units in the names).
#[derive(Debug, Serialize)]
struct MetricsJson {
    penetrate_cm: Option<f64>,
    float_cm: Option<f64>,
    skate_pct: Option<f64>,
    skate_speed_cms: Option<f64>,
    dyn_stability_pct: Option<f64>,
    bos_dist_cm: Option<f64>,
    l_dyn: Option<f64>,
}

impl MetricsJson {
    fn new(m: &TableMetrics) -> Self {
        Self {
            penetrate_cm: finite(m.penetrate_cm),
            float_cm: finite(m.float_cm),
            skate_pct: m.skate_pct.and_then(finite),
            skate_speed_cms: m.skate_speed_cms.and_then(finite),
            dyn_stability_pct: finite(m.dyn_stability_pct),
            bos_dist_cm: m.bos_dist_cm.and_then(finite),
            l_dyn: m.l_dyn.and_then(finite),
        }
    }
}

/// One file that could not be scored.
#[derive(Debug, Serialize)]
struct ErrorJson<'a> {
    file: &'a str,
    /// The cause, without the file name (it is in `file`).
    error: String,
}
