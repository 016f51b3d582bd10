//! The robot's `[backend]` table (`kind = "robot"`): typed parameters with their defaults and
//! ranges, every error located.
//!
//! | key | default | range |
//! |---|---|---|
//! | `selection` | `"argmax"` | `"argmax"` (paper eq. 24) or `"blend"` |
//! | `arena_m` | `[8.0, 3.5]` | two lengths > 0 m |
//! | `start` | the arena's centre, heading 0 | x m, y m, heading rad (the teacher's) |
//! | `learner_start` | `start` turned half a turn about the arena's centre | x m, y m, heading rad |
//! | `walls` | true when `arena_m` is given | a robot stops at the arena's walls ([`crate::Walls`]) |
//! | `control_rate_hz` | 50 | 0 < rate ≤ 10000 Hz |
//! | `wheel_noise_mps` | 0 | 0 ≤ noise < 1 m/s |
//! | `camera_rate_hz` | 10 | 0 < rate ≤ 1000 Hz |
//! | `camera_noise_m` | 0 | 0 ≤ noise < 1 m |
//! | `smoothing_s` | derived ([`derived_smoothing_s`]) | 0 < half-window ≤ 60 s |
//! | `platform.*` | the Pioneer 3DX's | lengths, speeds, rates > 0; `body_radius_m` ≥ 0 |
//! | `[[backend.motifs]]` | — | one per motif: `kind` straight/left/right/spin, `speed_mps`, `radius_m`, `turn_rate_deg_s` |

use crate::pioneer::{MotifKind, Platform, WheelCommand};
use crate::robot::Selection;
use crate::units::{Meters, MetersPerSecond, RadiansPerSecond};
use engine::config::{BackendTable, Result};
use serde::Deserialize;
use toml::Spanned;

/// The validated robot backend.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotConfig {
    /// Platform geometry and limits.
    pub platform: Platform,
    /// One command per motif, motif 1 first.
    pub motifs: Vec<WheelCommand>,
    /// The motif kinds as written (for pictures).
    pub motif_kinds: Vec<String>,
    /// Argmax or blend.
    pub selection: Selection,
    /// Arena width and height, m.
    pub arena_m: [f64; 2],
    /// The teacher's start pose (x m, y m, heading rad).
    pub start: [f64; 3],
    /// The learner's start pose.
    pub learner_start: [f64; 3],
    /// The arena's walls, when robots are kept inside it.
    pub walls: Option<crate::Walls>,
    /// Rate at which the activity drives the wheels, Hz.
    pub control_rate_hz: f64,
    /// Standard deviation of wheel-speed noise, m/s.
    pub wheel_noise_mps: f64,
    /// Rate of the camera observing the paths, Hz.
    pub camera_rate_hz: f64,
    /// Standard deviation of the camera's position noise, m.
    pub camera_noise_m: f64,
    /// Half-width of the Savitzky–Golay smoothing window, s.
    pub smoothing_s: f64,
    /// Whether `smoothing_s` was configured or derived from the camera.
    pub smoothing_derived: bool,
}

/// The Savitzky–Golay half-window for a camera of position noise `noise_m` and `rate_hz`: the
/// window at which the noise in the estimated curvature is what a 2 s window leaves of 1 cm
/// noise at 10 Hz (a noise floor of D ≈ 0.5 1/m on the flower; README, "The robot"), never
/// below three camera periods.
///
/// A cubic fit's second derivative over a half-window of m samples h apart has noise
/// σ / (h² m^{5/2}) = σ h^{1/2} / T^{5/2} (T = m h): keeping it fixed gives
/// T ∝ σ^{2/5} h^{1/5}.
///
/// ```
/// use motifs_robot::config::derived_smoothing_s;
/// assert!((derived_smoothing_s(0.01, 10.0) - 2.0).abs() < 1e-12);
/// assert!((derived_smoothing_s(0.0, 10.0) - 0.3).abs() < 1e-12); // three camera periods
/// assert!(derived_smoothing_s(0.02, 10.0) > 2.0);
/// ```
pub fn derived_smoothing_s(noise_m: f64, rate_hz: f64) -> f64 {
    let h = 1.0 / rate_hz;
    let t = 2.0 * (noise_m / 0.01).powf(0.4) * (h / 0.1).powf(0.2);
    t.max(3.0 * h).min(60.0)
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    #[allow(dead_code)]
    kind: String,
    selection: Option<Spanned<String>>,
    arena_m: Option<Spanned<Vec<Spanned<f64>>>>,
    start: Option<Spanned<Vec<Spanned<f64>>>>,
    learner_start: Option<Spanned<Vec<Spanned<f64>>>>,
    walls: Option<Spanned<bool>>,
    control_rate_hz: Option<Spanned<f64>>,
    wheel_noise_mps: Option<Spanned<f64>>,
    camera_rate_hz: Option<Spanned<f64>>,
    camera_noise_m: Option<Spanned<f64>>,
    smoothing_s: Option<Spanned<f64>>,
    platform: Option<RawPlatform>,
    motifs: Option<Spanned<Vec<Spanned<RawMotif>>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlatform {
    wheel_radius_m: Option<Spanned<f64>>,
    wheel_separation_m: Option<Spanned<f64>>,
    max_speed_mps: Option<Spanned<f64>>,
    max_turn_rate_deg_s: Option<Spanned<f64>>,
    body_radius_m: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotif {
    kind: Spanned<String>,
    speed_mps: Option<Spanned<f64>>,
    radius_m: Option<Spanned<f64>>,
    turn_rate_deg_s: Option<Spanned<f64>>,
}

/// The robot's body radius unless `platform.body_radius_m` says otherwise: half the diagonal of
/// the Pioneer 3DX's 455 × 381 mm footprint, rounded down.
pub const DEFAULT_BODY_RADIUS_M: f64 = 0.25;

const KEYS: &[&str] = &[
    "kind",
    "selection",
    "arena_m",
    "start",
    "learner_start",
    "walls",
    "control_rate_hz",
    "wheel_noise_mps",
    "camera_rate_hz",
    "camera_noise_m",
    "smoothing_s",
    "platform",
    "motifs",
];
const PLATFORM_KEYS: &[&str] = &[
    "wheel_radius_m",
    "wheel_separation_m",
    "max_speed_mps",
    "max_turn_rate_deg_s",
    "body_radius_m",
];
const MOTIF_KEYS: &[&str] = &["kind", "speed_mps", "radius_m", "turn_rate_deg_s"];

impl RobotConfig {
    /// Read and check the `[backend]` table of a robot config.
    ///
    /// ```
    /// use engine::config::{BackendTable, Source};
    /// let text = "[backend]\nkind = \"robot\"\n[[backend.motifs]]\nkind = \"straight\"\nspeed_mps = 0.1\n";
    /// let t = BackendTable { source: Source::new("r.toml".as_ref(), text), motifs: Some(1) };
    /// let cfg = motifs_robot::RobotConfig::parse(&t).unwrap();
    /// assert_eq!(cfg.control_rate_hz, 50.0);
    /// let bad = "[backend]\nkind = \"robot\"\ngating = \"argmax\"\n";
    /// let t = BackendTable { source: Source::new("r.toml".as_ref(), bad), motifs: Some(1) };
    /// assert!(motifs_robot::RobotConfig::parse(&t).unwrap_err().to_string()
    ///     .starts_with("r.toml:3:1: backend.gating: not a robot key"));
    /// ```
    ///
    /// # Errors
    /// A key of another kind, a value out of range, a motif the platform cannot drive.
    pub fn parse(table: &BackendTable<'_>) -> Result<Self> {
        table.allow_keys("backend", KEYS, "a robot key")?;
        table.allow_keys("backend.platform", PLATFORM_KEYS, "a platform key")?;
        table.allow_keys("backend.motifs", MOTIF_KEYS, "a robot motif key")?;
        let raw = table.deserialize::<RawRobot>()?;
        let src = table.source;
        let b = raw.get_ref();
        let pos = |v: f64| v > 0.0 && v.is_finite();
        let platform = platform(table, b.platform.as_ref())?;
        let list = table.motif_table(&b.motifs, raw.span(), "a robot")?;
        let mut motifs = Vec::with_capacity(list.len());
        let mut kinds = Vec::with_capacity(list.len());
        for (j, m) in list.iter().enumerate() {
            motifs.push(motif(table, j, m, &platform)?);
            kinds.push(m.get_ref().kind.get_ref().clone());
        }
        let selection = match src.choice(
            "backend.selection",
            &b.selection,
            &["argmax", "blend"],
            "selection",
            raw.span(),
        )? {
            "blend" => Selection::Blend,
            _ => Selection::Argmax,
        };
        let arena = fixed_list(table, "backend.arena_m", &b.arena_m, vec![8.0, 3.5])?;
        if !arena.iter().all(|&a| pos(a)) {
            return src.error(
                b.arena_m.as_ref().map_or(raw.span(), |a| a.span()),
                "backend.arena_m",
                "allowed two lengths > 0 m (width, height)",
            );
        }
        let start = fixed_list(
            table,
            "backend.start",
            &b.start,
            vec![arena[0] / 2.0, arena[1] / 2.0, 0.0],
        )?;
        let finite = |key: &str, v: &Option<Spanned<Vec<Spanned<f64>>>>, p: &[f64]| {
            if p.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                src.error(
                    v.as_ref().map_or(raw.span(), |a| a.span()),
                    key,
                    format!("{p:?}: allowed finite numbers (x m, y m, heading rad)"),
                )
            }
        };
        finite("backend.start", &b.start, &start)?;
        let (w, h) = (arena[0], arena[1]);
        let learner_start = fixed_list(
            table,
            "backend.learner_start",
            &b.learner_start,
            vec![w - start[0], h - start[1], start[2] + std::f64::consts::PI],
        )?;
        finite("backend.learner_start", &b.learner_start, &learner_start)?;
        let body_radius = src.scalar(
            "backend.platform.body_radius_m",
            &b.platform.as_ref().and_then(|p| p.body_radius_m.clone()),
            DEFAULT_BODY_RADIUS_M,
            |v| (0.0..10.0).contains(&v),
            "0 ≤ radius < 10 m",
        )?;
        let walls_on = b
            .walls
            .as_ref()
            .map_or(b.arena_m.is_some(), |w| *w.get_ref());
        let walls = walls_on.then_some(crate::Walls {
            width: w,
            height: h,
            body_radius,
        });
        if walls.is_some() && 2.0 * body_radius >= w.min(h) {
            let span = b
                .platform
                .as_ref()
                .and_then(|p| p.body_radius_m.as_ref())
                .map_or(raw.span(), Spanned::span);
            return src.error(
                span,
                "backend.platform.body_radius_m",
                format!(
                    "{body_radius} m does not fit the {w} × {h} m arena between its walls: allowed a radius < {} m (half the shorter side), or a larger backend.arena_m, or walls = false",
                    w.min(h) / 2.0
                ),
            );
        }
        if let Some(walls) = &walls {
            for (key, pose, v) in [
                ("backend.start", &start, &b.start),
                ("backend.learner_start", &learner_start, &b.learner_start),
            ] {
                let inside = |c: f64, len: f64| c >= body_radius && c <= len - body_radius;
                if !(inside(pose[0], walls.width) && inside(pose[1], walls.height)) {
                    return src.error(
                        v.as_ref().map_or(raw.span(), |a| a.span()),
                        key,
                        format!(
                            "({}, {}) is outside the walls: allowed {body_radius} ≤ x ≤ {} and {body_radius} ≤ y ≤ {} (the arena less the body radius)",
                            pose[0],
                            pose[1],
                            w - body_radius,
                            h - body_radius
                        ),
                    );
                }
            }
        }
        let nonneg = |v: f64| (0.0..1.0).contains(&v);
        let camera_rate_hz = src.scalar(
            "backend.camera_rate_hz",
            &b.camera_rate_hz,
            10.0,
            |v| (0.1..=1e3).contains(&v),
            "0.1 ≤ rate ≤ 1000 Hz",
        )?;
        let camera_noise_m = src.scalar(
            "backend.camera_noise_m",
            &b.camera_noise_m,
            0.0,
            nonneg,
            "0 ≤ noise < 1 m",
        )?;
        Ok(Self {
            platform,
            motifs,
            motif_kinds: kinds,
            selection,
            arena_m: [arena[0], arena[1]],
            start: [start[0], start[1], start[2]],
            learner_start: [learner_start[0], learner_start[1], learner_start[2]],
            walls,
            control_rate_hz: src.scalar(
                "backend.control_rate_hz",
                &b.control_rate_hz,
                50.0,
                |v| (1.0..=1e4).contains(&v),
                "1 ≤ rate ≤ 10000 Hz (below 1 Hz a wheel command lasts longer than most motifs)",
            )?,
            wheel_noise_mps: src.scalar(
                "backend.wheel_noise_mps",
                &b.wheel_noise_mps,
                0.0,
                nonneg,
                "0 ≤ noise < 1 m/s",
            )?,
            camera_rate_hz,
            camera_noise_m,
            smoothing_s: src.scalar(
                "backend.smoothing_s",
                &b.smoothing_s,
                derived_smoothing_s(camera_noise_m, camera_rate_hz),
                |v| v > 0.0 && v <= 60.0,
                "0 < half-window ≤ 60 s",
            )?,
            smoothing_derived: b.smoothing_s.is_none(),
        })
    }
}

/// Every platform quantity is a positive finite number, defaulting to the Pioneer's.
fn platform(table: &BackendTable<'_>, raw: Option<&RawPlatform>) -> Result<Platform> {
    let defaults = Platform::default();
    let Some(p) = raw else {
        return Ok(defaults);
    };
    let positive = |key: &str, v: &Option<Spanned<f64>>, default: f64, allowed: &str| {
        let key = format!("backend.platform.{key}");
        table
            .source
            .scalar(&key, v, default, |v| v > 0.0 && v.is_finite(), allowed)
    };
    Ok(Platform {
        wheel_radius: Meters(positive(
            "wheel_radius_m",
            &p.wheel_radius_m,
            defaults.wheel_radius.value(),
            "a length > 0 m",
        )?),
        wheel_separation: Meters(positive(
            "wheel_separation_m",
            &p.wheel_separation_m,
            defaults.wheel_separation.value(),
            "a length > 0 m",
        )?),
        max_speed: MetersPerSecond(positive(
            "max_speed_mps",
            &p.max_speed_mps,
            defaults.max_speed.value(),
            "a speed > 0 m/s",
        )?),
        max_turn_rate: RadiansPerSecond(
            positive(
                "max_turn_rate_deg_s",
                &p.max_turn_rate_deg_s,
                defaults.max_turn_rate.value().to_degrees(),
                "a rate > 0 °/s",
            )?
            .to_radians(),
        ),
    })
}

fn motif(
    table: &BackendTable<'_>,
    j: usize,
    m: &Spanned<RawMotif>,
    platform: &Platform,
) -> Result<WheelCommand> {
    let src = table.source;
    let raw = m.get_ref();
    let key = format!("backend.motifs[{j}]");
    let kind = match raw.kind.get_ref().as_str() {
        "straight" => MotifKind::Straight,
        "left" => MotifKind::Left,
        "right" => MotifKind::Right,
        "spin" => MotifKind::Spin,
        other => {
            return src.error(
                raw.kind.span(),
                format!("{key}.kind"),
                format!(
                    "{other:?} is not a motif: allowed \"straight\", \"left\", \"right\", \"spin\""
                ),
            );
        }
    };
    // Keys that mean nothing for this kind are mistakes, not defaults.
    let takes: &[&str] = match kind {
        MotifKind::Straight => &["speed_mps"],
        MotifKind::Left | MotifKind::Right => &["speed_mps", "radius_m"],
        MotifKind::Spin => &["turn_rate_deg_s"],
    };
    for (name, given) in [
        ("speed_mps", raw.speed_mps.as_ref().map(Spanned::span)),
        ("radius_m", raw.radius_m.as_ref().map(Spanned::span)),
        (
            "turn_rate_deg_s",
            raw.turn_rate_deg_s.as_ref().map(Spanned::span),
        ),
    ] {
        if let Some(span) = given
            && !takes.contains(&name)
        {
            return src.error(
                span,
                format!("{key}.{name}"),
                format!(
                    "means nothing for a {:?} motif: it takes {}",
                    raw.kind.get_ref(),
                    takes.join(", ")
                ),
            );
        }
    }
    let speed = match kind {
        MotifKind::Spin => match &raw.turn_rate_deg_s {
            Some(r) => r.get_ref().to_radians(),
            None => {
                return src.error(
                    m.span(),
                    format!("{key}.turn_rate_deg_s"),
                    "missing: a spin needs turn_rate_deg_s (positive: left)",
                );
            }
        },
        _ => match &raw.speed_mps {
            Some(v) => *v.get_ref(),
            None => {
                return src.error(
                    m.span(),
                    format!("{key}.speed_mps"),
                    "missing: the motif's linear speed in m/s (negative: reverse)",
                );
            }
        },
    };
    let radius = raw.radius_m.as_ref().map(|r| *r.get_ref());
    match WheelCommand::new(kind, speed, radius, platform) {
        Ok(c) => Ok(c),
        Err(e) => src.error(m.span(), key, e.to_string()),
    }
}

/// A fixed-length list of numbers, else `default`.
fn fixed_list(
    table: &BackendTable<'_>,
    key: &str,
    v: &Option<Spanned<Vec<Spanned<f64>>>>,
    default: Vec<f64>,
) -> Result<Vec<f64>> {
    let Some(list) = v else {
        return Ok(default);
    };
    let len = default.len();
    if list.get_ref().len() != len {
        return table.source.error(
            list.span(),
            key,
            format!(
                "has {} entries: allowed exactly {len}",
                list.get_ref().len()
            ),
        );
    }
    Ok(list.get_ref().iter().map(|x| *x.get_ref()).collect())
}
