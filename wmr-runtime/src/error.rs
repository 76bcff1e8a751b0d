//! Why a kinematics request cannot be answered, and the messages every solver shares.
//! The errors borrow nothing: a wheel's name travels inline ([`WheelName`]), so they are
//! `Copy`, `'static` and convert into `Box<dyn Error>` with `?`.

use crate::math::Float;
use crate::types::{AxleCase, Posture, RobotType, Velocity};
use core::fmt;

/// The longest wheel name a description may give (bytes); names are ASCII identifiers.
pub const NAME_CAPACITY: usize = 32;

/// A wheel's name stored inline, so that errors and run-time plans own it without
/// allocating. Longer names are cut at [`NAME_CAPACITY`] bytes (the description rejects
/// them, so only hand-built plans can have one).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct WheelName {
    bytes: [u8; NAME_CAPACITY],
    len: u8,
}

impl WheelName {
    /// The empty name.
    pub const EMPTY: WheelName = WheelName { bytes: [0; NAME_CAPACITY], len: 0 };

    /// A name, cut to [`NAME_CAPACITY`] bytes on a character boundary.
    pub const fn new(name: &str) -> WheelName {
        let src = name.as_bytes();
        let mut len = if src.len() < NAME_CAPACITY { src.len() } else { NAME_CAPACITY };
        // Back off to a character boundary (a UTF-8 continuation byte is 0b10xx_xxxx).
        while len < src.len() && len > 0 && (src[len] & 0xC0) == 0x80 {
            len -= 1;
        }
        let mut bytes = [0u8; NAME_CAPACITY];
        let mut i = 0;
        while i < len {
            bytes[i] = src[i];
            i += 1;
        }
        WheelName { bytes, len: len as u8 }
    }

    /// The name.
    pub fn as_str(&self) -> &str {
        let b = &self.bytes[..usize::from(self.len).min(NAME_CAPACITY)];
        match core::str::from_utf8(b) {
            Ok(s) => s,
            // Unreachable for names built by `new`; never panic on a bad one.
            Err(e) => core::str::from_utf8(&b[..e.valid_up_to()]).unwrap_or(""),
        }
    }
}

impl fmt::Debug for WheelName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

impl fmt::Display for WheelName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `pad`, so that widths and alignment (`{:<14}`) apply as to a `str`.
        f.pad(self.as_str())
    }
}

/// The sliding constraint that fixes omega (eq. 12) or forbids a lateral velocity
/// (eq. 11): a fixed wheel's, or a skid-steer base's virtual axle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Constraint {
    /// The fixed wheel of this name.
    Wheel(WheelName),
    /// The virtual axle of a skid-steer base (its ICR model).
    SkidAxle,
}

impl fmt::Display for Constraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Constraint::Wheel(name) => write!(f, "fixed wheel \"{name}\""),
            Constraint::SkidAxle => f.write_str("the skid-steer base (its virtual axle)"),
        }
    }
}

/// A small quantity as it should read: fixed digits where they show it, scientific
/// notation where six decimals would print zero.
struct Amount(f64);

impl fmt::Display for Amount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || (x.abs() >= 1e-3 && x.abs() < 1e7) {
            write!(f, "{x:.6}")
        } else {
            write!(f, "{x:.2e}")
        }
    }
}

/// Why an inverse kinematics request cannot be answered.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum IkError {
    /// An input is NaN or infinite, or an output would be.
    NonFinite(&'static str),
    /// The number of sensed angles is not the number of wheels.
    AngleCount {
        /// Wheels in the robot.
        expected: usize,
        /// Angles given.
        found: usize,
    },
    /// Omega must be given; the text says why.
    MissingOmega(&'static str),
    /// The given omega breaks the fixed wheels' sliding constraint (eq. 12).
    OmegaContradicts {
        /// The constraint that fixes omega.
        constraint: Constraint,
        /// Omega given.
        given: f64,
        /// Omega the constraint requires.
        required: f64,
        /// How far apart rounding allows them to be (rad/s).
        tolerance: f64,
    },
    /// Origin on the fixed axle and a velocity along that axle (violates eq. 11).
    LateralVelocity {
        /// Whose axle it is.
        constraint: Constraint,
        /// The velocity component along the axle (m/s).
        lateral: f64,
        /// The largest component rounding explains (m/s).
        tolerance: f64,
    },
    /// The controller was generated from a description that was rejected at compile
    /// time (only the skeleton a failed derive leaves returns this).
    Rejected,
    /// Alpha must be given; the text says why.
    MissingAlpha(&'static str),
    /// The given alpha breaks the fixed wheels' sliding constraint (eq. 12 differentiated).
    AlphaContradicts {
        /// The constraint that fixes omega, and so alpha.
        constraint: Constraint,
        /// Alpha given (rad/s^2).
        given: f64,
        /// Alpha the constraint requires (rad/s^2).
        required: f64,
        /// How far apart rounding allows them to be (rad/s^2).
        tolerance: f64,
    },
    /// Origin on the fixed axle and an acceleration that would move it along that axle
    /// (violates eq. 11 differentiated: across the rolling direction the acceleration must
    /// be omega times the speed, the centripetal part).
    LateralAcceleration {
        /// Whose axle it is.
        constraint: Constraint,
        /// The rate of the velocity component along the axle (m/s^2).
        lateral: f64,
        /// The largest rate rounding explains (m/s^2).
        tolerance: f64,
    },
}

impl fmt::Display for IkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IkError::NonFinite(what) => write!(f, "{what} is not a finite number"),
            IkError::AngleCount { expected, found } => {
                write!(f, "{found} sensed angles given for {expected} wheels")
            }
            IkError::MissingOmega(why) => f.write_str(why),
            IkError::OmegaContradicts { constraint, given, required, tolerance } => write!(
                f,
                "omega = {} rad/s contradicts the sliding constraint of {constraint} (eq. 12), which requires omega = {} rad/s for this linear velocity (rounding allows {}); omit omega to have it completed",
                Amount(*given),
                Amount(*required),
                Amount(*tolerance)
            ),
            IkError::LateralVelocity { constraint, lateral, tolerance } => write!(
                f,
                "the origin of R is on the axle of {constraint}, so it cannot move along that axle (eq. 11), but the velocity has {} m/s along it, more than the {} m/s rounding allows; give a velocity along the rolling direction",
                Amount(*lateral),
                Amount(*tolerance)
            ),
            IkError::Rejected => f.write_str(REJECTED),
            IkError::MissingAlpha(why) => f.write_str(why),
            IkError::AlphaContradicts { constraint, given, required, tolerance } => write!(
                f,
                "alpha = {} rad/s^2 contradicts the sliding constraint of {constraint} (eq. 12 differentiated), which requires alpha = {} rad/s^2 for this velocity and linear acceleration (rounding allows {}); omit alpha to have it completed",
                Amount(*given),
                Amount(*required),
                Amount(*tolerance)
            ),
            IkError::LateralAcceleration { constraint, lateral, tolerance } => write!(
                f,
                "the origin of R is on the axle of {constraint}, so its velocity stays along the rolling direction (eq. 11 differentiated): across it the acceleration must be omega times the speed, but it is {} m/s^2 off, more than the {} m/s^2 rounding allows",
                Amount(*lateral),
                Amount(*tolerance)
            ),
        }
    }
}

impl core::error::Error for IkError {}

/// Why the forward kinematics cannot answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FkError {
    /// A reading or the heading is NaN or infinite.
    NonFinite(&'static str),
    /// The number of readings is not the number of wheels.
    ReadingCount {
        /// Wheels in the robot.
        expected: usize,
        /// Readings given.
        found: usize,
    },
    /// A reading is of another kind than its wheel.
    WrongKind {
        /// The wheel (file order).
        wheel: usize,
    },
    /// The readings do not determine the velocity (too few, or a singular steering).
    Singular {
        /// How many of the velocity components the robot can have they determine.
        rank: usize,
        /// How many it can have: 3, or 2 with fixed wheels (their sliding constraint
        /// fixes the third).
        needed: usize,
    },
    /// See [`IkError::Rejected`].
    Rejected,
}

impl fmt::Display for FkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FkError::NonFinite(what) => write!(f, "{what} is not a finite number"),
            FkError::ReadingCount { expected, found } => {
                write!(f, "{found} wheel readings given for {expected} wheels")
            }
            FkError::WrongKind { wheel } => {
                write!(f, "the reading of wheel {} is of another kind than the wheel", wheel + 1)
            }
            FkError::Singular { rank, needed: 3 } => write!(
                f,
                "the readings determine only {rank} of the 3 velocity components at this steering configuration"
            ),
            FkError::Singular { rank, needed } => write!(
                f,
                "the readings determine only {rank} of the {needed} velocity components the fixed wheels leave free at this steering configuration"
            ),
            FkError::Rejected => f.write_str(REJECTED),
        }
    }
}

impl core::error::Error for FkError {}

const REJECTED: &str =
    "the robot description was rejected at compile time: see the compiler's error on the derive";

/// Missing-omega messages, per robot type, shared by every solver.
pub fn missing_omega_message(t: RobotType, axle: AxleCase) -> &'static str {
    match (axle, t) {
        (AxleCase::OnAxle, _) => {
            "the origin of R is on the fixed wheels' axle, so the linear velocity does not fix omega: give omega (eqs. 28, 33: omega = turning rate of the path)"
        }
        (_, RobotType::Type1) => {
            "a type 1 robot has full maneuverability: give omega as well as vx, vy"
        }
        (_, RobotType::Type3) => {
            "a type 3 robot has full maneuverability: give omega as well as vx, vy"
        }
        (_, RobotType::Type5) => {
            "a type 5 robot has full maneuverability: give omega as well as vx, vy"
        }
        // Types 2 and 4 off their axle complete omega by eq. (12): never asked for.
        _ => "give omega as well as vx, vy",
    }
}

/// Missing-alpha messages, per robot type, shared by every solver (the acceleration
/// level's [`missing_omega_message`]).
pub fn missing_alpha_message(t: RobotType, axle: AxleCase) -> &'static str {
    match (axle, t) {
        (AxleCase::OnAxle, _) => {
            "the origin of R is on the fixed wheels' axle, so the linear acceleration does not fix alpha: give alpha (eqs. 28, 33 differentiated)"
        }
        (_, RobotType::Type1) => {
            "a type 1 robot has full maneuverability: give alpha as well as ax, ay"
        }
        (_, RobotType::Type3) => {
            "a type 3 robot has full maneuverability: give alpha as well as ax, ay"
        }
        _ => "a type 5 robot has full maneuverability: give alpha as well as ax, ay",
    }
}

/// Message of a wheel acceleration that overflows although every input is finite.
pub const ACCELERATION_TOO_LARGE: &str =
    "a wheel acceleration (the acceleration is too large for this geometry)";

/// The slow path of a failed finiteness test over the acceleration level's inputs and
/// outputs (the velocity level's passed): names the non-finite acceleration component,
/// else the outputs (they overflowed).
#[cold]
pub fn non_finite_acceleration<F: Float>(a: &crate::command::Acceleration<F>) -> IkError {
    let checks = [
        (a.ax, "acceleration ax"),
        (a.ay, "acceleration ay"),
        (a.alpha.unwrap_or(F::ZERO), "acceleration alpha"),
    ];
    let what = checks.iter().find(|(x, _)| !x.is_finite()).map(|(_, what)| *what);
    IkError::NonFinite(what.unwrap_or(ACCELERATION_TOO_LARGE))
}

/// Checks a given alpha against the one the fixed wheels require (eq. 12
/// differentiated); returns the required one. `linear` is the body acceleration's size
/// (|a_u| + |a_v| + |omega| (|u| + |v|)) divided by the robot's length scale: alpha and
/// it are compared to the type's [`Float::TOLERANCE`], as [`check_omega`] compares omega.
#[inline]
pub fn check_alpha<F: Float>(
    constraint: Constraint,
    given: Option<F>,
    required: F,
    linear: F,
) -> Result<F, IkError> {
    if let Some(g) = given {
        if !g.is_finite() {
            return Err(IkError::NonFinite("acceleration alpha"));
        }
        if let Some(tolerance) = beyond(g - required, larger(required.abs(), g.abs()) + linear) {
            let (given, required) = (g.to_f64(), required.to_f64());
            return Err(IkError::AlphaContradicts { constraint, given, required, tolerance });
        }
    }
    Ok(required)
}

/// Checks the rate of the velocity component along the fixed axle (eq. 11
/// differentiated), given the body acceleration's size |a_u| + |a_v| + |omega| (|u| +
/// |v|), to the type's [`Float::TOLERANCE`], as [`check_lateral`] checks the velocity.
#[inline]
pub fn check_lateral_acceleration<F: Float>(
    constraint: Constraint,
    lateral: F,
    size: F,
) -> Result<(), IkError> {
    match beyond(lateral, size) {
        Some(tolerance) => {
            Err(IkError::LateralAcceleration { constraint, lateral: lateral.to_f64(), tolerance })
        }
        None => Ok(()),
    }
}

/// Message of an odometry that overflows although every reading is finite.
pub const READINGS_TOO_LARGE: &str = "the odometry (the readings are too large for this geometry)";

/// Message of a wheel motion that overflows although every input is finite.
pub const TOO_LARGE: &str = "a wheel motion (the velocity is too large for this geometry)";

/// The slow path of a failed finiteness test over inputs and outputs: names the first
/// non-finite input, else the sensed angles, else the outputs (the velocity overflowed).
#[cold]
pub fn non_finite<F: Float>(p: &Posture<F>, v: &Velocity<F>, sensed_finite: bool) -> IkError {
    IkError::NonFinite(match name_non_finite(p, v) {
        Some(what) => what,
        None if !sensed_finite => "a sensed steering angle",
        None => TOO_LARGE,
    })
}

/// Which input is not finite, if any.
#[cold]
fn name_non_finite<F: Float>(p: &Posture<F>, v: &Velocity<F>) -> Option<&'static str> {
    let checks = [
        (p.x, "posture x"),
        (p.y, "posture y"),
        (p.theta, "posture theta"),
        (v.vx, "velocity vx"),
        (v.vy, "velocity vy"),
        (v.omega.unwrap_or(F::ZERO), "velocity omega"),
    ];
    checks.iter().find(|(x, _)| !x.is_finite()).map(|(_, what)| *what)
}

/// The larger of two numbers (NaN-free inputs).
#[inline]
fn larger<F: Float>(a: F, b: F) -> F {
    if a > b { a } else { b }
}

/// The tolerance, where `difference` exceeds the type's [`Float::TOLERANCE`] times
/// `size` (the checks of eqs. 11 and 12, at the velocity and the acceleration level).
#[inline]
fn beyond<F: Float>(difference: F, size: F) -> Option<f64> {
    let tol = F::TOLERANCE * size;
    (difference.abs() > tol).then(|| tol.to_f64())
}

/// Checks a given omega against the one the fixed wheels require (eq. 12); returns the
/// required one. `linear` is |u| + |v| divided by the robot's length scale: omega and
/// it are compared to the type's [`Float::TOLERANCE`].
#[inline]
pub fn check_omega<F: Float>(
    constraint: Constraint,
    given: Option<F>,
    required: F,
    linear: F,
) -> Result<F, IkError> {
    if let Some(g) = given {
        if !g.is_finite() {
            return Err(IkError::NonFinite("velocity omega"));
        }
        if let Some(tolerance) = beyond(g - required, larger(required.abs(), g.abs()) + linear) {
            let (given, required) = (g.to_f64(), required.to_f64());
            return Err(IkError::OmegaContradicts { constraint, given, required, tolerance });
        }
    }
    Ok(required)
}

/// Checks the velocity component along the fixed axle (eq. 11), given |u| + |v|, to the
/// type's [`Float::TOLERANCE`].
#[inline]
pub fn check_lateral<F: Float>(
    constraint: Constraint,
    lateral: F,
    speed: F,
) -> Result<(), IkError> {
    match beyond(lateral, speed) {
        Some(tolerance) => {
            Err(IkError::LateralVelocity { constraint, lateral: lateral.to_f64(), tolerance })
        }
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::{format, string::ToString};

    /// A name lines up in a table as a `str` does (`wmr ik --actuators` pads it).
    #[test]
    fn names_take_widths_and_alignment() {
        let n = WheelName::new("left");
        assert_eq!(format!("{n:<8}|{n:>6}|{n:^8}|"), "left    |  left|  left  |");
    }

    #[test]
    fn names_are_inline_and_cut_on_char_boundaries() {
        assert_eq!(WheelName::new("front_left").as_str(), "front_left");
        let long = "a".repeat(40);
        assert_eq!(WheelName::new(&long).as_str(), &long[..NAME_CAPACITY]);
        // 31 ASCII bytes then a 2-byte character: the cut falls inside it, backs off.
        let s = format!("{}é", "b".repeat(31));
        assert_eq!(WheelName::new(&s).as_str(), &s[..31]);
    }

    #[test]
    fn small_amounts_read_as_numbers() {
        let e = IkError::LateralVelocity {
            constraint: Constraint::Wheel(WheelName::new("left")),
            lateral: 3.1e-8,
            tolerance: 1.2e-8,
        };
        let text = e.to_string();
        assert!(
            text.contains("has 3.10e-8 m/s along it, more than the 1.20e-8 m/s rounding allows"),
            "{text}"
        );
    }
}
