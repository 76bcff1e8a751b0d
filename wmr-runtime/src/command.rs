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
pub struct FixedCommand<F = f64> {
    /// Rotation rate (rad/s).
    pub phi_dot: F,
}

/// Command of a centred orientable wheel (eqs. 8, 10 or their particular forms).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OrientableCommand<F = f64> {
    /// Steering angle (rad).
    pub beta: F,
    /// Rotation rate (rad/s).
    pub phi_dot: F,
    /// The angle is outside the steering range: stop and reorient this wheel.
    pub reorient: bool,
}

/// Command of a castor wheel (eqs. 17, 18), for the sensed angle `beta`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CastorCommand<F = f64> {
    /// The sensed steering angle the motion was computed for (rad).
    pub beta: F,
    /// Steering rate (rad/s).
    pub beta_dot: F,
    /// Rotation rate (rad/s).
    pub phi_dot: F,
}

/// Command of a Swedish wheel (eqs. 19, 20).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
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

/// Any wheel's command, for reading wheels generically.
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
            let c = &self.1;
            let mut m = s.serialize_map(None)?;
            m.serialize_entry("name", self.0)?;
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
            m.end()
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
pub use ser::NamedWheel;
