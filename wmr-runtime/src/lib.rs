//! The `no_std`, allocation-free runtime of `wmr` kinematic controllers.
//!
//! It holds the types every controller shares (posture, velocity, wheel kinds and
//! commands, the classification of a robot, the [`Robot`] trait that derived
//! controllers implement), the pieces of kinematics that generated code and the
//! generic model share, and the one math module through which they call `sin`, `cos`,
//! `atan2` and `sqrt` (libm, so it builds without `std`).
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

#[cfg(feature = "std")]
pub mod analysis;
pub mod control;
pub mod dynamic;
pub mod kinematics;
pub mod math;
pub mod reference;
pub mod safety;
#[cfg(feature = "std")]
pub mod sim;
mod types;

pub use control::{ControlError, Controller, DeadReckoning, Integral, Output};
pub use dynamic::{Kinematics, MAX_WHEELS, WheelSpec};
pub use reference::{Circle, Lemniscate, Line, Polyline, Reference, Sample, WithHeading};
pub use safety::{Safe, SafeOutput, Status};

pub use kinematics::{
    CastorCommand, Commands, FixedCommand, FkError, IkError, Limits, Odometry, OrientableCommand,
    Rates, Robot, RobotInfo, Solution, SwedishCommand, WheelCommand, WheelInfo,
};
pub use math::Float;
pub use types::{AxleCase, Posture, RobotType, Velocity, WheelKind};

/// Below this wheel-plane speed (m/s) an orientable wheel's angle is undefined: the
/// controllers hold the previous angle and command no rotation (equations.md section 3).
pub const STANDSTILL_SPEED: f64 = 1.0e-9;
