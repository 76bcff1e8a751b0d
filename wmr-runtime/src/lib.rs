//! The `no_std`, allocation-free runtime of `wmr` kinematic controllers.
//!
//! It holds the types every controller shares (posture, velocity, wheel kinds and
//! commands, the [`Robot`] trait that derived controllers implement), the kinematic
//! [`Plan`] and its evaluator (robots loaded at run time), the control loop and its
//! safety layer, and the one math module through which everything calls `sin`, `cos`,
//! `atan2` and `sqrt` (libm, so it builds without `std`).
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

mod command;
pub mod control;
mod error;
pub mod estimate;
pub mod eval;
mod info;
mod kinematics;
mod limits;
pub mod lsq;
pub mod math;
pub mod plan;
pub mod reference;
mod robot;
pub mod safety;
pub mod steer;
mod types;

pub use command::{
    Acceleration, AccelerationSolution, RobotAcceleration, WheelAcceleration, WheelAccelerations,
};
pub use command::{
    CastorCommand, Commands, FixedCommand, Motor, Odometry, OrientableCommand, Rates, Solution,
    SwedishCommand, WheelCommand, WheelIter,
};
#[cfg(feature = "serde")]
pub use command::{NamedWheel, NamedWheelAcceleration};
pub use control::{ControlError, Controller, DeadReckoning, Integral, Output};
pub use error::{
    ACCELERATION_TOO_LARGE, Constraint, FkError, IkError, NAME_CAPACITY, READINGS_TOO_LARGE,
    TOO_LARGE, WheelName, missing_alpha_message, missing_omega_message,
};
pub use estimate::{EstimateError, Estimator, Fix, GyroReading, Heading};
pub use eval::WheelReading;
pub use info::{RobotInfo, WheelInfo};
pub use kinematics::{Kinematics, MAX_WHEELS, WheelSpec};
pub use limits::{LimitError, LimitKey, Limits};
pub use math::Float;
pub use plan::{Equation, Equations, Plan, Tracking};
pub use reference::{Circle, Lemniscate, Line, Polyline, Reference, Sample, WithHeading};
pub use robot::Robot;
pub use safety::{Inputs, Safe, SafeOutput, Status, TimeError};
pub use types::{AxleCase, Posture, RobotType, Velocity, WheelKind, to_global, to_robot};

/// What generated code calls, and nothing else should: its items may change with the
/// derive, which is version-locked to this crate.
#[doc(hidden)]
pub mod __private {
    pub use crate::error::{
        READINGS_TOO_LARGE, check_alpha, check_lateral, check_lateral_acceleration, check_omega,
        missing_alpha_message, missing_omega_message, non_finite, non_finite_acceleration,
    };
    pub use crate::eval::body_acceleration;
    pub use crate::lsq::{least_squares_in, norm};
    pub use crate::plan::{ActuatorPlan, Condition, Equation, Flip, Manoeuvre, Tracking};
    pub use crate::steer::{
        flip_robot, steer_acceleration, steer_free, steer_narrow, steer_rare, steer_two_quadrant,
        steer_wide,
    };
    pub use crate::types::{to_global, to_robot};
    pub use crate::{
        Acceleration, AccelerationSolution, AxleCase, CastorCommand, Commands, Constraint,
        FixedCommand, FkError, Float, IkError, Limits, Motor, Odometry, OrientableCommand, Posture,
        Rates, Robot, RobotAcceleration, RobotInfo, RobotType, Solution, SwedishCommand, Velocity,
        WheelAcceleration, WheelAccelerations, WheelCommand, WheelInfo, WheelKind, WheelName,
    };
    pub use core;
}
