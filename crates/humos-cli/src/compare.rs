//! `humos compare A.json B.json`: two `humos eval --format json` outputs
//! side by side, for "did my change help?". The aggregate metrics with
//! B - A and whether that is better or worse (lower is better for every
//! metric except dynamic stability), then the sequences present in both,
//! matched by their path inside their group (so `runs/a/x.npz` meets
//! `runs/b/x.npz`), and a note when the protocols differ.

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::Path;

use anyhow::{Context, bail};
use comfy_table::presets::UTF8_FULL_CONDENSED;
use comfy_table::{CellAlignment, Table};
use serde_json::{Value, json};

use crate::ExitStatus;
use crate::args::{CompareArgs, CompareFormat};
use crate::inputs::relative_to_group;

/// The compared metrics: JSON key, table label, whether higher is better.
const METRICS: [(&str, &str, bool); 7] = [
    ("penetrate_cm", "Penetrate (cm)", false),
    ("float_cm", "Float (cm)", false),
    ("skate_pct", "Skate (%)", false),
    ("skate_speed_cms", "Skate speed (cm/s)", false),
    ("dyn_stability_pct", "Dyn. stability (%)", true),
    ("bos_dist_cm", "BoS dist (cm)", false),
    ("l_dyn", "L_dyn", false),
];

/// Runs `humos compare`.
///
/// # Errors
/// A file that cannot be read or is not a humos JSON output, or stdout
/// failing.
pub fn run(args: &CompareArgs) -> anyhow::Result<ExitStatus> {
    let a = read(&args.a)?;
    let b = read(&args.b)?;
    let comparison = Comparison::new(&a, &b);
    let mut stdout = io::stdout().lock();
    match args.format {
        CompareFormat::Table => comparison.write_table(&args.a, &args.b, &mut stdout)?,
        CompareFormat::Json => {
            serde_json::to_writer_pretty(&mut stdout, &comparison.to_json(&args.a, &args.b))?;
            writeln!(stdout)?;
        }
    }
    stdout.flush()?;
    Ok(ExitStatus::Success)
}

/// One humos JSON output.
fn read(path: &Path) -> anyhow::Result<Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let value: Value =
        serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
    if !value["sequences"].is_array() || value.get("protocol").is_none() {
        bail!(
            "{}: not a `humos eval --format json` output (no `sequences` or `protocol`)",
            path.display()
        );
    }
    Ok(value)
}

/// What the two outputs say.
struct Comparison {
    /// Protocol parameters that differ: (key, A's value, B's value).
    protocol_differences: Vec<(String, Value, Value)>,
    /// The aggregate metrics of A and B (`Null` when absent).
    aggregate: [Value; 2],
    /// Sequences in both: (path in group, A's metrics, B's metrics).
    common: Vec<(String, Value, Value)>,
    /// Sequences in only one: counts for A and B.
    only: [usize; 2],
}

impl Comparison {
    fn new(a: &Value, b: &Value) -> Self {
        let mut protocol_differences = Vec::new();
        if let (Some(pa), Some(pb)) = (a["protocol"].as_object(), b["protocol"].as_object()) {
            let keys: std::collections::BTreeSet<&String> = pa.keys().chain(pb.keys()).collect();
            for key in keys {
                let (va, vb) = (
                    pa.get(key).cloned().unwrap_or(Value::Null),
                    pb.get(key).cloned().unwrap_or(Value::Null),
                );
                if va != vb {
                    protocol_differences.push((key.clone(), va, vb));
                }
            }
        }
        for key in ["ground", "input_fps"] {
            if a[key] != b[key] {
                protocol_differences.push((key.into(), a[key].clone(), b[key].clone()));
            }
        }
        let by_name = |doc: &Value| -> BTreeMap<String, Value> {
            doc["sequences"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|s| {
                    let file = s["file"].as_str()?;
                    let group = s["group"].as_str().unwrap_or(file);
                    Some((
                        relative_to_group(file, group).to_string(),
                        s["metrics"].clone(),
                    ))
                })
                .collect()
        };
        let (sa, sb) = (by_name(a), by_name(b));
        let common: Vec<(String, Value, Value)> = sa
            .iter()
            .filter_map(|(name, ma)| {
                sb.get(name)
                    .map(|mb| (name.clone(), ma.clone(), mb.clone()))
            })
            .collect();
        let only = [sa.len() - common.len(), sb.len() - common.len()];
        Self {
            protocol_differences,
            aggregate: [a["aggregate"].clone(), b["aggregate"].clone()],
            common,
            only,
        }
    }

    fn write_table(&self, a: &Path, b: &Path, out: &mut dyn Write) -> io::Result<()> {
        writeln!(out, "A: {}", a.display())?;
        writeln!(out, "B: {}", b.display())?;
        if self.protocol_differences.is_empty() {
            writeln!(out, "same protocol and parameters")?;
        } else {
            writeln!(
                out,
                "note: the protocols differ, so the numbers are not directly comparable:"
            )?;
            for (key, va, vb) in &self.protocol_differences {
                writeln!(out, "  {key}: A {va}, B {vb}")?;
            }
        }
        let mut table = Table::new();
        table
            .load_preset(UTF8_FULL_CONDENSED)
            .set_header(["aggregate", "A", "B", "B - A", ""]);
        let [ga, gb] = &self.aggregate;
        for (key, label, higher_better) in METRICS {
            let (va, vb) = (ga[key].as_f64(), gb[key].as_f64());
            let diff = va.zip(vb).map(|(x, y)| y - x);
            table.add_row([
                label.to_string(),
                number(va),
                number(vb),
                signed(diff),
                verdict(diff, higher_better).to_string(),
            ]);
        }
        table.add_row([
            "sequences / frames".to_string(),
            format!("{} / {}", ga["sequences"], ga["frames"]),
            format!("{} / {}", gb["sequences"], gb["frames"]),
            String::new(),
            String::new(),
        ]);
        right_align(&mut table, 1..4);
        writeln!(out, "{table}")?;

        if !self.common.is_empty() {
            let mut header = vec!["sequence (B - A)".to_string()];
            header.extend(METRICS.iter().map(|(_, label, _)| (*label).to_string()));
            let mut table = Table::new();
            table.load_preset(UTF8_FULL_CONDENSED).set_header(header);
            for (name, ma, mb) in &self.common {
                let mut row = vec![name.clone()];
                for (key, _, higher_better) in METRICS {
                    let diff = ma[key].as_f64().zip(mb[key].as_f64()).map(|(x, y)| y - x);
                    row.push(format!("{} {}", signed(diff), arrow(diff, higher_better)));
                }
                table.add_row(row);
            }
            right_align(&mut table, 1..=METRICS.len());
            writeln!(out, "{table}")?;
        }
        writeln!(
            out,
            "{} sequences in both, {} only in A, {} only in B (matched by path within their group)",
            self.common.len(),
            self.only[0],
            self.only[1]
        )
    }

    fn to_json(&self, a: &Path, b: &Path) -> Value {
        let diffs = |ma: &Value, mb: &Value| -> Value {
            METRICS
                .iter()
                .map(|(key, _, higher_better)| {
                    let diff = ma[key].as_f64().zip(mb[key].as_f64()).map(|(x, y)| y - x);
                    (
                        (*key).to_string(),
                        json!({"a": ma[key], "b": mb[key], "b_minus_a": diff,
                               "verdict": verdict(diff, *higher_better)}),
                    )
                })
                .collect::<serde_json::Map<_, _>>()
                .into()
        };
        json!({
            "a": a.display().to_string(),
            "b": b.display().to_string(),
            "protocol_differences": self.protocol_differences.iter()
                .map(|(k, va, vb)| json!({"key": k, "a": va, "b": vb})).collect::<Vec<_>>(),
            "aggregate": diffs(&self.aggregate[0], &self.aggregate[1]),
            "sequences": self.common.iter()
                .map(|(name, ma, mb)| json!({"file": name, "metrics": diffs(ma, mb)}))
                .collect::<Vec<_>>(),
            "only_in_a": self.only[0],
            "only_in_b": self.only[1],
        })
    }
}

fn right_align(table: &mut Table, columns: impl IntoIterator<Item = usize>) {
    for index in columns {
        if let Some(column) = table.column_mut(index) {
            column.set_cell_alignment(CellAlignment::Right);
        }
    }
}

/// `better`, `worse`, `same` or `–` (undefined on either side).
fn verdict(diff: Option<f64>, higher_better: bool) -> &'static str {
    match diff {
        None => "–",
        Some(0.0) => "same",
        Some(d) if (d > 0.0) == higher_better => "better",
        Some(_) => "worse",
    }
}

/// `↑ better`-style mark: the direction of the change and its verdict.
fn arrow(diff: Option<f64>, higher_better: bool) -> &'static str {
    match (diff, verdict(diff, higher_better)) {
        (Some(d), "better") if d > 0.0 => "↑ better",
        (Some(_), "better") => "↓ better",
        (Some(d), "worse") if d > 0.0 => "↑ worse",
        (Some(_), "worse") => "↓ worse",
        _ => "",
    }
}

/// A value with four decimals (scientific below 0.01, as L_dyn is), or `–`.
fn number(value: Option<f64>) -> String {
    value.map_or("–".into(), |v| {
        if v != 0.0 && v.abs() < 0.01 {
            format!("{v:.3e}")
        } else {
            format!("{v:.4}")
        }
    })
}

/// A difference with its sign, or `–`.
fn signed(value: Option<f64>) -> String {
    value.map_or("–".into(), |v| {
        if v != 0.0 && v.abs() < 0.01 {
            format!("{v:+.3e}")
        } else {
            format!("{v:+.4}")
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lower_is_better_except_stability() {
        assert_eq!(verdict(Some(-1.0), false), "better");
        assert_eq!(verdict(Some(1.0), false), "worse");
        assert_eq!(verdict(Some(1.0), true), "better");
        assert_eq!(verdict(Some(0.0), true), "same");
        assert_eq!(verdict(None, true), "–");
        assert_eq!(arrow(Some(-2.0), false), "↓ better");
    }
}
