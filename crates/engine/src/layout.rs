//! A layout check of the SVG pictures this workspace writes: every text inside the picture,
//! no two legend entries on top of each other, no legend entry over a plot, no caption over a
//! node or a plot.
//!
//! It reads the few elements the pictures use (`text`, `rect`, `circle`, `line`, `g`) with
//! their absolute coordinates, so it holds for the hand-written SVG of [`crate::plot`] and of
//! the backends, not for SVG in general (no nested transforms, no CSS). Text boxes are
//! estimated with [`crate::plot::text_width`] (0.6 em a character, ascent 0.8 em, descent
//! 0.25 em), which over-estimates a sans-serif face: a box that fits here fits on screen.
//!
//! Classes it reads: `plot-area` (a `rect` holding data), `legend-entry` (a `g` with one
//! legend entry: its swatch and its text), `caption` (a `text` that must keep off the data),
//! `node` (a `circle` of a graph), `edge` (a `path` or `line` of a graph from one node to
//! another: `M x,y L x,y` or `M x,y Q cx,cy x,y`, which must not pass over a third node).
//!
//! ```
//! let good = r#"<svg width="200" height="100"><text x="10" y="20" font-size="10">fits</text></svg>"#;
//! assert!(engine::layout::check(good).is_empty());
//! let bad = r#"<svg width="200" height="100"><text x="190" y="20" font-size="10">far out</text></svg>"#;
//! assert_eq!(engine::layout::check(bad).len(), 1);
//! ```

use crate::plot::text_width;

/// An axis-aligned box: left, top, right, bottom (px).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Left edge.
    pub left: f64,
    /// Top edge.
    pub top: f64,
    /// Right edge.
    pub right: f64,
    /// Bottom edge.
    pub bottom: f64,
}

impl Bounds {
    /// Whether the two boxes overlap by more than half a pixel each way.
    ///
    /// ```
    /// use engine::layout::Bounds;
    /// let a = Bounds { left: 0.0, top: 0.0, right: 10.0, bottom: 10.0 };
    /// let b = Bounds { left: 9.0, top: 9.0, right: 20.0, bottom: 20.0 };
    /// assert!(a.intersects(&b));
    /// assert!(!a.intersects(&Bounds { left: 10.0, ..b }));
    /// ```
    pub fn intersects(&self, other: &Bounds) -> bool {
        const SLACK: f64 = 0.5;
        self.left < other.right - SLACK
            && other.left < self.right - SLACK
            && self.top < other.bottom - SLACK
            && other.top < self.bottom - SLACK
    }

    fn union(&self, other: &Bounds) -> Bounds {
        Bounds {
            left: self.left.min(other.left),
            top: self.top.min(other.top),
            right: self.right.max(other.right),
            bottom: self.bottom.max(other.bottom),
        }
    }

    fn inside(&self, outer: &Bounds) -> bool {
        const SLACK: f64 = 0.5;
        self.left >= outer.left - SLACK
            && self.top >= outer.top - SLACK
            && self.right <= outer.right + SLACK
            && self.bottom <= outer.bottom + SLACK
    }
}

/// One element the check measured.
#[derive(Debug, Clone)]
struct Item {
    tag: String,
    class: String,
    text: String,
    bounds: Bounds,
    legend: Option<usize>,
    /// For an edge: points along it, from its start to its end.
    trace: Vec<(f64, f64)>,
}

/// Points along an edge's path data (`M a L b` or `M a Q c b`), 40 steps.
fn edge_trace(d: &str) -> Vec<(f64, f64)> {
    let numbers: Vec<f64> = d
        .split(|c: char| c.is_ascii_alphabetic() || c == ',' || c.is_whitespace())
        .filter_map(|v| v.parse().ok())
        .collect();
    let (a, c, b) = match numbers.as_slice() {
        [x0, y0, x1, y1] => ((*x0, *y0), ((x0 + x1) / 2.0, (y0 + y1) / 2.0), (*x1, *y1)),
        [x0, y0, cx, cy, x1, y1] => ((*x0, *y0), (*cx, *cy), (*x1, *y1)),
        _ => return Vec::new(),
    };
    (0..=40)
        .map(|k| {
            let u = k as f64 / 40.0;
            let (p, q, r) = ((1.0 - u) * (1.0 - u), 2.0 * u * (1.0 - u), u * u);
            (p * a.0 + q * c.0 + r * b.0, p * a.1 + q * c.1 + r * b.1)
        })
        .collect()
}

/// Every layout problem of `svg`, each a sentence naming the elements (empty when it is clean).
pub fn check(svg: &str) -> Vec<String> {
    let (canvas, items) = parse(svg);
    let mut problems = Vec::new();
    let Some(canvas) = canvas else {
        return vec!["no <svg> element with a width and a height".into()];
    };
    for it in items.iter().filter(|i| i.tag == "text") {
        if !it.bounds.inside(&canvas) {
            problems.push(format!(
                "text \"{}\" at {} lies outside the picture ({} × {})",
                it.text,
                show(&it.bounds),
                canvas.right,
                canvas.bottom
            ));
        }
    }
    let mut entries: Vec<(usize, Bounds, String)> = Vec::new();
    for it in items.iter() {
        if let Some(k) = it.legend {
            match entries.iter_mut().find(|e| e.0 == k) {
                Some(e) => {
                    e.1 = e.1.union(&it.bounds);
                    e.2.push_str(&it.text);
                }
                None => entries.push((k, it.bounds, it.text.clone())),
            }
        }
    }
    for (a, ea) in entries.iter().enumerate() {
        for eb in &entries[a + 1..] {
            if ea.1.intersects(&eb.1) {
                problems.push(format!(
                    "legend entries \"{}\" {} and \"{}\" {} overlap",
                    ea.2,
                    show(&ea.1),
                    eb.2,
                    show(&eb.1)
                ));
            }
        }
    }
    let plots: Vec<&Item> = items.iter().filter(|i| i.class == "plot-area").collect();
    for e in &entries {
        for p in &plots {
            if e.1.intersects(&p.bounds) {
                problems.push(format!(
                    "legend entry \"{}\" {} lies over the plot {}",
                    e.2,
                    show(&e.1),
                    show(&p.bounds)
                ));
            }
        }
    }
    let keep_off: Vec<&Item> = items
        .iter()
        .filter(|i| i.class == "plot-area" || i.class == "node")
        .collect();
    for c in items.iter().filter(|i| i.class == "caption") {
        if let Some(k) = keep_off.iter().find(|k| c.bounds.intersects(&k.bounds)) {
            problems.push(format!(
                "caption \"{}\" {} lies over a {} {}",
                c.text,
                show(&c.bounds),
                k.class,
                show(&k.bounds)
            ));
        }
    }
    // An edge over a node other than its own two: a node is the edge's own when the edge
    // starts or ends within a node radius and a few px of its rim.
    let nodes: Vec<&Item> = items.iter().filter(|i| i.class == "node").collect();
    for e in items
        .iter()
        .filter(|i| i.class == "edge" && !i.trace.is_empty())
    {
        let (start, end) = (e.trace[0], e.trace[e.trace.len() - 1]);
        for node in &nodes {
            let b = node.bounds;
            let (cx, cy, r) = (
                (b.left + b.right) / 2.0,
                (b.top + b.bottom) / 2.0,
                (b.right - b.left) / 2.0,
            );
            let near = |p: (f64, f64)| (p.0 - cx).hypot(p.1 - cy);
            if near(start) <= r + 3.0 || near(end) <= r + 3.0 {
                continue;
            }
            if e.trace.iter().any(|&p| near(p) < r + 1.0) {
                problems.push(format!(
                    "edge from ({:.0}, {:.0}) to ({:.0}, {:.0}) passes over the node at ({cx:.0}, {cy:.0})",
                    start.0, start.1, end.0, end.1
                ));
            }
        }
    }
    problems
}

/// [`check`] for every `.svg` file in `dir`, in name order: each file with its problems (an
/// empty list when it is clean).
///
/// ```
/// let dir = std::env::temp_dir().join("engine-doc-layout-folder");
/// std::fs::create_dir_all(&dir).unwrap();
/// std::fs::write(dir.join("a.svg"), r#"<svg width="50" height="20"><text x="45" y="10" font-size="10">wide</text></svg>"#).unwrap();
/// let checked = engine::layout::check_folder(&dir).unwrap();
/// assert_eq!(checked.len(), 1);
/// assert_eq!(checked[0].1.len(), 1);
/// ```
///
/// # Errors
/// A folder or a picture that cannot be read.
pub fn check_folder(
    dir: &std::path::Path,
) -> std::io::Result<Vec<(std::path::PathBuf, Vec<String>)>> {
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)?
        .map(|e| e.map(|e| e.path()))
        .collect::<std::io::Result<_>>()?;
    files.retain(|p| p.extension().is_some_and(|e| e == "svg"));
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let problems = check(&std::fs::read_to_string(&p)?);
            Ok((p, problems))
        })
        .collect()
}

fn show(b: &Bounds) -> String {
    format!(
        "[{:.0}, {:.0}]–[{:.0}, {:.0}]",
        b.left, b.top, b.right, b.bottom
    )
}

/// The canvas and the measured elements, in document order.
fn parse(svg: &str) -> (Option<Bounds>, Vec<Item>) {
    let mut canvas = None;
    let mut items = Vec::new();
    // The legend entry each open <g> belongs to (None for other groups).
    let mut groups: Vec<Option<usize>> = Vec::new();
    let mut legend_count = 0;
    let mut rest = svg;
    while let Some(open) = rest.find('<') {
        rest = &rest[open + 1..];
        let Some(close) = rest.find('>') else { break };
        let tag_text = &rest[..close];
        rest = &rest[close + 1..];
        if let Some(name) = tag_text.strip_prefix('/') {
            if name.trim() == "g" {
                groups.pop();
            }
            continue;
        }
        let self_closing = tag_text.ends_with('/');
        let tag_text = tag_text.trim_end_matches('/');
        let name = tag_text.split_whitespace().next().unwrap_or("");
        let attr = |key: &str| attribute(tag_text, key);
        let num = |key: &str| attr(key).and_then(|v| v.trim().parse::<f64>().ok());
        let legend = groups.iter().rev().find_map(|g| *g);
        let class = attr("class").unwrap_or_default();
        match name {
            "svg" => {
                if let (Some(w), Some(h)) = (num("width"), num("height")) {
                    canvas = Some(Bounds {
                        left: 0.0,
                        top: 0.0,
                        right: w,
                        bottom: h,
                    });
                }
            }
            "g" if !self_closing => {
                if class == "legend-entry" {
                    groups.push(Some(legend_count));
                    legend_count += 1;
                } else {
                    groups.push(None);
                }
            }
            "text" => {
                let end = rest.find("</text>").unwrap_or(rest.len());
                let text = unescape(&strip_tags(&rest[..end]));
                rest = &rest[end..];
                let size = num("font-size").unwrap_or(16.0);
                let width = text_width(&text, size);
                let anchor = attr("text-anchor").unwrap_or_default();
                let (origin, rotated) = match attr("transform") {
                    Some(t) => (translation(&t), t.contains("rotate(-90)")),
                    None => ((num("x").unwrap_or(0.0), num("y").unwrap_or(0.0)), false),
                };
                let along = match anchor.as_str() {
                    "middle" => (-width / 2.0, width / 2.0),
                    "end" => (-width, 0.0),
                    _ => (0.0, width),
                };
                let bounds = if rotated {
                    Bounds {
                        left: origin.0 - 0.8 * size,
                        right: origin.0 + 0.25 * size,
                        top: origin.1 - along.1,
                        bottom: origin.1 - along.0,
                    }
                } else {
                    Bounds {
                        left: origin.0 + along.0,
                        right: origin.0 + along.1,
                        top: origin.1 - 0.8 * size,
                        bottom: origin.1 + 0.25 * size,
                    }
                };
                items.push(Item {
                    tag: "text".into(),
                    class,
                    text,
                    bounds,
                    legend,
                    trace: Vec::new(),
                });
            }
            "rect" | "circle" | "line" => {
                let bounds = match name {
                    "rect" => num("x").zip(num("y")).and_then(|(x, y)| {
                        let (w, h) = num("width").zip(num("height"))?;
                        Some(Bounds {
                            left: x,
                            top: y,
                            right: x + w,
                            bottom: y + h,
                        })
                    }),
                    "circle" => num("cx")
                        .zip(num("cy"))
                        .zip(num("r"))
                        .map(|((x, y), r)| Bounds {
                            left: x - r,
                            top: y - r,
                            right: x + r,
                            bottom: y + r,
                        }),
                    _ => num("x1").zip(num("y1")).zip(num("x2").zip(num("y2"))).map(
                        |((a, b), (c, d))| Bounds {
                            left: a.min(c),
                            top: b.min(d) - 1.5,
                            right: a.max(c),
                            bottom: b.max(d) + 1.5,
                        },
                    ),
                };
                if let Some(bounds) = bounds {
                    let trace = match (name, class == "edge") {
                        ("line", true) => num("x1")
                            .zip(num("y1"))
                            .zip(num("x2").zip(num("y2")))
                            .map(|((a, b), (c, d))| edge_trace(&format!("M{a},{b} L{c},{d}")))
                            .unwrap_or_default(),
                        _ => Vec::new(),
                    };
                    items.push(Item {
                        tag: name.into(),
                        class,
                        text: String::new(),
                        bounds,
                        legend,
                        trace,
                    });
                }
            }
            "path" if class == "edge" => {
                let trace = edge_trace(&attr("d").unwrap_or_default());
                if let Some(bounds) = trace.iter().fold(None, |b: Option<Bounds>, p| {
                    let point = Bounds {
                        left: p.0,
                        top: p.1,
                        right: p.0,
                        bottom: p.1,
                    };
                    Some(b.map_or(point, |b| b.union(&point)))
                }) {
                    items.push(Item {
                        tag: "path".into(),
                        class,
                        text: String::new(),
                        bounds,
                        legend,
                        trace,
                    });
                }
            }
            _ => {}
        }
    }
    (canvas, items)
}

/// The value of `key="…"` in a tag's text.
fn attribute(tag: &str, key: &str) -> Option<String> {
    let mut from = 0;
    while let Some(at) = tag[from..].find(key) {
        let start = from + at;
        let before_ok = start == 0 || tag.as_bytes()[start - 1].is_ascii_whitespace();
        let after = &tag[start + key.len()..];
        if before_ok && let Some(value) = after.strip_prefix("=\"") {
            return value.find('"').map(|end| value[..end].to_string());
        }
        from = start + key.len();
    }
    None
}

/// `(a, b)` of a `translate(a,b)` transform.
fn translation(transform: &str) -> (f64, f64) {
    let inner = transform
        .split("translate(")
        .nth(1)
        .and_then(|r| r.split(')').next())
        .unwrap_or("0,0");
    let mut it = inner
        .split([',', ' '])
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<f64>().unwrap_or(0.0));
    (it.next().unwrap_or(0.0), it.next().unwrap_or(0.0))
}

fn strip_tags(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut depth = 0;
    for c in s.chars() {
        match c {
            '<' => depth += 1,
            '>' if depth > 0 => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edge_over_a_third_node_is_found() {
        // Three nodes in a row: the straight edge from the first to the third crosses the
        // middle one; bowed 30 px away, it does not.
        let nodes = r#"<circle class="node" cx="20" cy="50" r="10"/><circle class="node" cx="60" cy="50" r="10"/><circle class="node" cx="100" cy="50" r="10"/>"#;
        let straight = format!(
            r#"<svg width="200" height="100">{nodes}<path class="edge" d="M31,50 Q60,50 89,50"/></svg>"#
        );
        let problems = check(&straight);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(problems[0].contains("passes over the node at (60, 50)"));
        let bowed = format!(
            r#"<svg width="200" height="100">{nodes}<path class="edge" d="M30,55 Q60,110 90,55"/></svg>"#
        );
        assert!(check(&bowed).is_empty(), "{:?}", check(&bowed));
        let line = format!(
            r#"<svg width="200" height="100">{nodes}<line class="edge" x1="31" y1="50" x2="89" y2="50"/></svg>"#
        );
        assert_eq!(check(&line).len(), 1);
    }

    #[test]
    fn overlapping_legend_entries_are_found() {
        let entry = |y: f64, label: &str| {
            format!(
                r##"<g class="legend-entry"><line x1="300" y1="{y}" x2="318" y2="{y}" stroke="#000"/><text x="324" y="{}" font-size="11">{label}</text></g>"##,
                y + 4.0
            )
        };
        let svg = |gap: f64| {
            format!(
                r#"<svg width="400" height="200"><rect class="plot-area" x="10" y="10" width="270" height="180"/>{}{}</svg>"#,
                entry(20.0, "x1"),
                entry(20.0 + gap, "x2")
            )
        };
        assert!(check(&svg(16.0)).is_empty(), "{:?}", check(&svg(16.0)));
        let problems = check(&svg(6.0));
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(problems[0].contains("\"x1\"") && problems[0].contains("overlap"));
    }

    #[test]
    fn a_legend_over_the_plot_and_a_caption_over_a_node_are_found() {
        let svg = r##"<svg width="400" height="200"><rect class="plot-area" x="10" y="10" width="300" height="180"/><g class="legend-entry"><text x="290" y="30" font-size="11">x1</text></g><circle class="node" cx="100" cy="100" r="11"/><text class="caption" x="100" y="104" font-size="10" text-anchor="middle">σ</text></svg>"##;
        let problems = check(svg);
        assert_eq!(problems.len(), 2, "{problems:?}");
    }

    #[test]
    fn rotated_and_anchored_text_is_measured_where_it_is_drawn() {
        // A 12 px y-axis label of 10 characters, centred at y = 100: 72 px tall.
        let svg = r#"<svg width="100" height="200"><text transform="translate(16.0,100.0) rotate(-90)" font-size="12" text-anchor="middle">0123456789</text><text x="100" y="50" font-size="10" text-anchor="end">right</text></svg>"#;
        assert!(check(svg).is_empty(), "{:?}", check(svg));
        let (_, items) = parse(svg);
        assert_eq!(items[0].bounds.top, 64.0);
        assert_eq!(items[0].bounds.bottom, 136.0);
    }
}
