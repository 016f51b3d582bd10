//! `learning.svg` (the learning of the temporal pattern, paper Fig. 3) and `durations.svg`
//! (the on-time law).

use super::{TimeUnit, activity_chart};
use crate::recorder::Recording;
use engine::plot::{self, Chart, Series, color, figure};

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

/// The segment of slope −κ (in ln) laid on the error curve where it decays: it ends where the
/// error first comes within 2× of its floor (the smallest error of the run's last tenth:
/// sampling or noise, where the exponential decay stops) and runs back at most 60 % of that
/// time or 30/κ. Anchored on the data, so it sits on the curve it describes.
fn kappa_guide(norm: &[(f64, f64)], kappa: f64) -> Option<Vec<(f64, f64)>> {
    let &(t_last, _) = norm.last()?;
    let tail_from = t_last * 0.9;
    let floor = norm
        .iter()
        .filter(|p| p.0 >= tail_from)
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min);
    let &(t_b, e_b) = norm.iter().find(|p| p.1 <= 2.0 * floor)?;
    let span = (t_b * 0.6).min(30.0 / kappa.max(1e-12));
    (span > 0.0 && kappa > 0.0).then(|| vec![(t_b - span, e_b * (kappa * span).exp()), (t_b, e_b)])
}

/// `learning.svg`, like the paper's Fig. 3: γ(t) converging to α (dashed) over the whole range
/// γ takes, the error ‖γ − α‖₂ (Definition 2) and max_j |γ_j − α_j| on a log scale with the
/// slope −κ drawn, and teacher vs learner activity.
pub fn learning_svg(
    times: &[f64],
    gamma: &[Vec<f64>],
    alpha: &[f64],
    kappa_per_s: Option<f64>,
    period: f64,
    (teacher, learner): (&Recording, &Recording),
    unit: TimeUnit,
) -> String {
    let n = alpha.len();
    let end = times.last().copied().unwrap_or(0.0);
    // Multiples of the teacher's period T on every time axis: the paper reads its Fig. 3 in
    // periods ("all γ in (0, 1) after about 1.5 T").
    let marks = plot::period_marks(period, end, 12);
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
    if let Some(k) = kappa_per_s
        && let Some(guide) = kappa_guide(&norm, k)
    {
        b_series.push(Series::dashed("slope −κ", "#d62728", guide));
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
    d.y_label = "activity y".into();
    for (j, s) in d.series.iter_mut().enumerate() {
        s.label = format!("y{}", j + 1);
    }
    let mut panels = [a, b, c, d];
    for p in &mut panels {
        p.x_marks.clone_from(&marks);
    }
    figure(&panels, 1100.0, 300.0)
}

/// `durations.svg`: a neuron's on-time against its coupling α for the run's ε (the curve: a
/// network with every α_j = α, measured by `wlc::measure_durations` at the couplings of
/// `rhythm::on_time_grid` as `mimic durations` does, joined by the monotone cubic through them),
/// and the run's own neurons (α_j, T_j) as dots, each named by its neuron.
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
            Series::line("every α_j = α", "#222", monotone_cubic(curve, 16)),
            Series::dots("this teacher", "#d62728", neurons.to_vec()),
        ],
        notes: dot_names(neurons),
        y_include: Some((0.0, 0.0)),
        ..Default::default()
    };
    figure(&[chart], 900.0, 380.0)
}

/// A note naming each dot by its neuron (1-based); dots that coincide (α within 0.005, T
/// within 2 %) share one note, "6, 13", so that names never print over each other.
fn dot_names(neurons: &[(f64, f64)]) -> Vec<plot::Note> {
    let mut notes: Vec<plot::Note> = Vec::new();
    for (j, &(x, y)) in neurons.iter().enumerate() {
        let same =
            |n: &&mut plot::Note| (n.x - x).abs() < 0.005 && (n.y - y).abs() <= 0.02 * y.abs();
        match notes.iter_mut().find(|n| same(n)) {
            Some(note) => note.text.push_str(&format!(", {}", j + 1)),
            None => notes.push(plot::Note {
                x,
                y,
                text: format!("{}", j + 1),
            }),
        }
    }
    notes
}

/// The monotone cubic (Fritsch–Carlson) through `knots` (x increasing, y monotone), `per`
/// points per interval: smooth, through every knot, and without the overshoot of a plain
/// spline, so the drawn law is monotone where the measured one is.
fn monotone_cubic(knots: &[(f64, f64)], per: usize) -> Vec<(f64, f64)> {
    let m = knots.len();
    if m < 3 {
        return knots.to_vec();
    }
    let h: Vec<f64> = knots.windows(2).map(|w| w[1].0 - w[0].0).collect();
    let delta: Vec<f64> = knots
        .windows(2)
        .zip(&h)
        .map(|(w, h)| (w[1].1 - w[0].1) / h)
        .collect();
    let mut slope = vec![0.0; m];
    slope[0] = delta[0];
    slope[m - 1] = delta[m - 2];
    for k in 1..m - 1 {
        slope[k] = if delta[k - 1] * delta[k] <= 0.0 {
            0.0
        } else {
            // The weighted harmonic mean keeps each piece monotone.
            let (w1, w2) = (2.0 * h[k] + h[k - 1], h[k] + 2.0 * h[k - 1]);
            (w1 + w2) / (w1 / delta[k - 1] + w2 / delta[k])
        };
    }
    let mut out = Vec::with_capacity((m - 1) * per + 1);
    for k in 0..m - 1 {
        let ((x0, y0), (x1, y1)) = (knots[k], knots[k + 1]);
        for i in 0..per {
            let u = i as f64 / per as f64;
            let (h00, h10) = (
                2.0 * u.powi(3) - 3.0 * u * u + 1.0,
                u.powi(3) - 2.0 * u * u + u,
            );
            let (h01, h11) = (-2.0 * u.powi(3) + 3.0 * u * u, u.powi(3) - u * u);
            let y = h00 * y0 + h10 * h[k] * slope[k] + h01 * y1 + h11 * h[k] * slope[k + 1];
            out.push((x0 + u * (x1 - x0), y));
        }
    }
    out.extend(knots.last());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An error decaying as e^(−κt) to a floor of 1e-6 at t ≈ 138: the guide ends on the curve
    /// where it meets the floor and lies on the curve all along (within 1 %).
    #[test]
    fn the_kappa_guide_lies_on_the_decay() {
        let kappa = 0.1;
        let norm: Vec<(f64, f64)> = (0..=400)
            .map(|k| {
                let t = k as f64 * 0.5;
                (t, (-kappa * t).exp().max(1e-6))
            })
            .collect();
        let guide = kappa_guide(&norm, kappa).unwrap();
        for &(t, e) in &guide {
            let on_curve = (-kappa * t).exp().max(1e-6);
            assert!(
                (e / on_curve - 1.0).abs() < 0.01,
                "guide at t = {t}: {e} vs {on_curve}"
            );
        }
        assert!(
            guide[1].0 < 138.2,
            "the guide ends where the floor starts: {guide:?}"
        );
    }

    #[test]
    fn the_drawn_law_is_smooth_monotone_and_through_every_knot() {
        let knots: Vec<(f64, f64)> = crate::rhythm::on_time_grid()
            .into_iter()
            .map(|a| (a, 10.0 / (1.0 - a)))
            .collect();
        let drawn = monotone_cubic(&knots, 16);
        assert!(
            drawn
                .windows(2)
                .all(|w| w[1].0 > w[0].0 && w[1].1 >= w[0].1)
        );
        for k in &knots {
            assert!(
                drawn
                    .iter()
                    .any(|p| (p.0 - k.0).abs() < 1e-12 && (p.1 - k.1).abs() < 1e-9)
            );
        }
    }

    #[test]
    fn coinciding_dots_share_one_name() {
        let notes = dot_names(&[(0.5, 16.0), (0.2, 11.0), (0.5, 16.1)]);
        let texts: Vec<&str> = notes.iter().map(|n| n.text.as_str()).collect();
        assert_eq!(texts, ["1, 3", "2"]);
    }
}
