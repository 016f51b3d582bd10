//! Motifs recognised from a robot's path: what a camera (or motion capture, or an odometry
//! export) sees of a teacher, read back into the order and durations of its motifs.
//!
//! 1. Speed v̂ and turn rate ω̂ at every sample, from Savitzky–Golay derivatives of x and y over
//!    ±0.5 s (at least ±3 samples).
//! 2. The motif table's commands grouped into classes that move alike (M1 and M2 of the flower
//!    both drive straight at 0.1 m/s): a path cannot tell the motifs of one class apart.
//! 3. A hidden Markov model over the classes — Gaussian emissions of (v̂, ω̂) around each class's
//!    command, with spreads estimated from the data (median absolute deviations), and a switch
//!    penalty — decoded by Viterbi into segments.
//! 4. Each switch dated to a fraction of the sampling period, where the two classes' likelihoods
//!    cross (linear interpolation between the two samples around the crossing); then short
//!    runs that are a blend of their neighbours dropped, and every switch re-dated by the two
//!    classes' motion models fitted to the raw positions around it (`refine_switches`): where
//!    the derivatives' likelihoods cross is biased towards the slower motif when the two move
//!    at different speeds.
//! 5. The cycle of segments (the shortest period of the class sequence, seen at least twice)
//!    mapped onto the motifs: the k-th segment of a class in the cycle becomes that class's k-th
//!    motif, in the table's order; each position's duration is the median over the periods.
//!    A class with fewer segments per period than motifs (alike
//!    motifs that follow each other, as the zigzag's two straights) has its longest segments
//!    split evenly between them.

use crate::config::RobotConfig;
use crate::curvature::Smoother;
use engine::plugin::{Recognised, Segment};
use std::path::Path;

/// The penalty (nats) of a switch in the Viterbi decoding: a new segment must be supported by
/// that much evidence over staying, a few samples' worth at the estimated spreads.
const SWITCH_PENALTY: f64 = 25.0;

/// The closest spacing of a path's samples, s (a 10 kHz camera or motion capture).
pub const MIN_PATH_STEP_S: f64 = 1e-4;
/// The widest, s.
pub const MAX_PATH_STEP_S: f64 = 60.0;

/// Half-width of the derivative window for recognition, s.
const RECOGNITION_HALF_WINDOW_S: f64 = 1.0;

/// Read a path CSV: header `t,x,y` (and optionally `heading`), t in seconds, evenly spaced and
/// increasing, x and y in metres.
///
/// ```
/// let file = std::env::temp_dir().join("mimic-doc-path.csv");
/// let rows: String = (0..20).map(|k| format!("{},{},0\n", k as f64 * 0.1, k as f64 * 0.01)).collect();
/// std::fs::write(&file, format!("t,x,y\n{rows}")).unwrap();
/// let path = motifs_robot::recognise::read_path(&file).unwrap();
/// assert_eq!((path.t.len(), path.points[3]), (20, (0.03, 0.0)));
/// std::fs::write(&file, "t,x,y\n0,0,0\n0.1,NaN,0\n").unwrap();
/// assert!(motifs_robot::recognise::read_path(&file).unwrap_err().contains(":3: x = \"NaN\""));
/// ```
///
/// # Errors
/// A file that cannot be read, another header, a value that is not a finite number, time that
/// does not advance evenly; each names the file and the line.
pub fn read_path(path: &Path) -> Result<SampledPath, String> {
    let name = path.display();
    let mut table = engine::table::Table::open(path, engine::input::TABLE_BYTES)?;
    let head = table.header().to_vec();
    if !(head.len() >= 3
        && head[..3] == ["t", "x", "y"]
        && (head.len() == 3 || head[3..] == ["heading"]))
    {
        return Err(format!(
            "{name}:1: the header is {:?}: expected t,x,y or t,x,y,heading (seconds, metres, radians)",
            head.join(",")
        ));
    }
    let columns = head.len();
    let (mut t, mut pts) = (Vec::new(), Vec::new());
    while let Some(row) = table.next_row()? {
        let line_no = row.line;
        if row.len() != columns {
            return Err(row.error(&format!(
                "has {} columns, expected {columns} ({})",
                row.len(),
                head.join(",")
            )));
        }
        let mut v = [0.0; 3];
        for (c, value) in v.iter_mut().enumerate() {
            *value = row.number(c, &head[c])?;
        }
        if columns == 4 {
            // Not used (the heading is read off the path), but a bad one is a bad file.
            row.number(3, "heading")?;
        }
        if let Some(&prev) = t.last() {
            if v[0] <= prev {
                return Err(format!(
                    "{name}:{line_no}: t = {} does not come after the previous t = {prev}: time must increase",
                    v[0]
                ));
            }
            let h: f64 = t.get(1).map_or(v[0] - prev, |t1: &f64| t1 - t[0]);
            if ((v[0] - prev) - h).abs() > 1e-6 * h + 1e-9 * v[0].abs() {
                return Err(format!(
                    "{name}:{line_no}: t jumps from {prev} to {}: samples must be evenly spaced ({h} s apart, as the first two); a gap or an uneven step",
                    v[0]
                ));
            }
        }
        t.push(v[0]);
        pts.push((v[1], v[2]));
    }
    if t.len() < 10 {
        return Err(format!(
            "{name}: has {} samples: a path needs at least two periods of its motifs",
            t.len()
        ));
    }
    // The recognition window spans ±1 s of samples: the spacing bounds its size.
    let h = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if !(MIN_PATH_STEP_S..=MAX_PATH_STEP_S).contains(&h) {
        return Err(format!(
            "{name}: its samples are {h:e} s apart: allowed {MIN_PATH_STEP_S} s (a 10 kHz camera) to {MAX_PATH_STEP_S} s"
        ));
    }
    Ok(SampledPath { t, points: pts })
}

/// A path sampled at even times: seconds and (x, y) metres.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledPath {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Positions, m.
    pub points: Vec<(f64, f64)>,
}

/// A class of motifs that move alike: their command and their numbers (0-based).
pub type LookAlike = (f64, f64, Vec<usize>);

/// What the cycle of segments says: order (1-based from motif 1), mean on-time per motif, and
/// the segments by motif.
type SeenCycle = (Vec<usize>, Vec<f64>, Vec<Segment>);

/// The classes of motifs that move alike: `(speed, turn rate, motifs)`, motifs 0-based in the
/// table's order.
pub fn look_alike_classes(cfg: &RobotConfig) -> Vec<LookAlike> {
    let mut classes: Vec<LookAlike> = Vec::new();
    for (m, c) in cfg.motifs.iter().enumerate() {
        let (v, w) = (c.speed.value(), c.turn_rate.value());
        match classes
            .iter_mut()
            .find(|k| (k.0 - v).abs() < 1e-9 && (k.1 - w).abs() < 1e-9)
        {
            Some(k) => k.2.push(m),
            None => classes.push((v, w, vec![m])),
        }
    }
    classes
}

/// Recognise the motifs of the path in `file` (see the module docs).
///
/// # Errors
/// As [`read_path`]; a path in which no motif of the table is seen, or whose segments follow
/// no cycle seen twice; each in words that name the file.
pub fn recognise(file: &Path, cfg: &RobotConfig) -> Result<Recognised, String> {
    let SampledPath { t, points: pts } = read_path(file)?;
    let name = file.display();
    let h = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let classes = look_alike_classes(cfg);
    // A short window (±0.5 s): D(t)'s smoothing (seconds wide) would blur each switch into a
    // stretch of in-between motion that decodes as a motif of its own; the noise it lets
    // through is what the Viterbi decoding averages over a segment.
    let half = ((RECOGNITION_HALF_WINDOW_S / h).round() as usize).max(3);
    if pts.len() < 2 * half + 2 {
        return Err(format!(
            "{name}: {} samples are fewer than the recognition window needs ({})",
            pts.len(),
            2 * half + 2
        ));
    }
    let (speed, turn) = motion(&pts, h, &Smoother::cubic(half));
    plausible_speed(&speed, &classes).map_err(|m| format!("{name}: {m}"))?;
    let spread = spreads(&speed, &turn, &classes);
    let ll = |k: usize, c: usize| -> f64 {
        let (v, w) = (classes[c].0, classes[c].1);
        -0.5 * (((speed[k] - v) / spread.0).powi(2) + ((turn[k] - w) / spread.1).powi(2))
    };
    let states = viterbi(pts.len(), classes.len(), &ll);
    // Runs, each switch dated where the two likelihoods cross.
    let mut runs: Vec<(usize, f64, f64)> = Vec::new();
    let mut start = t[0];
    for k in 1..states.len() {
        let (a, b) = (states[k - 1], states[k]);
        if a == b {
            continue;
        }
        let d = |j: usize| ll(j, b) - ll(j, a);
        let lo = k.saturating_sub(half).max(1);
        let hi = (k + half).min(states.len() - 1);
        let j = (lo..=hi)
            .find(|&j| d(j - 1) <= 0.0 && d(j) > 0.0)
            .unwrap_or(k);
        let (d0, d1) = (d(j - 1), d(j));
        let frac = if d1 > d0 { -d0 / (d1 - d0) } else { 0.5 };
        let at = (t[j - 1] + h * frac.clamp(0.0, 1.0)).max(start);
        runs.push((a, start, at));
        start = at;
    }
    runs.push((states[states.len() - 1], start, t[t.len() - 1]));
    let mut runs = merge_blurred(runs, 2.0 * half as f64 * h);
    // The derivative window is cut at the recording's ends, where a moment of another class
    // can be decoded; it would make the cut first (or last) motif count as complete.
    let window = 2.0 * half as f64 * h;
    while runs.len() > 2 && runs[0].2 - runs[0].1 < window {
        runs.remove(0);
        runs[0].1 = t[0];
    }
    while runs.len() > 2 && runs[runs.len() - 1].2 - runs[runs.len() - 1].1 < window {
        runs.pop();
        let last = runs.len() - 1;
        runs[last].2 = t[t.len() - 1];
    }
    let mut runs = drop_blends(runs, &t, &pts, &classes);
    refine_switches(&mut runs, &t, &pts, &classes);
    if runs.len() < 3 {
        return Err(format!(
            "{name}: the path is one motif class throughout ({}): no switch between motifs is seen, so there is no cycle to learn",
            class_name(&classes[runs[0].0])
        ));
    }
    let (order, durations_s, segments) =
        cycle(&runs, &classes, cfg.motifs.len()).map_err(|m| format!("{name}: {m}"))?;
    let picture = seen_picture(&t, &turn, &classes, &segments, cfg.motifs.len());
    // The take's rhythm over the motifs read: cycles set aside, spreads, drift. Where it reads
    // the same cycle, its medians over the cycles kept are the durations.
    let rhythm = engine::rhythm::rhythm(&segments, cfg.motifs.len())
        .ok()
        .filter(|r| r.order == order);
    let durations_s = rhythm
        .as_ref()
        .map_or(durations_s, |r| r.durations_s.clone());
    let mut heard = Recognised::new(file, order, durations_s, segments)
        .why(format!(
            "a path: segmented by speed and turn rate (spreads {:.2e} m/s, {:.2e} rad/s) into {} classes of motifs that move alike ({}); each segment of a class in the cycle is the class's next motif in table order (motifs that look alike cannot be told apart, so they may trade numbers); a WLC teacher is calibrated to the order and durations seen",
            spread.0,
            spread.1,
            classes.len(),
            classes
                .iter()
                .map(|c| format!(
                    "{}: {}",
                    class_name(c),
                    c.2.iter()
                        .map(|m| format!("M{}", m + 1))
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
                .collect::<Vec<_>>()
                .join("; ")
        ))
        .rate_hz(1.0 / h)
        .look_alike(classes
            .iter()
            .filter(|c| c.2.len() > 1)
            .map(|c| c.2.clone())
            .collect())
        .picture(picture, None);
    heard.rhythm = rhythm;
    Ok(heard)
}

/// `seen.svg`: the turn rate seen along the path, the motif table's turn rates dashed, and the
/// segments found as a stripe coloured by motif.
fn seen_picture(
    t: &[f64],
    turn: &[f64],
    classes: &[LookAlike],
    segments: &[Segment],
    n: usize,
) -> String {
    use engine::plot::{Chart, Interval, Note, Series, color, figure};
    let (start, end) = (t[0], t[t.len() - 1]);
    let mut series = vec![Series::line(
        "seen",
        "#222",
        t.iter().zip(turn).map(|(&a, &b)| (a, b)).collect(),
    )];
    // The table's turn rates in grey, each named where it starts: the colours belong to the
    // motifs of the stripe, whose legend follows.
    let mut notes = Vec::new();
    for c in classes {
        series.push(Series::dashed(
            class_name(c),
            "#888",
            vec![(start, c.1), (end, c.1)],
        ));
        notes.push(Note {
            x: start,
            y: c.1,
            text: class_name(c),
        });
    }
    // Legend entries only (no points): the stripe's motif colours.
    series.extend(
        (0..n).map(|m| Series::line(format!("stripe: M{}", m + 1), color(m, n), Vec::new())),
    );
    let chart = Chart {
        title: "The path's turn rate (from its speed and curvature) and the motifs found in it; grey dashed: the table's turn rates".into(),
        x_label: "time (s)".into(),
        y_label: "turn rate (rad/s)".into(),
        series,
        notes,
        stripe: segments
            .iter()
            .map(|s| Interval {
                start: s.start_s,
                end: s.end_s,
                color: color(s.motif, n),
                label: Some(format!("M{}", s.motif + 1)),
            })
            .collect(),
        ..Default::default()
    };
    figure(&[chart], 1100.0, 340.0)
}

/// The derivative window blurs each switch over its width: between a left and a right turn the
/// estimate passes through "straight" for a moment. A run shorter than the window between two
/// runs of other classes is that blur, not a motif: its time goes to its neighbours, split at
/// its middle (a motif that short never reaches its plateau at this window: it cannot be
/// resolved from a path anyway).
fn merge_blurred(runs: Vec<(usize, f64, f64)>, window_s: f64) -> Vec<(usize, f64, f64)> {
    let mut out: Vec<(usize, f64, f64)> = Vec::with_capacity(runs.len());
    let mut k = 0;
    while k < runs.len() {
        let r = runs[k];
        let inner = k > 0 && k + 1 < runs.len();
        if inner && r.2 - r.1 < window_s && !out.is_empty() {
            let mid = 0.5 * (r.1 + r.2);
            let last = out.last_mut().expect("a run before");
            last.2 = mid;
            let next = runs[k + 1];
            if next.0 == last.0 {
                last.2 = next.2;
                k += 2;
            } else {
                out.push((next.0, mid, next.2));
                k += 2;
            }
            continue;
        }
        match out.last_mut() {
            Some(last) if last.0 == r.0 => last.2 = r.2,
            _ => out.push(r),
        }
        k += 1;
    }
    out
}

/// How far (s) a switch may move from where the likelihoods cross, and how much of each
/// neighbouring run (at most) its fit reads.
const REFINE_REACH_S: f64 = 1.5;
const REFINE_WINDOW_S: f64 = 3.0;

/// Re-date every switch by the motion models of the two classes it joins, on the raw positions.
///
/// The speed and turn rate come from derivatives over a window, and across a switch between
/// motifs of different speeds the faster one dominates the blended velocity: where (v̂, ω̂) cross
/// between two classes is biased towards the slower motif. Here each candidate switch time τ
/// predicts the positions around it exactly — class A's arc (its speed and turn rate) up to τ,
/// class B's after, from one unknown pose at τ — and the pose is fitted by least squares, a
/// rigid 2-D Procrustes problem with a closed form. The τ of least residual (a grid of a tenth
/// of the sampling period, then a parabola through the best three) is the switch.
fn refine_switches(
    runs: &mut [(usize, f64, f64)],
    t: &[f64],
    pts: &[(f64, f64)],
    classes: &[LookAlike],
) {
    let h = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for k in 1..runs.len() {
        let (a, b) = (runs[k - 1], runs[k]);
        let at = b.1;
        let lo = at - REFINE_WINDOW_S.min(0.5 * (a.2 - a.1));
        let hi = at + REFINE_WINDOW_S.min(0.5 * (b.2 - b.1));
        let first = t.partition_point(|&x| x < lo);
        let last = t.partition_point(|&x| x <= hi);
        if last < first + 8 {
            continue;
        }
        let (ma, mb) = (
            (classes[a.0].0, classes[a.0].1),
            (classes[b.0].0, classes[b.0].1),
        );
        let cost = |tau: f64| {
            procrustes_residual(&t[first..last], &pts[first..last], &[(tau, ma), (hi, mb)])
        };
        let reach = REFINE_REACH_S.min(0.45 * (hi - lo));
        let step = 0.1 * h;
        let count = (2.0 * reach / step).ceil() as usize;
        let grid: Vec<(f64, f64)> = (0..=count)
            .map(|i| {
                let tau = at - reach + i as f64 * step;
                (tau, cost(tau))
            })
            .collect();
        let Some(best) = (0..grid.len()).min_by(|&i, &j| grid[i].1.total_cmp(&grid[j].1)) else {
            continue;
        };
        let mut tau = grid[best].0;
        if best > 0 && best + 1 < grid.len() {
            let (c0, c1, c2) = (grid[best - 1].1, grid[best].1, grid[best + 1].1);
            let curve = c0 - 2.0 * c1 + c2;
            if curve > 0.0 {
                tau += 0.5 * step * (c0 - c2) / curve;
            }
        }
        let tau = tau.clamp(a.1.max(lo), b.2.min(hi));
        runs[k - 1].2 = tau;
        runs[k].1 = tau;
    }
}

/// The displacement after `dt` (s; negative: before) of a unicycle moving at `v` with turn rate
/// `w` from the origin, heading along x.
fn arc(v: f64, w: f64, dt: f64) -> (f64, f64) {
    if (w * dt).abs() < 1e-9 {
        (v * dt, 0.5 * v * w * dt * dt)
    } else {
        (v / w * (w * dt).sin(), v / w * (1.0 - (w * dt).cos()))
    }
}

/// A unicycle's position at `t` when it moves by `pieces` — (end time, (speed, turn rate)), the
/// last running on for ever — from the origin heading along x at `t0` (t may precede t0: the
/// first piece then runs backwards).
fn piecewise_position(pieces: &[(f64, (f64, f64))], t0: f64, t: f64) -> (f64, f64) {
    let (mut x, mut y, mut th, mut from) = (0.0, 0.0, 0.0f64, t0);
    for (k, &(end, (v, w))) in pieces.iter().enumerate() {
        let last = k + 1 == pieces.len();
        let until = if last || t < end { t } else { end };
        let (dx, dy) = arc(v, w, until - from);
        let (c, s) = (th.cos(), th.sin());
        x += c * dx - s * dy;
        y += s * dx + c * dy;
        th += w * (until - from);
        if last || t < end {
            break;
        }
        from = end;
    }
    (x, y)
}

/// The least-squares residual of the positions against a piecewise motion (see
/// [`piecewise_position`]), from the best pose at the window's start: a rigid 2-D Procrustes
/// problem, rotation and translation in closed form.
fn procrustes_residual(t: &[f64], pts: &[(f64, f64)], pieces: &[(f64, (f64, f64))]) -> f64 {
    let model: Vec<(f64, f64)> = t
        .iter()
        .map(|&tk| piecewise_position(pieces, t[0], tk))
        .collect();
    let k = pts.len() as f64;
    let mean = |v: &[(f64, f64)]| {
        let (sx, sy) = v.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1));
        (sx / k, sy / k)
    };
    let (mq, mp) = (mean(&model), mean(pts));
    let (mut dot, mut cross, mut qq, mut pp) = (0.0, 0.0, 0.0, 0.0);
    for (q, p) in model.iter().zip(pts) {
        let (qx, qy, px, py) = (q.0 - mq.0, q.1 - mq.1, p.0 - mp.0, p.1 - mp.1);
        dot += qx * px + qy * py;
        cross += qx * py - qy * px;
        qq += qx * qx + qy * qy;
        pp += px * px + py * py;
    }
    // min over θ of Σ|p − R(θ)q|² = Σ|p|² + Σ|q|² − 2·|(dot, cross)|.
    (pp + qq - 2.0 * dot.hypot(cross)).max(0.0)
}

/// Drop the short runs that are a blend of their neighbours, not a motion of their own.
///
/// Between two motifs of different speeds the blended (v̂, ω̂) can pass near a third class
/// (from 0.13 to 0.07 m/s through a straight at 0.095) for long enough to decode as a segment.
/// A run shorter than twice [`REFINE_WINDOW_S`] is kept only when its own motion explains the
/// raw positions around it better than its neighbours meeting directly, by more than
/// [`SWITCH_PENALTY`] in units of the camera's noise variance (estimated from the fit itself).
fn drop_blends(
    runs: Vec<(usize, f64, f64)>,
    t: &[f64],
    pts: &[(f64, f64)],
    classes: &[LookAlike],
) -> Vec<(usize, f64, f64)> {
    let motion = |c: usize| (classes[c].0, classes[c].1);
    let mut out: Vec<(usize, f64, f64)> = Vec::with_capacity(runs.len());
    let mut k = 0;
    while k < runs.len() {
        let r = runs[k];
        let inner = !out.is_empty() && k + 1 < runs.len();
        if inner && r.2 - r.1 < 2.0 * REFINE_WINDOW_S {
            let (a, b) = (*out.last().expect("a run before"), runs[k + 1]);
            let lo = r.1 - REFINE_WINDOW_S.min(0.5 * (a.2 - a.1));
            let hi = r.2 + REFINE_WINDOW_S.min(0.5 * (b.2 - b.1));
            let (first, last) = (
                t.partition_point(|&x| x < lo),
                t.partition_point(|&x| x <= hi),
            );
            if last > first + 8 {
                let (tw, pw) = (&t[first..last], &pts[first..last]);
                let own = procrustes_residual(
                    tw,
                    pw,
                    &[(r.1, motion(a.0)), (r.2, motion(r.0)), (hi, motion(b.0))],
                );
                let steps = 12;
                let direct = (0..=steps)
                    .map(|i| {
                        let tau = r.1 + (r.2 - r.1) * i as f64 / steps as f64;
                        procrustes_residual(tw, pw, &[(tau, motion(a.0)), (hi, motion(b.0))])
                    })
                    .fold(f64::INFINITY, f64::min);
                let noise = (own / (2.0 * tw.len() as f64)).max(1e-12);
                if (direct - own) / noise < SWITCH_PENALTY {
                    let last = out.last_mut().expect("a run before");
                    if b.0 == last.0 {
                        last.2 = b.2;
                        k += 2;
                    } else {
                        let mid = 0.5 * (r.1 + r.2);
                        last.2 = mid;
                        out.push((b.0, mid, b.2));
                        k += 2;
                    }
                    continue;
                }
            }
        }
        out.push(r);
        k += 1;
    }
    out
}

fn class_name(c: &LookAlike) -> String {
    match c.1 {
        w if w.abs() < 1e-12 => format!("straight at {} m/s", c.0),
        w if w > 0.0 => format!("left, r = {:.3} m", c.0 / w),
        w => format!("right, r = {:.3} m", c.0 / -w),
    }
}

/// How far a path's typical speed may be from its motif table's speeds (either way) before it
/// cannot be these motifs: wheel noise and blends move the median by percents, a wrong unit
/// (cm for m, ms for s) by a factor of 100 or more.
const SPEED_FACTOR: f64 = 3.0;

/// The path's median speed lies within [`SPEED_FACTOR`] of its table's speeds (the slowest
/// class's bound skipped when a class turns in place).
fn plausible_speed(speed: &[f64], classes: &[LookAlike]) -> Result<(), String> {
    let mut sorted: Vec<f64> = speed.iter().copied().filter(|v| v.is_finite()).collect();
    if sorted.is_empty() {
        return Ok(());
    }
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let fastest = classes.iter().map(|c| c.0.abs()).fold(0.0, f64::max);
    let slowest = classes
        .iter()
        .map(|c| c.0.abs())
        .fold(f64::INFINITY, f64::min);
    let too_fast = median > SPEED_FACTOR * fastest;
    let too_slow = slowest > 0.0 && median < slowest / SPEED_FACTOR;
    if too_fast || too_slow {
        return Err(format!(
            "the path moves at a median {median:.4} m/s and the motif table's motifs at {slowest}–{fastest} m/s: it cannot be these motifs (a path in another unit of length or time, or the config of another robot); allowed a median within {SPEED_FACTOR}× of the table's speeds"
        ));
    }
    Ok(())
}

/// Speed and turn rate at every sample.
fn motion(pts: &[(f64, f64)], h: f64, smoother: &Smoother) -> (Vec<f64>, Vec<f64>) {
    let xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let (x1, x2) = smoother.derivatives(&xs, h);
    let (y1, y2) = smoother.derivatives(&ys, h);
    (0..pts.len())
        .map(|i| {
            let v2 = x1[i] * x1[i] + y1[i] * y1[i];
            let w = if v2 > 1e-18 {
                (x1[i] * y2[i] - y1[i] * x2[i]) / v2
            } else {
                0.0
            };
            (v2.sqrt(), w)
        })
        .unzip()
}

/// Robust spreads of speed and turn rate around the nearest class (1.4826 × the median absolute
/// deviation), floored so that a noise-free path does not make every sample a certainty.
fn spreads(speed: &[f64], turn: &[f64], classes: &[LookAlike]) -> (f64, f64) {
    let scale_v = classes
        .iter()
        .map(|c| c.0.abs())
        .fold(0.0, f64::max)
        .max(1e-3);
    let scale_w = classes
        .iter()
        .map(|c| c.1.abs())
        .fold(0.0, f64::max)
        .max(1e-3);
    let (mut dv, mut dw): (Vec<f64>, Vec<f64>) = speed
        .iter()
        .zip(turn)
        .map(|(&v, &w)| {
            let c = classes
                .iter()
                .min_by(|a, b| {
                    let da = ((v - a.0) / scale_v).powi(2) + ((w - a.1) / scale_w).powi(2);
                    let db = ((v - b.0) / scale_v).powi(2) + ((w - b.1) / scale_w).powi(2);
                    da.total_cmp(&db)
                })
                .expect("a motif table has motifs");
            ((v - c.0).abs(), (w - c.1).abs())
        })
        .unzip();
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    (
        (1.4826 * median(&mut dv)).max(0.02 * scale_v),
        (1.4826 * median(&mut dw)).max(0.02 * scale_w),
    )
}

/// The most likely class at every sample: Viterbi with [`SWITCH_PENALTY`] per change.
fn viterbi(len: usize, states: usize, ll: &dyn Fn(usize, usize) -> f64) -> Vec<usize> {
    let mut score: Vec<f64> = (0..states).map(|c| ll(0, c)).collect();
    let mut back = vec![vec![0usize; states]; len];
    for (k, back_k) in back.iter_mut().enumerate().skip(1) {
        let (best, best_score) = (0..states)
            .map(|c| (c, score[c]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("states");
        let mut next = vec![0.0; states];
        for c in 0..states {
            let (from, s) = if score[c] >= best_score - SWITCH_PENALTY {
                (c, score[c])
            } else {
                (best, best_score - SWITCH_PENALTY)
            };
            back_k[c] = from;
            next[c] = s + ll(k, c);
        }
        score = next;
    }
    let mut c = (0..states)
        .max_by(|&a, &b| score[a].total_cmp(&score[b]))
        .unwrap_or(0);
    let mut path = vec![0; len];
    for k in (0..len).rev() {
        path[k] = c;
        c = back[k][c];
    }
    path
}

/// A candidate cycle: segments it misses, its period, its pattern, the alignment.
type CycleFit = (usize, usize, Vec<usize>, Vec<(usize, usize)>);

/// Every segment from `start` on aligned to its place in `pattern`: a segment that fits no
/// place (a glitch: a motif seen for a moment, a switch missed) is left out, and the walk picks
/// up at the next one that fits. Returns (segment, place) pairs and the glitches.
fn align(seq: &[usize], pattern: &[usize], start: usize) -> (Vec<(usize, usize)>, usize) {
    let period = pattern.len();
    let mut aligned = Vec::new();
    let (mut glitches, mut place) = (0usize, 0usize);
    for (i, &c) in seq.iter().enumerate().skip(start) {
        if c == pattern[place % period] {
            aligned.push((i, place % period));
            place += 1;
        } else if c == pattern[(place + 1) % period] {
            // The expected segment was missed: skip its place.
            glitches += 1;
            aligned.push((i, (place + 1) % period));
            place += 2;
        } else {
            glitches += 1;
        }
    }
    (aligned, glitches)
}

/// Order (1-based, from motif 1), median duration per motif and the segments (by motif), from the
/// runs of classes.
fn cycle(runs: &[(usize, f64, f64)], classes: &[LookAlike], n: usize) -> Result<SeenCycle, String> {
    // Complete runs only: the first and last are cut by the recording's ends.
    let complete = &runs[1..runs.len() - 1];
    let seq: Vec<usize> = complete.iter().map(|r| r.0).collect();
    let no_cycle = || {
        format!(
            "its {} segments follow no cycle seen twice (classes in turn: {})",
            seq.len(),
            seq.iter()
                .take(12)
                .map(|&c| class_name(&classes[c]))
                .collect::<Vec<_>>()
                .join(" → ")
                + if seq.len() > 12 { " → …" } else { "" }
        )
    };
    // The cycle: among the periods p of which some stretch of the sequence shows two clean
    // repeats (its first p segments the pattern), the one that fits the most segments (the
    // shortest on a tie).
    // (segments missed, period, pattern, alignment) of the best period so far.
    let mut best: Option<CycleFit> = None;
    for p in 1..=seq.len() / 2 {
        let Some(start) =
            (0..=seq.len() - 2 * p).find(|&j| (j + p..j + 2 * p).all(|i| seq[i] == seq[i - p]))
        else {
            continue;
        };
        let pattern = seq[start..start + p].to_vec();
        let (aligned, glitches) = align(&seq, &pattern, start);
        let misses = glitches + start;
        if best.as_ref().is_none_or(|b| misses < b.0) {
            best = Some((misses, p, pattern, aligned));
        }
    }
    let (misses, period, pattern, aligned) = best.ok_or_else(no_cycle)?;
    if misses * 10 > seq.len() {
        return Err(format!(
            "{} (the best cycle, of {period} segments, fits only {} of {})",
            no_cycle(),
            seq.len() - misses,
            seq.len()
        ));
    }
    if let Some(c) = (0..classes.len()).find(|c| !pattern.contains(c)) {
        return Err(format!(
            "motifs {} ({}) are never seen in its cycle",
            classes[c]
                .2
                .iter()
                .map(|m| format!("M{}", m + 1))
                .collect::<Vec<_>>()
                .join(", "),
            class_name(&classes[c])
        ));
    }
    // Per position in the cycle: the median duration over the periods seen (a segment merged
    // with a missed neighbour, or cut short by a glitch, moves a median by one rank only).
    let mut seen = vec![Vec::new(); period];
    for &(i, p) in &aligned {
        let r = complete[i];
        seen[p].push(r.2 - r.1);
    }
    let mean: Vec<f64> = seen.iter().map(|v| engine::rhythm::median(v)).collect();
    // Positions → motifs by the rule live streams use too ([`engine::live::cycle::motif_slots`]).
    for (c, class) in classes.iter().enumerate() {
        let positions = pattern.iter().filter(|&&p| p == c).count();
        if class.2.len() < positions {
            return Err(format!(
                "its cycle has {positions} segments of {} but the motif table has only {} such motif(s): add motifs, or check the motif table",
                class_name(class),
                class.2.len()
            ));
        }
    }
    let members: Vec<Vec<usize>> = classes.iter().map(|c| c.2.clone()).collect();
    let slots = engine::live::cycle::motif_slots(&members, &pattern, &mean)
        .ok_or_else(|| "its cycle cannot be mapped onto the motif table".to_string())?;
    let mut durations = vec![0.0; n];
    for &(p, share, m) in &slots {
        durations[m] = mean[p] * share;
    }
    let cycle_motifs: Vec<usize> = slots.iter().map(|s| s.2).collect();
    let first = cycle_motifs.iter().position(|&m| m == 0).unwrap_or(0);
    let mut order: Vec<usize> = cycle_motifs.iter().map(|m| m + 1).collect();
    order.rotate_left(first);
    let mut segments = Vec::new();
    for &(i, p) in &aligned {
        let r = complete[i];
        let mut at = r.1;
        for s in slots.iter().filter(|s| s.0 == p) {
            let end = at + (r.2 - r.1) * s.1;
            segments.push(Segment {
                motif: s.2,
                start_s: at,
                end_s: end,
            });
            at = end;
        }
    }
    Ok((order, durations, segments))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(got: &[f64], want: &[f64]) {
        assert!(
            got.len() == want.len() && got.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9),
            "{got:?} against {want:?}"
        );
    }

    fn flower_classes() -> Vec<LookAlike> {
        vec![
            (0.1, 0.0, vec![0, 1]),
            (0.1, 0.1 / 0.17, vec![2, 3]),
            (0.1, -0.1 / 0.17, vec![4, 5]),
        ]
    }

    /// Runs of classes over `periods` repetitions of `pattern` (class, seconds).
    fn runs(pattern: &[(usize, f64)], periods: usize) -> Vec<(usize, f64, f64)> {
        let mut t = 0.0;
        let mut out = Vec::new();
        for _ in 0..periods {
            for &(c, d) in pattern {
                out.push((c, t, t + d));
                t += d;
            }
        }
        out
    }

    #[test]
    fn the_flower_cycle_is_mapped_onto_its_motifs() {
        // S 7.0, L 4.1, R 11.0, L 4.1, S 7.1, R 9.4 (M1 M3 M6 M4 M2 M5).
        let pattern = [(0, 7.0), (1, 4.1), (2, 11.0), (1, 4.1), (0, 7.1), (2, 9.4)];
        let (order, durations, segments) = cycle(&runs(&pattern, 4), &flower_classes(), 6).unwrap();
        // The first complete run is the L after the cut-off S: it becomes M3, and so on.
        assert_eq!(order.len(), 6);
        let kinds: Vec<usize> = order.iter().map(|m| (m - 1) / 2).collect();
        let rotations: Vec<Vec<usize>> = (0..6)
            .map(|k| [&kinds[k..], &kinds[..k]].concat())
            .collect();
        assert!(rotations.contains(&vec![0, 1, 2, 1, 0, 2]), "{order:?}");
        let mut sorted = durations.clone();
        sorted.sort_by(f64::total_cmp);
        close(&sorted, &[4.1, 4.1, 7.0, 7.1, 9.4, 11.0]);
        assert!(segments.iter().all(|s| s.end_s > s.start_s));
    }

    #[test]
    fn alike_motifs_that_follow_each_other_share_their_run() {
        // The zigzag: S 10 (M1 + M2), L 2.67 (M3 + M4), R 2.67 (M5 + M6).
        let pattern = [(0, 10.0), (1, 2.67), (2, 2.67)];
        let (order, durations, _) = cycle(&runs(&pattern, 5), &flower_classes(), 6).unwrap();
        assert_eq!(order, vec![1, 2, 3, 4, 5, 6]);
        close(&durations, &[5.0, 5.0, 1.335, 1.335, 1.335, 1.335]);
    }

    #[test]
    fn a_blurred_switch_is_not_a_motif() {
        // L → (0.8 s of "straight" while the estimate passes through ω = 0) → R.
        let r = vec![
            (0, 0.0, 5.0),
            (1, 5.0, 9.0),
            (0, 9.0, 9.8),
            (2, 9.8, 20.0),
            (0, 20.0, 27.0),
        ];
        let merged = merge_blurred(r, 2.0);
        assert_eq!(
            merged,
            vec![
                (0, 0.0, 5.0),
                (1, 5.0, 9.4),
                (2, 9.4, 20.0),
                (0, 20.0, 27.0)
            ]
        );
    }

    #[test]
    fn a_sequence_without_a_cycle_is_refused() {
        let r = vec![
            (0, 0.0, 1.0),
            (1, 1.0, 2.0),
            (2, 2.0, 3.0),
            (1, 3.0, 4.0),
            (0, 4.0, 5.0),
            (1, 5.0, 6.0),
        ];
        let e = cycle(&r, &flower_classes(), 6).unwrap_err();
        assert!(e.contains("follow no cycle seen twice"), "{e}");
    }
}
