//! Watching a robot live (`mimic live`, `teacher.live = "poses"`): positions as a camera, motion
//! capture or a ROS 2 bridge reports them, each the centre of a window of ±1 s (at least ±3
//! poses) whose local quadratic fit gives speed and turn rate; the motif class that moves
//! nearest is the label, its runs tracked into the cycle seen ([`engine::live::CycleTracker`],
//! alike motifs numbered as in a recording, [`crate::recognise`]). The learner watches the
//! teacher re-made from that cycle.

use crate::config::RobotConfig;
use crate::recognise::look_alike_classes;
use engine::live::{ClassRuns, CycleTracker, LiveSensor, Refusal, Row, SeenCycle};
use engine::plugin::Listening;
use std::collections::VecDeque;

/// Half-width of the fitting window, s.
const HALF_WINDOW_S: f64 = 1.0;
/// Spacings measured before the window is sized.
const SPACINGS: usize = 5;
/// Poses moving faster than this many times the fastest motif are in the wrong unit.
const UNIT_FACTOR: f64 = 20.0;

/// The live eye of a robot backend.
///
/// ```
/// use engine::live::{LiveSensor, Row};
/// use motifs_robot::live::PoseSensor;
/// use engine::config::{BackendTable, Source};
/// let text = "[backend]\nkind = \"robot\"\n[[backend.motifs]]\nkind = \"straight\"\nspeed_mps = 0.1\n\
///     [[backend.motifs]]\nkind = \"left\"\nspeed_mps = 0.1\nradius_m = 0.2\n\
///     [[backend.motifs]]\nkind = \"right\"\nspeed_mps = 0.1\nradius_m = 0.2\n";
/// let table = BackendTable { source: Source::new("r.toml".as_ref(), text), motifs: Some(3) };
/// let cfg = motifs_robot::RobotConfig::parse(&table).unwrap();
/// let mut eye = PoseSensor::new(&cfg);
/// // Straight 4 s, left 3 s, right 5 s, again and again, seen at 10 Hz.
/// let (mut x, mut y, mut h) = (0.0f64, 0.0f64, 0.0f64);
/// for k in 0..1200 {
///     let t = k as f64 * 0.1;
///     let phase = t % 12.0;
///     let w = if phase < 4.0 { 0.0 } else if phase < 7.0 { 0.5 } else { -0.5 };
///     let row = Row { t_s: t, values: vec![("x".into(), vec![x]), ("y".into(), vec![y])] };
///     eye.row(t, &row).unwrap();
///     x += 0.01 * h.cos();
///     y += 0.01 * h.sin();
///     h += w * 0.1;
/// }
/// let seen = eye.cycle().unwrap();
/// assert_eq!(seen.order, vec![1, 2, 3]);
/// assert!((seen.durations_s[0] - 4.0).abs() < 0.2 && (seen.durations_s[2] - 5.0).abs() < 0.2, "{seen:?}");
/// ```
pub struct PoseSensor {
    classes: Vec<(f64, f64)>,
    scale: (f64, f64),
    fastest: f64,
    spacings: Vec<f64>,
    half: Option<usize>,
    window: VecDeque<(f64, f64, f64)>,
    runs: Option<ClassRuns>,
    // The latest labels (time, class): the runs are cut from their mode, so a label that
    // flickers under the camera's noise does not cut a run.
    labels: VecDeque<(f64, usize)>,
    tracker: CycleTracker,
    checked_units: bool,
}

impl PoseSensor {
    /// The sensor of a robot backend's motif table.
    pub fn new(cfg: &RobotConfig) -> Self {
        let looks = look_alike_classes(cfg);
        let classes: Vec<(f64, f64)> = looks.iter().map(|c| (c.0, c.1)).collect();
        let fastest = classes.iter().map(|c| c.0.abs()).fold(0.0, f64::max);
        // Half the closest distance between two classes in each coordinate sets its scale.
        let closest = |f: &dyn Fn(&(f64, f64)) -> f64| {
            let mut d = f64::INFINITY;
            for (i, a) in classes.iter().enumerate() {
                for b in &classes[i + 1..] {
                    let gap = (f(a) - f(b)).abs();
                    if gap > 1e-9 {
                        d = d.min(gap);
                    }
                }
            }
            if d.is_finite() { 0.5 * d } else { 1.0 }
        };
        Self {
            scale: (closest(&|c| c.0).max(0.02), closest(&|c| c.1).max(0.02)),
            classes,
            fastest,
            spacings: Vec::new(),
            half: None,
            window: VecDeque::new(),
            runs: None,
            labels: VecDeque::new(),
            tracker: CycleTracker::new(looks.into_iter().map(|c| c.2).collect()),
            checked_units: false,
        }
    }

    /// The class that moves nearest (speed, turn rate).
    fn label(&self, v: f64, w: f64) -> usize {
        let d = |c: &(f64, f64)| {
            ((v - c.0) / self.scale.0).powi(2) + ((w - c.1) / self.scale.1).powi(2)
        };
        (0..self.classes.len())
            .min_by(|&a, &b| d(&self.classes[a]).total_cmp(&d(&self.classes[b])))
            .unwrap_or(0)
    }
}

/// Speed and turn rate at the window's centre from quadratic least-squares fits of x(t), y(t).
fn motion_at_centre(window: &VecDeque<(f64, f64, f64)>) -> Option<(f64, f64, f64)> {
    let centre = window[window.len() / 2].0;
    let mut s = [0.0f64; 5];
    let (mut bx, mut by) = ([0.0f64; 3], [0.0f64; 3]);
    for &(t, x, y) in window {
        let tau = t - centre;
        let mut p = 1.0;
        for (k, sk) in s.iter_mut().enumerate() {
            *sk += p;
            if k < 3 {
                bx[k] += x * p;
                by[k] += y * p;
            }
            p *= tau;
        }
    }
    let m = [[s[0], s[1], s[2]], [s[1], s[2], s[3]], [s[2], s[3], s[4]]];
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    if d.abs() < 1e-300 || !d.is_finite() {
        return None;
    }
    // Cramer's rule for the linear and quadratic coefficients.
    let solve = |b: &[f64; 3], col: usize| {
        let mut mm = m;
        for r in 0..3 {
            mm[r][col] = b[r];
        }
        det(&mm) / d
    };
    let (vx, vy) = (solve(&bx, 1), solve(&by, 1));
    let (ax, ay) = (2.0 * solve(&bx, 2), 2.0 * solve(&by, 2));
    let speed2 = vx * vx + vy * vy;
    let speed = speed2.sqrt();
    let turn = if speed2 > 1e-12 {
        (vx * ay - vy * ax) / speed2
    } else {
        0.0
    };
    Some((centre, speed, turn))
}

impl LiveSensor for PoseSensor {
    fn row(&mut self, t_s: f64, row: &Row) -> Result<(), Refusal> {
        let (Some(x), Some(y)) = (row.scalar("x"), row.scalar("y")) else {
            return Err(Refusal::Unusable(format!(
                "a pose needs x and y (m), one number each; the row has {}",
                row.values
                    .iter()
                    .map(|(k, _)| k.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        };
        if let Some(&(last, _, _)) = self.window.back()
            && self.half.is_none()
        {
            self.spacings.push(t_s - last);
            if self.spacings.len() == SPACINGS {
                let h = engine::rhythm::median(&self.spacings).max(1e-6);
                let half = ((HALF_WINDOW_S / h).round() as usize).clamp(3, 10_000);
                self.half = Some(half);
                self.runs = Some(ClassRuns::new(2.0 * half as f64 * h).blurred());
            }
        }
        self.window.push_back((t_s, x, y));
        let Some(half) = self.half else {
            return Ok(());
        };
        while self.window.len() > 2 * half + 1 {
            self.window.pop_front();
        }
        if self.window.len() < 2 * half + 1 {
            return Ok(());
        }
        let Some((centre, speed, turn)) = motion_at_centre(&self.window) else {
            return Ok(());
        };
        if !self.checked_units {
            self.checked_units = true;
            if speed > UNIT_FACTOR * self.fastest.max(0.01) {
                return Err(Refusal::Unusable(format!(
                    "the poses move at {speed:.3} m/s where the motif table's fastest motif drives at {} m/s: positions must be in metres (millimetres or pixels?)",
                    self.fastest
                )));
            }
        }
        let label = self.label(speed, turn);
        self.labels.push_back((centre, label));
        while self.labels.len() > half + 1 {
            self.labels.pop_front();
        }
        let mut counts = vec![0usize; self.classes.len()];
        for &(_, c) in &self.labels {
            counts[c] += 1;
        }
        let mode = (0..counts.len())
            .max_by_key(|&c| counts[c])
            .unwrap_or(label);
        // The mode changes about half the window after the motion does: dated at the middle.
        let at = self.labels[self.labels.len() / 2].0;
        if let Some(runs) = self.runs.as_mut()
            && let Some(run) = runs.push(at, Some(mode))
        {
            self.tracker.push(run);
        }
        Ok(())
    }

    fn cycle(&self) -> Option<&SeenCycle> {
        self.tracker.seen()
    }

    fn listening(&self) -> Listening {
        Listening::Segmentation
    }

    fn reads(&self) -> String {
        "poses: JSON lines {\"t\": s, \"x\": m, \"y\": m} (heading optional) or CSV rows under a t,x,y header".into()
    }
}
