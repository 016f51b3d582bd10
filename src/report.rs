//! `report.html`: one self-contained page with a run's pictures and numbers.

use crate::summary::Summary;
use engine::plot::escape;
use std::fmt::Write;

fn row(out: &mut String, key: &str, value: String) {
    let _ = write!(
        out,
        "<tr><th>{}</th><td>{}</td></tr>",
        escape(key),
        escape(&value)
    );
}

fn list(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The page: the key numbers of `summary` and every SVG picture inline.
pub fn report_html(summary: &Summary, pictures: &[(String, String)]) -> String {
    let mut t = String::new();
    let s = summary;
    row(&mut t, "config", s.config.path.clone());
    row(
        &mut t,
        "motifs, ε, time scale",
        format!(
            "{}, {:e}, {:.4} s per model unit",
            s.network.n, s.network.epsilon, s.network.time_scale_s
        ),
    );
    row(&mut t, "teacher order", format!("{:?}", s.teacher.order));
    row(
        &mut t,
        "teacher durations (s)",
        list(&s.teacher.durations_s, 4),
    );
    row(
        &mut t,
        "teacher period (s)",
        format!("{:.4}", s.teacher.period_s),
    );
    if let (Some(l), Some(r), Some(tm)) = (&s.learner, &s.rewiring, &s.timing) {
        row(
            &mut t,
            "learner order",
            format!(
                "{:?} ({})",
                l.order,
                if r.converged {
                    "the teacher's"
                } else {
                    "not the teacher's"
                }
            ),
        );
        row(
            &mut t,
            "rewiring iterations (bound n−1)",
            format!("{:?} ({})", r.iterations, r.bound),
        );
        row(
            &mut t,
            "edges found per iteration",
            format!("{:?}", r.edges_found),
        );
        row(
            &mut t,
            "learner durations (s)",
            l.durations_s.as_ref().map_or("—".into(), |d| list(d, 4)),
        );
        row(
            &mut t,
            "duration errors",
            l.duration_errors
                .as_ref()
                .map_or("—".into(), |d| list(d, 6)),
        );
        row(
            &mut t,
            "κ (per model unit), measured decay",
            format!("{:?}, {:?}", tm.kappa, tm.measured_decay_rate),
        );
        row(
            &mut t,
            "max |γ − α|, periods to 1e-3",
            format!("{:.3e}, {:?}", tm.max_gamma_error, tm.periods_to_1e_3),
        );
    }
    for (label, value) in &s.backend_report {
        row(&mut t, label, value.clone());
    }
    if let Some(r) = &s.recording {
        row(&mut t, "recording", format!("{} — {}", r.file, r.why));
    }
    let mut html = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>mimic: {}</title><style>body{{font-family:sans-serif;max-width:1150px;margin:2em auto;color:#222}}table{{border-collapse:collapse}}th,td{{text-align:left;padding:4px 10px;border-bottom:1px solid #ddd;vertical-align:top}}th{{width:18em}}figure{{margin:2em 0}}svg{{max-width:100%;height:auto}}</style></head><body><h1>mimic run: {}</h1><table>{t}</table>",
        escape(&s.config.path),
        escape(&s.config.path)
    );
    for (name, svg) in pictures {
        let _ = write!(
            html,
            "<figure>{svg}<figcaption>{}</figcaption></figure>",
            escape(name)
        );
    }
    html.push_str("<p>Numbers in full: summary.json; data: the CSV and WAV files beside this page.</p></body></html>\n");
    html
}
