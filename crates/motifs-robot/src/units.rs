//! Units as types: metres, metres per second, radians, radians per second, seconds.
//!
//! Odometry code in the field has repeatedly mixed displacement and velocity; here a speed
//! times a duration is the only way to get a distance.

use std::ops::{Add, Mul, Neg, Sub};

macro_rules! unit {
    ($(#[$doc:meta])* $name:ident, $symbol:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default)]
        pub struct $name(pub f64);

        impl $name {
            /// The raw value in
            #[doc = $symbol]
            pub fn value(self) -> f64 {
                self.0
            }
        }

        impl Add for $name {
            type Output = Self;
            fn add(self, o: Self) -> Self {
                Self(self.0 + o.0)
            }
        }

        impl Sub for $name {
            type Output = Self;
            fn sub(self, o: Self) -> Self {
                Self(self.0 - o.0)
            }
        }

        impl Neg for $name {
            type Output = Self;
            fn neg(self) -> Self {
                Self(-self.0)
            }
        }

        impl Mul<f64> for $name {
            type Output = Self;
            fn mul(self, k: f64) -> Self {
                Self(self.0 * k)
            }
        }
    };
}

unit!(
    /// A length in metres.
    Meters, "m"
);
unit!(
    /// A linear speed in metres per second.
    MetersPerSecond, "m/s"
);
unit!(
    /// An angle in radians.
    Radians, "rad"
);
unit!(
    /// An angular speed in radians per second.
    RadiansPerSecond, "rad/s"
);
unit!(
    /// A duration in seconds.
    Seconds, "s"
);

impl Mul<Seconds> for MetersPerSecond {
    type Output = Meters;
    fn mul(self, t: Seconds) -> Meters {
        Meters(self.0 * t.0)
    }
}

impl Mul<Seconds> for RadiansPerSecond {
    type Output = Radians;
    fn mul(self, t: Seconds) -> Radians {
        Radians(self.0 * t.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_times_time_is_distance() {
        let d: Meters = MetersPerSecond(0.1) * Seconds(7.0);
        assert!((d.value() - 0.7).abs() < 1e-15);
        let a: Radians = RadiansPerSecond(2.0) * Seconds(0.5);
        assert_eq!(a, Radians(1.0));
    }
}
