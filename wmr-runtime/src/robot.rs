//! The trait every derived controller implements.

use crate::command::WheelAccelerations;
use crate::command::{Acceleration, AccelerationSolution, Commands, Odometry, Solution};
use crate::error::{FkError, IkError};
use crate::info::RobotInfo;
use crate::math::Float;
use crate::types::{Posture, Velocity};

/// A robot whose controller `#[derive(WmrController)]` generated.
pub trait Robot {
    /// The scalar type (`f64` by default, `f32` with `float = "f32"`).
    type Float: Float;
    /// Per-wheel commands; also the readings of the forward kinematics.
    type Command: Commands<Self::Float> + Copy + Default + core::fmt::Debug;
    /// Sensed castor angles and previous steering angles, one field per steerable wheel.
    type Sensed: Default + Copy + core::fmt::Debug;
    /// Motor set-points or encoder readings in the motors' units, one [`Motor`](crate::Motor) field
    /// per wheel with a motor or an encoder (driven wheels, steered wheels, castors).
    type Motors: Default + Copy + core::fmt::Debug;
    /// Per-wheel accelerations, one [`WheelAcceleration`](crate::WheelAcceleration) field
    /// per wheel, named as in the file.
    type Accelerations: WheelAccelerations<Self::Float> + Copy + Default + core::fmt::Debug;
    /// The classification and wheels.
    const INFO: RobotInfo;
    /// Inverse kinematics: every wheel's motion for a robot velocity at a posture,
    /// with the same inputs and meaning as the model's generic solver and `wmr ik`.
    fn inverse(
        posture: &Posture<Self::Float>,
        velocity: &Velocity<Self::Float>,
        sensed: &Self::Sensed,
    ) -> Result<Solution<Self::Command, Self::Float>, IkError>;
    /// Acceleration-level inverse kinematics: [`Robot::inverse`]'s solution (the same
    /// commands) with every wheel's accelerations for a robot acceleration in G, the time
    /// derivative of the velocity level along a motion with this velocity and
    /// acceleration. Alpha is completed as omega is (eq. 12 differentiated; a given one
    /// must agree); with the origin on the fixed axle it must be given and the
    /// acceleration must keep the velocity along the rolling direction (eq. 11
    /// differentiated). NaN and infinite inputs are errors, as for `inverse`.
    #[allow(clippy::type_complexity)]
    fn inverse_acceleration(
        posture: &Posture<Self::Float>,
        velocity: &Velocity<Self::Float>,
        acceleration: &Acceleration<Self::Float>,
        sensed: &Self::Sensed,
    ) -> Result<AccelerationSolution<Self::Command, Self::Accelerations, Self::Float>, IkError>;
    /// Forward kinematics (odometry) at heading `theta` from wheel readings given as a
    /// command: the rotation rate of driven wheels, the angle of orientable and castor
    /// wheels and the steering rate of steered castors are read; the rest is ignored.
    fn forward(
        theta: Self::Float,
        readings: &Self::Command,
    ) -> Result<Odometry<Self::Float>, FkError>;
    /// The motor set-points of a command (the description's `actuator` conversions,
    /// constants folded): drive rates, steering positions and rates in the motors'
    /// units. `steering_rates` holds per steerable wheel its steering rate (rad/s), for
    /// the coupling of coaxial modules (a castor's command carries its own).
    fn to_motors(command: &Self::Command, steering_rates: &Self::Sensed) -> Self::Motors;
    /// The wheel readings (the input of [`Robot::forward`]) of encoder values in the
    /// motors' units: the inverse of [`Robot::to_motors`].
    fn from_encoders(encoders: &Self::Motors) -> Self::Command;
    /// Updates the previous steering angles from the last command (orientable wheels).
    fn remember(sensed: &mut Self::Sensed, command: &Self::Command);
    /// Sets the sensed (castor) or previous (orientable) angle of wheel `index`, in file
    /// order; `false` if that wheel has no steering angle.
    fn set_angle(sensed: &mut Self::Sensed, index: usize, angle: Self::Float) -> bool;
}
