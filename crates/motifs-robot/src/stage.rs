//! The robot on stage: the teacher's and the learner's robots for one run, the camera that
//! watches them, the curvature distance D(t), and the files and pictures of a robot run (paper
//! sec. V, Fig. 5).

use crate::config::RobotConfig;
use crate::curvature::{Smoother, distance_of_paths};
use crate::pioneer::Pose;
use crate::robot::{PathSample, Robot};
use crate::units::{Meters, Radians};
use engine::plot::{Chart, Series, color, escape};
use engine::plugin::{
    Backend, Fields, LiveDevice, Plugin, Recognised, RunFacts, Section, Stage, StageSetup,
};
use engine::{OutputDir, WriteError, csv};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use serde_json::Value;
use std::fmt::Write;
use std::path::Path;
use wlc::{DynMotifs, Motifs};

/// The robot plug-in: `[backend] kind = "robot"`.
#[derive(Debug, Clone, Copy, Default)]
pub struct RobotPlugin;

impl Plugin for RobotPlugin {
    fn kind(&self) -> &'static str {
        "robot"
    }

    fn reads_recordings(&self) -> bool {
        true
    }

    fn configure(
        &self,
        table: &engine::config::BackendTable<'_>,
    ) -> Result<Box<dyn Backend>, engine::config::ConfigError> {
        Ok(Box::new(RobotConfig::parse(table)?))
    }
}

impl Backend for RobotConfig {
    fn motif_count(&self) -> usize {
        self.motifs.len()
    }

    fn stage(&self, setup: &StageSetup) -> Box<dyn Stage> {
        Box::new(RobotStage::new(self, setup))
    }

    fn read_recording(&self, file: &Path) -> Option<Result<Recognised, String>> {
        Some(crate::recognise::recognise(file, self))
    }

    fn seen_behaviour(&self) -> Option<&'static str> {
        Some("teacher_camera.csv")
    }

    fn live_sensor(
        &self,
        input: &str,
        _pcm_rate_hz: Option<f64>,
    ) -> Option<Result<Box<dyn engine::live::LiveSensor>, String>> {
        (input == "poses").then(|| {
            Ok(Box::new(crate::live::PoseSensor::new(self)) as Box<dyn engine::live::LiveSensor>)
        })
    }

    fn live(&self) -> Option<Box<dyn LiveDevice>> {
        Some(Box::new(LiveRobot {
            camera: (self.camera_rate_hz, self.camera_noise_m, self.start),
            robot: Robot::new(
                self.platform,
                self.motifs.clone(),
                self.selection,
                self.control_rate_hz,
            ),
        }))
    }
}

/// The robot in `mimic drive`: each tick's `cmd_vel` as a Twist's two non-zero fields
/// ([`crate::twist`]) and the running motif, 1-based.
struct LiveRobot {
    robot: Robot,
    camera: (f64, f64, [f64; 3]),
}

/// What the zenithal camera sees of a robot driven live: its pose integrated along exact arcs
/// every tick, reported every camera frame with the camera's Gaussian position noise.
struct LiveCameraView {
    robot: Robot,
    rate_hz: f64,
    noise_m: f64,
    pose: (f64, f64, f64),
    last_t: f64,
    next_frame: u64,
    rng: ChaCha8Rng,
}

impl engine::plugin::LiveCamera for LiveCameraView {
    fn see(&mut self, x: &[f64], t_s: f64) -> Option<Fields> {
        let dt = t_s - self.last_t;
        self.last_t = t_s;
        let (cmd, _) = self.robot.command_for(x);
        let (v, w) = crate::twist(&cmd);
        let (px, py, h) = self.pose;
        self.pose = if w.abs() < 1e-12 {
            (px + v * dt * h.cos(), py + v * dt * h.sin(), h)
        } else {
            let r = v / w;
            (
                px + r * ((h + w * dt).sin() - h.sin()),
                py - r * ((h + w * dt).cos() - h.cos()),
                h + w * dt,
            )
        };
        if t_s + 1e-9 < self.next_frame as f64 / self.rate_hz {
            return None;
        }
        self.next_frame += 1;
        let (nx, ny) = (
            engine::normal(&mut self.rng) * self.noise_m,
            engine::normal(&mut self.rng) * self.noise_m,
        );
        Some(fields([
            ("x", (self.pose.0 + nx).into()),
            ("y", (self.pose.1 + ny).into()),
            ("heading", self.pose.2.into()),
        ]))
    }
}

impl LiveDevice for LiveRobot {
    fn rate_hz(&self) -> f64 {
        wlc::Motifs::sample_rate_hz(&self.robot)
    }

    fn command(&mut self, x: &[f64]) -> Fields {
        let (cmd, motif) = self.robot.command_for(x);
        let (v, w) = crate::twist(&cmd);
        fields([
            ("linear_x", v.into()),
            ("angular_z", w.into()),
            ("motif", (motif + 1).into()),
        ])
    }

    fn stop(&self) -> Fields {
        fields([
            ("linear_x", 0.0.into()),
            ("angular_z", 0.0.into()),
            ("motif", Value::Null),
        ])
    }

    fn camera(&self) -> Option<Box<dyn engine::plugin::LiveCamera>> {
        let (rate_hz, noise_m, start) = self.camera;
        Some(Box::new(LiveCameraView {
            robot: self.robot.clone(),
            rate_hz,
            noise_m,
            pose: (start[0], start[1], start[2]),
            last_t: 0.0,
            next_frame: 0,
            rng: ChaCha8Rng::seed_from_u64(0xCA3E7A),
        }))
    }
}

/// A line's fields in the order given (a number that is not finite becomes `null`).
fn fields<const N: usize>(pairs: [(&str, Value); N]) -> Fields {
    pairs.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
}

/// The two robots of a run: the teacher's and, with a learner, the learner's.
#[derive(Debug, Clone)]
pub struct RobotStage {
    cfg: RobotConfig,
    /// The teacher's robot.
    pub teacher: Robot,
    /// The learner's robot.
    pub learner: Option<Robot>,
    seed: u64,
}

impl RobotStage {
    /// Robots for `cfg` at its control rate; wheel noise seeded from the run's seed (the
    /// teacher's with the seed, the learner's with seed + 1).
    pub fn new(cfg: &RobotConfig, setup: &StageSetup) -> Self {
        let pose = |p: [f64; 3]| Pose {
            x: Meters(p[0]),
            y: Meters(p[1]),
            heading: Radians(p[2]),
        };
        let make = |s: u64, start: [f64; 3]| {
            let robot = Robot::new(
                cfg.platform,
                cfg.motifs.clone(),
                cfg.selection,
                cfg.control_rate_hz,
            )
            .with_start(pose(start))
            .with_wheel_noise(cfg.wheel_noise_mps, s);
            match cfg.walls {
                Some(w) => robot.with_walls(w),
                None => robot,
            }
        };
        Self {
            cfg: cfg.clone(),
            teacher: make(setup.seed, cfg.start),
            learner: setup
                .learner
                .then(|| make(setup.seed.wrapping_add(1), cfg.learner_start)),
            seed: setup.seed,
        }
    }
}

/// The report's caption of `paths.svg`.
const PATHS_CAPTION: &str = "Teacher (A) and learner (B) paths in the arena at the same scale, like the paper's Fig. 5A–B; colour is the motif being driven, brightness grows with time. C: the curvature distance D(t) between them (the paper's eq. 26), with the noise floor: D between two observed copies of the teacher's own path.";

/// The report's caption of `curvature.svg`.
const CURVATURE_CAPTION: &str = "Like the inset of the paper's Fig. 5C: the learner's path curvature (blue) with the teacher's superimposed (orange) in three windows, shifted by the lag D(t) picks; they coincide more as the learner learns. Numbers: `curvature.csv`.";

impl Stage for RobotStage {
    fn devices(&mut self) -> (&mut dyn DynMotifs, Option<&mut dyn DynMotifs>) {
        (
            &mut self.teacher,
            self.learner.as_mut().map(|r| r as &mut dyn DynMotifs),
        )
    }

    fn finish(
        self: Box<Self>,
        facts: &RunFacts,
        out: &mut OutputDir,
    ) -> Result<Option<Section>, WriteError> {
        let metric = write_robot_outputs(out, &self, facts)?;
        let at_periods = metric
            .distance_at_period
            .iter()
            .map(|d| d.map_or("—".into(), |v| format!("{v:.3}")))
            .collect::<Vec<_>>()
            .join(", ");
        let floor = format!("{:.3}", metric.noise_floor);
        Ok(Some(
            Section::new("metric", serde_json::to_value(metric).unwrap_or_default())
                .row("D at each period (1/m)", at_periods)
                .row("D noise floor", floor)
                .caption("paths.svg", PATHS_CAPTION)
                .caption("curvature.svg", CURVATURE_CAPTION),
        ))
    }
}

/// The `metric` section of `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct MetricSummary {
    /// D at the end of the run (1/m).
    pub final_distance: Option<f64>,
    /// D at the end of each teacher period (from the second on; the first has no history).
    pub distance_at_period: Vec<Option<f64>>,
    /// D between two independently observed copies of the teacher's own path: the floor set by
    /// camera noise and smoothing.
    pub noise_floor: f64,
    /// Fraction of the last period in which the learner runs the same motif as the teacher at
    /// the best lag. D cannot tell motifs that move alike apart (M1/M2 both go straight); this,
    /// `learner.order` and `learner.duration_errors` can.
    pub motif_agreement_last_period: Option<f64>,
    /// Bounding box of the teacher's path, m: [x_min, y_min, x_max, y_max].
    pub teacher_bounding_box_m: [f64; 4],
    /// True when the teacher's path stays inside the arena without touching a wall.
    pub teacher_fits_arena: bool,
    /// Camera rate and noise, and the smoothing half-window used.
    pub camera_rate_hz: f64,
    /// Camera position noise, m.
    pub camera_noise_m: f64,
    /// Smoothing half-window, s.
    pub smoothing_s: f64,
    /// Where the half-window came from: `configured`, or `derived from the camera: …`.
    pub smoothing_rule: String,
    /// Whether the arena's walls kept the robots in.
    pub walls: bool,
    /// Wall contacts per robot (each contact counted once, however long).
    pub wall_contacts: WallContacts,
    /// Bounding box of the learner's path, m: [x_min, y_min, x_max, y_max].
    pub learner_bounding_box_m: Option<[f64; 4]>,
    /// True when the learner's path stays inside the arena without touching a wall: its
    /// bounding box inside, and no wall contact (a robot the walls stopped has a path that fits
    /// only because it was stopped).
    pub learner_fits_arena: Option<bool>,
}

/// Wall contacts of the two robots.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct WallContacts {
    /// The teacher's robot.
    pub teacher: usize,
    /// The learner's robot (`null` without a learner).
    pub learner: Option<usize>,
}

/// What the camera sees: the path every 1/rate s with Gaussian position noise.
pub fn observe_path(
    path: &[PathSample],
    rate_hz: f64,
    noise_m: f64,
    seed: u64,
) -> (Vec<(f64, f64)>, f64) {
    let dt = if path.len() > 1 {
        path[1].t - path[0].t
    } else {
        1.0
    };
    let every = ((1.0 / (rate_hz * dt)).round() as usize).max(1);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pts = path
        .iter()
        .step_by(every)
        .map(|s| {
            (
                s.pose.x.value() + noise_m * engine::normal(&mut rng),
                s.pose.y.value() + noise_m * engine::normal(&mut rng),
            )
        })
        .collect();
    (pts, dt * every as f64)
}

/// D(t) of two observed paths on the camera grid: (t, D) pairs.
pub fn distance_series(
    teacher: &[(f64, f64)],
    learner: &[(f64, f64)],
    h: f64,
    period_s: f64,
    smoothing_s: f64,
) -> Vec<(f64, f64)> {
    let smoother = Smoother::cubic((smoothing_s / h).round() as usize);
    distance_of_paths(teacher, learner, h, period_s, &smoother)
}

fn bounding_box(path: &[PathSample]) -> [f64; 4] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for s in path {
        let (x, y) = (s.pose.x.value(), s.pose.y.value());
        b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
    }
    b
}

/// The largest share of the teacher's last `window` samples whose motif the learner's path
/// shows `lag` samples earlier, over lags 0..=window. Both motif sequences are runs of one
/// motif, so the agreement is a sum of one trapezoid in the lag per pair of runs of the same
/// motif: piecewise linear, its maximum at a lag where some run edge meets another (or at the
/// ends). Those lags alone are evaluated, each exactly: O(runs²) per lag instead of O(window),
/// the same counts as sample by sample (tested), however high the control rate.
fn motif_agreement(teacher: &[PathSample], learner: &[PathSample], window: usize) -> Option<f64> {
    let m = teacher.len().min(learner.len());
    if m < 2 * window || window == 0 {
        return None;
    }
    let start = m - window;
    let t_runs = runs(teacher.iter().map(|p| p.motif), start, m);
    // Learner samples s − lag for s in start..m and lag in 0..=window.
    let l_runs = runs(learner.iter().map(|p| p.motif), start - window, m);
    let mut lags = vec![0i64, window as i64];
    for &(_, a0, a1) in &t_runs {
        for &(_, b0, b1) in &l_runs {
            // Overlap of [a0, a1) with [b0 + lag, b1 + lag) changes slope where edges meet.
            for lag in [a0 - b0, a0 - b1, a1 - b0, a1 - b1] {
                if (0..=window as i64).contains(&lag) {
                    lags.push(lag);
                }
            }
        }
    }
    lags.sort_unstable();
    lags.dedup();
    lags.iter()
        .map(|&lag| {
            let mut agree = 0i64;
            for &(ma, a0, a1) in &t_runs {
                for &(mb, b0, b1) in &l_runs {
                    if ma == mb {
                        agree += (a1.min(b1 + lag) - a0.max(b0 + lag)).max(0);
                    }
                }
            }
            agree as f64 / window as f64
        })
        .reduce(f64::max)
}

/// Runs (motif, start, end) of the motifs of samples `from..to`, indices absolute.
fn runs(motifs: impl Iterator<Item = usize>, from: usize, to: usize) -> Vec<(usize, i64, i64)> {
    let mut out: Vec<(usize, i64, i64)> = Vec::new();
    for (k, motif) in motifs.enumerate().skip(from).take(to - from) {
        match out.last_mut() {
            Some(r) if r.0 == motif => r.2 = k as i64 + 1,
            _ => out.push((motif, k as i64, k as i64 + 1)),
        }
    }
    out
}

/// Write the paths, the distance and the picture; return the metric section.
fn write_robot_outputs(
    dir: &mut OutputDir,
    stage: &RobotStage,
    facts: &RunFacts,
) -> Result<MetricSummary, WriteError> {
    let (period_s, periods, seed) = (facts.period_s, facts.periods, stage.seed);
    let cfg = &stage.cfg;
    let empty = Vec::new();
    let tp = stage.teacher.behaviour();
    let lp = stage.learner.as_ref().map_or(&empty, |r| r.behaviour());
    let header: Vec<String> = ["t", "x", "y", "heading", "motif"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let rows = |p: &[PathSample]| {
        p.iter()
            .map(|s| {
                vec![
                    s.t,
                    s.pose.x.value(),
                    s.pose.y.value(),
                    s.pose.heading.value(),
                    (s.motif + 1) as f64,
                ]
            })
            .collect::<Vec<_>>()
    };
    dir.write(
        "teacher_path.csv",
        csv(&header, rows(tp).into_iter()).as_bytes(),
    )?;
    // A teacher rendered alone has no learner path, hence no distance.
    let with_learner = stage.learner.is_some();
    if with_learner {
        dir.write(
            "learner_path.csv",
            csv(&header, rows(lp).into_iter()).as_bytes(),
        )?;
    }
    let (ot, h) = observe_path(tp, cfg.camera_rate_hz, cfg.camera_noise_m, seed ^ 0xC0FFEE);
    let (ol, _) = observe_path(lp, cfg.camera_rate_hz, cfg.camera_noise_m, seed ^ 0xBEEF);
    let d = if with_learner {
        distance_series(&ot, &ol, h, period_s, cfg.smoothing_s)
    } else {
        Vec::new()
    };
    let (ot2, _) = observe_path(tp, cfg.camera_rate_hz, cfg.camera_noise_m, seed ^ 0xF00D);
    let floor = distance_series(&ot, &ot2, h, period_s, cfg.smoothing_s)
        .last()
        .map_or(0.0, |p| p.1);
    dir.write(
        "teacher_camera.csv",
        csv(
            &["t", "x", "y"].map(String::from),
            ot.iter()
                .enumerate()
                .map(|(k, p)| vec![k as f64 * h, p.0, p.1]),
        )
        .as_bytes(),
    )?;
    if with_learner {
        write_curvature(dir, (&ot, &ol), h, period_s, cfg.smoothing_s)?;
        dir.write(
            "distance.csv",
            csv(
                &["t".to_string(), "D".to_string()],
                d.iter().map(|&(t, v)| vec![t, v]),
            )
            .as_bytes(),
        )?;
    }
    // D(t) ends the smoother's half-window before the data: accept the last value that close.
    let reach = cfg.smoothing_s + 1.5 * h;
    let at = |t: f64| {
        d.iter()
            .rev()
            .find(|p| p.0 <= t + 1e-9)
            .filter(|p| p.0 >= t - reach)
            .map(|p| p.1)
    };
    let bbox = bounding_box(tp);
    let control_window = if tp.len() > 1 {
        (period_s / (tp[1].t - tp[0].t)).round() as usize
    } else {
        0
    };
    let fits = |b: [f64; 4]| {
        b[0] >= 0.0 && b[1] >= 0.0 && b[2] <= cfg.arena_m[0] && b[3] <= cfg.arena_m[1]
    };
    let learner_box = with_learner.then(|| bounding_box(lp));
    #[cfg(feature = "rosbag")]
    write_rosbag(dir, stage, &ot, &ol, h, &d)?;
    let metric = MetricSummary {
        final_distance: d.last().map(|p| p.1),
        distance_at_period: (1..=periods).map(|k| at(k as f64 * period_s)).collect(),
        noise_floor: floor,
        motif_agreement_last_period: if with_learner {
            motif_agreement(tp, lp, control_window)
        } else {
            None
        },
        teacher_bounding_box_m: bbox,
        teacher_fits_arena: fits(bbox) && stage.teacher.wall_contacts() == 0,
        camera_rate_hz: cfg.camera_rate_hz,
        camera_noise_m: cfg.camera_noise_m,
        smoothing_s: cfg.smoothing_s,
        smoothing_rule: if cfg.smoothing_derived {
            format!(
                "derived from the camera ({} m at {} Hz): 2 s × (noise / 1 cm)^0.4 × (period / 0.1 s)^0.2, at least 3 camera periods",
                cfg.camera_noise_m, cfg.camera_rate_hz
            )
        } else {
            "configured".into()
        },
        walls: cfg.walls.is_some(),
        wall_contacts: WallContacts {
            teacher: stage.teacher.wall_contacts(),
            learner: stage.learner.as_ref().map(Robot::wall_contacts),
        },
        learner_bounding_box_m: learner_box,
        learner_fits_arena: learner_box.map(|b| {
            fits(b)
                && stage
                    .learner
                    .as_ref()
                    .is_none_or(|r| r.wall_contacts() == 0)
        }),
    };
    dir.write(
        "paths.svg",
        paths_svg(
            cfg,
            tp,
            if with_learner { lp } else { &[] },
            &d,
            floor,
            facts.remade_from.as_deref(),
        )
        .as_bytes(),
    )?;
    Ok(metric)
}

/// `robot.mcap` and `metadata.yaml`: the run as a ROS 2 bag ([`crate::rosbag`]).
#[cfg(feature = "rosbag")]
fn write_rosbag(
    dir: &mut OutputDir,
    stage: &RobotStage,
    teacher_view: &[(f64, f64)],
    learner_view: &[(f64, f64)],
    camera_dt: f64,
    distance: &[(f64, f64)],
) -> Result<(), WriteError> {
    let mut tracks = vec![crate::rosbag::RobotTrack {
        name: "teacher",
        path: stage.teacher.behaviour(),
        camera: teacher_view,
        camera_dt,
    }];
    if let Some(l) = &stage.learner {
        tracks.push(crate::rosbag::RobotTrack {
            name: "learner",
            path: l.behaviour(),
            camera: learner_view,
            camera_dt,
        });
    }
    let (mcap, yaml) = crate::rosbag::recording(&tracks, distance).map_err(|e| WriteError {
        path: dir.root().join("robot.mcap"),
        source: std::io::Error::other(e),
    })?;
    dir.write("robot.mcap", &mcap)?;
    dir.write("metadata.yaml", yaml.as_bytes())
}

/// Like the paper's Fig. 5: teacher and learner paths side by side at the same scale (the
/// arena and everything either robot drove), axes in metres, coloured by motif and fading with
/// age, one legend under both, and D(t) below with its noise `floor` (D between two observed
/// copies of the teacher's own path) dashed; `remade_from` names where a re-made teacher was
/// heard.
pub fn paths_svg(
    cfg: &RobotConfig,
    teacher: &[PathSample],
    learner: &[PathSample],
    d: &[(f64, f64)],
    floor: f64,
    remade_from: Option<&str>,
) -> String {
    let n = cfg.motifs.len();
    let (aw, ah) = (cfg.arena_m[0], cfg.arena_m[1]);
    let mut b = [0.0, 0.0, aw, ah];
    for path in [teacher, learner] {
        if !path.is_empty() {
            let p = bounding_box(path);
            b = [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[2]),
                b[3].max(p[3]),
            ];
        }
    }
    let v = [b[0] - 0.1, b[1] - 0.1, b[2] + 0.1, b[3] + 0.1];
    let (width, left, gap) = (1100.0, 56.0, 70.0);
    let panel_w = (width - left - gap - 20.0) / 2.0;
    let scale = (panel_w / (v[2] - v[0])).min(600.0 / (v[3] - v[1]));
    let (inner_w, inner_h) = ((v[2] - v[0]) * scale, (v[3] - v[1]) * scale);
    let top = 40.0;
    let legend_y = top + inner_h + 56.0;
    let kinds: Vec<String> = cfg
        .motif_kinds
        .iter()
        .enumerate()
        .map(|(m, kind)| format!("M{} {kind}", m + 1))
        .collect();
    let legend_rows = legend_layout(&kinds, width - 2.0 * left);
    let note_y = legend_y + 18.0 * legend_rows.len() as f64 + 6.0;
    let panel_h = note_y + 24.0;
    let chart_h = 260.0;
    let height = panel_h + chart_h + 10.0;
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>"#
    );
    // A teacher re-made from what was seen is labelled so: it is the network heard in the
    // take, driven from where the take starts.
    let teacher_title = match remade_from {
        Some(file) => format!("A  teacher, re-made from {file}"),
        None => "A  teacher".to_string(),
    };
    for (k, (title, path)) in [(teacher_title.as_str(), teacher), ("B  learner", learner)]
        .into_iter()
        .enumerate()
    {
        let ox = left + k as f64 * (panel_w + gap);
        let sx = |x: f64| ox + (x - v[0]) * scale;
        let sy = |y: f64| top + (v[3] - y) * scale;
        let _ = write!(
            svg,
            r#"<text x="{ox:.1}" y="24" font-size="14" font-weight="bold">{}</text>"#,
            escape(title)
        );
        let _ = write!(
            svg,
            r##"<rect class="plot-area" x="{ox:.1}" y="{top:.1}" width="{inner_w:.1}" height="{inner_h:.1}" fill="none" stroke="#bbb"/><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#fafafa" stroke="#444"/>"##,
            sx(0.0),
            sy(ah),
            aw * scale,
            ah * scale
        );
        axes_in_metres(&mut svg, v, (ox, top, inner_w, inner_h), k == 0);
        let end = path.last().map_or(1.0, |s| s.t).max(1e-9);
        let px = |s: &PathSample| (sx(s.pose.x.value()), sy(s.pose.y.value()));
        // One polyline per run of a motif; opacity grows with time (the brighter, the newer).
        let mut i = 0;
        while i + 1 < path.len() {
            let motif = path[i].motif;
            let mut j = i;
            let mut pts = String::new();
            while j + 1 < path.len() && path[j].motif == motif {
                let (x, y) = px(&path[j]);
                let _ = write!(pts, "{x:.1},{y:.1} ");
                j += 1;
            }
            let (x, y) = px(&path[j]);
            let _ = write!(pts, "{x:.1},{y:.1}");
            // From 0.35: the first loops stay visible (a learner's first circle is its story).
            let opacity = 0.35 + 0.65 * path[i].t / end;
            let _ = write!(
                svg,
                r#"<polyline points="{pts}" fill="none" stroke="{}" stroke-width="2" stroke-opacity="{opacity:.2}"/>"#,
                color(motif, n)
            );
            i = j;
        }
    }
    for (row, entries) in legend_rows.iter().enumerate() {
        let ly = legend_y + 18.0 * row as f64;
        for &(m, x) in entries {
            let lx = left + x;
            let _ = write!(
                svg,
                r#"<g class="legend-entry"><rect x="{lx:.1}" y="{:.1}" width="12" height="12" fill="{}"/><text x="{:.1}" y="{ly:.1}" font-size="11">{}</text></g>"#,
                ly - 10.0,
                color(m, n),
                lx + 16.0,
                escape(&kinds[m])
            );
        }
    }
    for (k, line) in [
        "Colour: the motif being driven. Faint = early in the run, full colour = its end",
        "(opacity grows with time, as in the paper's Fig. 5A). Dark frame: the arena.",
    ]
    .iter()
    .enumerate()
    {
        let _ = write!(
            svg,
            r##"<text x="{left:.1}" y="{:.1}" font-size="11" fill="#444">{line}</text>"##,
            note_y + 14.0 * k as f64
        );
    }
    let chart = Chart {
        title: "C  curvature distance D(t) between teacher and learner (paper eq. 26); dashed: the noise floor".into(),
        x_label: "time (s)".into(),
        y_label: "D (1/m)".into(),
        series: {
            let mut series = vec![Series::line("D(t)", "#222", d.to_vec())];
            if let (Some(first), Some(last)) = (d.first(), d.last())
                && floor.is_finite()
            {
                series.push(Series::line(
                    "noise floor",
                    "#d62728",
                    vec![(first.0, floor), (last.0, floor)],
                ));
                series.last_mut().expect("just pushed").style = engine::plot::Style::Dashed;
            }
            series
        },
        // D is a distance: its axis starts at 0.
        y_include: Some((0.0, 0.0)),
        ..Default::default()
    };
    chart.render_into(&mut svg, 0.0, panel_h, width, chart_h);
    svg.push_str("</svg>\n");
    svg
}

/// Legend entries `(index, x offset)` in rows no wider than `width`: a 12 px swatch, the
/// label, 20 px between entries.
fn legend_layout(labels: &[String], width: f64) -> Vec<Vec<(usize, f64)>> {
    let mut rows = vec![Vec::new()];
    let mut x = 0.0;
    for (m, label) in labels.iter().enumerate() {
        let w = 16.0 + engine::plot::text_width(label, 11.0) + 20.0;
        if x > 0.0 && x + w > width {
            rows.push(Vec::new());
            x = 0.0;
        }
        rows.last_mut().expect("one row at least").push((m, x));
        x += w;
    }
    rows
}

/// Ticks in metres under a panel and, for the first panel, left of it (both panels share the
/// scale, so the second's vertical axis is the first's).
fn axes_in_metres(
    svg: &mut String,
    v: [f64; 4],
    (ox, oy, w, h): (f64, f64, f64, f64),
    y_axis: bool,
) {
    let scale = w / (v[2] - v[0]);
    for t in engine::plot::ticks(v[0], v[2], 6) {
        let x = ox + (t - v[0]) * scale;
        let _ = write!(
            svg,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444"/><text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"##,
            oy + h,
            oy + h + 4.0,
            oy + h + 16.0,
            engine::plot::tick_label(t)
        );
    }
    let _ = write!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">x (m)</text>"#,
        ox + w / 2.0,
        oy + h + 32.0
    );
    if !y_axis {
        return;
    }
    for t in engine::plot::ticks(v[1], v[3], 5) {
        let y = oy + (v[3] - t) * scale;
        let _ = write!(
            svg,
            r##"<line x1="{:.1}" y1="{y:.1}" x2="{ox:.1}" y2="{y:.1}" stroke="#444"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"##,
            ox - 4.0,
            ox - 6.0,
            y + 4.0,
            engine::plot::tick_label(t)
        );
    }
    let _ = write!(
        svg,
        r#"<text transform="translate({:.1},{:.1}) rotate(-90)" font-size="12" text-anchor="middle">y (m)</text>"#,
        ox - 40.0,
        oy + h / 2.0
    );
}

/// The camera's views of the teacher and the learner, (x, y) every camera period.
type CameraViews<'a> = (&'a [(f64, f64)], &'a [(f64, f64)]);

/// `curvature.csv` (t, c_teacher, c_learner: the curvature of each robot's camera view after
/// smoothing, in 1/m) and `curvature.svg`, the paper's Fig. 5C inset: the learner's curvature
/// with the teacher's superimposed, in the first, a middle and the last full period, the
/// teacher shifted by the lag that D(t) picks at the window's end.
fn write_curvature(
    dir: &mut OutputDir,
    views: CameraViews<'_>,
    h: f64,
    period_s: f64,
    smoothing_s: f64,
) -> Result<(), WriteError> {
    let smoother = crate::curvature::Smoother::cubic((smoothing_s / h).round() as usize);
    let trim = |mut c: Vec<f64>| {
        c.truncate(c.len().saturating_sub(smoother.half_window));
        c
    };
    let (teacher, learner) = views;
    let ct = trim(crate::curvature::curvature(teacher, h, &smoother));
    let cl = trim(crate::curvature::curvature(learner, h, &smoother));
    let m = ct.len().min(cl.len());
    dir.write(
        "curvature.csv",
        csv(
            &["t", "c_teacher", "c_learner"].map(String::from),
            (0..m).map(|k| vec![k as f64 * h, ct[k], cl[k]]),
        )
        .as_bytes(),
    )?;
    let window = ((period_s / h).round() as usize).max(1);
    let full = m / window;
    if full == 0 {
        return Ok(());
    }
    let picks = [0, full / 2, full - 1];
    let names = ["first period", "a middle period", "last period"];
    let charts: Vec<Chart> = picks
        .iter()
        .zip(names)
        .enumerate()
        .map(|(i, (&p, name))| {
            let (a, b) = (p * window, (p + 1) * window);
            let lag = best_lag(&ct, &cl, b, window);
            Chart {
                title: format!(
                    "{}  {name}: learner (blue) and teacher (orange) shifted by D(t)'s lag, {:.1} s",
                    ["A", "B", "C"][i],
                    lag as f64 * h
                ),
                x_label: "time (s)".into(),
                y_label: "curvature (1/m)".into(),
                series: vec![
                    Series::line(
                        "learner",
                        "#1f77b4",
                        (a..b).map(|k| (k as f64 * h, cl[k])).collect(),
                    ),
                    Series::line(
                        "teacher",
                        "#ff7f0e",
                        (a..b)
                            .filter(|&k| k + lag < m)
                            .map(|k| (k as f64 * h, ct[k + lag]))
                            .collect(),
                    ),
                ],
                ..Default::default()
            }
        })
        .collect();
    dir.write(
        "curvature.svg",
        engine::plot::figure(&charts, 1100.0, 230.0).as_bytes(),
    )
}

/// The lag k ≤ `window` that D(t) (paper eq. 26) picks for the window of learner samples
/// ending at `end`: the teacher's curvature at s + k closest to the learner's at s.
fn best_lag(teacher: &[f64], learner: &[f64], end: usize, window: usize) -> usize {
    let start = end.saturating_sub(window);
    let m = teacher.len().min(learner.len());
    let cost = |k: usize| -> f64 {
        (start..end)
            .filter(|s| s + k < m)
            .map(|s| {
                let d = teacher[s + k] - learner[s];
                d * d
            })
            .sum::<f64>()
            / (start..end).filter(|s| s + k < m).count().max(1) as f64
    };
    (0..=window)
        .min_by(|&a, &b| cost(a).total_cmp(&cost(b)))
        .unwrap_or(0)
}

#[cfg(test)]
mod agreement_tests {
    use super::*;

    fn path(motifs: &[usize]) -> Vec<PathSample> {
        motifs
            .iter()
            .enumerate()
            .map(|(k, &motif)| PathSample {
                t: k as f64,
                pose: crate::Pose::default(),
                motif,
                command: crate::WheelCommand {
                    speed: crate::units::MetersPerSecond(0.1),
                    turn_rate: crate::units::RadiansPerSecond(0.0),
                },
            })
            .collect()
    }

    fn brute(teacher: &[PathSample], learner: &[PathSample], window: usize) -> Option<f64> {
        let m = teacher.len().min(learner.len());
        if m < 2 * window || window == 0 {
            return None;
        }
        let start = m - window;
        (0..=window)
            .map(|lag| {
                (start..m)
                    .filter(|&s| teacher[s].motif == learner[s - lag].motif)
                    .count() as f64
                    / window as f64
            })
            .reduce(f64::max)
    }

    #[test]
    fn runs_give_the_sample_by_sample_agreement() {
        let mut seed = 7u64;
        let mut next = |k: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % k
        };
        for _ in 0..200 {
            let len = 20 + next(200) as usize;
            let mut seq = |flip: u64| {
                let mut m = next(4) as usize;
                (0..len)
                    .map(|_| {
                        if next(flip) == 0 {
                            m = next(4) as usize;
                        }
                        m
                    })
                    .collect::<Vec<_>>()
            };
            let (a, b) = (path(&seq(9)), path(&seq(5)));
            let window = 1 + next(len as u64 / 2) as usize;
            assert_eq!(motif_agreement(&a, &b, window), brute(&a, &b, window));
        }
    }
}
