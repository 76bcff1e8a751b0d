//! Reading and validating a robot description (`shared/design/robot-description.md`).
//!
//! The text is parsed once into a `serde_yaml::Value`; every rule is then checked on
//! that tree, so all problems of a file are reported together. Positions are looked up
//! only for the values that are rejected (see [`crate::locate`]).

use crate::error::{Diagnostic, Errors};
use crate::locate::{Seg, Target, locate};
use serde_yaml::{Mapping, Value};
use wmr_runtime::WheelKind;

/// The most wheels a description may have.
pub const MAX_WHEELS: usize = 16;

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
    /// The source text, to quote lines in diagnostics.
    pub text: String,
}

/// One wheel, every angle in radians.
#[derive(Clone, Debug, PartialEq)]
pub struct Wheel {
    /// Identifier, unique in the file.
    pub name: String,
    /// Position of the wheel centre (castor: of its steering axis) in R, metres.
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// Wheel radius r.
    pub radius: f64,
    /// Constant axle angle (fixed, Swedish) or initial steering angle (orientable, castor).
    pub beta: f64,
    /// Whether `phi_dot` is actuated.
    pub driven: bool,
    /// The kind and its own parameters.
    pub params: KindParams,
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

    /// Whether its steering angle is actuated (every orientable wheel; steered castors).
    pub fn steering_actuated(&self) -> bool {
        match self.params {
            KindParams::Orientable { .. } => true,
            KindParams::Castor { steered, .. } => steered,
            KindParams::Fixed | KindParams::Swedish { .. } => false,
        }
    }
}

const TOP_KEYS: &[&str] = &["name", "description", "angles", "wheels", "limits"];

/// The keys of `limits`, each a positive number in SI units.
const LIMIT_KEYS: &[&str] = &[
    "wheel_speed",
    "wheel_acceleration",
    "steering_rate",
    "linear_speed",
    "angular_speed",
    "linear_acceleration",
    "angular_acceleration",
    "linear_jerk",
    "angular_jerk",
    "timeout",
];
const WHEEL_KEYS: &[&str] = &[
    "name",
    "kind",
    "position",
    "radius",
    "beta",
    "offset",
    "delta",
    "gamma",
    "roller_radius",
    "steering_range",
    "driven",
    "steered",
];
const KINDS: &str = "`fixed`, `orientable`, `castor` or `swedish`";

/// Rust keywords cannot be field names, and wheel names become fields of generated code.
const RUST_KEYWORDS: &[&str] = &[
    "abstract", "as", "async", "await", "become", "box", "break", "const", "continue", "crate",
    "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "gen", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "self", "static", "struct", "super", "trait", "true", "try", "type", "typeof",
    "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// Which kinds a wheel key belongs to, and why it exists, for "does not belong" messages.
fn key_kinds(key: &str) -> Option<(&'static [WheelKind], &'static str)> {
    use WheelKind::*;
    Some(match key {
        "offset" => (&[Castor], "only castor wheels have a steering-link offset"),
        "delta" => (&[Castor], "only castor wheels have a delta angle"),
        "steered" => (
            &[Castor],
            "only a castor's steering may be actuated or not; an orientable wheel's always is",
        ),
        "gamma" => (&[Swedish], "only Swedish wheels have rollers"),
        "roller_radius" => (&[Swedish], "only Swedish wheels have rollers"),
        "steering_range" => (&[Orientable], "only orientable wheels have a steering range"),
        _ => return None,
    })
}

/// Reads and validates a description. `file` is the name used in diagnostics.
pub fn parse(file: &str, text: &str) -> Result<Description, Errors> {
    let root: Value = match serde_yaml::from_str(text) {
        Ok(v) => v,
        Err(err) => {
            let (line, column) = err.location().map_or((1, 1), |l| (l.line(), l.column()));
            let message = yaml_message(&err);
            return Err(Errors(vec![diagnostic(file, text, line, column, None, message)]));
        }
    };
    let mut cx = Checker { file, text, problems: Vec::new() };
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

pub(crate) fn diagnostic(
    file: &str,
    text: &str,
    line: usize,
    column: usize,
    subject: Option<String>,
    message: String,
) -> Diagnostic {
    let source_line = text.lines().nth(line.saturating_sub(1)).unwrap_or("").to_string();
    Diagnostic { file: file.to_string(), line, column, subject, message, source_line }
}

struct Problem {
    path: Vec<Seg>,
    target: Target,
    subject: Option<String>,
    message: String,
}

struct Checker<'a> {
    file: &'a str,
    text: &'a str,
    problems: Vec<Problem>,
}

/// The wheel being read, for messages.
struct WheelCx {
    subject: String,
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
                diagnostic(self.file, self.text, line, column, p.subject, p.message)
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

        let degrees = match map.get("angles") {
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
                    list.iter().enumerate().map(|(i, w)| self.wheel(i, w, degrees)).collect();
                self.duplicate_names(list);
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
                format!("`limits` must be a mapping of {}, found {found}", list(LIMIT_KEYS)),
            );
            return out;
        };
        let at = [Seg::Key("limits")];
        self.unknown_keys(map, &at, LIMIT_KEYS, None);
        for (k, value) in map {
            let Some(key) = k.as_str().and_then(|k| LIMIT_KEYS.iter().find(|l| **l == k)) else {
                continue;
            };
            let path = vec![Seg::Key("limits"), Seg::Key(key)];
            let Some(x) = self.number(value, path.clone(), None, key) else { continue };
            if x <= 0.0 {
                self.report(
                    path,
                    Target::Value,
                    None,
                    format!("limit `{key}` must be positive, found {x}; omit it for no limit"),
                );
                continue;
            }
            let slot = match *key {
                "wheel_speed" => &mut out.wheel_speed,
                "wheel_acceleration" => &mut out.wheel_acceleration,
                "steering_rate" => &mut out.steering_rate,
                "linear_speed" => &mut out.linear_speed,
                "angular_speed" => &mut out.angular_speed,
                "linear_acceleration" => &mut out.linear_acceleration,
                "angular_acceleration" => &mut out.angular_acceleration,
                "linear_jerk" => &mut out.linear_jerk,
                "angular_jerk" => &mut out.angular_jerk,
                _ => &mut out.timeout,
            };
            *slot = Some(x);
        }
        out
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

    fn identifier(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        what: &str,
    ) -> Option<String> {
        let Some(s) = v.as_str() else {
            let found = describe(v);
            self.report(
                path,
                Target::Value,
                subject,
                format!("{what} must be an identifier like `left_wheel`, found {found}"),
            );
            return None;
        };
        let mut chars = s.chars();
        let well_formed = chars.next().is_some_and(|c| c.is_ascii_lowercase())
            && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !well_formed {
            self.report(
                path,
                Target::Value,
                subject,
                format!(
                    "{what} `{s}` is malformed: use a lowercase letter followed by lowercase letters, digits or `_`, e.g. `{}`",
                    suggest_identifier(s)
                ),
            );
            return None;
        }
        if RUST_KEYWORDS.contains(&s) {
            self.report(
                path,
                Target::Value,
                subject,
                format!("{what} `{s}` is a Rust keyword and cannot name a field of generated code: use e.g. `{s}_wheel`"),
            );
            return None;
        }
        Some(s.to_string())
    }

    /// A finite number at `path`, or a reported problem. `degrees` converts angles.
    fn number(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
    ) -> Option<f64> {
        match v {
            Value::Number(n) => match n.as_f64() {
                Some(x) if x.is_finite() => Some(x),
                _ => {
                    self.report(
                        path,
                        Target::Value,
                        subject,
                        format!("`{key}` must be a finite number, found {n}"),
                    );
                    None
                }
            },
            other => {
                let found = describe(other);
                self.report(
                    path,
                    Target::Value,
                    subject,
                    format!("`{key}` must be a number, found {found}"),
                );
                None
            }
        }
    }

    fn length(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
    ) -> Option<f64> {
        let x = self.number(v, path.clone(), subject, key)?;
        if x.abs() > MAX_LENGTH {
            self.report(
                path,
                Target::Value,
                subject,
                format!("`{key}` = {x:e} m is out of range: lengths are metres, at most {MAX_LENGTH:e} in magnitude"),
            );
            return None;
        }
        Some(x)
    }

    fn angle(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
        degrees: bool,
    ) -> Option<f64> {
        let x = self.number(v, path, subject, key)?;
        Some(if degrees { x.to_radians() } else { x })
    }

    fn boolean(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
    ) -> Option<bool> {
        match v {
            Value::Bool(b) => Some(*b),
            other => {
                let found = describe(other);
                self.report(
                    path,
                    Target::Value,
                    subject,
                    format!("`{key}` must be `true` or `false`, found {found}"),
                );
                None
            }
        }
    }

    fn wheel(&mut self, index: usize, v: &Value, degrees: bool) -> Option<Wheel> {
        let at = vec![Seg::Key("wheels"), Seg::Index(index)];
        let here = |key: &'static str| {
            let mut p = at.clone();
            p.push(Seg::Key(key));
            p
        };
        let Some(map) = v.as_mapping() else {
            let found = describe(v);
            let subject = format!("wheel {}", index + 1);
            self.report(
                at.clone(),
                Target::Value,
                Some(&subject),
                format!("a wheel is a mapping with keys `name`, `kind`, `position`, `radius`, ...; found {found}"),
            );
            return None;
        };
        // Name first: every later message about this wheel names it.
        let name = map.get("name").and_then(|n| n.as_str()).map(str::to_string);
        let cx = WheelCx {
            subject: match &name {
                Some(n) => format!("wheel \"{n}\""),
                None => format!("wheel {}", index + 1),
            },
        };
        let subject = Some(cx.subject.as_str());
        self.unknown_keys(map, &at, WHEEL_KEYS, subject);

        let name = match map.get("name") {
            None => {
                self.missing(&at, "name", subject, "a unique identifier, e.g. `name: left`");
                None
            }
            Some(n) => self.identifier(n, here("name"), subject, "wheel name"),
        };

        let kind = match map.get("kind") {
            None => {
                self.missing(&at, "kind", subject, &format!("one of {KINDS}"));
                None
            }
            Some(Value::String(k)) => match k.as_str() {
                "fixed" => Some(WheelKind::Fixed),
                "orientable" => Some(WheelKind::Orientable),
                "castor" => Some(WheelKind::Castor),
                "swedish" => Some(WheelKind::Swedish),
                other => {
                    self.report(
                        here("kind"),
                        Target::Value,
                        subject,
                        format!("unknown kind `{other}`: expected {KINDS}"),
                    );
                    None
                }
            },
            Some(other) => {
                let found = describe(other);
                self.report(
                    here("kind"),
                    Target::Value,
                    subject,
                    format!("`kind` must be {KINDS}, found {found}"),
                );
                None
            }
        };

        if let Some(kind) = kind {
            for key in map.keys().filter_map(Value::as_str) {
                if let Some((kinds, why)) = key_kinds(key)
                    && !kinds.contains(&kind)
                {
                    let mut p = at.clone();
                    p.push(Seg::OwnedKey(key.to_string()));
                    self.report(
                        p,
                        Target::Key,
                        subject,
                        format!("`{key}` does not belong to a {} wheel: {why}; remove it or change `kind`", kind.as_str()),
                    );
                }
            }
        }

        let position = self.position(map.get("position"), &at, &cx, degrees);

        let radius = match map.get("radius") {
            None => {
                self.missing(&at, "radius", subject, "the wheel radius r > 0, in metres");
                None
            }
            Some(r) => self.positive(r, here("radius"), subject, "radius", "the wheel radius r"),
        };

        let beta = match map.get("beta") {
            None => match kind {
                Some(WheelKind::Fixed) | Some(WheelKind::Swedish) => {
                    let k = kind.map_or("", WheelKind::as_str);
                    self.missing(
                        &at,
                        "beta",
                        subject,
                        &format!("a {k} wheel needs its constant axle angle"),
                    );
                    None
                }
                _ => Some(0.0),
            },
            Some(b) => self.angle(b, here("beta"), subject, "beta", degrees),
        };

        let driven = match map.get("driven") {
            None => Some(kind != Some(WheelKind::Castor)),
            Some(d) => self.boolean(d, here("driven"), subject, "driven"),
        };

        let params = match kind? {
            WheelKind::Fixed => Some(KindParams::Fixed),
            WheelKind::Orientable => {
                let range = match map.get("steering_range") {
                    None => Some(None),
                    Some(r) => self.range(r, here("steering_range"), subject, degrees).map(Some),
                };
                if let (Some(Some((lo, hi))), Some(b)) = (range, beta)
                    && !(lo..=hi).contains(&b)
                {
                    let path = if map.contains_key("beta") {
                        here("beta")
                    } else {
                        here("steering_range")
                    };
                    self.report(
                        path,
                        Target::Value,
                        subject,
                        format!(
                            "initial angle beta = {b} rad is outside steering_range [{lo}, {hi}] rad: give a `beta` inside the range"
                        ),
                    );
                }
                range.map(|steering_range| KindParams::Orientable { steering_range })
            }
            WheelKind::Castor => {
                let offset = match map.get("offset") {
                    None => {
                        self.missing(
                            &at,
                            "offset",
                            subject,
                            "the steering-link length d != 0 (paper Fig. 1)",
                        );
                        None
                    }
                    Some(d) => {
                        let d = self.length(d, here("offset"), subject, "offset");
                        match d {
                            Some(d) if d.abs() < ZERO_TOLERANCE => {
                                self.report(
                                    here("offset"),
                                    Target::Value,
                                    subject,
                                    "offset must be non-zero (a castor with d = 0 is a centred orientable wheel: use kind: orientable)".to_string(),
                                );
                                None
                            }
                            d => d,
                        }
                    }
                };
                let delta = match map.get("delta") {
                    None => Some(0.0),
                    Some(v) => match self.angle(v, here("delta"), subject, "delta", degrees) {
                        Some(dl) if dl.cos().abs() < ZERO_TOLERANCE => {
                            self.report(
                                here("delta"),
                                Target::Value,
                                subject,
                                "cos(delta) must be non-zero: with delta = +/-90 degrees the wheel cannot roll in its steering direction (eqs. 17, 18 divide by cos(delta)); use a delta between -90 and 90 degrees".to_string(),
                            );
                            None
                        }
                        d => d,
                    },
                };
                let steered = match map.get("steered") {
                    None => Some(false),
                    Some(s) => self.boolean(s, here("steered"), subject, "steered"),
                };
                Some(KindParams::Castor { offset: offset?, delta: delta?, steered: steered? })
            }
            WheelKind::Swedish => {
                let gamma = match map.get("gamma") {
                    None => {
                        self.missing(
                            &at,
                            "gamma",
                            subject,
                            "the roller angle (45 degrees: mecanum, 90 degrees: omni)",
                        );
                        None
                    }
                    Some(v) => match self.angle(v, here("gamma"), subject, "gamma", degrees) {
                        Some(g) if g.sin().abs() < ZERO_TOLERANCE => {
                            self.report(
                                here("gamma"),
                                Target::Value,
                                subject,
                                "sin(gamma) must be non-zero: rollers parallel to the wheel make it a plain fixed wheel (eqs. 19, 20 divide by sin(gamma)); use e.g. 45 degrees (mecanum) or 90 degrees (omni), or kind: fixed".to_string(),
                            );
                            None
                        }
                        g => g,
                    },
                };
                let roller_radius = match map.get("roller_radius") {
                    None => {
                        self.missing(
                            &at,
                            "roller_radius",
                            subject,
                            "the roller radius r_r > 0, in metres",
                        );
                        None
                    }
                    Some(r) => self.positive(
                        r,
                        here("roller_radius"),
                        subject,
                        "roller_radius",
                        "the roller radius r_r",
                    ),
                };
                Some(KindParams::Swedish { gamma: gamma?, roller_radius: roller_radius? })
            }
        };

        let (x, y) = position?;
        let at_pos = self.position_of(&at, Target::Value);
        Some(Wheel {
            name: name?,
            x,
            y,
            radius: radius?,
            beta: beta?,
            driven: driven?,
            params: params?,
            at: at_pos,
        })
    }

    fn positive(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        key: &str,
        what: &str,
    ) -> Option<f64> {
        let r = self.length(v, path.clone(), subject, key)?;
        if r <= 0.0 {
            self.report(
                path,
                Target::Value,
                subject,
                format!("{what} must be positive, found {r}; give it in metres, e.g. `{key}: 0.1`"),
            );
            return None;
        }
        if r < MIN_RADIUS {
            self.report(
                path,
                Target::Value,
                subject,
                format!(
                    "{what} = {r:e} m is too small: at least {MIN_RADIUS:e} m (radii are metres)"
                ),
            );
            return None;
        }
        Some(r)
    }

    fn position(
        &mut self,
        v: Option<&Value>,
        at: &[Seg],
        cx: &WheelCx,
        degrees: bool,
    ) -> Option<(f64, f64)> {
        let subject = Some(cx.subject.as_str());
        let mut path = at.to_vec();
        path.push(Seg::Key("position"));
        let Some(v) = v else {
            self.missing(
                at,
                "position",
                subject,
                "polar `{l: L, alpha: A}` or Cartesian `{x: X, y: Y}`, in frame R, metres",
            );
            return None;
        };
        let Some(map) = v.as_mapping() else {
            let found = describe(v);
            self.report(
                path,
                Target::Value,
                subject,
                format!(
                    "`position` must be `{{l: L, alpha: A}}` or `{{x: X, y: Y}}`, found {found}"
                ),
            );
            return None;
        };
        let has = |k: &str| map.contains_key(k);
        let sub = |k: &'static str| {
            let mut p = path.clone();
            p.push(Seg::Key(k));
            p
        };
        let polar = has("l") || has("alpha");
        let cartesian = has("x") || has("y");
        if polar && cartesian {
            self.report(path, Target::Value, subject, "`position` mixes polar (`l`, `alpha`) and Cartesian (`x`, `y`) keys: use `{l: L, alpha: A}` or `{x: X, y: Y}`".to_string());
            return None;
        }
        let allowed: &[&str] = if polar { &["l", "alpha"] } else { &["x", "y"] };
        let before = self.problems.len();
        self.unknown_keys(map, &path, allowed, subject);
        let (a, b) = (allowed[0], allowed[1]);
        for k in [a, b] {
            if !has(k) {
                self.missing(&path, k, subject, &format!("a position is `{{{a}: .., {b}: ..}}`"));
            }
        }
        if self.problems.len() > before {
            return None;
        }
        if polar {
            let l = self.length(&map["l"], sub("l"), subject, "l");
            let alpha = self.angle(&map["alpha"], sub("alpha"), subject, "alpha", degrees);
            let l = l?;
            if l < 0.0 {
                self.report(sub("l"), Target::Value, subject, format!("`l` is a distance and must be >= 0, found {l}; turn `alpha` by half a turn instead"));
                return None;
            }
            let alpha = alpha?;
            Some((l * alpha.cos(), l * alpha.sin()))
        } else {
            let x = self.length(&map["x"], sub("x"), subject, "x");
            let y = self.length(&map["y"], sub("y"), subject, "y");
            Some((x?, y?))
        }
    }

    fn range(
        &mut self,
        v: &Value,
        path: Vec<Seg>,
        subject: Option<&str>,
        degrees: bool,
    ) -> Option<(f64, f64)> {
        let items = match v.as_sequence() {
            Some(s) if s.len() == 2 => s,
            _ => {
                let found = describe(v);
                self.report(
                    path,
                    Target::Value,
                    subject,
                    format!("`steering_range` must be `[min, max]`, found {found}"),
                );
                return None;
            }
        };
        let item = |i: usize| {
            let mut p = path.clone();
            p.push(Seg::Index(i));
            p
        };
        let lo = self.angle(&items[0], item(0), subject, "steering_range", degrees);
        let hi = self.angle(&items[1], item(1), subject, "steering_range", degrees);
        let (lo, hi) = (lo?, hi?);
        if lo >= hi {
            let what = if lo == hi { "is empty" } else { "has min > max" };
            self.report(
                path,
                Target::Value,
                subject,
                format!("`steering_range` [{lo}, {hi}] {what}: give `[min, max]` with min < max (a wheel that cannot steer is kind: fixed)"),
            );
            return None;
        }
        Some((lo, hi))
    }
}

/// A short description of a YAML value for "found ..." messages.
fn describe(v: &Value) -> String {
    match v {
        Value::Null => "nothing (null)".to_string(),
        Value::Bool(b) => format!("`{b}`"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the text `{s}`"),
        Value::Sequence(_) => "a list".to_string(),
        Value::Mapping(_) => "a mapping".to_string(),
        Value::Tagged(t) => format!("a value tagged `{}`", t.tag),
    }
}

fn list(keys: &[&str]) -> String {
    keys.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
}

/// The allowed key nearest to a misspelt one, if it is near enough to be a typo.
fn closest<'k>(key: &str, allowed: &[&'k str]) -> Option<&'k str> {
    allowed
        .iter()
        .map(|a| (edit_distance(key, a), *a))
        .filter(|(d, a)| *d <= 2.max(a.len() / 4) && *d < a.len())
        .min_by_key(|(d, _)| *d)
        .map(|(_, a)| a)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = if ca == *cb { prev } else { 1 + prev.min(row[j]).min(cur) };
            prev = cur;
        }
    }
    row[b.len()]
}

fn suggest_identifier(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_lowercase()) {
        out.insert(0, 'w');
    }
    out
}
