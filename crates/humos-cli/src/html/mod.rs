//! `humos eval --report DIR`: a self-contained HTML report, `DIR/index.html`
//! (inline CSS, inline SVG plots and a few lines of plain JavaScript that
//! sort the table; nothing is fetched when it is viewed).
//!
//! The page: the protocol and its parameters; the table, one row per scored
//! sequence in `<tbody id="sequences">` and the pooled aggregate in
//! `<tfoot>`, sortable by any column (the first click puts the worst first);
//! the files that failed; what each metric means; per sequence four plots
//! (z_min with the +-5 mm band, the ZMP's signed distance to the base of
//! support, skate per foot point, a top-down map of CoM, ZMP and CoP over
//! the base-of-support hulls).
//!
//! The output is deterministic: no date, fixed number formatting, input
//! order; the same input gives the same bytes.
//!
//! Big batches: up to [`PLOT_ALL_LIMIT`] scored sequences every one gets
//! its plots; beyond, only the union of the [`PLOT_WORST`] worst by each
//! metric (dynamic stability lowest; penetrate, float, skate, skate speed,
//! BoS distance, L_dyn highest; perfect and undefined values rank no one)
//! does, and the table still lists all.
//!
//! The folder: created if missing; used if empty or if it holds a previous
//! humos report (the marker file [`MARKER`]); refused otherwise, so that a
//! user's own files are never overwritten.

mod series;
pub mod svg;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use humos_core::TableMetrics;

pub use self::series::PlotSeries;
use self::svg::{Plot, escape};
use crate::report::{GroundRecord, Report, Scored};

/// The marker file that says a folder holds a humos report (and may be
/// overwritten by the next one).
pub const MARKER: &str = ".humos-report";

/// The report folder of the bundled run (`humos eval` without PATH).
pub const DEFAULT_DIR: &str = "humos-report";

/// Up to this many scored sequences, every one gets its plots.
pub const PLOT_ALL_LIMIT: usize = 200;

/// Beyond [`PLOT_ALL_LIMIT`], the worst this many by each metric get plots.
pub const PLOT_WORST: usize = 50;

/// What the report shows: the batch and how it was read.
#[derive(Debug, Clone, Copy)]
pub struct ReportData<'a> {
    /// The scored batch (with each file's [`PlotSeries`] when kept).
    pub report: &'a Report,
    /// `--input-fps`, the rate of files that record none.
    pub input_fps: Option<f64>,
}

/// Checks that `dir` can take a report: missing (it is created), empty, or
/// holding a previous report (the [`MARKER`] file).
///
/// # Errors
/// `dir` is a file, holds other files and no marker, or cannot be created
/// or read.
pub fn prepare_dir(dir: &Path) -> anyhow::Result<()> {
    if !dir.exists() {
        return std::fs::create_dir_all(dir)
            .with_context(|| format!("creating the report folder {}", dir.display()));
    }
    if !dir.is_dir() {
        bail!("report folder {} exists and is not a folder", dir.display());
    }
    let mut entries = std::fs::read_dir(dir)
        .with_context(|| format!("reading the report folder {}", dir.display()))?;
    if entries.next().is_none() || dir.join(MARKER).is_file() {
        return Ok(());
    }
    bail!(
        "report folder {} is not empty and holds no humos report (no {MARKER} file); \
         name a new or empty folder",
        dir.display()
    )
}

/// Writes `DIR/index.html` (and the [`MARKER`] file) and returns the page's
/// path. Call [`prepare_dir`] before scoring to fail early; this checks
/// again.
///
/// # Errors
/// The folder is refused by [`prepare_dir`], or writing fails.
pub fn write_report(dir: &Path, data: &ReportData<'_>) -> anyhow::Result<PathBuf> {
    prepare_dir(dir)?;
    let marker = dir.join(MARKER);
    std::fs::write(
        &marker,
        "This folder holds a report written by `humos eval --report`; the next report may overwrite it.\n",
    )
    .with_context(|| format!("writing {}", marker.display()))?;
    let index = dir.join("index.html");
    std::fs::write(&index, page(data)).with_context(|| format!("writing {}", index.display()))?;
    Ok(index)
}

/// Which way is worse for a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Worst {
    /// Larger is worse.
    High,
    /// Smaller is worse.
    Low,
}

/// One metric column: key, header, unit, decimals (`None`: scientific),
/// which way is worse, the value.
struct Column {
    header: &'static str,
    unit: &'static str,
    decimals: Option<usize>,
    worst: Worst,
    value: fn(&TableMetrics) -> Option<f64>,
}

/// The metric columns, in the CLI table's order.
const COLUMNS: [Column; 7] = [
    Column {
        header: "Penetrate",
        unit: "cm",
        decimals: Some(2),
        worst: Worst::High,
        value: |m| Some(m.penetrate_cm),
    },
    Column {
        header: "Float",
        unit: "cm",
        decimals: Some(2),
        worst: Worst::High,
        value: |m| Some(m.float_cm),
    },
    Column {
        header: "Skate",
        unit: "%",
        decimals: Some(2),
        worst: Worst::High,
        value: |m| m.skate_pct,
    },
    Column {
        header: "Skate speed",
        unit: "cm/s",
        decimals: Some(2),
        worst: Worst::High,
        value: |m| m.skate_speed_cms,
    },
    Column {
        header: "Dyn. stability",
        unit: "%",
        decimals: Some(1),
        worst: Worst::Low,
        value: |m| Some(m.dyn_stability_pct),
    },
    Column {
        header: "BoS dist",
        unit: "cm",
        decimals: Some(2),
        worst: Worst::High,
        value: |m| m.bos_dist_cm,
    },
    Column {
        header: "L_dyn",
        unit: "m²",
        decimals: None,
        worst: Worst::High,
        value: |m| m.l_dyn,
    },
];

/// Shown for an undefined value.
const UNDEFINED: &str = "–";

/// The whole page.
fn page(data: &ReportData<'_>) -> String {
    let report = data.report;
    let mut out = String::with_capacity(64 * 1024);
    out.push_str(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>humos report</title>\n<style>\n",
    );
    out.push_str(CSS);
    out.push_str("</style>\n</head>\n<body>\n");
    header(&mut out, data);
    table(&mut out, report);
    errors(&mut out, report);
    out.push_str(METRICS_PANEL);
    sections(&mut out, report);
    out.push_str("<script>\n");
    out.push_str(SCRIPT);
    out.push_str("</script>\n</body>\n</html>\n");
    out
}

/// The title and the protocol's parameters.
fn header(out: &mut String, data: &ReportData<'_>) {
    let report = data.report;
    let p = &report.protocol;
    let rate = match p.eval_fps {
        Some(fps) => format!("{} fps", number(fps)),
        None => "the source rate".into(),
    };
    let input_fps = match data.input_fps {
        Some(fps) => format!(
            "{} fps (--input-fps) for files that record none",
            number(fps)
        ),
        None => "each file's own".into(),
    };
    let ground = match &report.ground {
        GroundRecord::Plane { height_m } => format!("plane z = {} m", number(*height_m)),
        GroundRecord::Scene {
            file,
            triangles,
            up,
        } => format!("scene {file} ({triangles} triangles, {up} up)"),
    };
    let scored = report.scored().count();
    let failed = report.failed().count();
    let _ = write!(
        out,
        "<header>\n<h1>humos report</h1>\n<p class=\"sub\">humos {} · {scored} sequence(s) scored, {failed} failed</p>\n<dl class=\"params\">\n",
        env!("CARGO_PKG_VERSION")
    );
    let params: [(&str, String); 11] = [
        ("protocol", p.name.to_string()),
        ("evaluated at", rate),
        ("input rate", input_fps),
        ("ground", ground),
        ("body mass", format!("{} kg", number(p.mass_kg))),
        ("gravity", format!("{} m/s²", number(p.gravity_m_s2))),
        (
            "ZMP denominator, part caps",
            format!("{:?}, {:?}", p.zmp_denominator, p.cap_fan),
        ),
        (
            "pressure",
            format!(
                "alpha {} /m, gamma {} /m, {} points, seed {}",
                number(p.pressure_alpha),
                number(p.pressure_gamma),
                p.pressure_points,
                p.pressure_seed
            ),
        ),
        (
            "ground band",
            format!("±{} mm", number(1000.0 * p.ground_band_m)),
        ),
        (
            "contact",
            format!(
                "vertices below {} m moving less than {} m per frame; foot points below {} m",
                number(p.contact_height_m),
                number(p.contact_displacement_m),
                number(p.foot_contact_height_m)
            ),
        ),
        ("L_dyn scale rho", format!("{} m", number(p.gmof_rho))),
    ];
    for (name, value) in params {
        let _ = writeln!(out, "<dt>{}</dt><dd>{}</dd>", name, escape(&value));
    }
    out.push_str("</dl>\n</header>\n");
}

/// The table: one row per scored file, the aggregate in the footer.
fn table(out: &mut String, report: &Report) {
    out.push_str(
        "<section>\n<h2>Sequences</h2>\n<p class=\"hint\">Click a column header to sort: \
         the first click puts the worst first (highest penetrate, float, skate, BoS dist, \
         L_dyn; lowest dynamic stability), a second click reverses; undefined values (–) \
         stay last.</p>\n<div class=\"scroll\">\n<table id=\"table\">\n<thead><tr>\
         <th data-type=\"text\" data-worst=\"asc\" scope=\"col\">File</th>\
         <th data-worst=\"desc\" scope=\"col\">Frames</th>\
         <th data-worst=\"desc\" scope=\"col\">fps</th>",
    );
    for column in &COLUMNS {
        let worst = match column.worst {
            Worst::High => "desc",
            Worst::Low => "asc",
        };
        let _ = write!(
            out,
            "<th data-worst=\"{worst}\" scope=\"col\">{} ({})</th>",
            column.header, column.unit
        );
    }
    out.push_str(
        "<th data-type=\"text\" data-worst=\"desc\" scope=\"col\">Warnings</th></tr></thead>\n<tbody id=\"sequences\">\n",
    );
    let plotted = plotted(report);
    for (index, (file, scored)) in report.scored().enumerate() {
        let name = escape(file);
        let label = if plotted.contains(&index) {
            format!("<a href=\"#seq-{index}\">{name}</a>")
        } else {
            name.clone()
        };
        let _ = write!(
            out,
            "<tr data-i=\"{index}\"><td data-v=\"{name}\">{label}</td><td data-v=\"{}\">{}</td><td data-v=\"{}\">{}</td>",
            scored.frames,
            scored.frames,
            scored.fps,
            number(scored.fps)
        );
        metric_cells(out, &scored.metrics);
        let warnings = scored.warnings.join("; ");
        let _ = writeln!(
            out,
            "<td data-v=\"{}\" class=\"warn\">{}</td></tr>",
            escape(&warnings),
            escape(&warnings)
        );
    }
    out.push_str("</tbody>\n");
    if let Some(aggregate) = &report.aggregate {
        let _ = write!(
            out,
            "<tfoot><tr><th scope=\"row\">aggregate ({} files, pooled)</th><td>{}</td><td></td>",
            aggregate.sequences, aggregate.frames
        );
        metric_cells(out, &aggregate.metrics());
        out.push_str("<td></td></tr></tfoot>\n");
    }
    out.push_str("</table>\n</div>\n</section>\n");
}

/// The seven metric cells of a row, each with its raw value for sorting.
fn metric_cells(out: &mut String, metrics: &TableMetrics) {
    for column in &COLUMNS {
        match (column.value)(metrics).filter(|v| v.is_finite()) {
            Some(v) => {
                let text = match column.decimals {
                    Some(d) => format!("{v:.d$}"),
                    None => format!("{v:.3e}"),
                };
                let _ = write!(out, "<td data-v=\"{v}\">{text}</td>");
            }
            None => {
                let _ = write!(out, "<td data-v=\"\">{UNDEFINED}</td>");
            }
        }
    }
}

/// The failed files and why.
fn errors(out: &mut String, report: &Report) {
    let mut failed = report.failed().peekable();
    if failed.peek().is_none() {
        return;
    }
    out.push_str("<section>\n<h2>Files that failed</h2>\n<ul id=\"errors\">\n");
    for (file, failure) in failed {
        let _ = writeln!(
            out,
            "<li><code>{}</code>: {}</li>",
            escape(file),
            escape(&failure.cause())
        );
    }
    out.push_str("</ul>\n</section>\n");
}

/// Indices (among the scored files) whose plots are shown.
fn plotted(report: &Report) -> Vec<usize> {
    let scored: Vec<&Scored> = report.scored().map(|(_, s)| s).collect();
    let with_plot: Vec<usize> = (0..scored.len())
        .filter(|&i| scored[i].plot.is_some())
        .collect();
    if with_plot.len() <= PLOT_ALL_LIMIT {
        return with_plot;
    }
    let mut keep = vec![false; scored.len()];
    for column in &COLUMNS {
        let mut ranked: Vec<(usize, f64)> = with_plot
            .iter()
            .filter_map(|&i| {
                // Only bad values rank: a perfect 0 (or 100 % stable) is
                // nobody's worst.
                (column.value)(&scored[i].metrics)
                    .filter(|&v| match column.worst {
                        Worst::High => v.is_finite() && v > 0.0,
                        Worst::Low => v.is_finite() && v < 100.0,
                    })
                    .map(|v| (i, v))
            })
            .collect();
        // Worst first; ties keep input order (a stable sort).
        ranked.sort_by(|a, b| match column.worst {
            Worst::High => b.1.total_cmp(&a.1),
            Worst::Low => a.1.total_cmp(&b.1),
        });
        for &(i, _) in ranked.iter().take(PLOT_WORST) {
            keep[i] = true;
        }
    }
    with_plot.into_iter().filter(|&i| keep[i]).collect()
}

/// One section of four plots per plotted sequence.
fn sections(out: &mut String, report: &Report) {
    let plotted = plotted(report);
    let scored: Vec<(&str, &Scored)> = report.scored().collect();
    out.push_str("<section>\n<h2>Per sequence</h2>\n");
    if plotted.len() < scored.len() {
        let _ = writeln!(
            out,
            "<p class=\"hint\">Plots for {} of {} sequences: with more than {PLOT_ALL_LIMIT} \
             sequences only the {PLOT_WORST} worst by each metric are plotted.</p>",
            plotted.len(),
            scored.len()
        );
    }
    for index in plotted {
        let (file, s) = scored[index];
        let Some(plot) = &s.plot else { continue };
        let name = escape(file);
        let _ = write!(
            out,
            "<section class=\"seq\" id=\"seq-{index}\">\n<h3>{name}</h3>\n<p class=\"hint\">{} frames at {} fps",
            s.frames,
            number(s.fps)
        );
        if plot.bucket_frames > 1 {
            let _ = write!(
                out,
                "; each plotted point covers {} frames (their lowest and highest values)",
                plot.bucket_frames
            );
        }
        out.push_str(".</p>\n<div class=\"plots\">\n");
        for svg in [
            zmin_plot(plot, file),
            distance_plot(plot, file),
            skate_plot(plot, file),
            map_plot(plot, file),
        ] {
            out.push_str(&svg);
            out.push('\n');
        }
        out.push_str("</div>\n</section>\n");
    }
    out.push_str("</section>\n");
}

/// Plot sizes (pixels).
const WIDTH: f64 = 600.0;
const HEIGHT: f64 = 300.0;

/// Colours (readable on white, distinct for common colour blindness: the
/// Okabe-Ito palette).
const BLUE: &str = "#0072b2";
const ORANGE: &str = "#d55e00";
const GREEN_BAND: &str = "rgba(0,158,115,0.18)";
const RED_SHADE: &str = "rgba(213,94,0,0.22)";
const GREY_SHADE: &str = "rgba(120,120,120,0.25)";
const DARK: &str = "#333333";

/// The time range of a plot (s).
fn time_range(p: &PlotSeries) -> (f64, f64) {
    (0.0, p.time_s(p.zmin_cm.len().max(1)))
}

/// A span series as a polyline: each bucket's low and high at its centre.
fn envelope(p: &PlotSeries, spans: &[series::Span]) -> Vec<(f64, f64)> {
    let half = 0.5 * p.bucket_s();
    let mut points = Vec::with_capacity(2 * spans.len());
    for (i, s) in spans.iter().enumerate() {
        let t = p.time_s(i) + if p.bucket_frames > 1 { half } else { 0.0 };
        points.push((t, f64::from(s.lo)));
        if s.hi != s.lo {
            points.push((t, f64::from(s.hi)));
        }
    }
    points
}

/// The range of the spans' values, padded, and including `[must_lo, must_hi]`.
fn value_range(spans: &[series::Span], must_lo: f64, must_hi: f64) -> (f64, f64) {
    let (lo, hi) = spans
        .iter()
        .filter(|s| s.lo.is_finite() && s.hi.is_finite())
        .fold((must_lo, must_hi), |(lo, hi), s| {
            (lo.min(f64::from(s.lo)), hi.max(f64::from(s.hi)))
        });
    let pad = 0.08 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Shades the runs of buckets where `flag` holds.
fn shade_runs(
    plot: &mut Plot,
    p: &PlotSeries,
    flags: &[bool],
    rows: Option<(f64, f64)>,
    fill: &str,
) {
    let mut i = 0;
    while i < flags.len() {
        if !flags[i] {
            i += 1;
            continue;
        }
        let start = i;
        while i < flags.len() && flags[i] {
            i += 1;
        }
        plot.vspan(p.time_s(start), p.time_s(i), rows, fill);
    }
}

/// (1) z_min over time with the +-5 mm band and the ground line.
fn zmin_plot(p: &PlotSeries, file: &str) -> String {
    let mut plot = Plot::new(
        "Lowest vertex z_min over time",
        WIDTH,
        HEIGHT,
        time_range(p),
        value_range(&p.zmin_cm, -1.0, 1.0),
    );
    plot.axes("time (s)", "z_min (cm)");
    plot.hband(-0.5, 0.5, GREEN_BAND);
    plot.hline(0.0, DARK, true);
    plot.polyline(&envelope(p, &p.zmin_cm), BLUE, 1.5);
    plot.legend(GREEN_BAND, "±5 mm: neither");
    plot.legend(BLUE, "z_min");
    plot.finish(file)
}

/// (2) The ZMP's signed distance to the base of support; frames outside
/// shaded red, hull-less frames grey.
fn distance_plot(p: &PlotSeries, file: &str) -> String {
    let mut plot = Plot::new(
        "ZMP signed distance to the base of support",
        WIDTH,
        HEIGHT,
        time_range(p),
        value_range(&p.signed_distance_cm, -1.0, 1.0),
    );
    plot.axes("time (s)", "distance (cm), < 0 inside");
    shade_runs(&mut plot, p, &p.outside, None, RED_SHADE);
    shade_runs(&mut plot, p, &p.hull_less, None, GREY_SHADE);
    plot.hline(0.0, DARK, true);
    plot.polyline(&envelope(p, &p.signed_distance_cm), BLUE, 1.5);
    plot.legend(RED_SHADE, "outside");
    plot.legend(GREY_SHADE, "no hull (unstable)");
    plot.legend(BLUE, "signed distance");
    plot.finish(file)
}

/// The four foot points, as the lanes of the skate plot name them.
const FEET: [&str; 4] = ["L ankle", "L toe", "R ankle", "R toe"];

/// (3) Skate: one lane per foot point, its in-contact speed and its contact
/// spans shaded; every lane shares one scale.
fn skate_plot(p: &PlotSeries, file: &str) -> String {
    let title = "Foot speed while in contact, per foot point";
    let top = p
        .feet
        .iter()
        .flat_map(|f| f.contact_speed_cms.iter().flatten())
        .fold(0.0f64, |m, &v| m.max(f64::from(v)));
    let scale = if top > 0.0 { top } else { 1.0 };
    let mut plot = Plot::new(title, WIDTH, HEIGHT, time_range(p), (0.0, 4.0));
    let ticks: Vec<(f64, String)> = FEET
        .iter()
        .enumerate()
        .map(|(k, name)| (3.0 - k as f64 + 0.45, (*name).to_string()))
        .collect();
    if p.feet.is_empty() {
        plot.axes_with("time (s)", "", Some(&[]));
        plot.label(0.3, 2.0, "no foot points: skate is undefined");
        return plot.finish(file);
    }
    plot.axes_with(
        "time (s)",
        &format!("speed, lane top {} cm/s", number_short(scale)),
        Some(&ticks),
    );
    let half = 0.5 * p.bucket_s();
    for (k, foot) in p.feet.iter().enumerate().take(4) {
        // Left ankle on top.
        let base = 3.0 - k as f64;
        shade_runs(
            &mut plot,
            p,
            &foot.in_contact,
            Some((base, base + 0.92)),
            GREEN_BAND,
        );
        plot.hline(base, "#bbbbbb", false);
        let points: Vec<(f64, f64)> = foot
            .contact_speed_cms
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let y = v.map_or(f64::NAN, |v| base + 0.9 * f64::from(v) / scale);
                (p.time_s(i) + half, y)
            })
            .collect();
        plot.polyline(&points, ORANGE, 1.4);
    }
    plot.legend(GREEN_BAND, "in contact");
    plot.legend(ORANGE, "speed in contact");
    plot.finish(file)
}

/// (4) Top down: base-of-support hulls, CoM, ZMP and CoP tracks, one scale.
fn map_plot(p: &PlotSeries, file: &str) -> String {
    let points = p
        .com_xy
        .iter()
        .chain(&p.zmp_xy)
        .chain(&p.cop_xy)
        .chain(p.hulls.iter().flat_map(|(_, h)| h))
        .filter(|q| q[0].is_finite() && q[1].is_finite());
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in points {
        for a in 0..2 {
            lo[a] = lo[a].min(f64::from(q[a]));
            hi[a] = hi[a].max(f64::from(q[a]));
        }
    }
    let pad = 0.05 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.2);
    let mut plot = Plot::equal_aspect(
        "Top-down view: CoM, ZMP and CoP over the base of support",
        WIDTH,
        HEIGHT,
        (lo[0] - pad, hi[0] + pad),
        (lo[1] - pad, hi[1] + pad),
    );
    plot.axes("x (m)", "y (m)");
    for (_, hull) in &p.hulls {
        let vertices: Vec<(f64, f64)> = hull
            .iter()
            .map(|q| (f64::from(q[0]), f64::from(q[1])))
            .collect();
        plot.polygon(&vertices, "rgba(0,158,115,0.06)", "rgba(0,120,90,0.55)");
    }
    let track = |xy: &[[f32; 2]]| -> Vec<(f64, f64)> {
        xy.iter()
            .map(|q| (f64::from(q[0]), f64::from(q[1])))
            .collect()
    };
    // A dot where each track starts: a body standing still has a track
    // of one point.
    for (xy, colour, width) in [
        (&p.com_xy, DARK, 1.6),
        (&p.cop_xy, ORANGE, 1.2),
        (&p.zmp_xy, BLUE, 1.2),
    ] {
        let points = track(xy);
        plot.polyline(&points, colour, width);
        if let Some(&first) = points.first() {
            plot.polyline(&[first], colour, 3.0);
        }
    }
    plot.legend(
        "rgba(0,158,115,0.25)",
        &format!("BoS hulls ({} shown)", p.hulls.len()),
    );
    plot.legend(DARK, "CoM");
    plot.legend(BLUE, "ZMP");
    plot.legend(ORANGE, "CoP");
    plot.finish(file)
}

/// A parameter without trailing zeros (`20`, `29.97`, `0.005`).
fn number(value: f64) -> String {
    if value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{value:.0}")
    } else {
        format!("{value}")
    }
}

/// A plot scale with three significant digits.
fn number_short(value: f64) -> String {
    if value >= 100.0 {
        format!("{value:.0}")
    } else if value >= 1.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.3}")
    }
}

/// The page's style.
const CSS: &str = r#"body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #222; margin: 1.5rem; max-width: 1280px; }
h1 { margin: 0 0 .2rem; } h2 { margin-top: 2rem; border-bottom: 1px solid #ddd; } h3 { margin-bottom: .2rem; word-break: break-all; }
.sub, .hint { color: #555; font-size: .9rem; margin: .2rem 0 .6rem; }
dl.params { display: grid; grid-template-columns: max-content auto; gap: .15rem 1rem; font-size: .9rem; }
dl.params dt { color: #555; } dl.params dd { margin: 0; }
.scroll { overflow-x: auto; }
table { border-collapse: collapse; font-size: .9rem; font-variant-numeric: tabular-nums; }
th, td { padding: .25rem .6rem; border-bottom: 1px solid #e4e4e4; text-align: right; }
th:first-child, td:first-child { text-align: left; overflow-wrap: anywhere; min-width: 14rem; }
td.warn { text-align: left; color: #8a4b00; max-width: 22rem; }
thead th { background: #f3f3f3; cursor: pointer; user-select: none; position: sticky; top: 0; }
thead th:hover, thead th:focus { background: #e3ecf6; }
thead th[data-sorted="asc"]::after { content: " ▲"; } thead th[data-sorted="desc"]::after { content: " ▼"; }
tfoot th, tfoot td { font-weight: 600; border-top: 2px solid #999; }
a { color: #0058a0; }
.metrics dt { font-weight: 600; margin-top: .5rem; } .metrics dd { margin-left: 1rem; }
.plots { display: grid; grid-template-columns: repeat(auto-fill, minmax(600px, 1fr)); gap: .8rem; }
svg { background: #fff; border: 1px solid #ddd; font-family: inherit; }
svg .tick { font-size: 11px; fill: #444; } svg .axis { font-size: 12px; fill: #222; } svg .ptitle { font-size: 12px; font-weight: 600; fill: #222; }
"#;

/// What each metric means (docs/metrics.md, METRICS.md 7).
const METRICS_PANEL: &str = r#"<section class="metrics">
<h2>What each metric means</h2>
<dl>
<dt>Penetrate (cm)</dt><dd>Mean depth of the lowest vertex below the ground, over frames with z_min &lt; −5 mm (0 if none).</dd>
<dt>Float (cm)</dt><dd>Mean height of the lowest vertex above the ground, over frames with z_min ≥ +5 mm (0 if none). Frames within ±5 mm count toward neither.</dd>
<dt>Skate (%)</dt><dd>Share of (adjacent frame pair, foot point) entries in contact (the point below 1.5 cm in both frames) whose horizontal displacement is above zero. Foot points: left and right ankle and toe. Undefined (–) without foot joints.</dd>
<dt>Skate speed (cm/s)</dt><dd>Mean over all entries of horizontal displacement × contact × fps: the sliding speed in contact.</dd>
<dt>Dyn. stability (%)</dt><dd>Share of frames whose zero moment point (ZMP) is strictly inside the base of support, the convex hull of the contact vertices (below 5 cm, moving less than 2 cm to the next frame). Frames without a hull count as unstable. Higher is better.</dd>
<dt>BoS dist (cm)</dt><dd>Mean distance of the ZMP outside the base of support, over frames outside; undefined (–) when it never leaves it.</dd>
<dt>L_dyn (m²)</dt><dd>Mean Geman-McClure penalty of |CoP − ZMP| over the centre frames (rho = 30 m), the HUMOS training loss; for small residuals the mean squared distance between the centre of pressure and the ZMP.</dd>
</dl>
<p class="hint">The aggregate row pools the frames (and foot entries) of every scored sequence, so a long sequence weighs more than a short one. Plots: z_min with the ±5 mm band; the ZMP's signed distance to the base of support (negative inside, red where outside, grey where there is no hull); each foot point's horizontal speed while in contact (green: in contact); a top-down map of the CoM, ZMP and CoP tracks over a few frames' base-of-support hulls, one scale on both axes.</p>
</section>
"#;

/// Sorting by a header click (worst first, then reversed; undefined values
/// always last), and a flag that the script ran to the end (the browser
/// check reads it from the DOM).
const SCRIPT: &str = r##"(function () {
  "use strict";
  var tbody = document.getElementById("sequences");
  var heads = Array.prototype.slice.call(document.querySelectorAll("#table thead th"));
  function sortBy(col) {
    var th = heads[col];
    var worst = th.dataset.worst;
    var dir = th.dataset.sorted === worst ? (worst === "desc" ? "asc" : "desc") : worst;
    heads.forEach(function (h) { delete h.dataset.sorted; h.removeAttribute("aria-sort"); });
    th.dataset.sorted = dir;
    th.setAttribute("aria-sort", dir === "asc" ? "ascending" : "descending");
    var text = th.dataset.type === "text";
    var rows = Array.prototype.slice.call(tbody.rows);
    rows.sort(function (a, b) {
      var x = a.cells[col].dataset.v, y = b.cells[col].dataset.v;
      var order = Number(a.dataset.i) - Number(b.dataset.i);
      if (x === "" || y === "") { return x === y ? order : (x === "" ? 1 : -1); }
      var c = text ? x.localeCompare(y) : parseFloat(x) - parseFloat(y);
      if (dir === "desc") { c = -c; }
      return c || order;
    });
    rows.forEach(function (r) { tbody.appendChild(r); });
  }
  heads.forEach(function (th, col) {
    th.tabIndex = 0;
    th.addEventListener("click", function () { sortBy(col); });
    th.addEventListener("keydown", function (e) {
      if (e.key === "Enter" || e.key === " ") { e.preventDefault(); sortBy(col); }
    });
  });
  document.body.dataset.ok = "1";
})();
"##;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_foreign_folder_is_refused_and_a_previous_report_reused() {
        let tmp = std::env::temp_dir().join(format!("humos-html-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&tmp);
        prepare_dir(&tmp).expect("a missing folder is created");
        prepare_dir(&tmp).expect("an empty folder is used");
        std::fs::write(tmp.join("notes.txt"), "mine").expect("write");
        assert!(prepare_dir(&tmp).is_err());
        std::fs::write(tmp.join(MARKER), "").expect("write");
        prepare_dir(&tmp).expect("a previous report is overwritten");
        let _ = std::fs::remove_dir_all(&tmp);
    }

    /// A batch of `n` scored files; file i penetrates i mm and is stable
    /// (100 - i / 10) % of frames.
    fn batch(n: usize) -> Report {
        use crate::report::FileReport;
        use humos_core::result::SequenceStats;
        let files = (0..n)
            .map(|i| {
                let mut metrics = SequenceStats::default().metrics();
                metrics.penetrate_cm = i as f64 / 10.0;
                metrics.dyn_stability_pct = 100.0 - i as f64 / 10.0;
                FileReport {
                    file: format!("seq{i:04}.npz"),
                    group: 0,
                    outcome: Ok(Scored {
                        frames: 3,
                        fps: 20.0,
                        source_fps: 20.0,
                        metrics,
                        stats: SequenceStats::default(),
                        warnings: Vec::new(),
                        notes: Vec::new(),
                        plot: Some(PlotSeries::default()),
                    }),
                }
            })
            .collect();
        Report::new(humos_core::Protocol::humos(), files, vec!["batch".into()])
    }

    #[test]
    fn big_batches_plot_only_the_worst() {
        assert_eq!(plotted(&batch(PLOT_ALL_LIMIT)).len(), PLOT_ALL_LIMIT);
        let picked = plotted(&batch(1000));
        // Both metrics rank the files alike; the all-zero columns rank no
        // one: the 50 worst.
        assert_eq!(picked, (950..1000).collect::<Vec<_>>());
        let page = page(&ReportData {
            report: &batch(1000),
            input_fps: None,
        });
        assert_eq!(page.matches("<tr data-i=").count(), 1000);
        assert_eq!(page.matches("<section class=\"seq\"").count(), PLOT_WORST);
    }

    #[test]
    fn parameters_print_without_trailing_zeros() {
        assert_eq!(number(20.0), "20");
        assert_eq!(number(0.005), "0.005");
        assert_eq!(number(72.4), "72.4");
    }
}
