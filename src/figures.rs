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

/// An activity chart: each neuron's x(t) with the stripe of active intervals.
pub fn activity_chart(title: &str, rec: &Recording, n: usize) -> Chart {
    let end = rec.trace.t.last().copied().unwrap_or(0.0);
    let series = (0..n)
        .map(|j| Series {
            label: format!("x{}", j + 1),
            color: color(j, n),
            points: rec
                .trace
                .t
                .iter()
                .zip(&rec.trace.x)
                .map(|(&t, x)| (t, x[j]))
                .collect(),
            dashed: false,
        })
        .collect();
    Chart {
        title: title.to_string(),
        x_label: "time (s)".into(),
        y_label: "activity x".into(),
        series,
        stripe: stripe(rec, n, end),
        y_range: Some((0.0, 1.05)),
        log_y: false,
    }
}

/// `activity.svg`: like the paper's Fig. 2B.
pub fn activity_svg(rec: &Recording, n: usize, title: &str) -> String {
    figure(&[activity_chart(title, rec, n)], 1100.0, 340.0)
}

/// `learning.svg`, like the paper's Fig. 3: γ(t) converging to α (dashed), the error
/// max_j |γ_j − α_j| on a log scale with the slope −κ drawn, and teacher vs learner activity.
pub fn learning_svg(
    times: &[f64],
    gamma: &[Vec<f64>],
    alpha: &[f64],
    kappa_per_s: Option<f64>,
    teacher: &Recording,
    learner: &Recording,
) -> String {
    let n = alpha.len();
    let mut series = Vec::new();
    for j in 0..n {
        series.push(Series {
            label: format!("γ{}", j + 1),
            color: color(j, n),
            points: times.iter().zip(gamma).map(|(&t, g)| (t, g[j])).collect(),
            dashed: false,
        });
        let end = times.last().copied().unwrap_or(0.0);
        series.push(Series {
            label: format!("α{}", j + 1),
            color: color(j, n),
            points: vec![(0.0, alpha[j]), (end, alpha[j])],
            dashed: true,
        });
    }
    let lo = gamma
        .iter()
        .flatten()
        .cloned()
        .fold(0.0f64, f64::min)
        .max(-1.0);
    let hi = gamma
        .iter()
        .flatten()
        .cloned()
        .fold(1.0f64, f64::max)
        .min(3.0);
    let a = Chart {
        title: "A  learner couplings γ(t) (solid) and teacher α (dashed)".into(),
        x_label: "time (s)".into(),
        y_label: "coupling".into(),
        series,
        y_range: Some((lo, hi)),
        ..Default::default()
    };
    let err: Vec<(f64, f64)> = times
        .iter()
        .zip(gamma)
        .map(|(&t, g)| {
            (
                t,
                g.iter()
                    .zip(alpha)
                    .map(|(g, a)| (g - a).abs())
                    .fold(0.0, f64::max)
                    .max(1e-16),
            )
        })
        .collect();
    let mut b_series = vec![Series {
        label: "max |γ−α|".into(),
        color: "#222".into(),
        points: err.clone(),
        dashed: false,
    }];
    if let (Some(k), Some(&(t_end, e_end))) = (kappa_per_s, err.last()) {
        // The slope −κ through the final error, drawn back over the tuning phase.
        let span = (t_end * 0.6).min(30.0 / k.max(1e-12));
        b_series.push(Series {
            label: "slope −κ".into(),
            color: "#d62728".into(),
            points: vec![(t_end - span, e_end * (k * span).exp()), (t_end, e_end)],
            dashed: true,
        });
    }
    let b = Chart {
        title: "B  exponential convergence (dashed: slope −κ)".into(),
        x_label: "time (s)".into(),
        y_label: "max |γ − α|".into(),
        series: b_series,
        log_y: true,
        ..Default::default()
    };
    let c = activity_chart("C  teacher activity x(t)", teacher, n);
    let d = activity_chart("D  learner activity y(t)", learner, n);
    figure(&[a, b, c, d], 1100.0, 300.0)
}

/// `graph.svg`, like the paper's Fig. 4: the learner's graph per iteration; filled red arrows
/// newly found edges, light red previously found ones, grey dashed wrong ones.
pub fn graph_svg(n: usize, reports: &[learning::IterationReport]) -> String {
    use std::fmt::Write;
    let rewiring: Vec<&learning::IterationReport> = reports
        .iter()
        .filter(|r| matches!(r.phase, learning::Phase::Rewiring { .. }))
        .collect();
    let cols = rewiring.len().clamp(1, 4);
    let rows = rewiring.len().div_ceil(cols).max(1);
    let (pw, ph) = (280.0, 310.0);
    let (w, h) = (pw * cols as f64, ph * rows as f64);
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/><defs><marker id="ar" viewBox="0 0 10 10" refX="10" refY="5" markerUnits="userSpaceOnUse" markerWidth="11" markerHeight="11" orient="auto"><path d="M0,0L10,5L0,10z" fill="context-stroke"/></marker></defs>"#
    );
    for (k, r) in rewiring.iter().enumerate() {
        let (ox, oy) = (pw * (k % cols) as f64, ph * (k / cols) as f64);
        let (cx, cy, rad) = (ox + pw / 2.0, oy + 150.0, 105.0);
        let pos = |j: usize| {
            let a = std::f64::consts::TAU * j as f64 / n as f64 - std::f64::consts::FRAC_PI_2;
            (cx + rad * a.cos(), cy + rad * a.sin())
        };
        let _ = write!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="14" font-weight="bold">Iteration {}</text>"#,
            ox + 12.0,
            oy + 22.0,
            r.iteration
        );
        let mut edges: Vec<(usize, usize, &str, &str, f64)> = Vec::new();
        edges.extend(r.wrong.iter().map(|&(a, b)| (a, b, "#999", "4,3", 1.2)));
        edges.extend(
            r.confirmed_before
                .iter()
                .map(|&(a, b)| (a, b, "#f2a0a0", "", 2.0)),
        );
        edges.extend(
            r.newly_found
                .iter()
                .map(|&(a, b)| (a, b, "#d62728", "", 3.0)),
        );
        for (a, b, col, dash, width) in edges {
            let ((x1, y1), (x2, y2)) = (pos(a), pos(b));
            let (dx, dy) = (x2 - x1, y2 - y1);
            let len = (dx * dx + dy * dy).sqrt().max(1e-9);
            let s = 12.0 / len;
            let _ = write!(
                svg,
                r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{col}" stroke-width="{width}" stroke-dasharray="{dash}" marker-end="url(#ar)"/>"#,
                x1 + dx * s,
                y1 + dy * s,
                x2 - dx * s,
                y2 - dy * s
            );
        }
        for j in 0..n {
            let (x, y) = pos(j);
            let _ = write!(
                svg,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="11" fill="white" stroke="#333"/><text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"##,
                y + 4.0,
                j + 1
            );
        }
        let cycles = cycles_text(&r.sigma);
        let summary = format!(
            "found {}, wrong {}",
            r.newly_found.len() + r.confirmed_before.len(),
            r.wrong.len()
        );
        for (line, text) in std::iter::once(summary)
            .chain(wrap(&cycles, 46))
            .enumerate()
        {
            let _ = write!(
                svg,
                r#"<text x="{cx:.1}" y="{:.1}" font-size="10" text-anchor="middle">{}</text>"#,
                oy + ph - 40.0 + 12.0 * line as f64,
                engine::plot::escape(&text)
            );
        }
    }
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
