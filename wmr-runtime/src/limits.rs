//! A robot's optional limits (the description's `limits`), with one table of their
//! keys ([`LimitKey::ALL`]) that the parser, the derive, the conversions and the
//! run-time checks all read: adding a limit is one row here and its field.

use crate::math::Float;
use core::fmt;

/// Optional limits of a robot (the description's `limits`), SI units: rad/s, rad/s^2,
/// m/s, m/s^2, s. `None`: unlimited.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits<F = f64> {
    /// Largest |phi_dot| of any driven wheel (rad/s).
    pub wheel_speed: Option<F>,
    /// Largest change of any driven wheel's phi_dot per second (rad/s^2).
    pub wheel_acceleration: Option<F>,
    /// Largest steering rate of an orientable wheel (rad/s).
    pub steering_rate: Option<F>,
    /// Largest speed of the origin of R (m/s).
    pub linear_speed: Option<F>,
    /// Largest |omega| (rad/s).
    pub angular_speed: Option<F>,
    /// Largest change of the origin's velocity per second (m/s^2).
    pub linear_acceleration: Option<F>,
    /// Largest change of omega per second (rad/s^2).
    pub angular_acceleration: Option<F>,
    /// Largest change of the origin's acceleration per second (m/s^3).
    pub linear_jerk: Option<F>,
    /// Largest change of the angular acceleration per second (rad/s^3).
    pub angular_jerk: Option<F>,
    /// A reference or posture estimate older than this (s) brakes the robot to a stop.
    pub timeout: Option<F>,
}

/// One key of `limits:`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LimitKey {
    /// `wheel_speed`.
    WheelSpeed,
    /// `wheel_acceleration`.
    WheelAcceleration,
    /// `steering_rate`.
    SteeringRate,
    /// `linear_speed`.
    LinearSpeed,
    /// `angular_speed`.
    AngularSpeed,
    /// `linear_acceleration`.
    LinearAcceleration,
    /// `angular_acceleration`.
    AngularAcceleration,
    /// `linear_jerk`.
    LinearJerk,
    /// `angular_jerk`.
    AngularJerk,
    /// `timeout`.
    Timeout,
}

impl LimitKey {
    /// Every key, in the order of the description's documentation.
    pub const ALL: [LimitKey; 10] = [
        LimitKey::WheelSpeed,
        LimitKey::WheelAcceleration,
        LimitKey::SteeringRate,
        LimitKey::LinearSpeed,
        LimitKey::AngularSpeed,
        LimitKey::LinearAcceleration,
        LimitKey::AngularAcceleration,
        LimitKey::LinearJerk,
        LimitKey::AngularJerk,
        LimitKey::Timeout,
    ];

    /// The key as the description writes it (and the field of [`Limits`]).
    pub const fn name(self) -> &'static str {
        match self {
            LimitKey::WheelSpeed => "wheel_speed",
            LimitKey::WheelAcceleration => "wheel_acceleration",
            LimitKey::SteeringRate => "steering_rate",
            LimitKey::LinearSpeed => "linear_speed",
            LimitKey::AngularSpeed => "angular_speed",
            LimitKey::LinearAcceleration => "linear_acceleration",
            LimitKey::AngularAcceleration => "angular_acceleration",
            LimitKey::LinearJerk => "linear_jerk",
            LimitKey::AngularJerk => "angular_jerk",
            LimitKey::Timeout => "timeout",
        }
    }

    /// Its SI unit.
    pub const fn unit(self) -> &'static str {
        match self {
            LimitKey::WheelSpeed | LimitKey::SteeringRate | LimitKey::AngularSpeed => "rad/s",
            LimitKey::WheelAcceleration | LimitKey::AngularAcceleration => "rad/s^2",
            LimitKey::LinearSpeed => "m/s",
            LimitKey::LinearAcceleration => "m/s^2",
            LimitKey::LinearJerk => "m/s^3",
            LimitKey::AngularJerk => "rad/s^3",
            LimitKey::Timeout => "s",
        }
    }

    /// What it bounds.
    pub const fn meaning(self) -> &'static str {
        match self {
            LimitKey::WheelSpeed => "largest |phi_dot| of a driven wheel",
            LimitKey::WheelAcceleration => "largest change of a driven wheel's phi_dot per second",
            LimitKey::SteeringRate => "largest steering rate of an orientable wheel",
            LimitKey::LinearSpeed => "largest speed of the origin of R",
            LimitKey::AngularSpeed => "largest |omega|",
            LimitKey::LinearAcceleration => "largest change of the origin's velocity per second",
            LimitKey::AngularAcceleration => "largest change of omega per second",
            LimitKey::LinearJerk => {
                "largest change of the acceleration along the path per second (soft)"
            }
            LimitKey::AngularJerk => "largest change of the angular acceleration per second (soft)",
            LimitKey::Timeout => {
                "a reference or posture estimate older than this brakes the robot to a stop"
            }
        }
    }

    /// The key called `name`.
    pub fn from_name(name: &str) -> Option<LimitKey> {
        LimitKey::ALL.into_iter().find(|k| k.name() == name)
    }
}

impl fmt::Display for LimitKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A limit that is no limit: zero, negative, NaN or infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitError {
    /// Which limit.
    pub key: LimitKey,
    /// The value given.
    pub value: f64,
}

impl fmt::Display for LimitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "limit `{}` must be positive, found {}; omit it for no limit",
            self.key, self.value
        )
    }
}

impl core::error::Error for LimitError {}

impl LimitKey {
    /// The one rule of a limit's value, for the description's parser and for limits
    /// given at run time alike: a positive finite number (a zero, negative, NaN or
    /// infinite limit would disable a check or stall the robot).
    pub fn check(self, value: f64) -> Result<(), LimitError> {
        if value.is_finite() && value > 0.0 { Ok(()) } else { Err(LimitError { key: self, value }) }
    }
}

impl<F: Float> Limits<F> {
    /// No limit at all.
    pub const NONE: Limits<F> = Limits {
        wheel_speed: None,
        wheel_acceleration: None,
        steering_rate: None,
        linear_speed: None,
        angular_speed: None,
        linear_acceleration: None,
        angular_acceleration: None,
        linear_jerk: None,
        angular_jerk: None,
        timeout: None,
    };

    /// The field of `key`.
    pub fn get(&self, key: LimitKey) -> Option<F> {
        *self.field(key)
    }

    /// Sets the field of `key`.
    pub fn set(&mut self, key: LimitKey, value: Option<F>) {
        *self.field_mut(key) = value;
    }

    fn field(&self, key: LimitKey) -> &Option<F> {
        match key {
            LimitKey::WheelSpeed => &self.wheel_speed,
            LimitKey::WheelAcceleration => &self.wheel_acceleration,
            LimitKey::SteeringRate => &self.steering_rate,
            LimitKey::LinearSpeed => &self.linear_speed,
            LimitKey::AngularSpeed => &self.angular_speed,
            LimitKey::LinearAcceleration => &self.linear_acceleration,
            LimitKey::AngularAcceleration => &self.angular_acceleration,
            LimitKey::LinearJerk => &self.linear_jerk,
            LimitKey::AngularJerk => &self.angular_jerk,
            LimitKey::Timeout => &self.timeout,
        }
    }

    fn field_mut(&mut self, key: LimitKey) -> &mut Option<F> {
        match key {
            LimitKey::WheelSpeed => &mut self.wheel_speed,
            LimitKey::WheelAcceleration => &mut self.wheel_acceleration,
            LimitKey::SteeringRate => &mut self.steering_rate,
            LimitKey::LinearSpeed => &mut self.linear_speed,
            LimitKey::AngularSpeed => &mut self.angular_speed,
            LimitKey::LinearAcceleration => &mut self.linear_acceleration,
            LimitKey::AngularAcceleration => &mut self.angular_acceleration,
            LimitKey::LinearJerk => &mut self.linear_jerk,
            LimitKey::AngularJerk => &mut self.angular_jerk,
            LimitKey::Timeout => &mut self.timeout,
        }
    }

    /// The same limits in another float type.
    pub fn cast<G: Float>(&self) -> Limits<G> {
        let mut out = Limits::<G>::NONE;
        for key in LimitKey::ALL {
            out.set(key, self.get(key).map(|v| G::from_f64(v.to_f64())));
        }
        out
    }

    /// Checks every limit given by [`LimitKey::check`], the rule the description's
    /// parser applies.
    pub fn validate(&self) -> Result<(), LimitError> {
        for key in LimitKey::ALL {
            if let Some(v) = self.get(key) {
                key.check(v.to_f64())?;
            }
        }
        Ok(())
    }
}
