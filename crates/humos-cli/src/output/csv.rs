//! `--format csv`: one row per scored sequence under a fixed header (the
//! columns are listed in the README). CSV has no room for a header block,
//! so the protocol name and the humos version are constant columns of
//! every row; the protocol's parameters are in the JSON output only.
//! Undefined values are empty cells; numbers are written in Rust's shortest
//! round-trip form, so they parse back to the JSON's values exactly.

use std::io::{self, Write};

use super::finite;
use crate::report::Report;

/// The header, in column order. Stable: add columns at the end only.
pub const COLUMNS: [&str; 15] = [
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
    "humos_version",
];

/// Writes the header and one row per scored sequence, in input order.
pub fn write(report: &Report, out: &mut dyn Write) -> io::Result<()> {
    let mut writer = ::csv::Writer::from_writer(out);
    writer.write_record(COLUMNS)?;
    for (file, group, scored) in report.scored_in_groups() {
        let m = &scored.metrics;
        let record = [
            file.to_string(),
            group.to_string(),
            scored.frames.to_string(),
            number(Some(scored.fps)),
            number(Some(scored.source_fps)),
            number(Some(m.penetrate_cm)),
            number(Some(m.float_cm)),
            number(m.skate_pct),
            number(m.skate_speed_cms),
            number(Some(m.dyn_stability_pct)),
            number(m.bos_dist_cm),
            number(m.l_dyn),
            scored.warnings.join("; "),
            report.protocol.name.to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ];
        writer.write_record(&record)?;
    }
    writer.flush()
}

/// A finite value in shortest round-trip form, else an empty cell.
fn number(value: Option<f64>) -> String {
    value
        .and_then(finite)
        .map(|v| v.to_string())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_undefined_is_empty() {
        assert_eq!(number(None), "");
        assert_eq!(number(Some(f64::NAN)), "");
        let v = 0.1 + 0.2;
        assert_eq!(number(Some(v)).parse::<f64>().ok(), Some(v));
    }
}
