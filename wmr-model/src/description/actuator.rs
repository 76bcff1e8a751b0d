//! The `actuator` block of a wheel (docs/description.md, "Actuators and encoders"):
//! how its motors and encoders see its motions, and the conversions, written once.
//!
//! With s = -1 when inverted, else 1, every conversion is exact and invertible:
//! drive motor rate = s_d ratio_d (phi_dot - coupling beta_dot), in `drive.unit`;
//! steering motor position = s_s ratio_s (beta - zero), in `steer.unit`.

use super::Checker;
use super::keys::{ACTUATOR_KEYS, DRIVE_KEYS, DRIVE_UNITS, STEER_KEYS, STEER_UNITS};
use super::values::{alternatives, closest, describe, join};
use super::wheel::WheelCx;
use crate::locate::{Seg, Target};
use serde_yaml::{Mapping, Value};
use std::f64::consts::{PI, TAU};
use wmr_runtime::WheelKind;

/// Smallest accepted `ratio` or `counts_per_rev`: the inverse conversions (encoder
/// readings back to wheel motions) divide by them.
pub const MIN_ACTUATOR_FACTOR: f64 = 1.0e-6;

/// Largest accepted `ratio` or `counts_per_rev`, so that a conversion and its inverse
/// both stay finite and normal.
pub const MAX_ACTUATOR_FACTOR: f64 = 1.0e12;

/// How a wheel's motors and encoders see its motions (`actuator:`).
/// `Actuator::default()` stands for a wheel with no block: its motors see `phi_dot` and
/// `beta` as they are.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Actuator {
    /// `drive`: the drive motor and its encoder; only on driven wheels. `None`: they see
    /// `phi_dot` in rad/s ([`DriveActuator::default`]).
    pub drive: Option<DriveActuator>,
    /// `steer`: the steering motor or encoder; only on orientable wheels and castors.
    /// `None`: they see `beta` in rad ([`SteerActuator::default`]).
    pub steer: Option<SteerActuator>,
    /// `coupling`: wheel revolutions caused by one steering revolution with the drive
    /// motor held (coaxial swerve modules); only on wheels that are driven and steer
    /// (driven orientable wheels and driven castors). 0 when absent. It applies whether
    /// or not `drive` is given.
    pub coupling: f64,
}

impl Actuator {
    /// The drive conversion as numbers `(k, c)`: drive motor rate
    /// `= k (phi_dot - c beta_dot)` in the drive unit, and back
    /// `phi_dot = rate / k + c beta_dot`. `k` is [`DriveActuator::rate_factor`] (1 with no
    /// `drive`), `c` the coupling.
    pub fn drive_conversion(&self) -> (f64, f64) {
        (self.drive.unwrap_or_default().rate_factor(), self.coupling)
    }

    /// The steering conversion as numbers `(k, zero)`: steering motor position
    /// `= k (beta - zero)` in the steering unit, and back `beta = zero + position / k`.
    /// `k` is [`SteerActuator::position_factor`] (1 with no `steer`), `zero` in radians.
    pub fn steer_conversion(&self) -> (f64, f64) {
        let steer = self.steer.unwrap_or_default();
        (steer.position_factor(), steer.zero)
    }
}

/// `actuator.drive`: the drive motor, seen through a sign, a gear ratio and a unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriveActuator {
    /// `inverted`: the motor turns against `phi_dot` (mounted mirrored). Default false.
    pub inverted: bool,
    /// `ratio`: motor revolutions per wheel revolution, in
    /// [[`MIN_ACTUATOR_FACTOR`], [`MAX_ACTUATOR_FACTOR`]]. Default 1.
    pub ratio: f64,
    /// `unit` (and `counts_per_rev`): what the motor's rate is measured in.
    pub unit: DriveUnit,
}

impl Default for DriveActuator {
    fn default() -> Self {
        DriveActuator { inverted: false, ratio: 1.0, unit: DriveUnit::RadPerSecond }
    }
}

impl DriveActuator {
    /// Drive motor rate (in [`DriveActuator::unit`]) per rad/s of `phi_dot - coupling
    /// beta_dot`: `s_d ratio_d` times the unit's factor ([`DriveUnit::per_rad_per_s`]).
    pub fn rate_factor(&self) -> f64 {
        sign(self.inverted) * self.ratio * self.unit.per_rad_per_s()
    }
}

/// `actuator.drive.unit`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DriveUnit {
    /// `rad/s` (the default).
    RadPerSecond,
    /// `rpm`: motor revolutions per minute.
    Rpm,
    /// `counts/s`: encoder counts per second.
    CountsPerSecond {
        /// `counts_per_rev`: encoder counts per motor revolution, in
        /// [[`MIN_ACTUATOR_FACTOR`], [`MAX_ACTUATOR_FACTOR`]].
        counts_per_rev: f64,
    },
}

impl DriveUnit {
    /// The unit as a file spells it (one of [`DRIVE_UNITS`]).
    pub fn name(&self) -> &'static str {
        match self {
            DriveUnit::RadPerSecond => "rad/s",
            DriveUnit::Rpm => "rpm",
            DriveUnit::CountsPerSecond { .. } => "counts/s",
        }
    }

    /// The rate in this unit of 1 rad/s: 1, 60 / (2 pi), or counts_per_rev / (2 pi).
    pub fn per_rad_per_s(&self) -> f64 {
        match *self {
            DriveUnit::RadPerSecond => 1.0,
            DriveUnit::Rpm => 60.0 / TAU,
            DriveUnit::CountsPerSecond { counts_per_rev } => counts_per_rev / TAU,
        }
    }

    fn from_name(name: &str, counts_per_rev: Option<f64>) -> Option<DriveUnit> {
        Some(match name {
            "rad/s" => DriveUnit::RadPerSecond,
            "rpm" => DriveUnit::Rpm,
            "counts/s" => DriveUnit::CountsPerSecond { counts_per_rev: counts_per_rev? },
            _ => return None,
        })
    }
}

/// `actuator.steer`: the steering motor or encoder, seen through a sign, a zero, a gear
/// ratio and a unit. A castor's angle is always sensed (the kinematics needs it), so a
/// passive castor may carry `steer` too: it then describes the encoder only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteerActuator {
    /// `inverted`: the motor turns against `beta`. Default false.
    pub inverted: bool,
    /// `zero`: the wheel angle `beta` at which the encoder reads 0, in radians (the file
    /// gives it in its own angle unit). Default 0.
    pub zero: f64,
    /// `ratio`: steering-motor revolutions per wheel steering revolution, in
    /// [[`MIN_ACTUATOR_FACTOR`], [`MAX_ACTUATOR_FACTOR`]]. Default 1.
    pub ratio: f64,
    /// `unit` (and `counts_per_rev`): what the steering position is measured in.
    pub unit: SteerUnit,
}

impl Default for SteerActuator {
    fn default() -> Self {
        SteerActuator { inverted: false, zero: 0.0, ratio: 1.0, unit: SteerUnit::Radian }
    }
}

impl SteerActuator {
    /// Steering motor position (in [`SteerActuator::unit`]) per radian of `beta - zero`:
    /// `s_s ratio_s` times the unit's factor ([`SteerUnit::per_rad`]).
    pub fn position_factor(&self) -> f64 {
        sign(self.inverted) * self.ratio * self.unit.per_rad()
    }
}

/// `actuator.steer.unit`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SteerUnit {
    /// `rad` (the default).
    Radian,
    /// `deg`.
    Degree,
    /// `counts`: encoder counts.
    Counts {
        /// `counts_per_rev`: encoder counts per steering-motor revolution, in
        /// [[`MIN_ACTUATOR_FACTOR`], [`MAX_ACTUATOR_FACTOR`]].
        counts_per_rev: f64,
    },
}

impl SteerUnit {
    /// The unit as a file spells it (one of [`STEER_UNITS`]).
    pub fn name(&self) -> &'static str {
        match self {
            SteerUnit::Radian => "rad",
            SteerUnit::Degree => "deg",
            SteerUnit::Counts { .. } => "counts",
        }
    }

    /// The position in this unit of 1 rad: 1, 180 / pi, or counts_per_rev / (2 pi).
    pub fn per_rad(&self) -> f64 {
        match *self {
            SteerUnit::Radian => 1.0,
            SteerUnit::Degree => 180.0 / PI,
            SteerUnit::Counts { counts_per_rev } => counts_per_rev / TAU,
        }
    }

    fn from_name(name: &str, counts_per_rev: Option<f64>) -> Option<SteerUnit> {
        Some(match name {
            "rad" => SteerUnit::Radian,
            "deg" => SteerUnit::Degree,
            "counts" => SteerUnit::Counts { counts_per_rev: counts_per_rev? },
            _ => return None,
        })
    }
}

fn sign(inverted: bool) -> f64 {
    if inverted { -1.0 } else { 1.0 }
}

/// What `drive` and `steer` have in common, for reading and for messages.
struct MotorSpec {
    block: &'static str,
    keys: &'static [&'static str],
    units: &'static [&'static str],
    /// The unit read in encoder counts (the one that needs `counts_per_rev`).
    counts: &'static str,
    /// What `ratio` is, for its message.
    ratio_is: &'static str,
}

const DRIVE: MotorSpec = MotorSpec {
    block: "drive",
    keys: DRIVE_KEYS,
    units: DRIVE_UNITS,
    counts: "counts/s",
    ratio_is: "the motor revolutions per wheel revolution (default 1); a motor turning the other way is `inverted: true`",
};

const STEER: MotorSpec = MotorSpec {
    block: "steer",
    keys: STEER_KEYS,
    units: STEER_UNITS,
    counts: "counts",
    ratio_is: "the steering-motor revolutions per wheel steering revolution (default 1); a motor turning the other way is `inverted: true`",
};

/// The keys `drive` and `steer` share, as read.
struct Motor {
    inverted: bool,
    ratio: f64,
    unit: &'static str,
    counts_per_rev: Option<f64>,
}

impl Checker<'_> {
    /// A wheel's `actuator` block; `kind` and `driven` as read (`None`: rejected, so the
    /// rules that need them are not checked).
    pub(super) fn actuator(
        &mut self,
        w: &WheelCx,
        kind: Option<WheelKind>,
        driven: Option<bool>,
    ) -> Option<Actuator> {
        let Some(v) = w.get("actuator") else {
            return Some(Actuator::default());
        };
        let path = w.here("actuator");
        let map = self.block(v, &path, w.subject(), "actuator", ACTUATOR_KEYS)?;
        let drive = match map.get("drive") {
            None => Some(None),
            Some(d) if self.check_drive_belongs(w, kind, driven) => {
                self.drive(d, join(&path, "drive"), w.subject()).map(Some)
            }
            Some(_) => None,
        };
        let steer = match map.get("steer") {
            None => Some(None),
            Some(s) if self.check_steer_belongs(w, kind) => {
                self.steer(s, join(&path, "steer"), w.subject()).map(Some)
            }
            Some(_) => None,
        };
        let coupling = match map.get("coupling") {
            None => Some(0.0),
            Some(c) if self.check_coupling_belongs(w, kind, driven) => {
                self.number(c, join(&path, "coupling"), w.subject(), "coupling")
            }
            Some(_) => None,
        };
        Some(Actuator { drive: drive?, steer: steer?, coupling: coupling? })
    }

    /// `drive` describes the motor of the wheel's rotation: a wheel that is not driven
    /// has none, and a block for it means `driven` was forgotten (castors default to
    /// `driven: false`) or the block was copied onto the wrong wheel.
    fn check_drive_belongs(
        &mut self,
        w: &WheelCx,
        kind: Option<WheelKind>,
        driven: Option<bool>,
    ) -> bool {
        if kind.is_none() || driven != Some(false) {
            return true;
        }
        let why = not_driven(w);
        self.report(
            w.here_in_actuator("drive"),
            Target::Key,
            w.subject(),
            format!(
                "`drive` does not belong to a wheel that is not driven ({why}): only a driven wheel's rotation has a motor; set `driven: true` or remove `drive`"
            ),
        );
        false
    }

    /// `steer` describes the motor or encoder of the steering angle: fixed and Swedish
    /// wheels have a constant `beta`, so nothing steers or senses it. Every castor may
    /// carry it, steered or not: a castor's angle is always sensed for the kinematics
    /// (eqs. 17, 18), and on a passive castor `steer` describes that encoder.
    fn check_steer_belongs(&mut self, w: &WheelCx, kind: Option<WheelKind>) -> bool {
        let Some(kind @ (WheelKind::Fixed | WheelKind::Swedish)) = kind else {
            return true;
        };
        let k = kind.as_str();
        self.report(
            w.here_in_actuator("steer"),
            Target::Key,
            w.subject(),
            format!(
                "`steer` does not belong to a {k} wheel: its axle angle is constant, so no motor steers it and no encoder senses it; remove it or change `kind`"
            ),
        );
        false
    }

    /// `coupling` is the wheel rotation a steering turn causes with the drive motor held
    /// (coaxial swerve modules): it links a drive to a steering, so it needs both, i.e. a
    /// driven orientable wheel or a driven castor.
    fn check_coupling_belongs(
        &mut self,
        w: &WheelCx,
        kind: Option<WheelKind>,
        driven: Option<bool>,
    ) -> bool {
        let message = match kind {
            None => return true,
            Some(kind @ (WheelKind::Fixed | WheelKind::Swedish)) => {
                let k = kind.as_str();
                format!(
                    "`coupling` does not belong to a {k} wheel: it is the wheel rotation a steering turn causes, and a {k} wheel does not steer; remove it or change `kind`"
                )
            }
            Some(WheelKind::Orientable | WheelKind::Castor) if driven == Some(false) => {
                let why = not_driven(w);
                format!(
                    "`coupling` does not belong to a wheel that is not driven ({why}): it is the wheel rotation a steering turn causes with the drive motor held, and this wheel has no drive motor; set `driven: true` or remove `coupling`"
                )
            }
            Some(_) => return true,
        };
        self.report(w.here_in_actuator("coupling"), Target::Key, w.subject(), message);
        false
    }

    fn drive(&mut self, v: &Value, path: Vec<Seg>, subject: Option<&str>) -> Option<DriveActuator> {
        let map = self.block(v, &path, subject, DRIVE.block, DRIVE.keys)?;
        let m = self.motor(map, &path, subject, &DRIVE)?;
        let unit = DriveUnit::from_name(m.unit, m.counts_per_rev)?;
        Some(DriveActuator { inverted: m.inverted, ratio: m.ratio, unit })
    }

    fn steer(&mut self, v: &Value, path: Vec<Seg>, subject: Option<&str>) -> Option<SteerActuator> {
        let map = self.block(v, &path, subject, STEER.block, STEER.keys)?;
        let zero = match map.get("zero") {
            None => Some(0.0),
            Some(z) => self.angle(z, join(&path, "zero"), subject, "zero"),
        };
        let m = self.motor(map, &path, subject, &STEER);
        let (zero, m) = (zero?, m?);
        let unit = SteerUnit::from_name(m.unit, m.counts_per_rev)?;
        Some(SteerActuator { inverted: m.inverted, zero, ratio: m.ratio, unit })
    }

    /// The keys `drive` and `steer` share.
    fn motor(
        &mut self,
        map: &Mapping,
        path: &[Seg],
        subject: Option<&str>,
        spec: &MotorSpec,
    ) -> Option<Motor> {
        let inverted = match map.get("inverted") {
            None => Some(false),
            Some(b) => self.boolean(b, join(path, "inverted"), subject, "inverted"),
        };
        let ratio = match map.get("ratio") {
            None => Some(1.0),
            Some(r) => self.factor(r, join(path, "ratio"), subject, "ratio", spec.ratio_is),
        };
        let unit = match map.get("unit") {
            None => Some(spec.units[0]),
            Some(u) => self.unit(u, join(path, "unit"), subject, spec),
        };
        let counts_per_rev = match map.get("counts_per_rev") {
            None => Some(None),
            Some(c) => self
                .factor(
                    c,
                    join(path, "counts_per_rev"),
                    subject,
                    "counts_per_rev",
                    "the encoder counts per motor revolution, e.g. `counts_per_rev: 2048`",
                )
                .map(Some),
        };
        let consistent = match unit {
            Some(unit) => self.check_counts_per_rev(map, path, subject, spec, unit),
            None => false,
        };
        Some(Motor {
            inverted: inverted?,
            ratio: ratio?,
            unit: unit.filter(|_| consistent)?,
            counts_per_rev: counts_per_rev?,
        })
    }

    /// `counts_per_rev` is what turns encoder counts into revolutions: a count unit
    /// means nothing without it, and beside any other unit it would be silently ignored.
    fn check_counts_per_rev(
        &mut self,
        map: &Mapping,
        path: &[Seg],
        subject: Option<&str>,
        spec: &MotorSpec,
        unit: &str,
    ) -> bool {
        let counts = spec.counts;
        match (unit == counts, map.contains_key("counts_per_rev")) {
            (true, false) => {
                self.report(
                    join(path, "unit"),
                    Target::Value,
                    subject,
                    format!(
                        "missing key `counts_per_rev`: `unit: {counts}` needs the encoder counts per motor revolution, e.g. `counts_per_rev: 2048`"
                    ),
                );
                false
            }
            (false, true) => {
                let default = if map.contains_key("unit") { "" } else { " (the default)" };
                self.report(
                    join(path, "counts_per_rev"),
                    Target::Key,
                    subject,
                    format!(
                        "`counts_per_rev` does not belong with `unit: {unit}`{default}: only `unit: {counts}` is read in encoder counts; remove it or set `unit: {counts}`"
                    ),
                );
                false
            }
            _ => true,
        }
    }

    /// A gear ratio or a count of encoder ticks: positive, and bounded so that the
    /// conversion and its inverse stay finite.
    fn factor(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
        what: &str,
    ) -> Option<f64> {
        let x = self.number(v, path.clone(), subject, key)?;
        if x <= 0.0 {
            self.report(
                path,
                Target::Value,
                subject,
                format!("`{key}` must be positive, found {x}: it is {what}"),
            );
            return None;
        }
        if !(MIN_ACTUATOR_FACTOR..=MAX_ACTUATOR_FACTOR).contains(&x) {
            self.report(
                path,
                Target::Value,
                subject,
                format!(
                    "`{key}` = {x:e} is out of range: between {MIN_ACTUATOR_FACTOR:e} and {MAX_ACTUATOR_FACTOR:e}, so that the conversion and its inverse stay finite"
                ),
            );
            return None;
        }
        Some(x)
    }

    fn unit(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        spec: &MotorSpec,
    ) -> Option<&'static str> {
        let expected = alternatives(spec.units);
        let message = match v {
            Value::String(s) => match spec.units.iter().find(|u| *u == s) {
                Some(unit) => return Some(unit),
                None => {
                    let hint = match closest(s, spec.units) {
                        Some(c) => format!("did you mean `{c}`?"),
                        None => format!("expected {expected}"),
                    };
                    format!("unknown {} unit `{s}`: {hint}", spec.block)
                }
            },
            other => format!("`unit` must be {expected}, found {}", describe(other)),
        };
        self.report(path, Target::Value, subject, message);
        None
    }
}

/// Why a wheel counts as not driven, for messages.
fn not_driven(w: &WheelCx) -> &'static str {
    if w.map.contains_key("driven") {
        "`driven: false`"
    } else {
        "castors default to `driven: false`"
    }
}

impl WheelCx<'_> {
    /// The path of a key of the wheel's `actuator` block.
    fn here_in_actuator(&self, key: &'static str) -> Vec<Seg> {
        join(&self.here("actuator"), key)
    }
}
