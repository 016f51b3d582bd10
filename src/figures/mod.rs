//! The pictures of a run, built from its recordings (SVG via [`engine::plot`]): the activity
//! pictures and the time unit here, the learning pictures in [`learning`], the network and the
//! graph of the rewiring in [`graph`].

mod graph;
mod learning;

pub use graph::{graph_svg, network_svg};
pub use learning::{durations_svg, learning_svg};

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
        .map(|j| Series::line(format!("x{}", j + 1), color(j, n), rec.drawn(j)))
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
        assert_eq!(super::graph::cyclic_orders_text(6), "120");
        assert_eq!(super::graph::cyclic_orders_text(13), "4.79e8");
    }
}
