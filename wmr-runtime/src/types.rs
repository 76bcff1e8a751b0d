//! The types every controller and the model share.

use crate::math::Float;

/// Posture p = (x, y, theta) of frame R in the global frame G (metres, radians).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Posture<F = f64> {
    /// x of the origin of R in G.
    pub x: F,
    /// y of the origin of R in G.
    pub y: F,
    /// Angle from G's X axis to R's X axis.
    pub theta: F,
}

impl<F: Float> Posture<F> {
    /// A posture from its three coordinates.
    #[inline]
    pub const fn new(x: F, y: F, theta: F) -> Self {
        Self { x, y, theta }
    }
}

/// Robot velocity pdot = (vx, vy, omega) in the global frame G (m/s, rad/s).
///
/// `omega` is `None` where the caller leaves it to the robot to complete: a robot of
/// restricted maneuverability whose origin is off its fixed wheels' axle gets omega from
/// the fixed wheels' constraint (paper eq. 12).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Velocity<F = f64> {
    /// Velocity of the origin of R along G's X axis.
    pub vx: F,
    /// Velocity of the origin of R along G's Y axis.
    pub vy: F,
    /// Angular velocity, where given.
    pub omega: Option<F>,
}

impl<F: Float> Velocity<F> {
    /// A velocity with all three components given.
    #[inline]
    pub const fn new(vx: F, vy: F, omega: F) -> Self {
        Self { vx, vy, omega: Some(omega) }
    }

    /// A linear velocity whose omega the robot completes (types 2 and 4, off axle).
    #[inline]
    pub const fn linear(vx: F, vy: F) -> Self {
        Self { vx, vy, omega: None }
    }

    /// The velocity expressed in R (the paper's R-bar, eq. 4): (u, v), with theta the
    /// robot's heading.
    #[inline]
    pub fn in_robot_frame(&self, theta: F) -> (F, F) {
        to_robot(theta.sin_cos(), self.vx, self.vy)
    }
}

/// Eq. (4): a vector of G in R, given (sin theta, cos theta) of the heading:
/// u = vx cos(theta) + vy sin(theta), v = vy cos(theta) - vx sin(theta).
#[inline]
pub fn to_robot<F: Float>((s, c): (F, F), vx: F, vy: F) -> (F, F) {
    (vx * c + vy * s, vy * c - vx * s)
}

/// The inverse of eq. (4): a vector of R in G, given (sin theta, cos theta).
#[inline]
pub fn to_global<F: Float>((s, c): (F, F), u: F, v: F) -> (F, F) {
    (u * c - v * s, u * s + v * c)
}

/// The four wheel kinds of the paper (section II.A).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum WheelKind {
    /// Fixed wheel: constant axle angle (eq. 2).
    Fixed,
    /// Centred orientable wheel: steered about its contact point (eq. 2).
    Orientable,
    /// Off-centred orientable (castor) wheel (eq. 1).
    Castor,
    /// Swedish (mecanum, omni) wheel (eq. 3).
    Swedish,
}

impl WheelKind {
    /// The name used in descriptions and reports.
    pub const fn as_str(self) -> &'static str {
        match self {
            WheelKind::Fixed => "fixed",
            WheelKind::Orientable => "orientable",
            WheelKind::Castor => "castor",
            WheelKind::Swedish => "swedish",
        }
    }
}

/// Campion's five types, by (mobility, steerability) (paper Table 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RobotType {
    /// (3, 0): omnidirectional.
    Type1,
    /// (2, 0): differential drive.
    Type2,
    /// (2, 1): one orientable wheel plus omnidirectional wheels.
    Type3,
    /// (1, 1): tricycle, bicycle, car-like.
    Type4,
    /// (1, 2): two or more independent orientable wheels.
    Type5,
}

impl RobotType {
    /// The type of a robot of mobility `m` and steerability `s`, if it is one of the five.
    pub const fn from_degrees(m: u8, s: u8) -> Option<Self> {
        match (m, s) {
            (3, 0) => Some(RobotType::Type1),
            (2, 0) => Some(RobotType::Type2),
            (2, 1) => Some(RobotType::Type3),
            (1, 1) => Some(RobotType::Type4),
            (1, 2) => Some(RobotType::Type5),
            _ => None,
        }
    }

    /// The type's number, 1 to 5.
    pub const fn number(self) -> u8 {
        match self {
            RobotType::Type1 => 1,
            RobotType::Type2 => 2,
            RobotType::Type3 => 3,
            RobotType::Type4 => 4,
            RobotType::Type5 => 5,
        }
    }

    /// Mobility degree m.
    pub const fn mobility(self) -> u8 {
        match self {
            RobotType::Type1 => 3,
            RobotType::Type2 | RobotType::Type3 => 2,
            RobotType::Type4 | RobotType::Type5 => 1,
        }
    }

    /// Steerability degree s.
    pub const fn steerability(self) -> u8 {
        match self {
            RobotType::Type1 | RobotType::Type2 => 0,
            RobotType::Type3 | RobotType::Type4 => 1,
            RobotType::Type5 => 2,
        }
    }

    /// Maneuverability g = m + s: 3 (full) for types 1, 3, 5, 2 (restricted) for 2, 4.
    pub const fn maneuverability(self) -> u8 {
        self.mobility() + self.steerability()
    }

    /// Whether the planner must give theta as well as (x, y) (full maneuverability).
    pub const fn full_maneuverability(self) -> bool {
        self.maneuverability() == 3
    }
}

/// Where the origin of R lies relative to the fixed wheels (paper section III.D).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AxleCase {
    /// No fixed wheel (types 1, 3, 5).
    NoFixedWheel,
    /// The origin is on the fixed wheels' common axle: l sin(beta_f - alpha_f) = 0.
    OnAxle,
    /// The origin is off that axle: omega follows from the linear velocity (eq. 12).
    OffAxle,
}
