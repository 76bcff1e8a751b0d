//! What a description says of a robot and its wheels, as constants of derived code.

use crate::limits::Limits;
use crate::plan::{ActuatorPlan, Equation, Flip, Tracking};
use crate::types::{AxleCase, RobotType, WheelKind};

/// What a description says of one wheel, as a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelInfo {
    /// Its name in the file (and field name in generated code).
    pub name: &'static str,
    /// Its kind.
    pub kind: WheelKind,
    /// The paper's equations that give its motion (the plan's choice).
    pub equations: &'static [Equation],
    /// Whether `phi_dot` is actuated (and sensed, for odometry).
    pub driven: bool,
    /// Whether its steering is actuated.
    pub steered: bool,
    /// Reachable steering angles of an orientable wheel (rad); `None`: unlimited.
    pub steering_range: Option<(f64, f64)>,
    /// The description's `beta`: the axle angle (fixed, Swedish) or initial angle (rad).
    pub initial_angle: f64,
    /// Position in R (m): the wheel centre, or a castor's steering axis.
    pub position: (f64, f64),
    /// Its motors' and encoders' conversions (the description's `actuator`).
    pub actuator: ActuatorPlan<f64>,
}

/// What the classification says of a robot, as a constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotInfo {
    /// The robot's name.
    pub name: &'static str,
    /// Campion type.
    pub robot_type: RobotType,
    /// Axle case.
    pub axle: AxleCase,
    /// Table 4: the references the planner gives and the condition under which they are
    /// tracked with no error.
    pub tracking: Tracking,
    /// The wheels, in file order.
    pub wheels: &'static [WheelInfo],
    /// With the origin on the fixed axle: the angle in R of the only direction the
    /// origin can move along (the fixed wheels' rolling direction, eq. 11).
    pub rolling_direction: Option<f64>,
    /// Length scale of the geometry (m), for tolerances.
    pub scale: f64,
    /// The description's limits.
    pub limits: Limits<f64>,
    /// Who decides the flips of wheels that may take either branch.
    pub flip: Flip,
}

impl RobotInfo {
    /// Index of the wheel called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.wheels.iter().position(|w| w.name == name)
    }

    /// The coordinates the planner gives: x, y, and theta for full maneuverability.
    pub fn references(&self) -> &'static [&'static str] {
        self.tracking.references()
    }
}
