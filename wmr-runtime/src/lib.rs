//! The `no_std`, allocation-free runtime of `wmr` kinematic controllers.
//!
//! It holds the types every controller shares (posture, velocity, wheel kinds, the
//! classification of a robot) and the one math module through which generated code
//! calls `sin`, `cos`, `atan2` and `sqrt` (libm, so it builds without `std`).
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

pub mod math;
mod types;

pub use math::Float;
pub use types::{AxleCase, Posture, RobotType, Velocity, WheelKind};

/// Below this wheel-plane speed (m/s) an orientable wheel's angle is undefined: the
/// controllers hold the previous angle and command no rotation (equations.md section 3).
pub const STANDSTILL_SPEED: f64 = 1.0e-9;
