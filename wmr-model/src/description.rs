//! Reading and validating a robot description (the format: `docs/description.md`).
//!
//! The text is parsed once into a `serde_yaml::Value`; every rule is then checked on
//! that tree, so all problems of a file are reported together. Positions are looked up
//! only for the values that are rejected (see [`crate::locate`]).
//!
//! Where things are:
//! - this file: the validated types, the entry point [`parse`], the top level;
//! - [`keys`]: every table of keys (top level, wheel, kinds, actuator, skid steer);
//! - `wheel.rs`: one wheel, the parameters of each kind, and the rules across its keys;
//! - `actuator.rs`: the `actuator` block of a wheel and its typed conversions;
//! - `skid_steer.rs`: the top-level `skid_steer` block and its rules on the wheels;
//! - `values.rs`: readers of single values (numbers, lengths, angles, names) and the
//!   wording shared by messages.

mod actuator;
pub mod keys;
mod skid_steer;
mod values;
mod wheel;

pub use actuator::{
    Actuator, DriveActuator, DriveUnit, MAX_ACTUATOR_FACTOR, MIN_ACTUATOR_FACTOR, SteerActuator,
    SteerUnit,
};
pub use skid_steer::{AXLE_TOLERANCE, SkidSteer, parallel_axles};

use crate::error::{Diagnostic, Errors};
use crate::locate::{Seg, Target, locate};
use keys::TOP_KEYS;
use serde_yaml::{Mapping, Value};
use values::{closest, describe, list};
use wmr_runtime::{LimitKey, WheelKind};

/// The most wheels a description may have: the runtime's bound (its fixed-size arrays).
pub use wmr_runtime::MAX_WHEELS;

/// The longest wheel name, in characters: generated error types carry the name inline,
/// so that reporting an error never allocates.
pub const MAX_NAME_LENGTH: usize = 32;

/// Largest accepted length (metres). Anything larger is no wheeled robot, and keeping
/// lengths bounded keeps every product in the kinematics finite.
pub const MAX_LENGTH: f64 = 1.0e6;

/// Smallest accepted wheel or roller radius (metres): the rotation rates divide by it.
pub const MIN_RADIUS: f64 = 1.0e-6;

/// Below this, an offset, sin(gamma) or cos(delta) counts as zero: the equations would
/// divide by it (eqs. 17, 18, 19, 20).
pub const ZERO_TOLERANCE: f64 = 1.0e-9;

/// A validated description.
#[derive(Clone, Debug, PartialEq)]
pub struct Description {
    /// The file as the user named it.
    pub file: String,
    /// The robot's identifier.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// The wheels, in file order.
    pub wheels: Vec<Wheel>,
    /// Where the `wheels` key stands, for problems of the robot as a whole.
    pub wheels_at: (usize, usize),
    /// Optional limits (`limits:`), SI units.
    pub limits: wmr_runtime::Limits<f64>,
    /// `skid_steer:` (version 1.1): the robot skids by design. When present, every wheel
    /// is fixed and every axle is parallel to the others.
    pub skid_steer: Option<SkidSteer>,
    /// The source text, to quote lines in diagnostics.
    pub text: String,
}

impl Description {
    /// Each wheel's weight in the odometry, sigma_min / sigma from its
    /// `odometry_deviation` (the most trusted wheel 1, the residual in its m/s); `None`
    /// for a wheel without one.
    pub fn odometry_weights(&self) -> Vec<Option<f64>> {
        let least =
            self.wheels.iter().filter_map(|w| w.odometry_deviation).fold(f64::INFINITY, f64::min);
        self.wheels.iter().map(|w| w.odometry_deviation.map(|sigma| least / sigma)).collect()
    }
}

/// One wheel, every angle in radians.
#[derive(Clone, Debug, PartialEq)]
pub struct Wheel {
    /// Identifier, unique in the file, at most [`MAX_NAME_LENGTH`] characters.
    pub name: String,
    /// Position of the wheel centre (castor: of its steering axis) in R, metres.
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// Wheel radius r.
    pub radius: f64,
    /// Constant axle angle (fixed, Swedish) or initial steering angle (orientable, castor).
    /// An orientable wheel given no `beta` starts at 0, or at the middle of its
    /// `steering_range` when 0 is outside it; a castor given none starts at 0.
    pub beta: f64,
    /// Whether `phi_dot` is actuated.
    pub driven: bool,
    /// The kind and its own parameters.
    pub params: KindParams,
    /// How the wheel's motors and encoders see its motions (`actuator:`, version 1.1);
    /// `Actuator::default()` when the wheel has no `actuator` block.
    pub actuator: Actuator,
    /// The standard deviation of the wheel's no-slip rows as the odometry reads them
    /// (`odometry_deviation`, m/s: encoder noise times the radius, plus slip); `None`
    /// when the file gives none. The odometry weighs each wheel by its inverse.
    pub odometry_deviation: Option<f64>,
    /// Where the wheel's entry stands in the file.
    pub at: (usize, usize),
}

/// Parameters that belong to one kind of wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KindParams {
    /// Fixed wheel.
    Fixed,
    /// Centred orientable wheel; its steering is always actuated.
    Orientable {
        /// Reachable steering angles `[min, max]`; `None`: unlimited.
        steering_range: Option<(f64, f64)>,
    },
    /// Castor (off-centred orientable) wheel.
    Castor {
        /// Steering-link length d (non-zero).
        offset: f64,
        /// delta, with cos(delta) non-zero.
        delta: f64,
        /// Whether its steering rate is actuated.
        steered: bool,
    },
    /// Swedish wheel.
    Swedish {
        /// Roller angle gamma, with sin(gamma) non-zero.
        gamma: f64,
        /// Roller radius r_r.
        roller_radius: f64,
    },
}

impl Wheel {
    /// The wheel's kind.
    pub fn kind(&self) -> WheelKind {
        match self.params {
            KindParams::Fixed => WheelKind::Fixed,
            KindParams::Orientable { .. } => WheelKind::Orientable,
            KindParams::Castor { .. } => WheelKind::Castor,
            KindParams::Swedish { .. } => WheelKind::Swedish,
        }
    }

    /// The paper's polar position (l, alpha).
    pub fn polar(&self) -> (f64, f64) {
        (self.x.hypot(self.y), self.y.atan2(self.x))
    }

    /// Whether the odometry reads any of its motions into a no-slip row: a driven
    /// wheel's rotation, an orientable wheel's angle, a steered castor's rate.
    pub fn odometry_reads(&self) -> bool {
        odometry_reads(&self.params, self.driven)
    }

    /// Whether its steering angle is actuated (every orientable wheel; steered castors).
    pub fn steering_actuated(&self) -> bool {
        match self.params {
            KindParams::Orientable { .. } => true,
            KindParams::Castor { steered, .. } => steered,
            KindParams::Fixed | KindParams::Swedish { .. } => false,
        }
    }
}

/// [`Wheel::odometry_reads`] of a wheel's parameters.
fn odometry_reads(params: &KindParams, driven: bool) -> bool {
    driven
        || matches!(
            params,
            KindParams::Orientable { .. } | KindParams::Castor { steered: true, .. }
        )
}

/// The keys of `limits`, each a positive number in SI units: the runtime's one table.
const LIMIT_KEYS: [&str; LimitKey::ALL.len()] = {
    let mut names = [""; LimitKey::ALL.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = LimitKey::ALL[i].name();
        i += 1;
    }
    names
};

/// Reads and validates a description. `file` is the name used in diagnostics.
pub fn parse(file: &str, text: &str) -> Result<Description, Errors> {
    let root: Value = match serde_yaml::from_str(text) {
        Ok(v) => v,
        Err(err) => {
            let (line, column) = err.location().map_or((1, 1), |l| (l.line(), l.column()));
            let message = yaml_message(&err);
            return Err(Errors(vec![Diagnostic::new(file, text, line, column, None, message)]));
        }
    };
    let mut cx = Checker { file, text, degrees: false, problems: Vec::new() };
    let description = cx.top(&root);
    if cx.problems.is_empty() {
        description.ok_or_else(|| Errors(Vec::new()))
    } else {
        Err(cx.into_errors())
    }
}

/// serde_yaml's message without its trailing "at line L column C" (we print positions
/// first, as compilers do).
fn yaml_message(err: &serde_yaml::Error) -> String {
    let text = err.to_string();
    let cut = text.find(" at line ").map_or(text.as_str(), |i| &text[..i]);
    format!("invalid YAML: {cut}")
}

struct Problem {
    path: Vec<Seg>,
    target: Target,
    subject: Option<String>,
    message: String,
}

/// The rules' shared state: the text, the file's angle unit, and the problems found so
/// far (located only at the end, and only if there are any).
struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    /// `angles: degrees`: every angle of the file is converted from degrees.
    degrees: bool,
    problems: Vec<Problem>,
}

impl<'a> Checker<'a> {
    fn report(&mut self, path: Vec<Seg>, target: Target, subject: Option<&str>, message: String) {
        let subject = subject.map(str::to_string);
        self.problems.push(Problem { path, target, subject, message });
    }

    fn into_errors(self) -> Errors {
        let mut out: Vec<Diagnostic> = self
            .problems
            .into_iter()
            .map(|p| {
                let (line, column) = locate(self.text, &p.path, p.target)
                    .or_else(|| {
                        locate(self.text, &p.path[..p.path.len().saturating_sub(1)], Target::Value)
                    })
                    .unwrap_or((1, 1));
                Diagnostic::new(self.file, self.text, line, column, p.subject, p.message)
            })
            .collect();
        out.sort_by_key(|d| (d.line, d.column));
        Errors(out)
    }

    fn position_of(&self, path: &[Seg], target: Target) -> (usize, usize) {
        locate(self.text, path, target).unwrap_or((1, 1))
    }

    fn top(&mut self, root: &Value) -> Option<Description> {
        let Some(map) = root.as_mapping() else {
            let found = describe(root);
            self.report(
                vec![],
                Target::Value,
                None,
                format!(
                    "a description is a mapping with keys `name` and `wheels` (and optional `description`, `angles`, `limits`), found {found}"
                ),
            );
            return None;
        };
        self.unknown_keys(map, &[], TOP_KEYS, None);

        self.degrees = match map.get("angles") {
            None => false,
            Some(Value::String(s)) if s == "degrees" => true,
            Some(Value::String(s)) if s == "radians" => false,
            Some(v) => {
                let found = describe(v);
                self.report(
                    vec![Seg::Key("angles")],
                    Target::Value,
                    None,
                    format!("`angles` must be `degrees` or `radians`, found {found}"),
                );
                false
            }
        };

        let name = match map.get("name") {
            None => {
                self.missing(&[], "name", None, "the robot's identifier, e.g. `name: my_robot`");
                None
            }
            Some(v) => self.identifier(v, vec![Seg::Key("name")], None, "robot name"),
        };

        let description = match map.get("description") {
            None => None,
            Some(Value::String(s)) => Some(s.clone()),
            Some(v) => {
                let found = describe(v);
                self.report(
                    vec![Seg::Key("description")],
                    Target::Value,
                    None,
                    format!("`description` must be text, found {found}"),
                );
                None
            }
        };

        let limits = match map.get("limits") {
            None => wmr_runtime::Limits::NONE,
            Some(v) => self.limits(v),
        };

        let skid_steer = map.get("skid_steer").and_then(|v| self.skid_steer(v));

        let wheels = match map.get("wheels") {
            None => {
                self.missing(&[], "wheels", None, "the list of 1 to 16 wheels");
                Vec::new()
            }
            Some(Value::Sequence(list)) => {
                if list.is_empty() || list.len() > MAX_WHEELS {
                    self.report(
                        vec![Seg::Key("wheels")],
                        Target::Value,
                        None,
                        format!(
                            "`wheels` lists {} wheels; a robot has 1 to {MAX_WHEELS}",
                            list.len()
                        ),
                    );
                }
                let wheels: Vec<Option<Wheel>> =
                    list.iter().enumerate().map(|(i, w)| self.wheel(i, w)).collect();
                self.duplicate_names(list);
                self.deviations_all_or_none(&wheels);
                if map.contains_key("skid_steer") {
                    self.check_skid_steer_kinds(list);
                    self.check_skid_steer_axles(list);
                }
                wheels.into_iter().flatten().collect()
            }
            Some(v) => {
                let found = describe(v);
                self.report(
                    vec![Seg::Key("wheels")],
                    Target::Value,
                    None,
                    format!("`wheels` must be a list of wheels, found {found}"),
                );
                Vec::new()
            }
        };

        if !self.problems.is_empty() {
            return None;
        }
        Some(Description {
            file: self.file.to_string(),
            name: name?,
            description,
            wheels,
            wheels_at: self.position_of(&[Seg::Key("wheels")], Target::Key),
            limits,
            skid_steer,
            text: self.text.to_string(),
        })
    }

    /// `limits:`: a mapping of positive numbers (rad/s, rad/s^2, m/s, m/s^2, m/s^3,
    /// rad/s^3, s).
    fn limits(&mut self, v: &Value) -> wmr_runtime::Limits<f64> {
        let mut out = wmr_runtime::Limits::NONE;
        let Some(map) = v.as_mapping() else {
            let found = describe(v);
            self.report(
                vec![Seg::Key("limits")],
                Target::Value,
                None,
                format!("`limits` must be a mapping of {}, found {found}", list(&LIMIT_KEYS)),
            );
            return out;
        };
        let at = [Seg::Key("limits")];
        self.unknown_keys(map, &at, &LIMIT_KEYS, None);
        for (k, value) in map {
            let Some(limit) = k.as_str().and_then(LimitKey::from_name) else {
                continue;
            };
            let key = limit.name();
            let path = vec![Seg::Key("limits"), Seg::Key(key)];
            let Some(x) = self.number(value, path.clone(), None, key) else { continue };
            if let Err(e) = limit.check(x) {
                self.report(path, Target::Value, None, e.to_string());
                continue;
            }
            out.set(limit, Some(x));
        }
        out
    }

    /// `odometry_deviation` on every wheel the odometry reads, or on none: the odometry
    /// weighs each by the inverse of its deviation, and a wheel without one would weigh
    /// nothing or everything.
    fn deviations_all_or_none(&mut self, wheels: &[Option<Wheel>]) {
        let Some((j, first)) = wheels.iter().enumerate().find_map(|(j, w)| {
            w.as_ref().filter(|w| w.odometry_deviation.is_some()).map(|w| (j, w))
        }) else {
            return;
        };
        let key = [Seg::Key("wheels"), Seg::Index(j), Seg::Key("odometry_deviation")];
        let (line, _) = self.position_of(&key, Target::Key);
        for (i, w) in wheels.iter().enumerate() {
            let Some(w) = w else { continue };
            if w.odometry_reads() && w.odometry_deviation.is_none() {
                self.report(
                    vec![Seg::Key("wheels"), Seg::Index(i)],
                    Target::Value,
                    Some(&format!("wheel \"{}\"", w.name)),
                    format!(
                        "this wheel has no `odometry_deviation`, but wheel \"{}\" has one (line {line}): the odometry weighs every wheel it reads by the inverse of its deviation, so give each of them one, or none",
                        first.name
                    ),
                );
            }
        }
    }

    /// Names are checked on the raw entries, so that a duplicate is reported even when
    /// either wheel has other problems.
    fn duplicate_names(&mut self, list: &[Value]) {
        let names: Vec<Option<&str>> =
            list.iter().map(|w| w.get("name").and_then(Value::as_str)).collect();
        for (i, name) in names.iter().enumerate() {
            let Some(name) = name else { continue };
            if let Some(j) = names[..i].iter().position(|n| n == &Some(*name)) {
                let path = |k: usize| vec![Seg::Key("wheels"), Seg::Index(k), Seg::Key("name")];
                let (line, _) = self.position_of(&path(j), Target::Value);
                self.report(
                    path(i),
                    Target::Value,
                    Some(&format!("wheel {}", i + 1)),
                    format!(
                        "name `{name}` is already used by wheel {} (line {line}); wheel names must be unique",
                        j + 1
                    ),
                );
            }
        }
    }

    fn unknown_keys(&mut self, map: &Mapping, at: &[Seg], allowed: &[&str], subject: Option<&str>) {
        for key in map.keys() {
            let mut path = at.to_vec();
            match key.as_str() {
                Some(k) if allowed.contains(&k) => {}
                Some(k) => {
                    path.push(Seg::OwnedKey(k.to_string()));
                    let hint = match closest(k, allowed) {
                        Some(c) => format!("did you mean `{c}`?"),
                        None => format!("expected one of {}", list(allowed)),
                    };
                    self.report(path, Target::Key, subject, format!("unknown key `{k}`: {hint}"));
                }
                None => {
                    let found = describe(key);
                    self.report(
                        at.to_vec(),
                        Target::Value,
                        subject,
                        format!(
                            "keys must be text, found {found}; expected one of {}",
                            list(allowed)
                        ),
                    );
                }
            }
        }
    }

    fn missing(&mut self, at: &[Seg], key: &str, subject: Option<&str>, what: &str) {
        self.report(at.to_vec(), Target::Value, subject, format!("missing key `{key}`: {what}"));
    }
}

#[cfg(test)]
mod tests {
    use super::keys::*;
    use super::*;

    /// The tables agree with the types they are read into.
    #[test]
    fn key_tables() {
        let names: Vec<&str> = WHEEL_KINDS.iter().map(|k| k.as_str()).collect();
        assert_eq!(names, ["fixed", "orientable", "castor", "swedish"]);
        assert_eq!(KINDS, "`fixed`, `orientable`, `castor` or `swedish`");
        for (key, kinds, _) in KIND_KEYS {
            assert!(WHEEL_KEYS.contains(key), "{key}");
            assert!(!kinds.is_empty() && kinds.len() < WHEEL_KINDS.len(), "{key}");
        }
        assert_eq!(key_kinds("gamma").map(|(k, _)| k), Some(&[WheelKind::Swedish][..]));
        assert_eq!(key_kinds("radius"), None);
        let cpr = 1.0;
        let drive = [
            DriveUnit::RadPerSecond,
            DriveUnit::Rpm,
            DriveUnit::CountsPerSecond { counts_per_rev: cpr },
        ];
        assert_eq!(drive.map(|u| u.name()), DRIVE_UNITS);
        let steer =
            [SteerUnit::Radian, SteerUnit::Degree, SteerUnit::Counts { counts_per_rev: cpr }];
        assert_eq!(steer.map(|u| u.name()), STEER_UNITS);
        for key in ["inverted", "ratio", "unit", "counts_per_rev"] {
            assert!(DRIVE_KEYS.contains(&key) && STEER_KEYS.contains(&key), "{key}");
        }
        assert_eq!(TOP_KEYS.last(), Some(&"skid_steer"));
        assert_eq!(WHEEL_KEYS.last(), Some(&"odometry_deviation"));
    }

    /// Each conversion is the formula of docs/description.md, and the two directions invert.
    #[test]
    fn conversions() {
        use std::f64::consts::TAU;
        let a = Actuator {
            drive: Some(DriveActuator {
                inverted: true,
                ratio: 24.0,
                unit: DriveUnit::CountsPerSecond { counts_per_rev: 2048.0 },
            }),
            steer: Some(SteerActuator {
                inverted: true,
                zero: 0.5,
                ratio: 3.0,
                unit: SteerUnit::Degree,
            }),
            coupling: 0.25,
        };
        let (kd, c) = a.drive_conversion();
        assert_eq!((kd, c), (-24.0 * (2048.0 / TAU), 0.25));
        let (phi_dot, beta_dot) = (3.0, -2.0);
        let rate = kd * (phi_dot - c * beta_dot);
        assert!((rate / kd + c * beta_dot - phi_dot).abs() < 1e-12);
        let (ks, zero) = a.steer_conversion();
        assert_eq!((ks, zero), (-3.0 * (180.0 / std::f64::consts::PI), 0.5));
        let beta = 1.25;
        assert!((zero + ks * (beta - zero) / ks - beta).abs() < 1e-15);
        assert_eq!(Actuator::default().drive_conversion(), (1.0, 0.0));
        assert_eq!(Actuator::default().steer_conversion(), (1.0, 0.0));
    }

    #[test]
    fn parallel() {
        use std::f64::consts::PI;
        assert!(parallel_axles(0.0, PI));
        assert!(parallel_axles(-PI / 2.0, 5.0 * PI / 2.0));
        assert!(parallel_axles(1.0, 1.0 + 0.9e-9));
        assert!(!parallel_axles(1.0, 1.0 + 1.1e-9));
        assert!(!parallel_axles(0.0, PI / 2.0));
        assert!(!parallel_axles(f64::MAX, -f64::MAX));
    }
}
