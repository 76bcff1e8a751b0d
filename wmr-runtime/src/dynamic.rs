//! One interface over derived controllers and the generic model, so that the control
//! loop, the odometry and the simulator are written once for both. Wheel data travel
//! as slices of [`WheelCommand`] in file order, at most [`MAX_WHEELS`] long.

use crate::kinematics::{Commands, FkError, IkError, Odometry, Rates, Robot, WheelCommand};
use crate::math::Float;
use crate::types::{AxleCase, Posture, RobotType, Velocity, WheelKind};

/// The most wheels a description may have (robot-description.md).
pub const MAX_WHEELS: usize = 16;

/// What the loop needs to know of one wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSpec<F> {
    /// Its kind.
    pub kind: WheelKind,
    /// Whether its rotation is actuated (and sensed).
    pub driven: bool,
    /// Whether its steering is actuated.
    pub steered: bool,
    /// Reachable steering angles (orientable wheels).
    pub steering_range: Option<(F, F)>,
    /// Axle angle (fixed, Swedish) or initial steering angle.
    pub initial_angle: F,
}

/// A robot's kinematics behind `&self`: implemented for every derived controller and
/// for the generic model (in `wmr-model`).
pub trait Kinematics {
    /// Scalar type.
    type Float: Float;
    /// Campion type.
    fn robot_type(&self) -> RobotType;
    /// Axle case.
    fn axle(&self) -> AxleCase;
    /// With the origin on the fixed axle: the angle in R along which the origin moves.
    fn rolling_direction(&self) -> Option<Self::Float>;
    /// Length scale (m).
    fn scale(&self) -> Self::Float;
    /// The description's limits.
    fn limits(&self) -> crate::kinematics::Limits<Self::Float>;
    /// Number of wheels.
    fn wheel_count(&self) -> usize;
    /// Wheel `i` (file order); `i` must be below `wheel_count`.
    fn wheel(&self, i: usize) -> WheelSpec<Self::Float>;
    /// Name of wheel `i`.
    fn wheel_name(&self, i: usize) -> &str;
    /// Inverse kinematics into `out` (one entry per wheel). `angles` holds per wheel the
    /// previous steering angle (orientable) or the sensed one (castor).
    fn inverse_into(
        &self,
        posture: &Posture<Self::Float>,
        velocity: &Velocity<Self::Float>,
        angles: &[Self::Float],
        out: &mut [WheelCommand<Self::Float>],
    ) -> Result<Rates<Self::Float>, IkError<'_>>;
    /// Forward kinematics from wheel motions given as commands (driven wheels' rotation,
    /// steering angles, steered castors' rates).
    fn forward_from(
        &self,
        theta: Self::Float,
        wheels: &[WheelCommand<Self::Float>],
    ) -> Result<Odometry<Self::Float>, FkError>;
}

impl<R: Robot> Kinematics for R {
    type Float = R::Float;

    fn robot_type(&self) -> RobotType {
        R::INFO.robot_type
    }
    fn axle(&self) -> AxleCase {
        R::INFO.axle
    }
    fn rolling_direction(&self) -> Option<R::Float> {
        R::INFO.rolling_direction.map(R::Float::from_f64)
    }
    fn scale(&self) -> R::Float {
        R::Float::from_f64(R::INFO.scale)
    }
    fn limits(&self) -> crate::kinematics::Limits<R::Float> {
        R::INFO.limits.cast()
    }
    fn wheel_count(&self) -> usize {
        R::INFO.wheels.len()
    }
    fn wheel(&self, i: usize) -> WheelSpec<R::Float> {
        match R::INFO.wheels.get(i) {
            Some(w) => WheelSpec {
                kind: w.kind,
                driven: w.driven,
                steered: w.steered,
                steering_range: w
                    .steering_range
                    .map(|(a, b)| (R::Float::from_f64(a), R::Float::from_f64(b))),
                initial_angle: R::Float::from_f64(w.initial_angle),
            },
            None => WheelSpec {
                kind: WheelKind::Fixed,
                driven: false,
                steered: false,
                steering_range: None,
                initial_angle: R::Float::ZERO,
            },
        }
    }
    fn wheel_name(&self, i: usize) -> &str {
        R::INFO.wheels.get(i).map_or("", |w| w.name)
    }
    fn inverse_into(
        &self,
        posture: &Posture<R::Float>,
        velocity: &Velocity<R::Float>,
        angles: &[R::Float],
        out: &mut [WheelCommand<R::Float>],
    ) -> Result<Rates<R::Float>, IkError<'_>> {
        let n = R::INFO.wheels.len();
        if angles.len() < n || out.len() < n {
            return Err(IkError::AngleCount { expected: n, found: angles.len().min(out.len()) });
        }
        let mut sensed = R::Sensed::default();
        for (i, a) in angles.iter().enumerate().take(n) {
            R::set_angle(&mut sensed, i, *a);
        }
        let sol = R::inverse(posture, velocity, &sensed)?;
        for (i, slot) in out.iter_mut().enumerate().take(n) {
            if let Some(c) = sol.command.wheel(i) {
                *slot = c;
            }
        }
        Ok(sol.velocity)
    }
    fn forward_from(
        &self,
        theta: R::Float,
        wheels: &[WheelCommand<R::Float>],
    ) -> Result<Odometry<R::Float>, FkError> {
        let n = R::INFO.wheels.len();
        if wheels.len() < n {
            return Err(FkError::ReadingCount { expected: n, found: wheels.len() });
        }
        let mut cmd = R::Command::default();
        for (i, w) in wheels.iter().enumerate().take(n) {
            if !cmd.set_wheel(i, *w) {
                return Err(FkError::NonFinite("a wheel reading of the wrong kind"));
            }
        }
        R::forward(theta, &cmd)
    }
}

/// A neutral command of the right kind for each wheel: zero rates, the given angle.
pub fn rest<F: Float>(kind: WheelKind, angle: F) -> WheelCommand<F> {
    use crate::kinematics::{CastorCommand, FixedCommand, OrientableCommand, SwedishCommand};
    match kind {
        WheelKind::Fixed => WheelCommand::Fixed(FixedCommand { phi_dot: F::ZERO }),
        WheelKind::Orientable => WheelCommand::Orientable(OrientableCommand {
            beta: angle,
            phi_dot: F::ZERO,
            reorient: false,
        }),
        WheelKind::Castor => {
            WheelCommand::Castor(CastorCommand { beta: angle, beta_dot: F::ZERO, phi_dot: F::ZERO })
        }
        WheelKind::Swedish => {
            WheelCommand::Swedish(SwedishCommand { phi_dot: F::ZERO, roller_phi_dot: F::ZERO })
        }
    }
}
