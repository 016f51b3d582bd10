//! (Tests.) The layout of every picture at every network size a user meets (n = 3 … 50): each text
//! inside the picture, no two legend entries on top of each other, no legend over a plot, no
//! caption over a node (`engine::layout::check`). The data is synthetic but shaped like a
//! run's: WLC-like switching, γ that dips far below 0 while rewiring, a learner that overshoots.

use crate::figures::{self, TimeUnit};
use crate::recorder::Recording;
use learning::{IterationReport, Phase};
use wlc::Switch;

const SIZES: [usize; 6] = [3, 6, 13, 25, 40, 50];

/// n neurons taking turns, each on for 1 + (j mod 3) time units, over `periods` periods.
fn recording(n: usize, periods: usize, peak: f64) -> Recording {
    let mut rec = Recording {
        max_x: peak,
        min_x: 1e-4,
        ..Default::default()
    };
    let mut t = 0.0;
    for k in 0..n * periods {
        let j = k % n;
        let on = 1.0 + (j % 3) as f64;
        for s in 0..10 {
            let tt = t + on * s as f64 / 10.0;
            let mut x = vec![1e-4; n];
            x[j] = if k == 0 { peak } else { 1.0 };
            rec.trace.t.push(tt);
            rec.trace.x.push(x);
        }
        t += on;
        rec.switches.push(Switch {
            t,
            from: j,
            to: (j + 1) % n,
        });
    }
    rec
}

fn reports(n: usize) -> Vec<IterationReport> {
    (1..=4)
        .map(|k| IterationReport {
            iteration: k,
            phase: Phase::Rewiring { iteration: k },
            t_start: k as f64,
            t_end: k as f64 + 1.0,
            sigma: (0..n).map(|j| (j + k) % n).collect(),
            fits: Vec::new(),
            newly_found: vec![(0, k % n)],
            confirmed_before: (1..k.min(n)).map(|j| (j, (j + 1) % n)).collect(),
            wrong: (k..n).map(|j| (j, (j + 2) % n)).collect(),
        })
        .collect()
}

fn assert_clean(name: &str, n: usize, svg: &str) {
    let problems = engine::layout::check(svg);
    assert!(
        problems.is_empty(),
        "{name} at n = {n}:\n{}",
        problems.join("\n")
    );
}

#[test]
fn every_picture_is_laid_out_cleanly_from_3_to_50_neurons() {
    for n in SIZES {
        let teacher = recording(n, 3, 1.0);
        let learner = recording(n, 3, 2.3);
        let alpha: Vec<f64> = (0..n).map(|j| 0.1 + 0.8 * j as f64 / n as f64).collect();
        let order: Vec<usize> = (1..=n).rev().collect();
        let times: Vec<f64> = (0..200).map(|k| k as f64).collect();
        let gamma: Vec<Vec<f64>> = times
            .iter()
            .map(|&t| {
                alpha
                    .iter()
                    .map(|a| a - 7.5 * (-t / 20.0f64).exp())
                    .collect()
            })
            .collect();
        for unit in [TimeUnit::Seconds, TimeUnit::Model] {
            assert_clean(
                "activity.svg",
                n,
                &figures::activity_svg(&teacher, n, "teacher activity: order 1 → 2", unit),
            );
            assert_clean(
                "learning.svg",
                n,
                &figures::learning_svg(
                    &times,
                    &gamma,
                    &alpha,
                    Some(0.05),
                    2.0 * n as f64,
                    (&teacher, &learner),
                    unit,
                ),
            );
        }
        assert_clean("network.svg", n, &figures::network_svg(&order, &alpha));
        let curve: Vec<(f64, f64)> = (1..20)
            .map(|k| (0.05 * k as f64, 10.0 / (1.0 - 0.05 * k as f64)))
            .collect();
        let dots: Vec<(f64, f64)> = alpha.iter().map(|&a| (a, 10.0 / (1.0 - a))).collect();
        assert_clean(
            "durations.svg",
            n,
            &figures::durations_svg(&curve, &dots, 1e-4, TimeUnit::Model),
        );
        assert_clean("graph.svg", n, &figures::graph_svg(n, &reports(n)));
    }
}

/// The check is not blind: squeezing a legend's rows together, as a careless change to the
/// chart code would, is reported with the entries that collide.
#[test]
fn a_deliberately_overlapping_legend_fails_the_check() {
    let svg = figures::activity_svg(&recording(6, 2, 1.0), 6, "teacher", TimeUnit::Model);
    // Rows are 16 px apart: move every legend entry's y up by 10 px per row.
    let squeezed = squeeze_legend(&svg, 10.0);
    let problems = engine::layout::check(&squeezed);
    assert!(
        problems
            .iter()
            .any(|p| p.contains("legend entries") && p.contains("overlap")),
        "{problems:?}"
    );
}

/// Shift the k-th legend entry of each panel up by `k × step` px.
fn squeeze_legend(svg: &str, step: f64) -> String {
    let mut out = String::new();
    let mut rest = svg;
    let mut k = 0usize;
    let mut last_y: Option<f64> = None;
    while let Some(at) = rest.find(r#"<g class="legend-entry">"#) {
        out.push_str(&rest[..at]);
        let end = rest[at..].find("</g>").unwrap() + at + 4;
        let entry = &rest[at..end];
        let y = attr(entry, "y=\"").unwrap_or(0.0);
        k = match last_y {
            Some(prev) if y > prev => k + 1,
            _ => 0,
        };
        last_y = Some(y);
        let shift = k as f64 * step;
        out.push_str(&shift_y(entry, shift));
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

fn attr(s: &str, key: &str) -> Option<f64> {
    let at = s.find(key)? + key.len();
    s[at..].split('"').next()?.parse().ok()
}

fn shift_y(entry: &str, shift: f64) -> String {
    let mut out = entry.to_string();
    for key in [" y1=\"", " y2=\"", " y=\"", " cy=\""] {
        let mut from = 0;
        while let Some(at) = out[from..].find(key) {
            let start = from + at + key.len();
            let end = start + out[start..].find('"').unwrap();
            let v: f64 = out[start..end].parse().unwrap();
            let moved = format!("{:.1}", v - shift);
            out.replace_range(start..end, &moved);
            from = start + moved.len();
        }
    }
    out
}

/// The pictures the README shows.
#[test]
fn the_readme_pictures_are_laid_out_cleanly() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/img");
    let checked = engine::layout::check_folder(&dir).unwrap();
    for (path, problems) in &checked {
        assert!(
            problems.is_empty(),
            "{}:\n{}",
            path.display(),
            problems.join("\n")
        );
    }
    let seen = checked.len();
    assert!(seen >= 5, "{seen} pictures in docs/img");
}
