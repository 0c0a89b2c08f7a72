//! `--format table`: one row per scored file and a pooled aggregate row,
//! for people. Undefined values show as an en dash.

use std::io::{self, Write};

use comfy_table::presets::UTF8_FULL_CONDENSED;
use comfy_table::{CellAlignment, Table};
use humos_core::TableMetrics;

use super::{TableOptions, finite};
use crate::report::{GroundRecord, Report};

/// The column headers, units included.
const HEADER: [&str; 10] = [
    "File",
    "Penetrate (cm)",
    "Float (cm)",
    "Skate (%)",
    "Skate speed (cm/s)",
    "Dyn. stability (%)",
    "BoS dist (cm)",
    "L_dyn",
    "Frames",
    "fps",
];

/// Batches with more sequences than this show only the aggregate rows
/// unless `--per-sequence`.
pub const MAX_SEQUENCE_ROWS: usize = 50;

/// Shown for an undefined value.
const UNDEFINED: &str = "–";

/// Writes a protocol line and the table; nothing when no file was scored
/// (the errors are on stderr). Rows: each sequence (up to
/// [`MAX_SEQUENCE_ROWS`] unless `per_sequence`), then one pooled row per
/// PATH when several were given (methods side by side), then the overall
/// aggregate.
pub fn write(report: &Report, options: TableOptions, out: &mut dyn Write) -> io::Result<()> {
    let Some(aggregate) = &report.aggregate else {
        return Ok(());
    };
    let mut table = Table::new();
    table.load_preset(UTF8_FULL_CONDENSED).set_header(HEADER);
    let sequences = report.scored().count();
    let show_sequences = options.per_sequence || sequences <= MAX_SEQUENCE_ROWS;
    if show_sequences {
        for (file, scored) in report.scored() {
            table.add_row(row(
                file.to_string(),
                &scored.metrics,
                scored.frames as u64,
                Some(scored.fps),
            ));
        }
    }
    // The pooled rate is shown only when every file was evaluated at it.
    let mut rates = report.scored().map(|(_, s)| s.fps);
    let first = rates.next();
    let common_fps = first.filter(|&f| rates.all(|r| r == f));
    if report.groups.len() > 1 {
        for group in &report.groups {
            if let Some(g) = &group.aggregate {
                table.add_row(row(
                    format!("{} ({} files, pooled)", group.path, g.sequences),
                    &g.metrics(),
                    g.frames,
                    common_fps,
                ));
            }
        }
    }
    table.add_row(row(
        format!("aggregate ({} files, pooled)", aggregate.sequences),
        &aggregate.metrics(),
        aggregate.frames,
        common_fps,
    ));
    for index in 1..HEADER.len() {
        if let Some(column) = table.column_mut(index) {
            column.set_cell_alignment(CellAlignment::Right);
        }
    }
    let rate = match report.protocol.eval_fps {
        Some(fps) => format!("{} fps", fps_text(fps)),
        None => "the source rate".to_string(),
    };
    let ground = match &report.ground {
        // The paper's ground goes without saying.
        g if g.is_flat() => String::new(),
        GroundRecord::Plane { height_m } => format!(", ground plane z = {height_m} m"),
        GroundRecord::Scene {
            file, triangles, ..
        } => format!(", ground scene {file} ({triangles} triangles)"),
    };
    writeln!(
        out,
        "protocol {}, evaluated at {rate}{ground}",
        report.protocol.name
    )?;
    writeln!(out, "{table}")?;
    if !show_sequences {
        writeln!(
            out,
            "({sequences} per-sequence rows not shown; --per-sequence shows them, --format csv lists them)"
        )?;
    }
    Ok(())
}

/// One table row.
fn row(label: String, m: &TableMetrics, frames: u64, fps: Option<f64>) -> Vec<String> {
    vec![
        label,
        number(Some(m.penetrate_cm), 2),
        number(Some(m.float_cm), 2),
        number(m.skate_pct, 2),
        number(m.skate_speed_cms, 2),
        number(Some(m.dyn_stability_pct), 1),
        number(m.bos_dist_cm, 2),
        l_dyn(m.l_dyn),
        frames.to_string(),
        number_with(fps, fps_text),
    ]
}

/// A value with `decimals` places, or the undefined mark.
fn number(value: Option<f64>, decimals: usize) -> String {
    number_with(value, |v| format!("{v:.decimals$}"))
}

/// L_dyn (m^2) spans orders of magnitude between motions: scientific
/// notation with four significant digits, alike in every row.
fn l_dyn(value: Option<f64>) -> String {
    number_with(value, |v| format!("{v:.3e}"))
}

/// A finite value formatted by `format`, or the undefined mark.
fn number_with(value: Option<f64>, format: impl Fn(f64) -> String) -> String {
    value.and_then(finite).map_or(UNDEFINED.into(), format)
}

/// A rate without trailing zeros: `20`, `29.97`.
fn fps_text(fps: f64) -> String {
    if fps.fract() == 0.0 && fps.abs() < 1e9 {
        format!("{fps:.0}")
    } else {
        format!("{fps:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undefined_values_show_a_dash_never_nan() {
        assert_eq!(number(None, 2), "–");
        assert_eq!(number(Some(f64::NAN), 2), "–");
        assert_eq!(number(Some(2.108_666), 2), "2.11");
        assert_eq!(l_dyn(Some(f64::INFINITY)), "–");
    }

    #[test]
    fn l_dyn_keeps_its_significant_digits() {
        assert_eq!(l_dyn(Some(0.004_009_2)), "4.009e-3");
        assert_eq!(l_dyn(Some(1.297_04e-6)), "1.297e-6");
    }

    #[test]
    fn rates_drop_trailing_zeros() {
        assert_eq!(fps_text(20.0), "20");
        assert_eq!(fps_text(29.97), "29.97");
    }
}
