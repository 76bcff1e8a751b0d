//! What every controller returns: the wheel commands (one type per wheel kind), generic
//! access to them, the completed robot velocity and the odometry's answer.

use crate::info::WheelInfo;
use crate::math::Float;
use crate::types::WheelKind;

/// A completed robot velocity in G (m/s, m/s, rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Rates<F = f64> {
    /// Along G's X axis.
    pub vx: F,
    /// Along G's Y axis.
    pub vy: F,
    /// Angular velocity.
    pub omega: F,
}

/// Command of a fixed wheel (eq. 10 with beta constant).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct FixedCommand<F = f64> {
    /// Rotation rate (rad/s).
    pub phi_dot: F,
}

/// Command of a centred orientable wheel (eqs. 8, 10 or their particular forms).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct OrientableCommand<F = f64> {
    /// Rotation rate (rad/s).
    pub phi_dot: F,
    /// Steering angle (rad).
    pub beta: F,
    /// The angle is outside the steering range: stop and reorient this wheel.
    pub reorient: bool,
}

/// Command of a castor wheel (eqs. 17, 18), for the sensed angle `beta`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct CastorCommand<F = f64> {
    /// Rotation rate (rad/s).
    pub phi_dot: F,
    /// The sensed steering angle the motion was computed for (rad).
    pub beta: F,
    /// Steering rate (rad/s).
    pub beta_dot: F,
}

/// Command of a Swedish wheel (eqs. 19, 20).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct SwedishCommand<F = f64> {
    /// Rotation rate (rad/s).
    pub phi_dot: F,
    /// Roller rotation rate (rad/s).
    pub roller_phi_dot: F,
}

/// A wheel's motor set-points, or its encoder readings, in the motors' own units (the
/// description's `actuator`): the drive motor's rate, the steering motor's position and
/// its rate. A wheel uses what it has: a fixed or Swedish wheel only `drive`; a steered
/// wheel `steer` and `steer_rate` (and `drive` where driven); the others stay zero.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Motor<F = f64> {
    /// Drive motor rate (the drive's unit: rad/s, rpm or counts/s).
    pub drive: F,
    /// Steering motor position (rad, deg or counts).
    pub steer: F,
    /// Steering motor rate (the steering unit per second).
    pub steer_rate: F,
}

/// Any wheel's command, for reading wheels generically. Every kind's rotation rate
/// comes first in its command (`#[repr(C)]`), so that reading it from any kind is one load,
/// not a match: the loaded model's odometry reads it once per wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WheelCommand<F = f64> {
    /// A fixed wheel.
    Fixed(FixedCommand<F>),
    /// A centred orientable wheel.
    Orientable(OrientableCommand<F>),
    /// A castor wheel.
    Castor(CastorCommand<F>),
    /// A Swedish wheel.
    Swedish(SwedishCommand<F>),
}

impl<F: Float> WheelCommand<F> {
    /// The wheel's kind.
    pub fn kind(&self) -> WheelKind {
        match self {
            WheelCommand::Fixed(_) => WheelKind::Fixed,
            WheelCommand::Orientable(_) => WheelKind::Orientable,
            WheelCommand::Castor(_) => WheelKind::Castor,
            WheelCommand::Swedish(_) => WheelKind::Swedish,
        }
    }
    /// Rotation rate, every kind.
    pub fn phi_dot(&self) -> F {
        match self {
            WheelCommand::Fixed(c) => c.phi_dot,
            WheelCommand::Orientable(c) => c.phi_dot,
            WheelCommand::Castor(c) => c.phi_dot,
            WheelCommand::Swedish(c) => c.phi_dot,
        }
    }
    /// Steering angle: commanded (orientable) or sensed (castor).
    pub fn beta(&self) -> Option<F> {
        match self {
            WheelCommand::Orientable(c) => Some(c.beta),
            WheelCommand::Castor(c) => Some(c.beta),
            _ => None,
        }
    }
    /// Steering rate of a castor.
    pub fn beta_dot(&self) -> Option<F> {
        match self {
            WheelCommand::Castor(c) => Some(c.beta_dot),
            _ => None,
        }
    }
    /// Roller rotation rate of a Swedish wheel.
    pub fn roller_phi_dot(&self) -> Option<F> {
        match self {
            WheelCommand::Swedish(c) => Some(c.roller_phi_dot),
            _ => None,
        }
    }
    /// Whether this wheel must stop and reorient (orientable, out of range).
    pub fn reorient(&self) -> bool {
        matches!(self, WheelCommand::Orientable(c) if c.reorient)
    }
    /// Whether every number in the command is finite.
    pub fn is_finite(&self) -> bool {
        self.phi_dot().is_finite()
            && self.beta().is_none_or(Float::is_finite)
            && self.beta_dot().is_none_or(Float::is_finite)
            && self.roller_phi_dot().is_none_or(Float::is_finite)
    }

    /// The sum of every number in the command: finite exactly when they all are (NaN
    /// and infinities propagate), for one finiteness test over many commands.
    #[inline]
    pub fn total(&self) -> F {
        match self {
            WheelCommand::Fixed(c) => c.phi_dot,
            WheelCommand::Orientable(c) => c.phi_dot + c.beta,
            WheelCommand::Castor(c) => c.phi_dot + c.beta + c.beta_dot,
            WheelCommand::Swedish(c) => c.phi_dot + c.roller_phi_dot,
        }
    }

    /// The same command with another rotation rate.
    pub fn with_phi_dot(self, phi_dot: F) -> Self {
        match self {
            WheelCommand::Fixed(_) => WheelCommand::Fixed(FixedCommand { phi_dot }),
            WheelCommand::Orientable(c) => {
                WheelCommand::Orientable(OrientableCommand { phi_dot, ..c })
            }
            WheelCommand::Castor(c) => WheelCommand::Castor(CastorCommand { phi_dot, ..c }),
            WheelCommand::Swedish(c) => WheelCommand::Swedish(SwedishCommand { phi_dot, ..c }),
        }
    }

    /// The command for the robot velocity scaled by `s`: every wheel motion is linear in
    /// the body velocity at a given steering (eqs. 10, 17-20), so every rate scales by
    /// `s` and the angles stay.
    pub fn scaled(self, s: F) -> Self {
        match self {
            WheelCommand::Fixed(c) => WheelCommand::Fixed(FixedCommand { phi_dot: c.phi_dot * s }),
            WheelCommand::Orientable(c) => {
                WheelCommand::Orientable(OrientableCommand { phi_dot: c.phi_dot * s, ..c })
            }
            WheelCommand::Castor(c) => WheelCommand::Castor(CastorCommand {
                phi_dot: c.phi_dot * s,
                beta_dot: c.beta_dot * s,
                ..c
            }),
            WheelCommand::Swedish(c) => WheelCommand::Swedish(SwedishCommand {
                phi_dot: c.phi_dot * s,
                roller_phi_dot: c.roller_phi_dot * s,
            }),
        }
    }

    /// The same wheel at rest: every rate zero, the steering angle held (castors keep
    /// their sensed angle).
    pub fn at_rest(self) -> Self {
        match self {
            WheelCommand::Orientable(c) => {
                WheelCommand::Orientable(OrientableCommand { phi_dot: F::ZERO, ..c })
            }
            WheelCommand::Castor(c) => WheelCommand::rest(WheelKind::Castor, c.beta),
            other => WheelCommand::rest(other.kind(), F::ZERO),
        }
    }

    /// A wheel of `kind` at rest at steering angle `angle` (ignored by fixed and Swedish
    /// wheels).
    pub fn rest(kind: WheelKind, angle: F) -> Self {
        let z = F::ZERO;
        match kind {
            WheelKind::Fixed => WheelCommand::Fixed(FixedCommand { phi_dot: z }),
            WheelKind::Orientable => WheelCommand::Orientable(OrientableCommand {
                beta: angle,
                phi_dot: z,
                reorient: false,
            }),
            WheelKind::Castor => {
                WheelCommand::Castor(CastorCommand { beta: angle, beta_dot: z, phi_dot: z })
            }
            WheelKind::Swedish => {
                WheelCommand::Swedish(SwedishCommand { phi_dot: z, roller_phi_dot: z })
            }
        }
    }
}

/// Wheel commands readable by index and name without allocating.
pub trait Commands<F: Float> {
    /// The wheels, in file order.
    const WHEELS: &'static [WheelInfo];
    /// The command of wheel `index` (file order).
    fn wheel(&self, index: usize) -> Option<WheelCommand<F>>;
    /// Sets wheel `index` (file order); `false` if the index or the kind is wrong.
    fn set_wheel(&mut self, index: usize, command: WheelCommand<F>) -> bool;
    /// The command of the wheel called `name`.
    fn wheel_named(&self, name: &str) -> Option<WheelCommand<F>> {
        let i = Self::WHEELS.iter().position(|w| w.name == name)?;
        self.wheel(i)
    }
    /// Every wheel's name and command, in file order.
    fn wheels(&self) -> WheelIter<'_, Self, F>
    where
        Self: Sized,
    {
        WheelIter { commands: self, next: 0, _f: core::marker::PhantomData }
    }
}

/// Iterator over a command's wheels.
pub struct WheelIter<'a, C, F> {
    commands: &'a C,
    next: usize,
    _f: core::marker::PhantomData<F>,
}

impl<C: Commands<F>, F: Float> Iterator for WheelIter<'_, C, F> {
    type Item = (&'static str, WheelCommand<F>);
    fn next(&mut self) -> Option<Self::Item> {
        let info = C::WHEELS.get(self.next)?;
        let cmd = self.commands.wheel(self.next)?;
        self.next += 1;
        Some((info.name, cmd))
    }
}

/// The inverse kinematics of a whole robot: the completed velocity and every command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution<C, F = f64> {
    /// The robot velocity, omega completed where the robot fixes it.
    pub velocity: Rates<F>,
    /// Per-wheel commands.
    pub command: C,
}

/// A robot acceleration in G (m/s^2, m/s^2, rad/s^2): the time derivative of a
/// [`Velocity`](crate::Velocity), (ax, ay) of the origin of R and alpha of the heading.
///
/// `alpha` is `None` where the caller leaves it to the robot to complete, as omega: a
/// robot of restricted maneuverability whose origin is off its fixed wheels' axle gets
/// it from the fixed wheels' constraint (eq. 12 differentiated).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Acceleration<F = f64> {
    /// Acceleration of the origin of R along G's X axis.
    pub ax: F,
    /// Along G's Y axis.
    pub ay: F,
    /// Angular acceleration, where given.
    pub alpha: Option<F>,
}

impl<F: Float> Acceleration<F> {
    /// An acceleration with all three components given.
    #[inline]
    pub const fn new(ax: F, ay: F, alpha: F) -> Self {
        Self { ax, ay, alpha: Some(alpha) }
    }

    /// A linear acceleration whose alpha the robot completes (types 2 and 4, off axle).
    #[inline]
    pub const fn linear(ax: F, ay: F) -> Self {
        Self { ax, ay, alpha: None }
    }
}

/// A completed robot acceleration in G (m/s^2, m/s^2, rad/s^2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RobotAcceleration<F = f64> {
    /// Along G's X axis.
    pub ax: F,
    /// Along G's Y axis.
    pub ay: F,
    /// Angular acceleration (completed by eq. 12 differentiated where the robot fixes it).
    pub alpha: F,
}

/// One wheel's accelerations (the time derivative of its command), the same type for
/// every kind: the kind is the command's beside it, and a field a kind does not have is
/// zero.
///
/// - `phi_ddot`: every wheel's rotation acceleration (rad/s^2).
/// - `beta_dot`: the steering rate (rad/s): an orientable wheel's, from the acceleration
///   (eq. 8 differentiated); a castor's is eq. (17)'s, the command's own. Zero for fixed
///   and Swedish wheels.
/// - `beta_ddot`: a castor's steering acceleration (eq. 17 differentiated). Zero for the
///   other kinds (an orientable wheel's would need the robot's jerk).
/// - `roller_phi_ddot`: a Swedish wheel's roller acceleration (eq. 20 differentiated).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct WheelAcceleration<F = f64> {
    /// Rotation acceleration (rad/s^2).
    pub phi_ddot: F,
    /// Steering rate (rad/s).
    pub beta_dot: F,
    /// Steering acceleration of a castor (rad/s^2).
    pub beta_ddot: F,
    /// Roller acceleration of a Swedish wheel (rad/s^2).
    pub roller_phi_ddot: F,
}

impl<F: Float> WheelAcceleration<F> {
    /// Every field zero.
    pub const ZERO: WheelAcceleration<F> = WheelAcceleration {
        phi_ddot: F::ZERO,
        beta_dot: F::ZERO,
        beta_ddot: F::ZERO,
        roller_phi_ddot: F::ZERO,
    };

    /// The sum of every field: finite exactly when they all are.
    #[inline]
    pub fn total(&self) -> F {
        self.phi_ddot + self.beta_dot + self.beta_ddot + self.roller_phi_ddot
    }
}

/// Per-wheel accelerations readable by index without allocating (the derive's
/// `<Name>Accelerations` implements it).
pub trait WheelAccelerations<F: Float> {
    /// The accelerations of wheel `index` (file order).
    fn acceleration(&self, index: usize) -> Option<WheelAcceleration<F>>;
}

/// The acceleration-level inverse kinematics of a whole robot: the velocity-level
/// solution (the completed velocity and every command, as `inverse` gives them) and
/// the completed acceleration with every wheel's accelerations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelerationSolution<C, A, F = f64> {
    /// The robot velocity, omega completed where the robot fixes it.
    pub velocity: Rates<F>,
    /// The robot acceleration, alpha completed where the robot fixes it.
    pub acceleration: RobotAcceleration<F>,
    /// Per-wheel commands (the velocity level).
    pub command: C,
    /// Per-wheel accelerations.
    pub accelerations: A,
}

/// The forward kinematics' answer.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Odometry<F = f64> {
    /// Robot velocity in G.
    pub velocity: Rates<F>,
    /// Norm of the no-slip residual of the least-squares fit (m/s): a slip indicator.
    pub residual: F,
}

#[cfg(feature = "serde")]
mod ser {
    use super::*;
    use serde::ser::{Serialize, SerializeMap, SerializeSeq, SerializeStruct, Serializer};

    /// One wheel as `wmr ik --json` prints it.
    pub struct NamedWheel<'a, F>(pub &'a str, pub WheelCommand<F>);

    impl<F: Float + Serialize> Serialize for NamedWheel<'_, F> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut m = s.serialize_map(None)?;
            command_entries(&mut m, self.0, &self.1)?;
            m.end()
        }
    }

    /// The entries of one wheel's command.
    fn command_entries<M: SerializeMap, F: Float + Serialize>(
        m: &mut M,
        name: &str,
        c: &WheelCommand<F>,
    ) -> Result<(), M::Error> {
        m.serialize_entry("name", name)?;
        m.serialize_entry("kind", c.kind().as_str())?;
        m.serialize_entry("phi_dot", &c.phi_dot())?;
        if let Some(b) = c.beta() {
            m.serialize_entry("beta", &b)?;
        }
        if let Some(b) = c.beta_dot() {
            m.serialize_entry("beta_dot", &b)?;
        }
        if let Some(b) = c.roller_phi_dot() {
            m.serialize_entry("roller_phi_dot", &b)?;
        }
        if c.reorient() {
            m.serialize_entry("reorient", &true)?;
        }
        Ok(())
    }

    /// One wheel as `wmr ik --acceleration --json` prints it: its command's entries, then
    /// `phi_ddot`, an orientable wheel's `beta_dot`, a castor's `beta_ddot` and a Swedish
    /// wheel's `roller_phi_ddot`.
    pub struct NamedWheelAcceleration<'a, F>(
        pub &'a str,
        pub WheelCommand<F>,
        pub WheelAcceleration<F>,
    );

    impl<F: Float + Serialize> Serialize for NamedWheelAcceleration<'_, F> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let (c, a) = (&self.1, &self.2);
            let mut m = s.serialize_map(None)?;
            command_entries(&mut m, self.0, c)?;
            m.serialize_entry("phi_ddot", &a.phi_ddot)?;
            match c.kind() {
                WheelKind::Orientable => m.serialize_entry("beta_dot", &a.beta_dot)?,
                WheelKind::Castor => m.serialize_entry("beta_ddot", &a.beta_ddot)?,
                WheelKind::Swedish => m.serialize_entry("roller_phi_ddot", &a.roller_phi_ddot)?,
                WheelKind::Fixed => {}
            }
            m.end()
        }
    }

    struct AccelerationWheels<'a, C, A, F>(&'a C, &'a A, core::marker::PhantomData<F>);

    impl<C: Commands<F>, A: WheelAccelerations<F>, F: Float + Serialize> Serialize
        for AccelerationWheels<'_, C, A, F>
    {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut seq = s.serialize_seq(Some(C::WHEELS.len()))?;
            for (i, (name, cmd)) in self.0.wheels().enumerate() {
                let a = self.1.acceleration(i).unwrap_or(WheelAcceleration::ZERO);
                seq.serialize_element(&NamedWheelAcceleration(name, cmd, a))?;
            }
            seq.end()
        }
    }

    impl<C: Commands<F>, A: WheelAccelerations<F>, F: Float + Serialize> Serialize
        for AccelerationSolution<C, A, F>
    {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut st = s.serialize_struct("AccelerationSolution", 3)?;
            st.serialize_field("velocity", &self.velocity)?;
            st.serialize_field("acceleration", &self.acceleration)?;
            let wheels =
                AccelerationWheels(&self.command, &self.accelerations, core::marker::PhantomData);
            st.serialize_field("wheels", &wheels)?;
            st.end()
        }
    }

    struct Wheels<'a, C, F>(&'a C, core::marker::PhantomData<F>);

    impl<C: Commands<F>, F: Float + Serialize> Serialize for Wheels<'_, C, F> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut seq = s.serialize_seq(Some(C::WHEELS.len()))?;
            for (name, cmd) in self.0.wheels() {
                seq.serialize_element(&NamedWheel(name, cmd))?;
            }
            seq.end()
        }
    }

    impl<C: Commands<F>, F: Float + Serialize> Serialize for Solution<C, F> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut st = s.serialize_struct("Solution", 2)?;
            st.serialize_field("velocity", &self.velocity)?;
            st.serialize_field("wheels", &Wheels(&self.command, core::marker::PhantomData))?;
            st.end()
        }
    }
}

#[cfg(feature = "serde")]
pub use ser::{NamedWheel, NamedWheelAcceleration};
