//! The pictures of a run, built from its recordings (SVG via [`crate::plot`]).

use crate::plot::{Chart, Interval, Series, color, figure};
use crate::teacher::Recording;

/// Winner intervals of a recording as coloured stripe segments (paper Fig. 2B, bottom).
pub fn stripe(rec: &Recording, n: usize, end_s: f64) -> Vec<Interval> {
    let mut out = Vec::new();
    let mut start = 0.0;
    let mut winner = rec.first_winner;
    for s in &rec.switches {
        out.push(Interval {
            start,
            end: s.t,
            color: color(winner, n),
        });
        start = s.t;
        winner = s.to;
    }
    out.push(Interval {
        start,
        end: end_s,
        color: color(winner, n),
    });
    out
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
