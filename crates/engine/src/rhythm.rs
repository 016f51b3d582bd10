//! The rhythm of a segmented performance: its cycle, robust durations, and the cycles that do
//! not fit it.
//!
//! A take of a real performance is imperfect: a note skipped, two neighbours swapped, one held
//! twice as long, a flicker at a hand-over. The order is the cycle the *majority* of hand-overs
//! follow (each motif's most frequent successor); every hand-over against it is an
//! out-of-cycle event. A cycle (from one start of the first motif to the next) that is not the
//! n motifs in that order, or in which a motif lasts more than [`STRETCH`] times (or less than
//! 1/[`STRETCH`] of) its median, is set aside and listed with what happened. Durations are the
//! **medians** over the cycles kept (a mistake moves a median by at most one rank), with each
//! motif's spread (1.4826 × the median absolute deviation, the standard deviation for Gaussian
//! timing) and the tempo drift over the take (the least-squares trend of the kept cycles'
//! periods).

use crate::plugin::Segment;

/// A motif's on-time this many times its median (or below its inverse) sets its cycle aside.
pub const STRETCH: f64 = 1.5;

/// A cycle set aside, and why.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SetAside {
    /// The cycle's number in the take (1 = the first complete one).
    pub cycle: usize,
    /// When it started, s.
    pub start_s: f64,
    /// Its period, s.
    pub period_s: f64,
    /// What happened, in words: "motif 3 skipped", "motifs 4 and 5 swapped", "motif 2
    /// repeated", "motif 6 held 2.0× its median".
    pub what: String,
}

/// A hand-over against the cycle.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OutOfCycle {
    /// When, s.
    pub t_s: f64,
    /// The motif that ended (1-based).
    pub after: usize,
    /// The motif that came (1-based).
    pub came: usize,
    /// The motif the cycle has next (1-based).
    pub expected: usize,
}

/// What a take's segments show (see the module docs).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Rhythm {
    /// The cycle, 1-based, from motif 1.
    pub order: Vec<usize>,
    /// The median on-time per motif over the cycles kept, s.
    pub durations_s: Vec<f64>,
    /// Each motif's spread over the cycles kept (1.4826 × MAD), s.
    pub spread_s: Vec<f64>,
    /// How the durations are estimated.
    pub estimate: &'static str,
    /// Complete cycles in the take.
    pub cycles: usize,
    /// The cycles kept.
    pub cycles_kept: usize,
    /// The cycles set aside.
    pub set_aside: Vec<SetAside>,
    /// The hand-overs against the cycle.
    pub out_of_cycle: Vec<OutOfCycle>,
    /// The kept cycles' periods, s, by cycle number (for the picture).
    pub periods_s: Vec<(usize, f64)>,
    /// Per motif, its on-times in the cycles kept, (cycle number, s) (for the picture).
    #[serde(skip)]
    pub on_times_s: Vec<Vec<(usize, f64)>>,
    /// The tempo drift over the take: the trend of the period from the first kept cycle to the
    /// last, relative to the median period (+0.08: the last cycles 8 % slower).
    pub tempo_drift: f64,
}

/// The rhythm of `segments` (0-based motifs, in time order) of `n` motifs; the first and last
/// segment are taken as cut by the take's ends.
///
/// ```
/// use engine::plugin::Segment;
/// // 1 → 2 → 3, each 2 s, for six cycles; motif 2 held 4 s once, and a flicker to 3 at t = 5.
/// let mut segs = Vec::new();
/// let mut t = 0.0;
/// for c in 0..6 {
///     for m in 0..3 {
///         let d = if c == 3 && m == 1 { 4.0 } else { 2.0 };
///         segs.push(Segment { motif: m, start_s: t, end_s: t + d });
///         t += d;
///     }
/// }
/// let r = engine::rhythm::rhythm(&segs, 3).unwrap();
/// assert_eq!(r.order, vec![1, 2, 3]);
/// assert_eq!(r.durations_s, vec![2.0, 2.0, 2.0]);
/// assert_eq!(r.set_aside.len(), 1);
/// assert!(r.set_aside[0].what.contains("motif 2 held 2.0×"), "{:?}", r.set_aside);
/// ```
///
/// # Errors
/// A motif never on, successors that do not make one cycle through all n, fewer than two
/// complete cycles that fit.
pub fn rhythm(segments: &[Segment], n: usize) -> Result<Rhythm, String> {
    if let Some(j) = (0..n).find(|&j| !segments.iter().any(|s| s.motif == j)) {
        return Err(format!("motif {} is never on", j + 1));
    }
    // Each motif's most frequent successor (ties: the first seen).
    let mut counts = vec![vec![0usize; n]; n];
    let mut first_seen = vec![vec![usize::MAX; n]; n];
    for (k, w) in segments.windows(2).enumerate() {
        let (a, b) = (w[0].motif, w[1].motif);
        counts[a][b] += 1;
        first_seen[a][b] = first_seen[a][b].min(k);
    }
    let next: Vec<Option<usize>> = (0..n)
        .map(|a| {
            (0..n).filter(|&b| counts[a][b] > 0).max_by(|&b, &c| {
                counts[a][b]
                    .cmp(&counts[a][c])
                    .then(first_seen[a][c].cmp(&first_seen[a][b]))
            })
        })
        .collect();
    let mut order = vec![0usize];
    while order.len() < n {
        match next[*order.last().unwrap_or(&0)] {
            Some(k) if !order.contains(&k) => order.push(k),
            _ => {
                return Err(format!(
                    "the hand-overs do not pass through all {n} motifs in one cycle (each motif's most frequent successor, from motif 1: {})",
                    order
                        .iter()
                        .map(|m| (m + 1).to_string())
                        .collect::<Vec<_>>()
                        .join(" → ")
                ));
            }
        }
    }
    if next[order[n - 1]] != Some(0) {
        return Err(format!(
            "the hand-overs do not return to motif 1 after motif {}",
            order[n - 1] + 1
        ));
    }
    let successor = |m: usize| order[(order.iter().position(|&o| o == m).unwrap_or(0) + 1) % n];
    let out_of_cycle = segments
        .windows(2)
        .filter(|w| w[1].motif != successor(w[0].motif))
        .map(|w| OutOfCycle {
            t_s: w[1].start_s,
            after: w[0].motif + 1,
            came: w[1].motif + 1,
            expected: successor(w[0].motif) + 1,
        })
        .collect();
    // Complete cycles: from a start of motif 1 to the next, after the take's cut first
    // segment (the cut last one can only close a cycle).
    let starts: Vec<usize> = (1..segments.len())
        .filter(|&k| segments[k].motif == 0)
        .collect();
    let cycles: Vec<&[Segment]> = starts.windows(2).map(|w| &segments[w[0]..w[1]]).collect();
    let fits = |c: &[Segment]| c.len() == n && c.iter().zip(&order).all(|(s, &m)| s.motif == m);
    let mut on_times = vec![Vec::new(); n];
    for c in cycles.iter().filter(|c| fits(c)) {
        for s in *c {
            on_times[s.motif].push(s.end_s - s.start_s);
        }
    }
    let first_medians: Vec<f64> = on_times.iter().map(|v| median(v)).collect();
    let mut set_aside = Vec::new();
    let mut kept = Vec::new();
    for (k, c) in cycles.iter().enumerate() {
        let what = if fits(c) {
            c.iter().find_map(|s| {
                let ratio = (s.end_s - s.start_s) / first_medians[s.motif];
                (!(1.0 / STRETCH..=STRETCH).contains(&ratio))
                    .then(|| format!("motif {} held {ratio:.1}× its median", s.motif + 1))
            })
        } else {
            Some(misfit(c, &order))
        };
        match what {
            Some(what) => set_aside.push(SetAside {
                cycle: k + 1,
                start_s: c[0].start_s,
                period_s: c.iter().map(|s| s.end_s - s.start_s).sum(),
                what,
            }),
            None => kept.push((k + 1, *c)),
        }
    }
    if kept.len() < 2 {
        return Err(format!(
            "shows {} complete cycle(s) that fit the cycle {} ({} set aside), fewer than two periods of its {n} motifs: a take needs at least two periods",
            kept.len(),
            order
                .iter()
                .map(|m| (m + 1).to_string())
                .collect::<Vec<_>>()
                .join(" → "),
            set_aside.len()
        ));
    }
    let mut on_times = vec![Vec::new(); n];
    let mut on_times_s = vec![Vec::new(); n];
    for (k, c) in &kept {
        for s in *c {
            on_times[s.motif].push(s.end_s - s.start_s);
            on_times_s[s.motif].push((*k, s.end_s - s.start_s));
        }
    }
    let durations_s: Vec<f64> = on_times.iter().map(|v| median(v)).collect();
    let spread_s = on_times
        .iter()
        .zip(&durations_s)
        .map(|(v, m)| 1.4826 * median(&v.iter().map(|d| (d - m).abs()).collect::<Vec<_>>()))
        .collect();
    let periods_s: Vec<(usize, f64)> = kept
        .iter()
        .map(|(k, c)| (*k, c.iter().map(|s| s.end_s - s.start_s).sum()))
        .collect();
    let tempo_drift = drift(&periods_s);
    Ok(Rhythm {
        order: order.iter().map(|m| m + 1).collect(),
        durations_s,
        spread_s,
        estimate: "median over the cycles kept",
        cycles: cycles.len(),
        cycles_kept: kept.len(),
        set_aside,
        out_of_cycle,
        periods_s,
        on_times_s,
        tempo_drift,
    })
}

impl Rhythm {
    /// Two charts of the take: each cycle's period with the set-aside cycles marked and the
    /// drift's trend, and each motif's on-times over the cycles kept with its median.
    ///
    /// ```
    /// use engine::plugin::Segment;
    /// let segs: Vec<Segment> = (0..20)
    ///     .map(|k| Segment { motif: k % 3, start_s: k as f64, end_s: k as f64 + 1.0 })
    ///     .collect();
    /// let charts = engine::rhythm::rhythm(&segs, 3).unwrap().charts();
    /// assert_eq!(charts.len(), 2);
    /// assert_eq!(charts[1].series.len(), 6); // each motif's on-times and its median
    /// ```
    pub fn charts(&self) -> Vec<crate::plot::Chart> {
        use crate::plot::{Chart, Series, color};
        let n = self.durations_s.len();
        let kept = Series::dots("cycles kept", "#1f77b4", self.period_points());
        let aside = Series::dots(
            "set aside",
            "#d62728",
            self.set_aside
                .iter()
                .map(|a| (a.cycle as f64, a.period_s))
                .collect(),
        );
        let mut tempo = Chart {
            title: format!(
                "The take's tempo: period per cycle ({} of {} kept), drift {:+.1} % over the take",
                self.cycles_kept,
                self.cycles,
                100.0 * self.tempo_drift
            ),
            x_label: "cycle".into(),
            y_label: "period (s)".into(),
            series: vec![kept],
            ..Default::default()
        };
        if !self.set_aside.is_empty() {
            tempo.series.push(aside);
        }
        if let Some(trend) = self.trend_line() {
            tempo.series.push(Series::dashed("trend", "#7f7f7f", trend));
        }
        let (first, last) = (
            self.periods_s.first().map_or(1, |p| p.0) as f64,
            self.periods_s.last().map_or(1, |p| p.0) as f64,
        );
        let mut on = Chart {
            title: "On-time per motif over the cycles kept: median ± 1.4826·MAD, s".into(),
            x_label: "cycle".into(),
            y_label: "on-time (s)".into(),
            ..Default::default()
        };
        for m in 0..n {
            let c = color(m, n);
            on.series.push(Series::dots(
                format!(
                    "M{} {:.3}±{:.3}",
                    m + 1,
                    self.durations_s[m],
                    self.spread_s[m]
                ),
                c.clone(),
                self.on_times_s[m]
                    .iter()
                    .map(|&(k, d)| (k as f64, d))
                    .collect(),
            ));
            on.series.push(Series::dashed(
                "",
                c,
                vec![(first, self.durations_s[m]), (last, self.durations_s[m])],
            ));
        }
        vec![tempo, on]
    }

    fn period_points(&self) -> Vec<(f64, f64)> {
        self.periods_s.iter().map(|&(k, p)| (k as f64, p)).collect()
    }

    /// The least-squares line through the kept periods, at the first and last kept cycle.
    fn trend_line(&self) -> Option<Vec<(f64, f64)>> {
        let pts = self.period_points();
        if pts.len() < 2 {
            return None;
        }
        let k = pts.len() as f64;
        let (mx, my) = (
            pts.iter().map(|p| p.0).sum::<f64>() / k,
            pts.iter().map(|p| p.1).sum::<f64>() / k,
        );
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
        let at = |x: f64| (x, my + slope * (x - mx));
        Some(vec![at(pts[0].0), at(pts[pts.len() - 1].0)])
    }

    /// `picture` (a backend's SVG of what it recognised, if any) with [`Rhythm::charts`] under
    /// it, as one SVG document: what `seen.svg` holds.
    ///
    /// ```
    /// use engine::plugin::Segment;
    /// let segs: Vec<Segment> = (0..20)
    ///     .map(|k| Segment { motif: k % 3, start_s: k as f64, end_s: k as f64 + 1.0 })
    ///     .collect();
    /// let r = engine::rhythm::rhythm(&segs, 3).unwrap();
    /// let svg = r.drawn_under(Some(r#"<svg xmlns="http://www.w3.org/2000/svg" width="600" height="200"><text x="10" y="20">spectrogram</text></svg>"#));
    /// assert!(svg.contains("spectrogram") && svg.contains("period (s)"));
    /// assert!(engine::layout::check(&svg).is_empty(), "{:?}", engine::layout::check(&svg));
    /// ```
    pub fn drawn_under(&self, picture: Option<&str>) -> String {
        const PANEL: f64 = 260.0;
        let (inner, w0, h0) = picture.map_or((String::new(), 0.0, 0.0), split_svg);
        let width = w0.max(760.0);
        let charts = self.charts();
        let height = h0 + PANEL * charts.len() as f64;
        let mut svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>{inner}"#
        );
        for (k, c) in charts.iter().enumerate() {
            c.render_into(&mut svg, 0.0, h0 + k as f64 * PANEL, width, PANEL);
        }
        svg.push_str("</svg>\n");
        svg
    }
}

/// The content of an SVG document between its root tags, and the root's width and height.
fn split_svg(svg: &str) -> (String, f64, f64) {
    let Some(open) = svg.find("<svg") else {
        return (String::new(), 0.0, 0.0);
    };
    let Some(close) = svg[open..].find('>').map(|k| open + k) else {
        return (String::new(), 0.0, 0.0);
    };
    let tag = &svg[open..close];
    let attr = |name: &str| {
        let key = format!(" {name}=\"");
        tag.find(&key)
            .and_then(|k| {
                let rest = &tag[k + key.len()..];
                rest[..rest.find('"')?].parse::<f64>().ok()
            })
            .unwrap_or(0.0)
    };
    let end = svg.rfind("</svg>").unwrap_or(svg.len()).max(close + 1);
    (
        svg[close + 1..end].to_string(),
        attr("width"),
        attr("height"),
    )
}

/// What is wrong with a cycle that is not the n motifs in order.
fn misfit(c: &[Segment], order: &[usize]) -> String {
    let n = order.len();
    let seen: Vec<usize> = c.iter().map(|s| s.motif).collect();
    let name = |m: usize| (m + 1).to_string();
    let missing: Vec<usize> = order
        .iter()
        .copied()
        .filter(|m| !seen.contains(m))
        .collect();
    let repeated: Vec<usize> = order
        .iter()
        .copied()
        .filter(|m| seen.iter().filter(|s| *s == m).count() > 1)
        .collect();
    if seen.len() == n && missing.is_empty() {
        let wrong: Vec<usize> = (0..n).filter(|&k| seen[k] != order[k]).collect();
        if wrong.len() == 2 && wrong[1] == wrong[0] + 1 {
            return format!(
                "motifs {} and {} swapped",
                name(order[wrong[0]]),
                name(order[wrong[1]])
            );
        }
        return format!(
            "out of order: {}",
            seen.iter()
                .map(|m| name(*m))
                .collect::<Vec<_>>()
                .join(" → ")
        );
    }
    let mut parts = Vec::new();
    if !missing.is_empty() {
        let list: Vec<String> = missing.iter().map(|m| name(*m)).collect();
        parts.push(format!("motif {} skipped", list.join(", ")));
    }
    if !repeated.is_empty() {
        let list: Vec<String> = repeated.iter().map(|m| name(*m)).collect();
        parts.push(format!("motif {} repeated", list.join(", ")));
    }
    if parts.is_empty() {
        parts.push(format!(
            "out of order: {}",
            seen.iter()
                .map(|m| name(*m))
                .collect::<Vec<_>>()
                .join(" → ")
        ));
    }
    parts.join(", ")
}

pub use learning::noise::median;

/// The least-squares trend of the periods over the cycles, from the first to the last,
/// relative to the median period.
fn drift(periods: &[(usize, f64)]) -> f64 {
    if periods.len() < 2 {
        return 0.0;
    }
    let k = periods.len() as f64;
    let mx = periods.iter().map(|p| p.0 as f64).sum::<f64>() / k;
    let my = periods.iter().map(|p| p.1).sum::<f64>() / k;
    let sxy: f64 = periods.iter().map(|p| (p.0 as f64 - mx) * (p.1 - my)).sum();
    let sxx: f64 = periods.iter().map(|p| (p.0 as f64 - mx).powi(2)).sum();
    let span = (periods[periods.len() - 1].0 - periods[0].0) as f64;
    let med = median(&periods.iter().map(|p| p.1).collect::<Vec<_>>());
    if sxx > 0.0 && med > 0.0 {
        sxy / sxx * span / med
    } else {
        0.0
    }
}

/// Segment an activity estimate into motifs: the loudest motif per frame, each switch dated
/// between frames where the two motifs' amplitudes cross (linear interpolation: sub-hop
/// precision), runs shorter than `min_s` merged into their neighbours (clicks, noise), and
/// silent frames (all below `floor`) attached to the running motif.
///
/// ```
/// // Two motifs handing over at t = 1.05 (their amplitudes cross between frames 1.0 and 1.1).
/// let mut trace = wlc::ActivityTrace::default();
/// for k in 0..21 {
///     let t = 0.1 * k as f64;
///     trace.t.push(t);
///     trace.x.push(if t < 1.05 { vec![0.9, 0.05] } else { vec![0.05, 0.9] });
/// }
/// let segs = engine::rhythm::segments(&trace, 0.1, 0.03);
/// assert_eq!(segs.len(), 2);
/// assert!((segs[0].end_s - 1.05).abs() < 1e-9 && segs[1].motif == 1);
/// ```
pub fn segments(trace: &wlc::ActivityTrace, floor: f64, min_s: f64) -> Vec<Segment> {
    let mut segs: Vec<Segment> = Vec::new();
    for (k, x) in trace.x.iter().enumerate() {
        let t = trace.t[k];
        let w = wlc::argmax(x);
        if x[w] < floor {
            if let Some(s) = segs.last_mut() {
                s.end_s = t;
            }
            continue;
        }
        match segs.last_mut() {
            Some(s) if s.motif == w => s.end_s = t,
            Some(s) => {
                let m = s.motif;
                let (da, db) = (trace.x[k - 1][w] - trace.x[k - 1][m], x[w] - x[m]);
                let tc = if da < 0.0 && db > da {
                    trace.t[k - 1] + (t - trace.t[k - 1]) * (-da) / (db - da)
                } else {
                    t
                };
                s.end_s = tc;
                segs.push(Segment {
                    motif: w,
                    start_s: tc,
                    end_s: t,
                });
            }
            None => segs.push(Segment {
                motif: w,
                start_s: t,
                end_s: t,
            }),
        }
    }
    // Merge short runs into the previous segment, then fuse equal neighbours.
    let mut out: Vec<Segment> = Vec::new();
    for s in segs {
        match out.last_mut() {
            Some(prev) if s.end_s - s.start_s < min_s || prev.motif == s.motif => {
                prev.end_s = s.end_s
            }
            _ => out.push(s),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn take(pattern: &[(usize, f64)]) -> Vec<Segment> {
        let mut t = 0.0;
        pattern
            .iter()
            .map(|&(m, d)| {
                let s = Segment {
                    motif: m,
                    start_s: t,
                    end_s: t + d,
                };
                t += d;
                s
            })
            .collect()
    }

    /// A melody of 4 notes over 8 cycles with one skip, one swap and one held note: the three
    /// cycles are set aside with what happened, and the durations are the clean ones.
    #[test]
    fn mistakes_are_set_aside_and_named() {
        let notes = [(0, 1.0), (1, 0.5), (2, 0.75), (3, 1.25)];
        let mut pattern = vec![(3, 0.6)];
        for c in 0..8 {
            let mut cycle = notes.to_vec();
            match c {
                2 => {
                    cycle.remove(2);
                }
                4 => cycle.swap(1, 2),
                6 => cycle[3].1 *= 2.0,
                _ => {}
            }
            pattern.extend(cycle);
        }
        pattern.push((0, 0.3));
        let r = rhythm(&take(&pattern), 4).unwrap();
        assert_eq!(r.order, vec![1, 2, 3, 4]);
        assert_eq!(r.durations_s, vec![1.0, 0.5, 0.75, 1.25]);
        let what: Vec<&str> = r.set_aside.iter().map(|s| s.what.as_str()).collect();
        assert_eq!(
            what,
            vec![
                "motif 3 skipped",
                "motifs 2 and 3 swapped",
                "motif 4 held 2.0× its median"
            ]
        );
        assert_eq!(r.cycles_kept, 5);
        assert!(r.out_of_cycle.len() >= 3);
        assert!(r.tempo_drift.abs() < 1e-12);
    }

    #[test]
    fn a_steady_slowing_is_measured_as_drift() {
        let mut pattern = vec![(2, 0.5)];
        for c in 0..10 {
            let s = 1.0 + 0.01 * c as f64;
            pattern.extend([(0, s), (1, 2.0 * s), (2, 3.0 * s)]);
        }
        pattern.push((0, 0.5));
        let r = rhythm(&take(&pattern), 3).unwrap();
        // 9 % slower from the first cycle to the last, relative to the median (1.045 × 6 s).
        assert!(
            (r.tempo_drift - 0.09 / 1.045).abs() < 1e-9,
            "{}",
            r.tempo_drift
        );
    }
}
