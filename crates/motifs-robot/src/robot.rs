//! The robot as a motif backend: a motif table, argmax or blended selection, wheel noise, and
//! the recorded path.

use crate::pioneer::{Platform, Pose, WheelCommand};
use crate::units::{MetersPerSecond, RadiansPerSecond, Seconds};
use wlc::Motifs;

/// How the activity picks the command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Selection {
    /// The motif of the most active neuron (paper eq. 24).
    Argmax,
    /// A blend: speed and turn rate weighted by x_j / Σx (smooth at switches).
    Blend,
}

/// One sample of a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample {
    /// Time, s.
    pub t: f64,
    /// Pose at `t`.
    pub pose: Pose,
    /// The motif running from `t` on (0-based).
    pub motif: usize,
    /// The command sent from `t` on (after selection, before wheel noise): what a controller
    /// publishes on `cmd_vel`.
    pub command: WheelCommand,
}

/// The walls of a rectangular arena `[0, width] × [0, height]` (m) and the robot's body radius:
/// the robot's centre stays at least `body_radius` from every wall. A command that would carry
/// it further is blocked in its outward component, as a bumper would stop it; it slides along
/// the wall and turns freely.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walls {
    /// Arena width, m.
    pub width: f64,
    /// Arena height, m.
    pub height: f64,
    /// The robot's body radius, m.
    pub body_radius: f64,
}

impl Walls {
    /// The position the wall lets the centre reach, and whether it blocked anything.
    fn confine(&self, x: f64, y: f64) -> (f64, f64, bool) {
        let r = self.body_radius;
        let cx = x.clamp(r, (self.width - r).max(r));
        let cy = y.clamp(r, (self.height - r).max(r));
        (cx, cy, cx != x || cy != y)
    }
}

/// A differential-drive robot driven by a network's activity.
///
/// ```
/// use motifs_robot::{MotifKind, Platform, Robot, Selection, WheelCommand};
/// use wlc::Motifs;
/// let p = Platform::default();
/// let table = vec![
///     WheelCommand::new(MotifKind::Straight, 0.1, None, &p).unwrap(),
///     WheelCommand::new(MotifKind::Left, 0.1, Some(0.17), &p).unwrap(),
///     WheelCommand::new(MotifKind::Right, 0.1, Some(0.17), &p).unwrap(),
/// ];
/// let mut robot = Robot::new(p, table, Selection::Argmax, 50.0);
/// for _ in 0..50 {
///     robot.advance(&[0.9, 0.05, 0.05], 0.02); // one second straight ahead
/// }
/// let end = robot.behaviour().last().unwrap().pose;
/// assert!((end.x.value() - 0.1).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct Robot {
    platform: Platform,
    table: Vec<WheelCommand>,
    selection: Selection,
    rate_hz: f64,
    start: Pose,
    path: Vec<PathSample>,
    t: f64,
    wheel_noise: f64,
    rng: rand_chacha::ChaCha8Rng,
    seed: u64,
    walls: Option<Walls>,
    touching: bool,
    contacts: usize,
}

impl Robot {
    /// A robot with a motif table (one command per neuron), sampled at `rate_hz`, starting at
    /// the origin facing +x.
    pub fn new(
        platform: Platform,
        table: Vec<WheelCommand>,
        selection: Selection,
        rate_hz: f64,
    ) -> Self {
        Self {
            platform,
            table,
            selection,
            rate_hz,
            start: Pose::default(),
            path: Vec::new(),
            t: 0.0,
            wheel_noise: 0.0,
            rng: rand::SeedableRng::seed_from_u64(0),
            seed: 0,
            walls: None,
            touching: false,
            contacts: 0,
        }
    }

    /// Keep the robot inside `walls` (see [`Walls`]).
    ///
    /// ```
    /// use motifs_robot::{MotifKind, Platform, Pose, Robot, Selection, Walls, WheelCommand};
    /// use motifs_robot::units::{Meters, Radians};
    /// use wlc::Motifs;
    /// let p = Platform::default();
    /// let ahead = vec![WheelCommand::new(MotifKind::Straight, 0.5, None, &p).unwrap()];
    /// let start = Pose { x: Meters(1.0), y: Meters(1.0), heading: Radians(0.0) };
    /// let mut robot = Robot::new(p, ahead, Selection::Argmax, 10.0)
    ///     .with_start(start)
    ///     .with_walls(Walls { width: 2.0, height: 2.0, body_radius: 0.2 });
    /// for _ in 0..100 { robot.advance(&[1.0], 0.1); } // 5 m straight at a wall 0.8 m away
    /// let end = robot.behaviour().last().unwrap().pose;
    /// assert_eq!(end.x.value(), 1.8);
    /// assert_eq!(robot.wall_contacts(), 1);
    /// ```
    pub fn with_walls(mut self, walls: Walls) -> Self {
        self.walls = Some(walls);
        self
    }

    /// How many times the robot ran into a wall (each contact counted once, however long).
    pub fn wall_contacts(&self) -> usize {
        self.contacts
    }

    /// Start from `pose` instead of the origin.
    pub fn with_start(mut self, pose: Pose) -> Self {
        self.start = pose;
        self
    }

    /// Add Gaussian noise of standard deviation `sd` m/s to each wheel's speed, independently
    /// per sample, reproducible from `seed`.
    pub fn with_wheel_noise(mut self, sd: f64, seed: u64) -> Self {
        self.wheel_noise = sd;
        self.seed = seed;
        self.rng = rand::SeedableRng::seed_from_u64(seed);
        self
    }

    fn normal(&mut self) -> f64 {
        engine::normal(&mut self.rng)
    }

    /// The command the activity `x` selects (before wheel noise), and the motif of the most
    /// active neuron.
    ///
    /// ```
    /// use motifs_robot::{MotifKind, Platform, Robot, Selection, WheelCommand};
    /// let p = Platform::default();
    /// let table = vec![
    ///     WheelCommand::new(MotifKind::Straight, 0.1, None, &p).unwrap(),
    ///     WheelCommand::new(MotifKind::Spin, 1.0, None, &p).unwrap(),
    /// ];
    /// let robot = Robot::new(p, table, Selection::Argmax, 50.0);
    /// let (cmd, motif) = robot.command_for(&[0.1, 0.9]);
    /// assert_eq!((cmd.speed.value(), cmd.turn_rate.value(), motif), (0.0, 1.0, 1));
    /// ```
    pub fn command_for(&self, x: &[f64]) -> (WheelCommand, usize) {
        let on = wlc::argmax(x);
        match self.selection {
            Selection::Argmax => (self.table[on], on),
            Selection::Blend => {
                let total: f64 = x
                    .iter()
                    .map(|v| v.max(0.0))
                    .sum::<f64>()
                    .max(f64::MIN_POSITIVE);
                let (mut v, mut w) = (0.0, 0.0);
                for (c, &xj) in self.table.iter().zip(x) {
                    v += c.speed.value() * xj.max(0.0) / total;
                    w += c.turn_rate.value() * xj.max(0.0) / total;
                }
                (
                    WheelCommand {
                        speed: MetersPerSecond(v),
                        turn_rate: RadiansPerSecond(w),
                    },
                    on,
                )
            }
        }
    }
}

impl Motifs for Robot {
    type Behaviour = Vec<PathSample>;

    fn motif_count(&self) -> usize {
        self.table.len()
    }

    fn advance(&mut self, x: &[f64], dt: f64) {
        let (commanded, motif) = self.command_for(x);
        let mut cmd = commanded;
        if self.wheel_noise > 0.0 {
            let (l, r) = cmd.wheel_speeds(&self.platform);
            let (nl, nr) = (
                self.normal() * self.wheel_noise,
                self.normal() * self.wheel_noise,
            );
            cmd = WheelCommand::from_wheels(
                l + MetersPerSecond(nl),
                r + MetersPerSecond(nr),
                &self.platform,
            );
        }
        let pose = self.path.last().map_or(self.start, |s| s.pose);
        if self.path.is_empty() {
            self.path.push(PathSample {
                t: 0.0,
                pose,
                motif,
                command: commanded,
            });
        }
        self.t += dt;
        let mut next = pose.advance(&cmd, Seconds(dt));
        if let Some(walls) = &self.walls {
            let (x, y, blocked) = walls.confine(next.x.value(), next.y.value());
            next.x = crate::units::Meters(x);
            next.y = crate::units::Meters(y);
            if blocked && !self.touching {
                self.contacts += 1;
            }
            self.touching = blocked;
        }
        if let Some(last) = self.path.last_mut() {
            last.motif = motif;
            last.command = commanded;
        }
        self.path.push(PathSample {
            t: self.t,
            pose: next,
            motif,
            command: commanded,
        });
    }

    fn behaviour(&self) -> &Vec<PathSample> {
        &self.path
    }

    fn sample_rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// Back to the start pose and the noise generator's first draw.
    fn reset(&mut self) {
        self.path.clear();
        self.t = 0.0;
        self.rng = rand::SeedableRng::seed_from_u64(self.seed);
        self.touching = false;
        self.contacts = 0;
    }
}
