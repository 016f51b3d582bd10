//! The pictures of a run, built from its recordings (SVG via [`engine::plot`]).

use crate::recorder::Recording;
use engine::plot::{Chart, Interval, Series, color, figure};

/// Stripe segments drawn at most: a picture is ~1000 pixels wide, so a long run's switches are
/// gathered into this many equal slots, each coloured by the neuron on longest in it (the
/// stripe, and the picture, stay the same size however many periods ran).
pub const MAX_STRIPE: usize = 4000;

/// Winner intervals of a recording as coloured stripe segments (paper Fig. 2B, bottom).
pub fn stripe(rec: &Recording, n: usize, end_s: f64) -> Vec<Interval> {
    let mut runs = Vec::with_capacity(rec.switches.len().min(MAX_STRIPE) + 1);
    let mut start = 0.0;
    let mut winner = rec.first_winner;
    for s in &rec.switches {
        runs.push((start, s.t, winner));
        start = s.t;
        winner = s.to;
    }
    runs.push((start, end_s, winner));
    if runs.len() > MAX_STRIPE && end_s > 0.0 {
        runs = gather(&runs, n, end_s);
    }
    runs.into_iter()
        .map(|(start, end, w)| Interval {
            start,
            end,
            color: color(w, n),
            label: None,
        })
        .collect()
}

/// [`MAX_STRIPE`] equal slots, each the neuron on longest within it.
fn gather(runs: &[(f64, f64, usize)], n: usize, end_s: f64) -> Vec<(f64, f64, usize)> {
    let width = end_s / MAX_STRIPE as f64;
    let mut time_on = vec![vec![0.0f64; n.max(1)]; MAX_STRIPE];
    for &(a, b, w) in runs {
        let (mut t, stop) = (a.max(0.0), b.min(end_s));
        while t < stop {
            let slot = ((t / width) as usize).min(MAX_STRIPE - 1);
            let slot_end = ((slot + 1) as f64 * width).min(stop);
            time_on[slot][w.min(n.max(1) - 1)] += slot_end - t;
            if slot_end <= t {
                break;
            }
            t = slot_end;
        }
    }
    time_on
        .iter()
        .enumerate()
        .map(|(k, on)| {
            let w = (0..on.len())
                .max_by(|&a, &b| on[a].total_cmp(&on[b]))
                .unwrap_or(0);
            (k as f64 * width, (k + 1) as f64 * width, w)
        })
        .collect()
}

/// What the time axis of a run counts: seconds, or the network's own time units when the config
/// fixes neither a time scale nor durations in seconds nor a backend that plays in real time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeUnit {
    /// Seconds.
    Seconds,
    /// Model time units (the paper's dimensionless t).
    Model,
}

impl TimeUnit {
    /// The axis label, e.g. "time (model units)".
    pub fn axis(self) -> &'static str {
        match self {
            Self::Seconds => "time (s)",
            Self::Model => "time (model units)",
        }
    }

    /// The unit's short name: "s" or "model units".
    pub fn short(self) -> &'static str {
        match self {
            Self::Seconds => "s",
            Self::Model => "model units",
        }
    }
}

/// An activity chart: each neuron's x(t) with the stripe of active intervals, each labelled
/// T_j where it is wide enough. The y axis spans [0, 1.05] and more when the data does (a
/// learner's y can overshoot while its couplings are far from the teacher's).
pub fn activity_chart(title: &str, rec: &Recording, n: usize, unit: TimeUnit) -> Chart {
    let end = rec.trace.t.last().copied().unwrap_or(0.0);
    let series = (0..n)
        .map(|j| {
            Series::line(
                format!("x{}", j + 1),
                color(j, n),
                rec.trace
                    .t
                    .iter()
                    .zip(&rec.trace.x)
                    .map(|(&t, x)| (t, x[j]))
                    .collect(),
            )
        })
        .collect();
    let peak = rec.max_x.max(1.0);
    Chart {
        title: if peak > 1.05 {
            format!("{title}; peak {peak:.2}, above the [0, 1] of a settled WLC network")
        } else {
            title.to_string()
        },
        x_label: unit.axis().into(),
        y_label: "activity x".into(),
        series,
        stripe: stripe(rec, n, end),
        y_include: Some((0.0, 1.05)),
        ..Default::default()
    }
}

/// `activity.svg`: like the paper's Fig. 2B: the whole run, and its last full period (n
/// switches) drawn wide, where every on-interval has room for its label T_j.
pub fn activity_svg(rec: &Recording, n: usize, title: &str, unit: TimeUnit) -> String {
    let whole = activity_chart(&format!("A  {title}"), rec, n, unit);
    let Some((start, end)) = last_period(rec, n) else {
        return figure(&[whole], 1100.0, 340.0);
    };
    // The labels T_j go on the wide panel B only: on A most intervals are too narrow for them.
    let mut zoom = activity_chart("B  the last full period", rec, n, unit);
    for s in &mut zoom.series {
        s.points.retain(|p| p.0 >= start && p.0 <= end);
    }
    // Its stripe from the switches themselves: one labelled interval per on-time T_j.
    let k = rec.switches.len();
    zoom.stripe = rec.switches[k - n - 1..]
        .windows(2)
        .map(|w| Interval {
            start: w[0].t,
            end: w[1].t,
            color: color(w[0].to, n),
            label: Some(format!("T{}", w[0].to + 1)),
        })
        .collect();
    figure(&[whole, zoom], 1100.0, 340.0)
}

/// The span of the last n on-intervals that a recording completed.
fn last_period(rec: &Recording, n: usize) -> Option<(f64, f64)> {
    let k = rec.switches.len();
    (k > n).then(|| (rec.switches[k - n - 1].t, rec.switches[k - 1].t))
}

/// The paper's ‖γ − α‖₂ of Definition 2 and the largest |γ_j − α_j|, floored at 1e-16 for a
/// log axis.
fn coupling_errors(gamma: &[f64], alpha: &[f64]) -> (f64, f64) {
    let (mut sq, mut max) = (0.0f64, 0.0f64);
    for (g, a) in gamma.iter().zip(alpha) {
        sq += (g - a) * (g - a);
        max = max.max((g - a).abs());
    }
    (sq.sqrt().max(1e-16), max.max(1e-16))
}

/// `learning.svg`, like the paper's Fig. 3: γ(t) converging to α (dashed) over the whole range
/// γ takes, the error ‖γ − α‖₂ (Definition 2) and max_j |γ_j − α_j| on a log scale with the
/// slope −κ drawn, and teacher vs learner activity.
pub fn learning_svg(
    times: &[f64],
    gamma: &[Vec<f64>],
    alpha: &[f64],
    kappa_per_s: Option<f64>,
    (teacher, learner): (&Recording, &Recording),
    unit: TimeUnit,
) -> String {
    let n = alpha.len();
    let end = times.last().copied().unwrap_or(0.0);
    let mut series = Vec::new();
    for j in 0..n {
        series.push(Series::line(
            format!("γ{}", j + 1),
            color(j, n),
            times.iter().zip(gamma).map(|(&t, g)| (t, g[j])).collect(),
        ));
        series.push(Series::dashed(
            format!("α{}", j + 1),
            color(j, n),
            vec![(0.0, alpha[j]), (end, alpha[j])],
        ));
    }
    let (lo, hi) = gamma
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &g| {
            (a.min(g), b.max(g))
        });
    let range_note = if lo < 0.0 || hi > 1.0 {
        format!("; γ spans [{lo:.2}, {hi:.2}], outside (0, 1) on the way")
    } else {
        String::new()
    };
    let a = Chart {
        title: format!("A  learner couplings γ(t) (solid) and teacher α (dashed){range_note}"),
        x_label: unit.axis().into(),
        y_label: "coupling".into(),
        series,
        y_include: Some((0.0, 1.0)),
        ..Default::default()
    };
    let errors: Vec<(f64, (f64, f64))> = times
        .iter()
        .zip(gamma)
        .map(|(&t, g)| (t, coupling_errors(g, alpha)))
        .collect();
    let norm: Vec<(f64, f64)> = errors.iter().map(|&(t, e)| (t, e.0)).collect();
    let mut b_series = vec![
        Series::line("‖γ−α‖₂", "#222", norm.clone()),
        Series::line(
            "max |γj−αj|",
            "#1f77b4",
            errors.iter().map(|&(t, e)| (t, e.1)).collect(),
        ),
    ];
    if let (Some(k), Some(&(t_end, e_end))) = (kappa_per_s, norm.last()) {
        // The slope −κ through the final error, drawn back over the tuning phase.
        let span = (t_end * 0.6).min(30.0 / k.max(1e-12));
        b_series.push(Series::dashed(
            "slope −κ",
            "#d62728",
            vec![(t_end - span, e_end * (k * span).exp()), (t_end, e_end)],
        ));
    }
    let b = Chart {
        title: "B  exponential convergence: ‖γ − α‖₂ (paper Definition 2) and max_j |γj − αj|; dashed red: slope −κ".into(),
        x_label: unit.axis().into(),
        y_label: "coupling error".into(),
        series: b_series,
        log_y: true,
        ..Default::default()
    };
    let c = activity_chart("C  teacher activity x(t)", teacher, n, unit);
    let mut d = activity_chart("D  learner activity y(t)", learner, n, unit);
    for (j, s) in d.series.iter_mut().enumerate() {
        s.label = format!("y{}", j + 1);
    }
    figure(&[a, b, c, d], 1100.0, 300.0)
}

/// `durations.svg`, like the paper's Fig. 2C: a neuron's on-time against its coupling α for
/// the run's ε (the curve: every α_j = α, measured by `wlc::measure_durations`, as `mimic
/// durations` does), and the run's own neurons (α_j, T_j) as dots.
pub fn durations_svg(
    curve: &[(f64, f64)],
    neurons: &[(f64, f64)],
    epsilon: f64,
    unit: TimeUnit,
) -> String {
    let chart = Chart {
        title: format!("On-time T against the coupling α, ε = {epsilon:e}"),
        x_label: "coupling α".into(),
        y_label: format!("on-time T ({})", unit.short()),
        series: vec![
            Series::line("every α_j = α", "#222", curve.to_vec()),
            Series::dots("this teacher", "#d62728", neurons.to_vec()),
        ],
        y_include: Some((0.0, 0.0)),
        ..Default::default()
    };
    figure(&[chart], 900.0, 380.0)
}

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

fn nodes(svg: &mut String, n: usize, centre: (f64, f64, f64), node_r: f64) {
    use std::fmt::Write;
    let font = if n <= 20 { 11.0 } else { 9.0 };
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
    let wrap_at = ((pw - 16.0) / (0.6 * 10.0)) as usize;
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
    let ph = 34.0 + ring_h + 12.0 * caption_lines as f64 + 14.0;
    let panels = captions.len();
    let cols = panels.clamp(1, ((1400.0 / pw) as usize).max(1));
    let rows = panels.div_ceil(cols);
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
            for (a, b, style) in edges {
                let style = format!(r#"{style} marker-end="url(#ar)""#);
                arrow(
                    &mut svg,
                    ring_position(a, n, centre),
                    ring_position(b, n, centre),
                    node_r,
                    &style,
                );
            }
        }
        nodes(&mut svg, n, centre, node_r);
        for (line, text) in caption.iter().enumerate() {
            let _ = write!(
                svg,
                r#"<text class="caption" x="{:.1}" y="{:.1}" font-size="10" text-anchor="middle">{}</text>"#,
                centre.0,
                oy + 34.0 + ring_h + 10.0 + 12.0 * line as f64,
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

#[cfg(test)]
mod tests {
    use super::*;
    use wlc::Switch;

    /// 20 000 switches: neuron 1 on 0.7 s and neuron 2 on 0.3 s of every second. The stripe
    /// keeps 4000 slots, each of neuron 1, the one on longest.
    #[test]
    fn a_long_run_stripe_is_gathered_by_the_longest_neuron() {
        let mut rec = Recording::default();
        for k in 0..10_000 {
            let t = k as f64;
            rec.switches.push(Switch {
                t: t + 0.7,
                from: 0,
                to: 1,
            });
            rec.switches.push(Switch {
                t: t + 1.0,
                from: 1,
                to: 0,
            });
        }
        let s = stripe(&rec, 2, 10_000.0);
        assert_eq!(s.len(), MAX_STRIPE);
        assert!(s.iter().all(|i| i.color == color(0, 2)));
        assert_eq!((s[0].start, s[MAX_STRIPE - 1].end), (0.0, 10_000.0));
        // A short run keeps every interval.
        rec.switches.truncate(10);
        assert_eq!(stripe(&rec, 2, 10.0).len(), 11);
    }
}

/// The examples of this module's items, run as tests (the module is private, so
/// rustdoc cannot run them).
#[cfg(test)]
mod examples {
    #[test]
    fn example_axis() {
        assert_eq!(crate::figures::TimeUnit::Model.axis(), "time (model units)");
    }

    #[test]
    fn example_durations_svg() {
        use crate::figures::{TimeUnit, durations_svg};
        let curve = crate::rhythm::on_time_curve(3, 1e-4, 1.0);
        let svg = durations_svg(&curve, &[(0.2, 11.07), (0.6, 18.8)], 1e-4, TimeUnit::Model);
        assert!(svg.contains("on-time T (model units)"));
    }

    #[test]
    fn example_network_svg() {
        let svg = crate::figures::network_svg(&[1, 3, 2], &[0.2, 0.6, 0.8]);
        assert_eq!(svg.matches(r#"class="node""#).count(), 3);
        assert!(engine::layout::check(&svg).is_empty());
    }

    #[test]
    fn example_cyclic_orders_text() {
        assert_eq!(crate::figures::cyclic_orders_text(6), "120");
        assert_eq!(crate::figures::cyclic_orders_text(13), "4.79e8");
    }
}
