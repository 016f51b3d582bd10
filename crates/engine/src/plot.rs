//! Small, dependency-free SVG charts: line charts with axes and ticks, and activity stripes.
//!
//! Written by hand because the pictures are simple and a plotting crate would double the build
//! time of the binary.

use std::fmt::Write;

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// CSS colour.
    pub color: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Dashed line (e.g. a target value).
    pub dashed: bool,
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
    /// Fixed y range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// Log-scale y axis (values must be > 0).
    pub log_y: bool,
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

/// Keep at most `max` points, evenly strided (the curves plotted are smooth at this density).
fn decimate(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max {
        return points.to_vec();
    }
    let stride = points.len().div_ceil(max);
    let mut out: Vec<(f64, f64)> = points.iter().step_by(stride).copied().collect();
    if let Some(&last) = points.last() {
        out.push(last);
    }
    out
}

impl Chart {
    /// Render the chart into an SVG group at `(x0, y0)` of size `w × h`.
    pub fn render_into(&self, svg: &mut String, x0: f64, y0: f64, w: f64, h: f64) {
        let (ml, mr, mt) = (64.0, 130.0, 28.0);
        let stripe_h = if self.stripe.is_empty() { 0.0 } else { 18.0 };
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
        let (mut ymin, mut ymax) = self
            .y_range
            .map(|(a, b)| (tr(a), tr(b)))
            .unwrap_or_else(|| {
                let ys = all().map(|p| tr(p.1)).filter(|v| v.is_finite());
                let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
                (lo, hi)
            });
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
            escape(&self.title)
        );
        let _ = write!(
            svg,
            r##"<rect x="{:.1}" y="{:.1}" width="{pw:.1}" height="{ph:.1}" fill="none" stroke="#444"/>"##,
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
            escape(&self.y_label)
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
            let pts = decimate(&s.points, 3000);
            if pts.is_empty() {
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
            let dash = if s.dashed {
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
        svg.push_str("</g>");
        for iv in &self.stripe {
            let _ = write!(
                svg,
                r#"<rect x="{:.2}" y="{:.1}" width="{:.2}" height="{:.1}" fill="{}"/>"#,
                sx(iv.start),
                y0 + mt + ph + 3.0,
                (sx(iv.end) - sx(iv.start)).max(0.3),
                stripe_h - 6.0,
                iv.color
            );
        }
        // Legend (solid series only; dashed ones share the colour of their solid twin).
        let mut row = 0.0;
        for s in self.series.iter().filter(|s| !s.dashed).take(24) {
            let ly = y0 + mt + 10.0 + row * 16.0;
            let lx = x0 + ml + pw + 12.0;
            let _ = write!(
                svg,
                r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{}" stroke-width="3"/><text x="{:.1}" y="{:.1}" font-size="11">{}</text>"#,
                lx + 18.0,
                s.color,
                lx + 24.0,
                ly + 4.0,
                escape(&s.label)
            );
            row += 1.0;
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
            series: vec![Series {
                label: "x1".into(),
                color: color(0, 3),
                points: (0..10).map(|k| (k as f64, (k * k) as f64)).collect(),
                dashed: false,
            }],
            stripe: vec![Interval {
                start: 0.0,
                end: 4.0,
                color: color(1, 3),
            }],
            ..Default::default()
        };
        let svg = figure(&[chart], 800.0, 300.0);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert!(svg.contains("a &lt; b"));
        assert_eq!(svg.matches("<path").count(), 1);
    }
}
