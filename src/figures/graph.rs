//! `network.svg` (the teacher's network, paper Fig. 2A) and `graph.svg` (the learning of the
//! teacher's graph, paper Fig. 4).

/// A ring of `n` nodes in a panel: centre, radius and node radius, with at least 26 px between
/// neighbours.
fn ring(n: usize) -> (f64, f64) {
    let node_r = if n <= 20 { 11.0 } else { 9.0 };
    let spacing = 2.0 * node_r + 6.0;
    let rad = (spacing * n as f64 / std::f64::consts::TAU).max(105.0);
    (rad, node_r)
}

fn ring_position(j: usize, n: usize, (cx, cy, rad): (f64, f64, f64)) -> (f64, f64) {
    let a = std::f64::consts::TAU * j as f64 / n as f64 - std::f64::consts::FRAC_PI_2;
    (cx + rad * a.cos(), cy + rad * a.sin())
}

/// An arrow from node `a` to node `b`, stopping `node_r` + 1 short of each centre.
fn arrow(svg: &mut String, from: (f64, f64), to: (f64, f64), node_r: f64, style: &str) {
    use std::fmt::Write;
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let len = (dx * dx + dy * dy).sqrt().max(1e-9);
    let s = (node_r + 1.0) / len;
    let _ = write!(
        svg,
        r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" {style}/>"#,
        from.0 + dx * s,
        from.1 + dy * s,
        to.0 - dx * s,
        to.1 - dy * s
    );
}

/// How far a routed edge keeps off every node but its own two, px (beyond the node's radius).
const CLEARANCE: f64 = 4.0;

/// A point of the quadratic curve from `a` over the control `c` to `b` at parameter `u`.
fn quadratic(a: (f64, f64), c: (f64, f64), b: (f64, f64), u: f64) -> (f64, f64) {
    let (p, q, r) = ((1.0 - u) * (1.0 - u), 2.0 * u * (1.0 - u), u * u);
    (p * a.0 + q * c.0 + r * b.0, p * a.1 + q * c.1 + r * b.1)
}

/// An arrow from the node at `from` to the node at `to` of a ring with centre `centre`, routed
/// as a quadratic curve bowed towards the centre just enough to keep [`CLEARANCE`] px off
/// every other node in `nodes` (a chord between nodes two apart passes over the one between),
/// then `part` px more (to keep it off the arrow the other way). It ends `node_r` + 1 short of
/// each centre; its `path` has the class `edge` ([`engine::layout::check`] measures it).
#[allow(clippy::too_many_arguments)]
fn routed_arrow(
    svg: &mut String,
    from: (f64, f64),
    to: (f64, f64),
    centre: (f64, f64),
    nodes: &[(f64, f64)],
    node_r: f64,
    part: f64,
    style: &str,
) {
    use std::fmt::Write;
    let mid = ((from.0 + to.0) / 2.0, (from.1 + to.1) / 2.0);
    let (chord_x, chord_y) = (to.0 - from.0, to.1 - from.1);
    let chord = chord_x.hypot(chord_y).max(1e-9);
    let (mut ux, mut uy) = (centre.0 - mid.0, centre.1 - mid.1);
    let inward = ux.hypot(uy);
    if inward < 1e-6 {
        // A diameter: bow to the chord's left.
        (ux, uy) = (-chord_y / chord, chord_x / chord);
    } else {
        (ux, uy) = (ux / inward, uy / inward);
    }
    let others: Vec<(f64, f64)> = nodes
        .iter()
        .copied()
        .filter(|p| (p.0 - from.0).hypot(p.1 - from.1) > 1.0)
        .filter(|p| (p.0 - to.0).hypot(p.1 - to.1) > 1.0)
        .collect();
    let clear = |c: (f64, f64)| {
        (1..40).all(|k| {
            let p = quadratic(from, c, to, k as f64 / 40.0);
            others
                .iter()
                .all(|o| (p.0 - o.0).hypot(p.1 - o.1) >= node_r + CLEARANCE)
        })
    };
    let control_at = |bow: f64| (mid.0 + ux * bow, mid.1 + uy * bow);
    let mut bow = 0.0;
    while !clear(control_at(bow)) && bow < chord {
        bow += 2.0;
    }
    let c = control_at(bow + part);
    let short = |end: (f64, f64)| {
        let (dx, dy) = (c.0 - end.0, c.1 - end.1);
        let len = dx.hypot(dy).max(1e-9);
        (
            end.0 + dx / len * (node_r + 1.0),
            end.1 + dy / len * (node_r + 1.0),
        )
    };
    let (a, b) = (short(from), short(to));
    let _ = write!(
        svg,
        r#"<path class="edge" d="M{:.1},{:.1} Q{:.1},{:.1} {:.1},{:.1}" fill="none" {style}/>"#,
        a.0, a.1, c.0, c.1, b.0, b.1
    );
}

fn nodes(svg: &mut String, n: usize, centre: (f64, f64, f64), node_r: f64) {
    use std::fmt::Write;
    let font = 11.0;
    for j in 0..n {
        let (x, y) = ring_position(j, n, centre);
        let _ = write!(
            svg,
            r##"<circle class="node" cx="{x:.1}" cy="{y:.1}" r="{node_r}" fill="white" stroke="#333"/><text x="{x:.1}" y="{:.1}" font-size="{font}" text-anchor="middle">{}</text>"##,
            y + font * 0.36,
            j + 1
        );
    }
}

const ARROW_MARKER: &str = r#"<defs><marker id="ar" viewBox="0 0 10 10" refX="10" refY="5" markerUnits="userSpaceOnUse" markerWidth="11" markerHeight="11" orient="auto"><path d="M0,0L10,5L0,10z" fill="context-stroke"/></marker></defs>"#;

fn svg_open(w: f64, h: f64) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>{ARROW_MARKER}"#
    )
}

/// One legend row of `(swatch, label)` entries from `(x, y)`, each entry a `legend-entry`
/// group; returns the row's width.
fn legend_row(svg: &mut String, x: f64, y: f64, entries: &[(String, &str)]) -> f64 {
    use std::fmt::Write;
    let mut lx = x;
    for (swatch, label) in entries {
        let _ = write!(
            svg,
            r#"<g class="legend-entry"><line x1="{lx:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" {swatch}/><text x="{:.1}" y="{:.1}" font-size="11">{}</text></g>"#,
            lx + 26.0,
            lx + 32.0,
            y + 4.0,
            engine::plot::escape(label)
        );
        lx += 32.0 + engine::plot::text_width(label, 11.0) + 18.0;
    }
    lx - x
}

/// `network.svg`, like the paper's Fig. 2A: the n neurons on a ring, every pair coupled by
/// inhibition of strength 2 (thin grey), and the pathway j → σ(j) in red with α_j on it (the
/// coupling that sets how long neuron j stays on).
pub fn network_svg(order: &[usize], alpha: &[f64]) -> String {
    use std::fmt::Write;
    let n = alpha.len();
    let (rad, node_r) = ring(n);
    let label_room = 40.0;
    let side = 2.0 * (rad + node_r + label_room);
    let (w, h) = (side.max(560.0), side + 90.0);
    let centre = (w / 2.0, 40.0 + side / 2.0, rad);
    // Neurons sit around the ring in the pathway's order, so that its arrows run round it.
    let mut place = vec![0; n];
    for (k, &m) in order.iter().enumerate() {
        place[m - 1] = k;
    }
    let at = |j: usize| ring_position(place[j], n, centre);
    let mut svg = svg_open(w, h);
    let _ = write!(
        svg,
        r#"<text x="12" y="22" font-size="14" font-weight="bold">The teacher's network: {n} neurons in the pathway's order</text>"#,
    );
    for a in 0..n {
        for b in a + 1..n {
            let (p, q) = (at(a), at(b));
            let _ = write!(
                svg,
                r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#bbb" stroke-width="0.6"/>"##,
                p.0, p.1, q.0, q.1
            );
        }
    }
    let font = if n <= 20 { 11.0 } else { 9.0 };
    for (k, &m) in order.iter().enumerate() {
        let (j, next) = (m - 1, order[(k + 1) % n] - 1);
        let (p, q) = (at(j), at(next));
        arrow(
            &mut svg,
            p,
            q,
            node_r,
            r##"stroke="#d62728" stroke-width="2" marker-end="url(#ar)""##,
        );
        // α_j outside the ring, beside the arrow's middle.
        let (mx, my) = ((p.0 + q.0) / 2.0, (p.1 + q.1) / 2.0);
        let (ox, oy) = (mx - centre.0, my - centre.1);
        let len = (ox * ox + oy * oy).sqrt().max(1e-9);
        let push = rad - len + node_r + 14.0;
        let _ = write!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" font-size="{font}" fill="#d62728" text-anchor="middle">{:.2}</text>"##,
            mx + ox / len * push,
            my + oy / len * push + 4.0,
            alpha[j]
        );
    }
    for j in 0..n {
        let (x, y) = at(j);
        let _ = write!(
            svg,
            r##"<circle class="node" cx="{x:.1}" cy="{y:.1}" r="{node_r}" fill="white" stroke="#333"/><text x="{x:.1}" y="{:.1}" font-size="{font}" text-anchor="middle">{}</text>"##,
            y + font * 0.36,
            j + 1
        );
    }
    let y = h - 30.0;
    legend_row(
        &mut svg,
        12.0,
        y,
        &[
            (
                r##"stroke="#d62728" stroke-width="2""##.into(),
                "pathway j → σ(j), labelled α_j",
            ),
            (
                r##"stroke="#bbb" stroke-width="1""##.into(),
                "inhibition of strength 2",
            ),
        ],
    );
    svg.push_str("</svg>\n");
    svg
}

/// `(n − 1)!`, the number of cyclic orders of n motifs, as text ("4.79e8" for 13).
pub fn cyclic_orders_text(n: usize) -> String {
    let log10: f64 = (2..n).map(|k| (k as f64).log10()).sum();
    if log10 < 6.0 {
        format!("{}", 10f64.powf(log10).round())
    } else {
        let exponent = log10.floor();
        let mantissa = 10f64.powf(log10 - exponent);
        // 9.995 rounds up to the next power.
        if mantissa >= 9.995 {
            format!("1.00e{}", exponent + 1.0)
        } else {
            format!("{mantissa:.2}e{exponent}")
        }
    }
}

/// `graph.svg`, like the paper's Fig. 4: first every possible connection (grey) with the count
/// of possible orders, then the learner's graph per iteration: red arrows newly found edges,
/// light red previously found ones, grey dashed wrong ones (the legend says so under the
/// panels), and under each panel the learner's wiring as its cycles.
pub fn graph_svg(n: usize, reports: &[learning::IterationReport]) -> String {
    use std::fmt::Write;
    let rewiring: Vec<&learning::IterationReport> = reports
        .iter()
        .filter(|r| matches!(r.phase, learning::Phase::Rewiring { .. }))
        .collect();
    let (rad, node_r) = ring(n);
    let pw = (2.0 * (rad + node_r) + 40.0).max(280.0);
    let wrap_at = ((pw - 16.0) / (0.6 * 11.0)) as usize;
    let captions: Vec<Vec<String>> = std::iter::once(vec![
        format!("all {} possible connections", n * (n - 1)),
        format!("{} possible orders (n − 1)!", cyclic_orders_text(n)),
    ])
    .chain(rewiring.iter().map(|r| {
        let mut lines = vec![format!(
            "found {}, wrong {}",
            r.newly_found.len() + r.confirmed_before.len(),
            r.wrong.len()
        )];
        lines.extend(wrap(&cycles_text(&r.sigma), wrap_at));
        lines
    }))
    .collect();
    let caption_lines = captions.iter().map(Vec::len).max().unwrap_or(1);
    let ring_h = 2.0 * (rad + node_r) + 20.0;
    let ph = 34.0 + ring_h + 13.0 * caption_lines as f64 + 14.0;
    // A balanced grid: as few rows as the width allows, the panels spread evenly over them.
    let panels = captions.len();
    let widest = ((1400.0 / pw) as usize).max(1);
    let rows = panels.div_ceil(widest);
    let cols = panels.div_ceil(rows);
    let legend_h = 34.0;
    let (w, h) = ((pw * cols as f64).max(760.0), ph * rows as f64 + legend_h);
    let mut svg = svg_open(w, h);
    for (k, caption) in captions.iter().enumerate() {
        let (ox, oy) = (pw * (k % cols) as f64, ph * (k / cols) as f64);
        let centre = (ox + pw / 2.0, oy + 34.0 + 10.0 + rad + node_r, rad);
        let title = match k {
            0 => "All connections".to_string(),
            _ => format!("Iteration {}", rewiring[k - 1].iteration),
        };
        let _ = write!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="14" font-weight="bold">{title}</text>"#,
            ox + 12.0,
            oy + 22.0,
        );
        if k == 0 {
            for a in 0..n {
                for b in a + 1..n {
                    let (p, q) = (ring_position(a, n, centre), ring_position(b, n, centre));
                    let _ = write!(
                        svg,
                        r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#aaa" stroke-width="0.7"/>"##,
                        p.0, p.1, q.0, q.1
                    );
                }
            }
        } else {
            let r = rewiring[k - 1];
            let mut edges: Vec<(usize, usize, &str)> = Vec::new();
            edges.extend(r.wrong.iter().map(|&(a, b)| {
                (
                    a,
                    b,
                    r##"stroke="#999" stroke-width="1.2" stroke-dasharray="4,3""##,
                )
            }));
            edges.extend(
                r.confirmed_before
                    .iter()
                    .map(|&(a, b)| (a, b, r##"stroke="#f2a0a0" stroke-width="2""##)),
            );
            edges.extend(
                r.newly_found
                    .iter()
                    .map(|&(a, b)| (a, b, r##"stroke="#d62728" stroke-width="3""##)),
            );
            let drawn: Vec<(usize, usize)> = edges.iter().map(|e| (e.0, e.1)).collect();
            let places: Vec<(f64, f64)> = (0..n).map(|j| ring_position(j, n, centre)).collect();
            for &(a, b, style) in &edges {
                let style = format!(r#"{style} marker-end="url(#ar)""#);
                // An edge drawn both ways: the one from the larger neuron bows further in.
                let part = if a > b && drawn.contains(&(b, a)) {
                    14.0
                } else {
                    0.0
                };
                routed_arrow(
                    &mut svg,
                    places[a],
                    places[b],
                    (centre.0, centre.1),
                    &places,
                    node_r,
                    part,
                    &style,
                );
            }
        }
        nodes(&mut svg, n, centre, node_r);
        for (line, text) in caption.iter().enumerate() {
            let _ = write!(
                svg,
                r#"<text class="caption" x="{:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"#,
                centre.0,
                oy + 34.0 + ring_h + 10.0 + 13.0 * line as f64,
                engine::plot::escape(text)
            );
        }
    }
    legend_row(
        &mut svg,
        12.0,
        h - legend_h / 2.0,
        &[
            (
                r##"stroke="#d62728" stroke-width="3""##.into(),
                "found in this iteration",
            ),
            (
                r##"stroke="#f2a0a0" stroke-width="2""##.into(),
                "found before",
            ),
            (
                r##"stroke="#999" stroke-width="1.2" stroke-dasharray="4,3""##.into(),
                "wrong: rewired next",
            ),
            (
                r##"stroke="#aaa" stroke-width="0.7""##.into(),
                "possible connection",
            ),
        ],
    );
    svg.push_str("</svg>\n");
    svg
}

/// The learner's wiring as its cycles, e.g. "σ: (1 2 4)(3 5)".
fn cycles_text(sigma: &[usize]) -> String {
    let n = sigma.len();
    let mut seen = vec![false; n];
    let mut out = String::from("σ: ");
    for s in 0..n {
        if seen[s] {
            continue;
        }
        let mut j = s;
        let mut cycle = Vec::new();
        while !seen[j] {
            seen[j] = true;
            cycle.push((j + 1).to_string());
            j = sigma[j];
        }
        out.push('(');
        out.push_str(&cycle.join(" "));
        out.push(')');
    }
    out
}

/// Break text at spaces into lines of at most `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let last = lines.last_mut().expect("one line at least");
        if !last.is_empty() && last.chars().count() + word.chars().count() + 1 > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}
