//! The model's answers as owned values (names included), for the command line and the
//! tests: the plan evaluator (`wmr_runtime::eval`) computes them.

use crate::Model;
use serde::Serialize;
use wmr_runtime::eval;
use wmr_runtime::{
    FkError, IkError, Kinematics, NamedWheel, Odometry, Posture, Rates, Velocity, WheelCommand,
    WheelReading,
};

/// One wheel's motion in a solution.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelSolution {
    /// The wheel's name.
    pub name: String,
    /// Its motion.
    pub command: WheelCommand<f64>,
}

impl Serialize for WheelSolution {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        NamedWheel(&self.name, self.command).serialize(s)
    }
}

/// The inverse kinematics of the whole robot, serialized as `wmr ik --json` prints it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Solution {
    /// The robot velocity, with omega completed where the robot fixes it.
    pub velocity: Rates,
    /// Every wheel, in file order.
    pub wheels: Vec<WheelSolution>,
}

impl Model {
    /// Initial steering angles of every wheel, as the description gives them (the
    /// constant axle angle for fixed and Swedish wheels).
    pub fn initial_angles(&self) -> Vec<f64> {
        self.description.wheels.iter().map(|w| w.beta).collect()
    }

    /// Inverse kinematics: the motions of every wheel for a robot velocity at a posture.
    /// `angles` holds, per wheel, the previous steering angle (orientable) or the sensed
    /// one (castor); entries of fixed and Swedish wheels are ignored.
    pub fn inverse(
        &self,
        posture: &Posture,
        velocity: &Velocity,
        angles: &[f64],
    ) -> Result<Solution, IkError> {
        let n = self.description.wheels.len();
        if angles.len() != n {
            return Err(IkError::AngleCount { expected: n, found: angles.len() });
        }
        let mut out =
            [WheelCommand::rest(wmr_runtime::WheelKind::Fixed, 0.0); wmr_runtime::MAX_WHEELS];
        let velocity = eval::inverse_into(&self.plan, posture, velocity, angles, &mut out[..n])?;
        let wheels = self
            .description
            .wheels
            .iter()
            .zip(&out[..n])
            .map(|(w, c)| WheelSolution { name: w.name.clone(), command: *c })
            .collect();
        Ok(Solution { velocity, wheels })
    }

    /// The readings a robot's sensors would give for a solution: the rotation rate of
    /// every driven wheel, every steering angle, the steering rate of steered castors.
    pub fn readings(&self, solution: &Solution) -> Vec<WheelReading> {
        self.plan
            .wheels()
            .iter()
            .zip(&solution.wheels)
            .map(|(w, s)| eval::reading(&w.spec, &s.command))
            .collect()
    }

    /// Forward kinematics (odometry): the robot velocity from wheel readings at heading
    /// `theta`, by least squares over every no-slip row whose wheel motions are read,
    /// inside the velocities the fixed wheels allow.
    pub fn forward(&self, theta: f64, readings: &[WheelReading]) -> Result<Odometry, FkError> {
        eval::forward(&self.plan, theta, readings)
    }

    /// [`Model::forward`] with a trust per wheel (`weights[i]`: the inverse of wheel
    /// `i`'s readings' standard deviation; a wheel known to slip counts less).
    pub fn forward_weighted(
        &self,
        theta: f64,
        readings: &[WheelReading],
        weights: &[f64],
    ) -> Result<Odometry, FkError> {
        eval::forward_weighted(&self.plan, theta, readings, weights)
    }
}

/// The model behind the runtime's common interface: its plan, evaluated (the model and
/// a reference to it).
macro_rules! model_kinematics {
    ($($t:ty),*) => {$(
impl Kinematics for $t {
    type Float = f64;

    fn robot_type(&self) -> wmr_runtime::RobotType {
        self.plan.robot_type
    }
    fn axle(&self) -> wmr_runtime::AxleCase {
        self.plan.axle
    }
    fn tracking(&self) -> wmr_runtime::Tracking {
        self.plan.tracking
    }
    fn rolling_direction(&self) -> Option<f64> {
        self.plan.rolling_direction
    }
    fn scale(&self) -> f64 {
        self.plan.scale
    }
    fn limits(&self) -> wmr_runtime::Limits<f64> {
        self.plan.limits
    }
    fn flip(&self) -> wmr_runtime::plan::Flip {
        self.plan.flip
    }
    fn wheel_count(&self) -> usize {
        self.plan.wheels().len()
    }
    fn wheel(&self, i: usize) -> wmr_runtime::WheelSpec<f64> {
        (&*self.plan).wheel(i)
    }
    fn wheel_name(&self, i: usize) -> &str {
        self.plan.wheels().get(i).map_or("", |w| w.name.as_str())
    }
    #[inline]
    fn inverse_into(
        &self,
        posture: &Posture,
        velocity: &Velocity,
        angles: &[f64],
        out: &mut [WheelCommand],
    ) -> Result<Rates, IkError> {
        eval::inverse_into(&self.plan, posture, velocity, angles, out)
    }
    #[inline]
    fn inverse_acceleration_into(
        &self,
        posture: &Posture,
        velocity: &Velocity,
        acceleration: &wmr_runtime::Acceleration,
        angles: &[f64],
        out: &mut [WheelCommand],
        accelerations: &mut [wmr_runtime::WheelAcceleration],
    ) -> Result<(Rates, wmr_runtime::RobotAcceleration), IkError> {
        eval::inverse_acceleration_into(
            &self.plan,
            posture,
            velocity,
            acceleration,
            angles,
            out,
            accelerations,
        )
    }
    #[inline]
    fn forward_from(&self, theta: f64, wheels: &[WheelCommand]) -> Result<Odometry, FkError> {
        eval::forward_from(&self.plan, theta, wheels)
    }
    fn actuator(&self, i: usize) -> wmr_runtime::plan::ActuatorPlan<f64> {
        (&*self.plan).actuator(i)
    }
}
    )*};
}

model_kinematics!(Model, &Model);
