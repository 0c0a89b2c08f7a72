//! A small SVG plot writer: a plot area mapped from data coordinates, axes
//! with ticks, polylines (broken at undefined points), horizontal bands,
//! vertical shaded spans, polygons and a legend.
//!
//! Hand-written rather than a crate: the report needs a few hundred lines of
//! markup with byte-for-byte deterministic number formatting (one decimal
//! place in pixels), and the `svg` crate would only replace the string
//! building, not the scales, ticks and gaps, which are the actual work.

use std::fmt::Write as _;

/// Escapes `text` for HTML and SVG text and attribute values (`&`, `<`,
/// `>`, `"`, `'`).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// About `count` round tick values (steps of 1, 2 or 5 x 10^k) covering
/// `[lo, hi]`; empty for an empty or non-finite range.
pub fn nice_ticks(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo || count == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / count as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * magnitude)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// A tick label: as few decimals as the step needs, and no `-0`.
fn tick_label(value: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let text = format!("{value:.decimals$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// Pixel margins around the plot area (left, right, top, bottom).
const MARGIN: (f64, f64, f64, f64) = (64.0, 12.0, 44.0, 38.0);

/// One SVG plot. Data coordinates map linearly onto the plot area, y up.
#[derive(Debug)]
pub struct Plot {
    width: f64,
    height: f64,
    x_range: (f64, f64),
    y_range: (f64, f64),
    title: String,
    body: String,
    legend: Vec<(String, String)>,
}

impl Plot {
    /// A `width` x `height` pixel plot showing `x_range` x `y_range` (data
    /// units). Empty or non-finite ranges are widened to `[v - 1, v + 1]`
    /// (or `[0, 1]`) so that nothing divides by zero.
    pub fn new(
        title: &str,
        width: f64,
        height: f64,
        x_range: (f64, f64),
        y_range: (f64, f64),
    ) -> Self {
        Self {
            width,
            height,
            x_range: usable(x_range),
            y_range: usable(y_range),
            title: title.to_string(),
            body: String::new(),
            legend: Vec::new(),
        }
    }

    /// Like [`Plot::new`], but the ranges are widened (about their centres)
    /// so that one data unit is as long in x as in y (a map).
    pub fn equal_aspect(
        title: &str,
        width: f64,
        height: f64,
        x_range: (f64, f64),
        y_range: (f64, f64),
    ) -> Self {
        let mut plot = Self::new(title, width, height, x_range, y_range);
        let (w, h) = plot.area_size();
        let (dx, dy) = (
            plot.x_range.1 - plot.x_range.0,
            plot.y_range.1 - plot.y_range.0,
        );
        let units_per_px = (dx / w).max(dy / h);
        let widen = |(lo, hi): (f64, f64), px: f64| {
            let centre = 0.5 * (lo + hi);
            let half = 0.5 * units_per_px * px;
            (centre - half, centre + half)
        };
        plot.x_range = widen(plot.x_range, w);
        plot.y_range = widen(plot.y_range, h);
        plot
    }

    /// Width and height of the plot area (pixels).
    fn area_size(&self) -> (f64, f64) {
        (
            self.width - MARGIN.0 - MARGIN.1,
            self.height - MARGIN.2 - MARGIN.3,
        )
    }

    /// The pixel x of data x.
    pub fn x_px(&self, x: f64) -> f64 {
        let (w, _) = self.area_size();
        MARGIN.0 + (x - self.x_range.0) / (self.x_range.1 - self.x_range.0) * w
    }

    /// The pixel y of data y (larger y is higher on the page).
    pub fn y_px(&self, y: f64) -> f64 {
        let (_, h) = self.area_size();
        MARGIN.2 + (self.y_range.1 - y) / (self.y_range.1 - self.y_range.0) * h
    }

    /// Data y clamped to the shown range (bands that extend past it).
    fn clamp_y(&self, y: f64) -> f64 {
        y.clamp(self.y_range.0, self.y_range.1)
    }

    /// Data x clamped to the shown range.
    fn clamp_x(&self, x: f64) -> f64 {
        x.clamp(self.x_range.0, self.x_range.1)
    }

    /// Grid lines, ticks with labels and the axis labels.
    pub fn axes(&mut self, x_label: &str, y_label: &str) {
        self.axes_with(x_label, y_label, None);
    }

    /// [`Plot::axes`] with given y ticks `(data y, label)` instead of round
    /// numbers (lanes of a stacked plot).
    pub fn axes_with(&mut self, x_label: &str, y_label: &str, y_ticks: Option<&[(f64, String)]>) {
        let (w, h) = self.area_size();
        let mut out = String::new();
        let xs = nice_ticks(self.x_range.0, self.x_range.1, 8);
        let x_step = step_of(&xs);
        for &x in &xs {
            let px = self.x_px(x);
            let _ = write!(
                out,
                r##"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="#e4e4e4"/><text x="{px:.1}" y="{:.1}" text-anchor="middle" class="tick">{}</text>"##,
                MARGIN.2,
                MARGIN.2 + h,
                MARGIN.2 + h + 14.0,
                tick_label(x, x_step)
            );
        }
        let ys: Vec<(f64, String)> = match y_ticks {
            Some(ticks) => ticks.to_vec(),
            None => {
                let ys = nice_ticks(self.y_range.0, self.y_range.1, 5);
                let y_step = step_of(&ys);
                ys.iter().map(|&y| (y, tick_label(y, y_step))).collect()
            }
        };
        // Given ticks label lanes: no grid line through them.
        let grid = if y_ticks.is_some() { "none" } else { "#e4e4e4" };
        for (y, label) in &ys {
            let py = self.y_px(*y);
            let _ = write!(
                out,
                r##"<line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="{grid}"/><text x="{:.1}" y="{:.1}" text-anchor="end" class="tick">{}</text>"##,
                MARGIN.0,
                MARGIN.0 + w,
                MARGIN.0 - 5.0,
                py + 4.0,
                escape(label)
            );
        }
        let _ = write!(
            out,
            r##"<rect x="{:.1}" y="{:.1}" width="{w:.1}" height="{h:.1}" fill="none" stroke="#888"/><text x="{:.1}" y="{:.1}" text-anchor="middle" class="axis">{}</text><text transform="translate(14 {:.1}) rotate(-90)" text-anchor="middle" class="axis">{}</text>"##,
            MARGIN.0,
            MARGIN.2,
            MARGIN.0 + 0.5 * w,
            self.height - 6.0,
            escape(x_label),
            MARGIN.2 + 0.5 * h,
            escape(y_label)
        );
        // Grid first: everything drawn later lies on top of it.
        self.body.insert_str(0, &out);
    }

    /// A polyline through `points` (data coordinates); a non-finite y
    /// breaks the line.
    pub fn polyline(&mut self, points: &[(f64, f64)], stroke: &str, width: f64) {
        for run in points
            .split(|(x, y)| !(x.is_finite() && y.is_finite()))
            .filter(|r| !r.is_empty())
        {
            if run.len() == 1 {
                let (x, y) = run[0];
                let _ = write!(
                    self.body,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="{stroke}"/>"#,
                    self.x_px(x),
                    self.y_px(y),
                    width
                );
                continue;
            }
            let _ = write!(
                self.body,
                r#"<polyline fill="none" stroke="{stroke}" stroke-width="{width:.1}" stroke-linejoin="round" points=""#
            );
            for (i, &(x, y)) in run.iter().enumerate() {
                let sep = if i == 0 { "" } else { " " };
                let _ = write!(self.body, "{sep}{:.1},{:.1}", self.x_px(x), self.y_px(y));
            }
            self.body.push_str(r#""/>"#);
        }
    }

    /// A band across the whole width between data y `y0` and `y1`.
    pub fn hband(&mut self, y0: f64, y1: f64, fill: &str) {
        let (w, _) = self.area_size();
        let (top, bottom) = (
            self.y_px(self.clamp_y(y0.max(y1))),
            self.y_px(self.clamp_y(y0.min(y1))),
        );
        let _ = write!(
            self.body,
            r#"<rect x="{:.1}" y="{top:.1}" width="{w:.1}" height="{:.1}" fill="{fill}"/>"#,
            MARGIN.0,
            bottom - top
        );
    }

    /// A horizontal line at data y (skipped when outside the shown range).
    pub fn hline(&mut self, y: f64, stroke: &str, dash: bool) {
        if !(self.y_range.0..=self.y_range.1).contains(&y) {
            return;
        }
        let (w, _) = self.area_size();
        let py = self.y_px(y);
        let dash = if dash {
            r#" stroke-dasharray="4 3""#
        } else {
            ""
        };
        let _ = write!(
            self.body,
            r#"<line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="{stroke}"{dash}/>"#,
            MARGIN.0,
            MARGIN.0 + w
        );
    }

    /// A shaded span over the full height between data x `x0` and `x1`,
    /// within the rows `[y0, y1]` of the data range when given.
    pub fn vspan(&mut self, x0: f64, x1: f64, rows: Option<(f64, f64)>, fill: &str) {
        let (left, right) = (self.x_px(self.clamp_x(x0)), self.x_px(self.clamp_x(x1)));
        let (top, bottom) = match rows {
            Some((y0, y1)) => (
                self.y_px(self.clamp_y(y0.max(y1))),
                self.y_px(self.clamp_y(y0.min(y1))),
            ),
            None => (self.y_px(self.y_range.1), self.y_px(self.y_range.0)),
        };
        let _ = write!(
            self.body,
            r#"<rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="{fill}"/>"#,
            (right - left).max(0.5),
            bottom - top
        );
    }

    /// A closed polygon through `points` (data coordinates).
    pub fn polygon(&mut self, points: &[(f64, f64)], fill: &str, stroke: &str) {
        if points.is_empty() {
            return;
        }
        let _ = write!(
            self.body,
            r#"<polygon fill="{fill}" stroke="{stroke}" stroke-width="0.8" points=""#
        );
        for (i, &(x, y)) in points.iter().enumerate() {
            let sep = if i == 0 { "" } else { " " };
            let _ = write!(self.body, "{sep}{:.1},{:.1}", self.x_px(x), self.y_px(y));
        }
        self.body.push_str(r#""/>"#);
    }

    /// A text label at data coordinates.
    pub fn label(&mut self, x: f64, y: f64, text: &str) {
        let _ = write!(
            self.body,
            r#"<text x="{:.1}" y="{:.1}" class="tick">{}</text>"#,
            self.x_px(x) + 3.0,
            self.y_px(y) - 3.0,
            escape(text)
        );
    }

    /// Adds a legend entry: a swatch of `colour` and `text`.
    pub fn legend(&mut self, colour: &str, text: &str) {
        self.legend.push((colour.to_string(), text.to_string()));
    }

    /// The finished `<svg>` element: its title, shown and as `<title>` (for
    /// screen readers and tooltips) with `description` (e.g. the file)
    /// appended there only; the legend on the line below; then the plot.
    pub fn finish(self, description: &str) -> String {
        let shown = escape(&self.title);
        let full = if description.is_empty() {
            shown.clone()
        } else {
            escape(&format!("{}, {description}", self.title))
        };
        let mut out = format!(
            r#"<svg role="img" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}"><title>{full}</title><text x="{:.1}" y="15" class="ptitle">{shown}</text>"#,
            MARGIN.0,
            w = self.width,
            h = self.height
        );
        // Legend entries left to right, about 6.5 px a letter.
        let mut x = MARGIN.0;
        for (colour, text) in &self.legend {
            let _ = write!(
                out,
                r##"<rect x="{x:.1}" y="23" width="12" height="10" fill="{colour}" stroke="#999" stroke-width="0.5"/><text x="{:.1}" y="32" class="tick">{}</text>"##,
                x + 16.0,
                escape(text)
            );
            x += 6.5 * text.chars().count() as f64 + 30.0;
        }
        out.push_str(&self.body);
        out.push_str("</svg>");
        out
    }
}

/// The step between the first two ticks (1 if fewer).
fn step_of(ticks: &[f64]) -> f64 {
    match ticks {
        [a, b, ..] => b - a,
        _ => 1.0,
    }
}

/// A range safe to divide by: finite, and widened when empty.
fn usable((lo, hi): (f64, f64)) -> (f64, f64) {
    match (lo.is_finite(), hi.is_finite()) {
        (true, true) if hi > lo => (lo, hi),
        (true, true) => (lo - 1.0, lo + 1.0),
        _ => (0.0, 1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_corners_map_to_the_plot_area_corners() {
        let plot = Plot::new("t", 200.0, 100.0, (0.0, 10.0), (-1.0, 1.0));
        assert_eq!(plot.x_px(0.0), MARGIN.0);
        assert_eq!(plot.x_px(10.0), 200.0 - MARGIN.1);
        // y up: the top of the range is the top of the area.
        assert_eq!(plot.y_px(1.0), MARGIN.2);
        assert_eq!(plot.y_px(-1.0), 100.0 - MARGIN.3);
        assert_eq!(
            plot.x_px(5.0),
            MARGIN.0 + 0.5 * (200.0 - MARGIN.0 - MARGIN.1)
        );
    }

    #[test]
    fn equal_aspect_gives_one_scale_on_both_axes() {
        let plot = Plot::equal_aspect("map", 400.0, 300.0, (0.0, 1.0), (0.0, 4.0));
        let x_scale = plot.x_px(1.0) - plot.x_px(0.0);
        let y_scale = plot.y_px(0.0) - plot.y_px(1.0);
        assert!((x_scale - y_scale).abs() < 1e-9, "{x_scale} vs {y_scale}");
        // The taller range fills the height.
        assert!((plot.y_px(0.0) - plot.y_px(4.0) - (300.0 - MARGIN.2 - MARGIN.3)).abs() < 1e-9);
    }

    #[test]
    fn degenerate_ranges_do_not_divide_by_zero() {
        let plot = Plot::new("t", 200.0, 100.0, (3.0, 3.0), (f64::NAN, 1.0));
        assert!(plot.x_px(3.0).is_finite());
        assert!(plot.y_px(0.5).is_finite());
    }

    #[test]
    fn markup_characters_in_names_are_escaped() {
        assert_eq!(
            escape(r#"a<b & "c" 'd'>.npz"#),
            "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;.npz"
        );
        let svg = Plot::new("<run & \"walk\">", 100.0, 100.0, (0.0, 1.0), (0.0, 1.0)).finish("");
        assert!(svg.contains("<title>&lt;run &amp; &quot;walk&quot;&gt;</title>"));
        assert!(!svg.contains("<run"));
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        assert_eq!(nice_ticks(-0.3, 0.3, 3), vec![-0.2, 0.0, 0.2]);
        assert!(nice_ticks(1.0, 1.0, 5).is_empty());
        assert_eq!(tick_label(-0.0, 0.5), "0.0");
        assert_eq!(tick_label(0.25, 0.05), "0.25");
    }

    #[test]
    fn undefined_points_break_the_line() {
        let mut plot = Plot::new("t", 200.0, 100.0, (0.0, 4.0), (0.0, 1.0));
        plot.polyline(
            &[
                (0.0, 0.0),
                (1.0, 1.0),
                (2.0, f64::NAN),
                (3.0, 0.0),
                (4.0, 1.0),
            ],
            "#000",
            1.0,
        );
        let svg = plot.finish("");
        assert_eq!(svg.matches("<polyline").count(), 2);
    }
}
