//! A differential-drive Pioneer 3DX: geometry, limits, motif commands and exact arc kinematics.
//!
//! # Geometry and limits (configurable; sources disagree)
//! | parameter | default | source |
//! |---|---|---|
//! | wheel radius | 0.0975 m | Adept MobileRobots Pioneer 3DX datasheet (195 mm wheels) |
//! | wheel separation | 0.33 m | Webots and Stage Pioneer 3DX models (ARIA's DiffConvFactor implies ≈ 0.357 m) |
//! | top linear speed | 1.2 m/s | datasheet |
//! | top turn rate | 300 °/s | datasheet |
//!
//! A motif is a wheel command held while its neuron is on (paper sec. V: 10 cm/s, turns of
//! 17 cm radius). Commands beyond the limits are rejected when the motif table is built.

use crate::units::{Meters, MetersPerSecond, Radians, RadiansPerSecond, Seconds};
use nalgebra::{Isometry2, Vector2};

/// The platform's geometry and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Platform {
    /// Wheel radius.
    pub wheel_radius: Meters,
    /// Distance between the wheels' contact points.
    pub wheel_separation: Meters,
    /// Largest speed of either wheel's contact point (and of the body).
    pub max_speed: MetersPerSecond,
    /// Largest turn rate.
    pub max_turn_rate: RadiansPerSecond,
}

impl Default for Platform {
    fn default() -> Self {
        Self {
            wheel_radius: Meters(0.0975),
            wheel_separation: Meters(0.33),
            max_speed: MetersPerSecond(1.2),
            max_turn_rate: RadiansPerSecond(300f64.to_radians()),
        }
    }
}

/// What a motif does, as written in a motif table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MotifKind {
    /// Forward (or backward, with a negative speed) in a straight line.
    Straight,
    /// Forward along a circle to the left (counter-clockwise) of the given radius.
    Left,
    /// Forward along a circle to the right (clockwise).
    Right,
    /// Turn on the spot at the given turn rate (positive: left).
    Spin,
}

/// A motif's command: body speed and turn rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelCommand {
    /// Linear speed of the body's centre.
    pub speed: MetersPerSecond,
    /// Turn rate (positive: counter-clockwise).
    pub turn_rate: RadiansPerSecond,
}

/// Why a command cannot be driven.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CommandError {
    /// A non-finite or non-positive parameter where one is needed.
    #[error("{what} = {value} is out of range: allowed {allowed}")]
    Parameter {
        /// Parameter name.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
    /// Beyond the platform's limits.
    #[error("{what} {value:.4} exceeds the platform limit {limit:.4}")]
    Limit {
        /// Which quantity.
        what: &'static str,
        /// Its magnitude.
        value: f64,
        /// The limit.
        limit: f64,
    },
}

impl WheelCommand {
    /// The command of a motif: `speed` (m/s) and, for turns, `radius` (m); for `Spin`, `speed`
    /// is read as the turn rate in rad/s.
    ///
    /// ```
    /// use motifs_robot::{MotifKind, Platform, WheelCommand};
    /// let left = WheelCommand::new(MotifKind::Left, 0.1, Some(0.17), &Platform::default()).unwrap();
    /// assert!((left.turn_rate.value() - 0.1 / 0.17).abs() < 1e-12);
    /// assert!(WheelCommand::new(MotifKind::Straight, 2.0, None, &Platform::default()).is_err());
    /// ```
    ///
    /// # Errors
    /// A missing or non-positive radius for a turn, or a wheel, speed or turn rate beyond the
    /// platform's limits.
    pub fn new(
        kind: MotifKind,
        speed: f64,
        radius: Option<f64>,
        platform: &Platform,
    ) -> Result<Self, CommandError> {
        if !speed.is_finite() {
            return Err(CommandError::Parameter {
                what: "speed_mps",
                value: speed,
                allowed: "a finite number".into(),
            });
        }
        let turn = |sign: f64| -> Result<Self, CommandError> {
            let r = radius.unwrap_or(f64::NAN);
            if !(r > 0.0 && r.is_finite()) {
                return Err(CommandError::Parameter {
                    what: "radius_m",
                    value: r,
                    allowed: "a finite radius > 0 m (required for left and right turns)".into(),
                });
            }
            Ok(Self {
                speed: MetersPerSecond(speed),
                turn_rate: RadiansPerSecond(sign * speed / r),
            })
        };
        let cmd = match kind {
            MotifKind::Straight => Self {
                speed: MetersPerSecond(speed),
                turn_rate: RadiansPerSecond(0.0),
            },
            MotifKind::Left => turn(1.0)?,
            MotifKind::Right => turn(-1.0)?,
            MotifKind::Spin => Self {
                speed: MetersPerSecond(0.0),
                turn_rate: RadiansPerSecond(speed),
            },
        };
        cmd.check(platform)?;
        Ok(cmd)
    }

    /// Left and right wheel (contact point) speeds: `v ∓ ω b / 2`.
    pub fn wheel_speeds(&self, platform: &Platform) -> (MetersPerSecond, MetersPerSecond) {
        let half = self.turn_rate.value() * platform.wheel_separation.value() / 2.0;
        (
            MetersPerSecond(self.speed.value() - half),
            MetersPerSecond(self.speed.value() + half),
        )
    }

    /// The command that wheel speeds produce (inverse of [`WheelCommand::wheel_speeds`]).
    pub fn from_wheels(left: MetersPerSecond, right: MetersPerSecond, platform: &Platform) -> Self {
        Self {
            speed: MetersPerSecond(0.5 * (left.value() + right.value())),
            turn_rate: RadiansPerSecond(
                (right.value() - left.value()) / platform.wheel_separation.value(),
            ),
        }
    }

    fn check(&self, p: &Platform) -> Result<(), CommandError> {
        let (l, r) = self.wheel_speeds(p);
        let limits = [
            ("speed (m/s)", self.speed.value().abs(), p.max_speed.value()),
            (
                "turn rate (rad/s)",
                self.turn_rate.value().abs(),
                p.max_turn_rate.value(),
            ),
            (
                "left wheel speed (m/s)",
                l.value().abs(),
                p.max_speed.value(),
            ),
            (
                "right wheel speed (m/s)",
                r.value().abs(),
                p.max_speed.value(),
            ),
        ];
        for (what, value, limit) in limits {
            if value > limit {
                return Err(CommandError::Limit { what, value, limit });
            }
        }
        Ok(())
    }
}

/// A planar pose: position (m) and heading (rad, counter-clockwise from the x axis).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// x position.
    pub x: Meters,
    /// y position.
    pub y: Meters,
    /// Heading.
    pub heading: Radians,
}

impl Pose {
    /// As an `Isometry2` (for rotations and translations of whole paths).
    pub fn isometry(&self) -> Isometry2<f64> {
        Isometry2::new(
            Vector2::new(self.x.value(), self.y.value()),
            self.heading.value(),
        )
    }

    /// Drive `cmd` for `dt` exactly: a straight segment or a circular arc, no Euler error.
    ///
    /// ```
    /// use motifs_robot::{Pose, WheelCommand, units::*};
    /// let quarter = WheelCommand { speed: MetersPerSecond(0.1), turn_rate: RadiansPerSecond(0.1 / 0.17) };
    /// let p = Pose::default().advance(&quarter, Seconds(std::f64::consts::FRAC_PI_2 * 0.17 / 0.1));
    /// assert!((p.x.value() - 0.17).abs() < 1e-12 && (p.y.value() - 0.17).abs() < 1e-12);
    /// ```
    pub fn advance(&self, cmd: &WheelCommand, dt: Seconds) -> Pose {
        let (v, w, t) = (cmd.speed.value(), cmd.turn_rate.value(), dt.value());
        let th = self.heading.value();
        let (dx, dy) = if (w * t).abs() < 1e-12 {
            (v * t * th.cos(), v * t * th.sin())
        } else {
            let r = v / w;
            (
                r * ((th + w * t).sin() - th.sin()),
                -r * ((th + w * t).cos() - th.cos()),
            )
        };
        Pose {
            x: self.x + Meters(dx),
            y: self.y + Meters(dy),
            heading: Radians(th + w * t),
        }
    }
}

/// The Twist a motif command is published as: (`linear.x` m/s, `angular.z` rad/s).
///
/// ```
/// use motifs_robot::{MotifKind, Platform, WheelCommand};
/// let p = Platform::default();
/// let left = WheelCommand::new(MotifKind::Left, 0.1, Some(0.2), &p).unwrap();
/// assert_eq!(motifs_robot::twist(&left), (0.1, 0.5)); // counter-clockwise: positive
/// ```
pub fn twist(cmd: &WheelCommand) -> (f64, f64) {
    (cmd.speed.value(), cmd.turn_rate.value())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_moves_v_t_along_the_heading() {
        let p = Pose {
            heading: Radians(0.3),
            ..Default::default()
        };
        let cmd = WheelCommand::new(MotifKind::Straight, 0.1, None, &Platform::default()).unwrap();
        let q = p.advance(&cmd, Seconds(7.0));
        assert!((q.x.value() - 0.7 * 0.3f64.cos()).abs() < 1e-15);
        assert!((q.y.value() - 0.7 * 0.3f64.sin()).abs() < 1e-15);
        assert_eq!(q.heading, Radians(0.3));
    }

    #[test]
    fn full_circle_returns_to_start_after_two_pi_r_over_v() {
        for kind in [MotifKind::Left, MotifKind::Right] {
            let cmd = WheelCommand::new(kind, 0.1, Some(0.17), &Platform::default()).unwrap();
            let period = std::f64::consts::TAU * 0.17 / 0.1;
            // In many small steps as a backend does, and in one.
            let mut p = Pose::default();
            for _ in 0..1000 {
                p = p.advance(&cmd, Seconds(period / 1000.0));
            }
            assert!(
                p.x.value().abs() < 1e-12 && p.y.value().abs() < 1e-12,
                "{p:?}"
            );
            let half = Pose::default().advance(&cmd, Seconds(period / 2.0));
            let side = if kind == MotifKind::Left { 1.0 } else { -1.0 };
            assert!((half.y.value() - side * 0.34).abs() < 1e-12);
        }
    }

    #[test]
    fn wheel_speeds_are_v_plus_minus_omega_b_over_two() {
        let p = Platform::default();
        let cmd = WheelCommand::new(MotifKind::Left, 0.1, Some(0.17), &p).unwrap();
        let (l, r) = cmd.wheel_speeds(&p);
        let w = 0.1 / 0.17;
        assert!((l.value() - (0.1 - w * 0.165)).abs() < 1e-15);
        assert!((r.value() - (0.1 + w * 0.165)).abs() < 1e-15);
        let back = WheelCommand::from_wheels(l, r, &p);
        assert!(
            (back.turn_rate.value() - w).abs() < 1e-12 && (back.speed.value() - 0.1).abs() < 1e-15
        );
    }

    #[test]
    fn rejects_commands_beyond_the_limits() {
        let p = Platform::default();
        assert!(matches!(
            WheelCommand::new(MotifKind::Straight, 1.5, None, &p),
            Err(CommandError::Limit { .. })
        ));
        assert!(matches!(
            WheelCommand::new(MotifKind::Spin, 6.0, None, &p),
            Err(CommandError::Limit { .. })
        ));
        // 1.0 m/s on a 5 cm radius: the outer wheel would need 1.0 + 20·0.165 = 4.3 m/s.
        assert!(matches!(
            WheelCommand::new(MotifKind::Left, 1.0, Some(0.05), &p),
            Err(CommandError::Limit { .. })
        ));
        assert!(matches!(
            WheelCommand::new(MotifKind::Left, 0.1, None, &p),
            Err(CommandError::Parameter { .. })
        ));
    }
}
