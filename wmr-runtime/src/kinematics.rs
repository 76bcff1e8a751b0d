//! One interface over derived controllers and plans loaded at run time, so that the
//! control loop, the odometry, the estimator and the simulator are written once for
//! both. Wheel data travel as slices of [`WheelCommand`] in file order, at most
//! [`MAX_WHEELS`] long.

use crate::command::{Acceleration, RobotAcceleration, WheelAcceleration, WheelAccelerations};
use crate::command::{Commands, Motor, Odometry, Rates, WheelCommand};
use crate::error::{FkError, IkError};
use crate::limits::Limits;
use crate::math::Float;
use crate::plan::{ActuatorPlan, Flip, Plan, Tracking};
use crate::robot::Robot;
use crate::types::{AxleCase, Posture, RobotType, Velocity, WheelKind};

/// The most wheels a description may have.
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
    /// Position in R (m): the wheel centre, or a castor's steering axis.
    pub position: (F, F),
}

impl<F: Float> WheelSpec<F> {
    /// The same in another float type.
    pub fn cast<G: Float>(&self) -> WheelSpec<G> {
        let c = |x: F| G::from_f64(x.to_f64());
        WheelSpec {
            kind: self.kind,
            driven: self.driven,
            steered: self.steered,
            steering_range: self.steering_range.map(|(a, b)| (c(a), c(b))),
            initial_angle: c(self.initial_angle),
            position: (c(self.position.0), c(self.position.1)),
        }
    }
}

/// A robot's kinematics behind `&self`: implemented for every derived controller and
/// for plans loaded at run time ([`Plan`], and the model of `wmr-model`).
pub trait Kinematics {
    /// Scalar type.
    type Float: Float;
    /// Campion type.
    fn robot_type(&self) -> RobotType;
    /// Axle case.
    fn axle(&self) -> AxleCase;
    /// Table 4: the references and the condition for tracking them with no error.
    fn tracking(&self) -> Tracking;
    /// With the origin on the fixed axle: the angle in R along which the origin moves.
    fn rolling_direction(&self) -> Option<Self::Float>;
    /// Length scale (m).
    fn scale(&self) -> Self::Float;
    /// The description's limits.
    fn limits(&self) -> Limits<Self::Float>;
    /// Who decides the flips of wheels that may take either branch (beta, beta +/- pi).
    fn flip(&self) -> Flip;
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
    ) -> Result<Rates<Self::Float>, IkError>;
    /// Acceleration-level inverse kinematics: the commands of
    /// [`Kinematics::inverse_into`] into `out` and every wheel's accelerations into
    /// `accelerations` (one entry per wheel): the time derivative of the velocity level
    /// along a motion with this velocity and acceleration (eqs. 4, 11, 12 and each
    /// wheel's equations differentiated). Returns the completed velocity and acceleration.
    #[allow(clippy::type_complexity)]
    fn inverse_acceleration_into(
        &self,
        posture: &Posture<Self::Float>,
        velocity: &Velocity<Self::Float>,
        acceleration: &Acceleration<Self::Float>,
        angles: &[Self::Float],
        out: &mut [WheelCommand<Self::Float>],
        accelerations: &mut [WheelAcceleration<Self::Float>],
    ) -> Result<(Rates<Self::Float>, RobotAcceleration<Self::Float>), IkError>;
    /// Forward kinematics from wheel motions given as commands (driven wheels' rotation,
    /// steering angles, steered castors' rates).
    fn forward_from(
        &self,
        theta: Self::Float,
        wheels: &[WheelCommand<Self::Float>],
    ) -> Result<Odometry<Self::Float>, FkError>;
    /// The conversions of wheel `i`'s motors and encoders (the description's
    /// `actuator`); `i` must be below `wheel_count`.
    fn actuator(&self, i: usize) -> ActuatorPlan<Self::Float>;
    /// Every wheel's motor set-points for commands (one entry per wheel, file order,
    /// [`crate::eval::motor`]); `steering_rates` holds per wheel its steering rate
    /// (rad/s), read for orientable wheels with a coupling (a shorter slice counts as
    /// zeros).
    fn motors_into(
        &self,
        commands: &[WheelCommand<Self::Float>],
        steering_rates: &[Self::Float],
        out: &mut [Motor<Self::Float>],
    ) -> Result<(), FkError> {
        let n = self.wheel_count();
        if commands.len() < n || out.len() < n {
            return Err(FkError::ReadingCount {
                expected: n,
                found: commands.len().min(out.len()),
            });
        }
        for i in 0..n {
            if commands[i].kind() != self.wheel(i).kind {
                return Err(FkError::WrongKind { wheel: i });
            }
            let rate = steering_rates.get(i).copied().unwrap_or(Self::Float::ZERO);
            out[i] = crate::eval::motor(&self.actuator(i), &commands[i], rate);
        }
        Ok(())
    }
    /// Every wheel's readings (the input of [`Kinematics::forward_from`]) from encoder
    /// values in the motors' units: the inverse of [`Kinematics::motors_into`];
    /// non-finite values are refused.
    fn readings_from_motors(
        &self,
        encoders: &[Motor<Self::Float>],
        out: &mut [WheelCommand<Self::Float>],
    ) -> Result<(), FkError> {
        let n = self.wheel_count();
        if encoders.len() < n || out.len() < n {
            return Err(FkError::ReadingCount {
                expected: n,
                found: encoders.len().min(out.len()),
            });
        }
        for i in 0..n {
            let e = &encoders[i];
            if !(e.drive.is_finite() && e.steer.is_finite() && e.steer_rate.is_finite()) {
                return Err(FkError::NonFinite("an encoder reading"));
            }
            let spec = self.wheel(i);
            let like = WheelCommand::rest(spec.kind, spec.initial_angle);
            out[i] = crate::eval::reading_of_motor(&self.actuator(i), e, like);
        }
        Ok(())
    }
}

impl<R: Robot> Kinematics for R {
    type Float = R::Float;

    fn robot_type(&self) -> RobotType {
        R::INFO.robot_type
    }
    fn axle(&self) -> AxleCase {
        R::INFO.axle
    }
    fn tracking(&self) -> Tracking {
        R::INFO.tracking
    }
    fn rolling_direction(&self) -> Option<R::Float> {
        R::INFO.rolling_direction.map(R::Float::from_f64)
    }
    fn scale(&self) -> R::Float {
        R::Float::from_f64(R::INFO.scale)
    }
    fn limits(&self) -> Limits<R::Float> {
        R::INFO.limits.cast()
    }
    fn flip(&self) -> Flip {
        R::INFO.flip
    }
    fn wheel_count(&self) -> usize {
        R::INFO.wheels.len()
    }
    fn wheel(&self, i: usize) -> WheelSpec<R::Float> {
        let f = R::Float::from_f64;
        match R::INFO.wheels.get(i) {
            Some(w) => WheelSpec {
                kind: w.kind,
                driven: w.driven,
                steered: w.steered,
                steering_range: w.steering_range.map(|(a, b)| (f(a), f(b))),
                initial_angle: f(w.initial_angle),
                position: (f(w.position.0), f(w.position.1)),
            },
            None => WheelSpec {
                kind: WheelKind::Fixed,
                driven: false,
                steered: false,
                steering_range: None,
                initial_angle: R::Float::ZERO,
                position: (R::Float::ZERO, R::Float::ZERO),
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
    ) -> Result<Rates<R::Float>, IkError> {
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
    fn inverse_acceleration_into(
        &self,
        posture: &Posture<R::Float>,
        velocity: &Velocity<R::Float>,
        acceleration: &Acceleration<R::Float>,
        angles: &[R::Float],
        out: &mut [WheelCommand<R::Float>],
        accelerations: &mut [WheelAcceleration<R::Float>],
    ) -> Result<(Rates<R::Float>, RobotAcceleration<R::Float>), IkError> {
        let n = R::INFO.wheels.len();
        let found = angles.len().min(out.len()).min(accelerations.len());
        if found < n {
            return Err(IkError::AngleCount { expected: n, found });
        }
        let mut sensed = R::Sensed::default();
        for (i, a) in angles.iter().enumerate().take(n) {
            R::set_angle(&mut sensed, i, *a);
        }
        let sol = R::inverse_acceleration(posture, velocity, acceleration, &sensed)?;
        for (i, (slot, acc)) in out.iter_mut().zip(accelerations.iter_mut()).enumerate().take(n) {
            if let Some(c) = sol.command.wheel(i) {
                *slot = c;
            }
            if let Some(a) = sol.accelerations.acceleration(i) {
                *acc = a;
            }
        }
        Ok((sol.velocity, sol.acceleration))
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
                return Err(FkError::WrongKind { wheel: i });
            }
        }
        R::forward(theta, &cmd)
    }
    fn actuator(&self, i: usize) -> ActuatorPlan<R::Float> {
        let f = R::Float::from_f64;
        match R::INFO.wheels.get(i) {
            Some(w) => {
                let a = w.actuator;
                ActuatorPlan {
                    drive: f(a.drive),
                    coupling: f(a.coupling),
                    steer: f(a.steer),
                    zero: f(a.zero),
                }
            }
            None => ActuatorPlan::NONE,
        }
    }
}

/// Plans evaluated at run time ([`crate::eval`]): no allocation per call. Both the
/// plan and a reference to it (a plan is large: share it).
macro_rules! plan_kinematics {
    ($($t:ty),*) => {$(
impl<F: Float> Kinematics for $t {
    type Float = F;

    fn robot_type(&self) -> RobotType {
        self.robot_type
    }
    fn axle(&self) -> AxleCase {
        self.axle
    }
    fn tracking(&self) -> Tracking {
        self.tracking
    }
    fn rolling_direction(&self) -> Option<F> {
        self.rolling_direction
    }
    fn scale(&self) -> F {
        self.scale
    }
    fn limits(&self) -> Limits<F> {
        self.limits
    }
    fn flip(&self) -> Flip {
        self.flip
    }
    fn wheel_count(&self) -> usize {
        self.wheels().len()
    }
    fn wheel(&self, i: usize) -> WheelSpec<F> {
        let w = self.wheels();
        w[i.min(w.len().saturating_sub(1))].spec
    }
    fn wheel_name(&self, i: usize) -> &str {
        self.wheels().get(i).map_or("", |w| w.name.as_str())
    }
    #[inline]
    fn inverse_into(
        &self,
        posture: &Posture<F>,
        velocity: &Velocity<F>,
        angles: &[F],
        out: &mut [WheelCommand<F>],
    ) -> Result<Rates<F>, IkError> {
        crate::eval::inverse_into(self, posture, velocity, angles, out)
    }
    #[inline]
    fn inverse_acceleration_into(
        &self,
        posture: &Posture<F>,
        velocity: &Velocity<F>,
        acceleration: &Acceleration<F>,
        angles: &[F],
        out: &mut [WheelCommand<F>],
        accelerations: &mut [WheelAcceleration<F>],
    ) -> Result<(Rates<F>, RobotAcceleration<F>), IkError> {
        crate::eval::inverse_acceleration_into(
            self,
            posture,
            velocity,
            acceleration,
            angles,
            out,
            accelerations,
        )
    }
    #[inline]
    fn forward_from(&self, theta: F, wheels: &[WheelCommand<F>]) -> Result<Odometry<F>, FkError> {
        crate::eval::forward_from(self, theta, wheels)
    }
    fn actuator(&self, i: usize) -> ActuatorPlan<F> {
        self.wheels().get(i).map_or(ActuatorPlan::NONE, |w| w.actuator)
    }
}
    )*};
}

plan_kinematics!(Plan<F>, &Plan<F>);
