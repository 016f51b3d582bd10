//! Small, dependency-free SVG charts: line charts with axes and ticks, and activity stripes.
//!
//! Written by hand because the pictures are simple and a plotting crate would double the build
//! time of the binary.

use std::fmt::Write;

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// A solid line, listed in the legend.
    #[default]
    Line,
    /// A dashed line (a target or reference value); it shares the colour of a solid twin, so
    /// it is not listed in the legend.
    Dashed,
    /// A dot at each point (measured values), listed in the legend.
    Dots,
}

/// One curve.
///
/// ```
/// use engine::plot::{Series, Style};
/// let s = Series::line("x1", "#1f77b4", vec![(0.0, 1.0), (1.0, 0.5)]);
/// assert_eq!(s.style, Style::Line);
/// assert_eq!(Series::dashed("α1", "#1f77b4", vec![]).style, Style::Dashed);
/// ```
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// CSS colour.
    pub color: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Line, dashed line or dots.
    pub style: Style,
}

impl Series {
    /// A solid line.
    pub fn line(
        label: impl Into<String>,
        color: impl Into<String>,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            label: label.into(),
            color: color.into(),
            points,
            style: Style::Line,
        }
    }

    /// A dashed line (not in the legend).
    pub fn dashed(
        label: impl Into<String>,
        color: impl Into<String>,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            style: Style::Dashed,
            ..Self::line(label, color, points)
        }
    }

    /// Dots at the points.
    pub fn dots(
        label: impl Into<String>,
        color: impl Into<String>,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            style: Style::Dots,
            ..Self::line(label, color, points)
        }
    }
}

/// A coloured interval on a stripe under a chart (e.g. which neuron is on).
#[derive(Debug, Clone)]
pub struct Interval {
    /// Start (x units).
    pub start: f64,
    /// End (x units).
    pub end: f64,
    /// CSS colour.
    pub color: String,
    /// Text written inside the interval when it is wide enough (e.g. "T3").
    pub label: Option<String>,
}

/// A chart panel.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// X-axis label.
    pub x_label: String,
    /// Y-axis label.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Optional stripe of intervals under the plot.
    pub stripe: Vec<Interval>,
    /// Fixed y range; `None` fits the data. Data outside a fixed range is not hidden: the
    /// chart marks each excursion with an arrow at the edge and its extreme value.
    pub y_range: Option<(f64, f64)>,
    /// A range the fitted y axis always includes (e.g. activity's [0, 1.05]); the data may
    /// extend it. Ignored when `y_range` is set.
    pub y_include: Option<(f64, f64)>,
    /// Log-scale y axis (values must be > 0).
    pub log_y: bool,
    /// Vertical marks across the plot at x values (e.g. multiples of a period), each labelled
    /// at its top.
    pub x_marks: Vec<Mark>,
    /// Text placed at data points (e.g. naming the neuron of each dot).
    pub notes: Vec<Note>,
}

/// A vertical mark across a chart's plot at `x`, labelled (e.g. "2T").
///
/// ```
/// let m = engine::plot::Mark { x: 121.4, label: "2T".into() };
/// assert_eq!(m.label, "2T");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Where, in x units.
    pub x: f64,
    /// Its label, written at the top of the plot.
    pub label: String,
}

/// Text at a data point `(x, y)`, written just above and right of it.
///
/// ```
/// let note = engine::plot::Note { x: 0.2, y: 11.0, text: "3".into() };
/// assert_eq!(note.text, "3");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Note {
    /// x of the point.
    pub x: f64,
    /// y of the point.
    pub y: f64,
    /// The text.
    pub text: String,
}

/// Marks at every multiple of `period` in `[0, end]`, labelled "T", "2T", … — at most about
/// `max` of them (every k-th multiple past that, so labels never crowd).
///
/// ```
/// let marks = engine::plot::period_marks(60.0, 200.0, 12);
/// let labels: Vec<&str> = marks.iter().map(|m| m.label.as_str()).collect();
/// assert_eq!(labels, ["T", "2T", "3T"]);
/// ```
pub fn period_marks(period: f64, end: f64, max: usize) -> Vec<Mark> {
    if !(period > 0.0) || !end.is_finite() {
        return Vec::new();
    }
    let count = (end / period).floor() as usize;
    let every = count.div_ceil(max.max(1)).max(1);
    (1..=count)
        .filter(|k| k % every == 0)
        .map(|k| Mark {
            x: k as f64 * period,
            label: if k == 1 { "T".into() } else { format!("{k}T") },
        })
        .collect()
}

/// A distinct colour for item `k` of `n` (a fixed palette for up to 10, then evenly spaced hues).
pub fn color(k: usize, n: usize) -> String {
    const PALETTE: [&str; 10] = [
        "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#17becf", "#8c564b", "#e377c2",
        "#7f7f7f", "#bcbd22",
    ];
    if n <= PALETTE.len() {
        PALETTE[k % PALETTE.len()].to_string()
    } else {
        format!("hsl({:.0}, 70%, 45%)", 360.0 * k as f64 / n as f64)
    }
}

fn nice_step(range: f64, target: usize) -> f64 {
    let raw = range / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let nice = if norm < 1.5 {
        1.0
    } else if norm < 3.0 {
        2.0
    } else if norm < 7.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Tick positions at a round step (1, 2 or 5 × 10^k) covering `[lo, hi]`, about `target` of
/// them.
///
/// ```
/// assert_eq!(engine::plot::ticks(0.0, 1.0, 5), vec![0.0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0]);
/// ```
pub fn ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(hi > lo) || !lo.is_finite() || !hi.is_finite() {
        return Vec::new();
    }
    let step = nice_step(hi - lo, target);
    let mut v = (lo / step).ceil() * step;
    let mut out = Vec::new();
    while v <= hi + 1e-9 * step {
        out.push(v);
        v += step;
    }
    out
}

/// A tick value as text: "0", "0.25", "1e-5".
///
/// ```
/// assert_eq!(engine::plot::tick_label(0.5000), "0.5");
/// ```
pub fn tick_label(v: f64) -> String {
    fmt_tick(v)
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Keep at most about `max` points: the points split into `max / 2` runs in order, and each
/// run's smallest and largest y kept (in their order), so that every spike and dip a pixel
/// column holds is still drawn, whatever the thinning.
///
/// ```
/// let mut points: Vec<(f64, f64)> = (0..10_000).map(|k| (k as f64, 0.0)).collect();
/// points[4321].1 = 5.9; // one short spike
/// let kept = engine::plot::thin(&points, 100);
/// assert!(kept.len() <= 102);
/// assert!(kept.contains(&(4321.0, 5.9)));
/// ```
pub fn thin(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max.max(4) {
        return points.to_vec();
    }
    let runs = (max / 2).max(2);
    let size = points.len().div_ceil(runs);
    let mut out = Vec::with_capacity(2 * runs + 1);
    for run in points.chunks(size) {
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in run.iter().enumerate() {
            if p.1 < run[lo].1 {
                lo = k;
            }
            if p.1 > run[hi].1 {
                hi = k;
            }
        }
        out.push(run[lo.min(hi)]);
        if lo != hi {
            out.push(run[lo.max(hi)]);
        }
    }
    // The ends stay where they are, so a thinned curve spans the same x range.
    if out.first() != points.first() {
        out.insert(0, points[0]);
    }
    if out.last() != points.last() {
        out.extend(points.last());
    }
    out
}

/// Width of `text` at `font_size` px, estimated for a sans-serif face (0.6 em a character,
/// which over-estimates the average so that a box drawn from it holds the rendered text).
///
/// ```
/// assert_eq!(engine::plot::text_width("abcde", 10.0), 30.0);
/// ```
pub fn text_width(text: &str, font_size: f64) -> f64 {
    text.chars().count() as f64 * 0.6 * font_size
}

/// Cut `text` to at most `width` px at `font_size`, ending in "…" when cut.
fn fit_text(text: &str, font_size: f64, width: f64) -> String {
    if text_width(text, font_size) <= width {
        return text.to_string();
    }
    let keep = ((width / (0.6 * font_size)) as usize).saturating_sub(1);
    text.chars().take(keep).chain(['…']).collect()
}

/// Legend rows, each 16 px high: every entry when they fit in `rows`, else the first
/// `rows − 2`, a "⋮ k more" line and the last (colours run in order, so the ends name the scale).
fn legend_rows(entries: &[&Series], rows: usize) -> Vec<Option<usize>> {
    if entries.len() <= rows {
        return (0..entries.len()).map(Some).collect();
    }
    let head = rows.saturating_sub(2);
    let mut out: Vec<Option<usize>> = (0..head).map(Some).collect();
    out.push(None);
    out.push(Some(entries.len() - 1));
    out
}

impl Chart {
    /// Render the chart into an SVG group at `(x0, y0)` of size `w × h`.
    ///
    /// The plot area is a `rect` of class `plot-area`; each legend entry is a `g` of class
    /// `legend-entry` right of it (what [`crate::layout::check`] measures).
    pub fn render_into(&self, svg: &mut String, x0: f64, y0: f64, w: f64, h: f64) {
        let (ml, mr, mt) = (64.0, 130.0, 28.0);
        let labelled = self.stripe.iter().any(|iv| iv.label.is_some());
        let stripe_h = match (self.stripe.is_empty(), labelled) {
            (true, _) => 0.0,
            (false, false) => 18.0,
            (false, true) => 24.0,
        };
        let mb = 44.0 + stripe_h;
        let (pw, ph) = (w - ml - mr, h - mt - mb);
        let all = || self.series.iter().flat_map(|s| s.points.iter());
        let tr = |v: f64| if self.log_y { v.max(1e-300).log10() } else { v };
        let mut xmin = all().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let mut xmax = all().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        for iv in &self.stripe {
            xmin = xmin.min(iv.start);
            xmax = xmax.max(iv.end);
        }
        let data_y = {
            let ys = all().map(|p| tr(p.1)).filter(|v| v.is_finite());
            ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
        };
        // A fitted axis leaves 4 % of room where the data sets its end, so curves do not run
        // along the frame; an included bound is kept as it is.
        let pad = if self.log_y {
            0.0
        } else {
            0.04 * (data_y.1 - data_y.0)
        };
        let (mut ymin, mut ymax) = match (self.y_range, self.y_include) {
            (Some((a, b)), _) => (tr(a), tr(b)),
            (None, Some((a, b))) => (
                if data_y.0 < tr(a) {
                    data_y.0 - pad
                } else {
                    tr(a)
                },
                if data_y.1 > tr(b) {
                    data_y.1 + pad
                } else {
                    tr(b)
                },
            ),
            (None, None) => (data_y.0 - pad, data_y.1 + pad),
        };
        if !xmin.is_finite() || !xmax.is_finite() || xmax <= xmin {
            (xmin, xmax) = (0.0, 1.0);
        }
        if !ymin.is_finite() || !ymax.is_finite() {
            (ymin, ymax) = (0.0, 1.0);
        }
        if ymax <= ymin {
            ymax = ymin + 1.0;
        }
        let sx = |x: f64| x0 + ml + (x - xmin) / (xmax - xmin) * pw;
        let sy = |y: f64| y0 + mt + ph - (tr(y) - ymin) / (ymax - ymin) * ph;
        let _ = write!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="14" font-weight="bold">{}</text>"#,
            x0 + ml,
            y0 + 18.0,
            escape(&fit_text(&self.title, 14.0, w - ml - 8.0))
        );
        let _ = write!(
            svg,
            r##"<rect class="plot-area" x="{:.1}" y="{:.1}" width="{pw:.1}" height="{ph:.1}" fill="none" stroke="#444"/>"##,
            x0 + ml,
            y0 + mt
        );
        // Ticks.
        let xs = nice_step(xmax - xmin, 8);
        let mut v = (xmin / xs).ceil() * xs;
        while v <= xmax + 1e-9 * xs {
            let px = sx(v);
            let _ = write!(
                svg,
                r##"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="#ddd"/><text x="{px:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"##,
                y0 + mt,
                y0 + mt + ph,
                y0 + mt + ph + stripe_h + 14.0,
                fmt_tick(v)
            );
            v += xs;
        }
        let ys = if self.log_y {
            1.0f64.max(nice_step(ymax - ymin, 6).round())
        } else {
            nice_step(ymax - ymin, 6)
        };
        let mut v = (ymin / ys).ceil() * ys;
        while v <= ymax + 1e-9 * ys {
            let py = y0 + mt + ph - (v - ymin) / (ymax - ymin) * ph;
            let label = if self.log_y {
                format!("1e{v:.0}")
            } else {
                fmt_tick(v)
            };
            let _ = write!(
                svg,
                r##"<line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{label}</text>"##,
                x0 + ml,
                x0 + ml + pw,
                x0 + ml - 6.0,
                py + 4.0
            );
            v += ys;
        }
        let _ = write!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"#,
            x0 + ml + pw / 2.0,
            y0 + h - 8.0,
            escape(&self.x_label)
        );
        let _ = write!(
            svg,
            r#"<text transform="translate({:.1},{:.1}) rotate(-90)" font-size="12" text-anchor="middle">{}</text>"#,
            x0 + 16.0,
            y0 + mt + ph / 2.0,
            escape(&fit_text(&self.y_label, 12.0, ph))
        );
        // Curves, clipped to the plot area.
        let clip = format!("clip{}", (x0 * 7.0 + y0 * 13.0) as i64);
        let _ = write!(
            svg,
            r#"<clipPath id="{clip}"><rect x="{:.1}" y="{:.1}" width="{pw:.1}" height="{ph:.1}"/></clipPath><g clip-path="url(#{clip})">"#,
            x0 + ml,
            y0 + mt
        );
        for s in &self.series {
            let pts = thin(&s.points, 3000);
            if pts.is_empty() {
                continue;
            }
            if s.style == Style::Dots {
                for &(x, y) in &pts {
                    let _ = write!(
                        svg,
                        r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{}"/>"#,
                        sx(x),
                        sy(y),
                        s.color
                    );
                }
                continue;
            }
            let mut d = String::with_capacity(pts.len() * 14);
            for (k, &(x, y)) in pts.iter().enumerate() {
                let _ = write!(
                    d,
                    "{}{:.1},{:.1}",
                    if k == 0 { "M" } else { "L" },
                    sx(x),
                    sy(y)
                );
            }
            let dash = if s.style == Style::Dashed {
                r#" stroke-dasharray="6,4""#
            } else {
                ""
            };
            let _ = write!(
                svg,
                r#"<path d="{d}" fill="none" stroke="{}" stroke-width="1.5"{dash}/>"#,
                s.color
            );
        }
        for m in &self.x_marks {
            if m.x < xmin || m.x > xmax {
                continue;
            }
            let px = sx(m.x);
            let _ = write!(
                svg,
                r##"<line class="x-mark" x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="#888" stroke-dasharray="2,3"/><text x="{:.1}" y="{:.1}" font-size="11" fill="#555">{}</text>"##,
                y0 + mt,
                y0 + mt + ph,
                px + 3.0,
                y0 + mt + 12.0,
                escape(&m.label)
            );
        }
        for note in &self.notes {
            let _ = write!(
                svg,
                r##"<text class="note" x="{:.1}" y="{:.1}" font-size="11" fill="#222" stroke="white" stroke-width="3" paint-order="stroke">{}</text>"##,
                sx(note.x) + 5.0,
                sy(note.y) - 5.0,
                escape(&note.text)
            );
        }
        svg.push_str("</g>");
        if self.y_range.is_some() {
            self.mark_excursions(svg, (ymin, ymax), (x0 + ml, y0 + mt, pw, ph), &sx);
        }
        for iv in &self.stripe {
            let (left, width) = (sx(iv.start), (sx(iv.end) - sx(iv.start)).max(0.3));
            let top = y0 + mt + ph + 3.0;
            let _ = write!(
                svg,
                r#"<rect x="{left:.2}" y="{top:.1}" width="{width:.2}" height="{:.1}" fill="{}"/>"#,
                stripe_h - 6.0,
                iv.color
            );
            if let Some(label) = iv.label.as_deref()
                && text_width(label, 11.0) + 4.0 <= width
            {
                let _ = write!(
                    svg,
                    r#"<text x="{:.1}" y="{:.1}" font-size="11" fill="white" text-anchor="middle">{}</text>"#,
                    left + width / 2.0,
                    top + (stripe_h - 6.0) / 2.0 + 4.0,
                    escape(label)
                );
            }
        }
        // Legend: solid lines and dots (dashed ones share the colour of their solid twin).
        let entries: Vec<&Series> = self
            .series
            .iter()
            .filter(|s| s.style != Style::Dashed)
            .collect();
        let rows = (((ph - 4.0) / 16.0).floor() as usize).max(1);
        let lx = x0 + ml + pw + 12.0;
        let label_w = mr - 12.0 - 24.0 - 4.0;
        for (row, entry) in legend_rows(&entries, rows).into_iter().enumerate() {
            let ly = y0 + mt + 10.0 + row as f64 * 16.0;
            let Some(k) = entry else {
                let more = entries.len() + 1 - rows;
                let _ = write!(
                    svg,
                    r#"<g class="legend-entry"><text x="{:.1}" y="{:.1}" font-size="11">⋮ {more} more</text></g>"#,
                    lx + 24.0,
                    ly + 4.0
                );
                continue;
            };
            let s = entries[k];
            let swatch = if s.style == Style::Dots {
                format!(
                    r#"<circle cx="{:.1}" cy="{ly:.1}" r="3.5" fill="{}"/>"#,
                    lx + 9.0,
                    s.color
                )
            } else {
                format!(
                    r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{}" stroke-width="3"/>"#,
                    lx + 18.0,
                    s.color
                )
            };
            let _ = write!(
                svg,
                r#"<g class="legend-entry">{swatch}<text x="{:.1}" y="{:.1}" font-size="11">{}</text></g>"#,
                lx + 24.0,
                ly + 4.0,
                escape(&fit_text(&s.label, 11.0, label_w))
            );
        }
    }

    /// For a fixed y range: where a curve leaves it, an arrow at the edge and the extreme value
    /// beside it, so that clipping never hides how far a value went.
    fn mark_excursions(
        &self,
        svg: &mut String,
        (ymin, ymax): (f64, f64),
        (left, top, pw, ph): (f64, f64, f64, f64),
        sx: &dyn Fn(f64) -> f64,
    ) {
        let tr = |v: f64| if self.log_y { v.max(1e-300).log10() } else { v };
        let untr = |v: f64| if self.log_y { 10f64.powf(v) } else { v };
        for (above, edge) in [(true, ymax), (false, ymin)] {
            let beyond = |p: &&(f64, f64)| {
                let v = tr(p.1);
                v.is_finite() && if above { v > edge } else { v < edge }
            };
            let extreme = self
                .series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(beyond)
                .max_by(|a, b| {
                    let (a, b) = (tr(a.1), tr(b.1));
                    if above {
                        a.total_cmp(&b)
                    } else {
                        b.total_cmp(&a)
                    }
                });
            let Some(&(x, y)) = extreme else { continue };
            let px = sx(x).clamp(left + 40.0, left + pw - 40.0);
            let (tip, base, text_y) = if above {
                (top + 2.0, top + 10.0, top + 22.0)
            } else {
                (top + ph - 2.0, top + ph - 10.0, top + ph - 14.0)
            };
            let _ = write!(
                svg,
                r##"<path d="M{:.1},{base:.1}L{px:.1},{tip:.1}L{:.1},{base:.1}z" fill="#d62728"/><text x="{px:.1}" y="{text_y:.1}" font-size="10" fill="#d62728" text-anchor="middle">{} {}</text>"##,
                px - 5.0,
                px + 5.0,
                if above { "max" } else { "min" },
                fmt_tick(untr(tr(y)))
            );
        }
    }
}

/// Stack charts vertically into one SVG document.
pub fn figure(charts: &[Chart], width: f64, panel_height: f64) -> String {
    let height = panel_height * charts.len() as f64;
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>"#
    );
    for (k, c) in charts.iter().enumerate() {
        c.render_into(&mut svg, 0.0, k as f64 * panel_height, width, panel_height);
    }
    svg.push_str("</svg>\n");
    svg
}

/// Escape text for SVG.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_a_well_formed_document() {
        let chart = Chart {
            title: "a < b".into(),
            series: vec![Series::line(
                "x1",
                color(0, 3),
                (0..10).map(|k| (k as f64, (k * k) as f64)).collect(),
            )],
            stripe: vec![Interval {
                start: 0.0,
                end: 4.0,
                color: color(1, 3),
                label: Some("T2".into()),
            }],
            ..Default::default()
        };
        let svg = figure(&[chart], 800.0, 300.0);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("a &lt; b"));
        assert_eq!(svg.matches("<path").count(), 1);
    }
}
