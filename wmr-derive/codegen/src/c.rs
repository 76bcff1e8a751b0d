//! Printing a robot's kinematic plan as a header-only C99 controller (`wmr generate
//! --lang c`), for firmware and C++ stacks: the same plan the derive prints as Rust
//! (`model.plan`, made by `wmr_model::plan`), printed piece by piece as `emit.rs` prints
//! it: every constant a literal, zero terms dropped and unit coefficients elided by the
//! same rule, sin/cos of each angle computed once, the same finiteness tests, and the
//! runtime helpers that generated Rust calls translated once each into `static inline`
//! C (`c/helpers.rs`). Nothing here decides an equation.
//!
//! The header needs only `<math.h>`, `<stdint.h>` and `<stdbool.h>`; it allocates
//! nothing, keeps no global state, does not recurse, and every function is reentrant.
//! It is also valid C++ (no designated initializers, no compound literals).

mod helpers;

use crate::attr::FloatType;
use std::collections::BTreeSet;
use std::fmt::Write;
use wmr_model::Model;
use wmr_runtime::plan::{
    Branch, Equations, Flip, Folded, ForwardPlan, Lin, Motion, MotionDerivative, Omega, Plan, Term,
    Trig, TrigLin,
};
use wmr_runtime::steer::FLIP_MARGIN;
use wmr_runtime::{
    AxleCase, Float, LimitKey, WheelKind, missing_alpha_message, missing_omega_message,
};

/// What `wmr generate --lang c` prints.
#[derive(Clone, Debug)]
pub struct Options {
    /// Scalar type: `double` (F64) or `float` (F32).
    pub float: FloatType,
    /// Prefix of every name the header declares (`NAME_inverse`, `NAME_OK`, ...); a C
    /// identifier (see [`check_prefix`]).
    pub prefix: String,
    /// The description's path, as the header's comment names it.
    pub source: String,
}

/// The default prefix: the robot's name (an identifier `[a-z][a-z0-9_]*`).
pub fn default_prefix(model: &Model) -> String {
    model.description.name.clone()
}

/// Checks that a prefix makes C identifiers that are not reserved: ASCII letters,
/// digits and `_`, not starting with a digit, `_` or `__`.
pub fn check_prefix(prefix: &str) -> Result<(), String> {
    let ok_chars = prefix.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
    let first = prefix.bytes().next();
    if prefix.is_empty() || !ok_chars || first.is_some_and(|b| b.is_ascii_digit()) {
        return Err(format!(
            "prefix `{prefix}` is not a C identifier: use letters, digits and `_`, not starting with a digit, e.g. `forklift`"
        ));
    }
    if first == Some(b'_') {
        return Err(format!(
            "prefix `{prefix}` starts with `_`: C reserves such names at file scope; use e.g. `{}`",
            prefix.trim_start_matches('_')
        ));
    }
    Ok(())
}

/// Lower-case words that C (C99 to C23, with `<stdbool.h>` and `<math.h>` macros) or
/// C++17 reserve, which description names (`[a-z][a-z0-9_]*`, not Rust keywords) can
/// still be.
const RESERVED: &[&str] = &[
    "alignas",
    "alignof",
    "and",
    "and_eq",
    "asm",
    "auto",
    "bitand",
    "bitor",
    "bool",
    "break",
    "case",
    "catch",
    "char",
    "char8_t",
    "char16_t",
    "char32_t",
    "class",
    "co_await",
    "co_return",
    "co_yield",
    "compl",
    "concept",
    "const",
    "const_cast",
    "consteval",
    "constexpr",
    "constinit",
    "continue",
    "decltype",
    "default",
    "delete",
    "do",
    "double",
    "dynamic_cast",
    "else",
    "enum",
    "explicit",
    "export",
    "extern",
    "false",
    "float",
    "for",
    "friend",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "math_errhandling",
    "mutable",
    "namespace",
    "new",
    "noexcept",
    "not",
    "not_eq",
    "nullptr",
    "operator",
    "or",
    "or_eq",
    "private",
    "protected",
    "public",
    "register",
    "reinterpret_cast",
    "requires",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "static_assert",
    "static_cast",
    "struct",
    "switch",
    "template",
    "this",
    "thread_local",
    "throw",
    "true",
    "try",
    "typedef",
    "typeid",
    "typename",
    "typeof",
    "typeof_unqual",
    "union",
    "unsigned",
    "using",
    "virtual",
    "void",
    "volatile",
    "wchar_t",
    "while",
    "xor",
    "xor_eq",
];

/// The C field of a wheel: its name, with `_` appended where C or C++ reserves it
/// (`class` becomes `class_`).
pub fn field_name(wheel: &str) -> String {
    if RESERVED.contains(&wheel) { format!("{wheel}_") } else { wheel.to_string() }
}

/// The header `NAME.h` of a robot's controller.
pub fn header(model: &Model, options: &Options) -> Result<String, String> {
    check_prefix(&options.prefix)?;
    let p = Printer::new(model, options);
    Ok(p.header())
}

/// The printer: the plan, the names and the float type's spelling.
struct Printer<'a> {
    model: &'a Model,
    plan: &'a Plan,
    options: &'a Options,
    float: FloatType,
    /// `double` or `float`.
    ty: &'static str,
    /// The prefix and its upper case.
    p: String,
    up: String,
    /// The wheels' C fields, in file order.
    fields: Vec<String>,
}

/// A term of a sum: a coefficient times an expression, or a bare constant.
type Term2 = (f64, Option<String>);

impl<'a> Printer<'a> {
    fn new(model: &'a Model, options: &'a Options) -> Self {
        let plan = &*model.plan;
        Printer {
            model,
            plan,
            options,
            float: options.float,
            ty: match options.float {
                FloatType::F64 => "double",
                FloatType::F32 => "float",
            },
            p: options.prefix.clone(),
            up: options.prefix.to_ascii_uppercase(),
            fields: plan.wheels().iter().map(|w| field_name(w.name.as_str())).collect(),
        }
    }

    /// A math function of the float type (`sin`, or `sinf` for `float`).
    fn m(&self, name: &str) -> String {
        match self.float {
            FloatType::F64 => name.to_string(),
            FloatType::F32 => format!("{name}f"),
        }
    }

    /// A non-negative literal of the float type, shortest round trip (`float`: rounded
    /// to `float` first, as the derive's `f32` literals are).
    fn mag(&self, m: f64) -> String {
        if !m.is_finite() {
            // The model bounds every length and radius, so this cannot happen; if it
            // did, the finiteness test of the outputs turns it into an error.
            return format!("(({})NAN)", self.ty);
        }
        match self.float {
            FloatType::F64 => format!("{m:?}"),
            FloatType::F32 => format!("{:?}f", m as f32),
        }
    }

    /// A literal of the float type.
    fn lit(&self, x: f64) -> String {
        if x < 0.0 { format!("-{}", self.mag(-x)) } else { self.mag(x) }
    }

    /// An `f64` constant of the robot info (double whatever the controller's type, as
    /// the derive's `RobotInfo`).
    fn lit64(x: f64) -> String {
        if x.is_finite() { format!("{x:?}") } else { "NAN".to_string() }
    }

    /// `sum(c_i * e_i)` with zero terms dropped and unit coefficients elided: the
    /// derive's rule (`emit.rs`), so that both compute the same products.
    fn sum(&self, terms: &[Term2]) -> String {
        let mut out = String::new();
        let mut first = true;
        for (c, e) in terms {
            if *c == 0.0 {
                continue;
            }
            let mag = c.abs();
            let unit = (mag - 1.0).abs() <= 4.0 * f64::EPSILON;
            let term = match (e, unit) {
                (Some(e), true) => e.clone(),
                (Some(e), false) => format!("{} * {e}", self.mag(mag)),
                (None, _) => self.mag(mag),
            };
            let sign = match (first, *c < 0.0) {
                (true, false) => "",
                (true, true) => "-",
                (false, false) => " + ",
                (false, true) => " - ",
            };
            out.push_str(sign);
            out.push_str(&term);
            first = false;
        }
        if first { self.mag(0.0) } else { out }
    }

    /// A linear form of the body velocity (u, v, w).
    fn lin(&self, l: &Lin) -> String {
        self.sum(&[(l.u, Some("u".into())), (l.v, Some("v".into())), (l.w, Some("w".into()))])
    }

    /// A linear form at the body acceleration (u_dot, v_dot, w_dot), named `ud`, `vd`,
    /// `wd`: the form's time derivative.
    fn lin_dot(&self, l: &Lin) -> String {
        self.sum(&[(l.u, Some("ud".into())), (l.v, Some("vd".into())), (l.w, Some("wd".into()))])
    }

    /// A coefficient k + s sin(beta) + c cos(beta), with (sin, cos) named `s`, `c`.
    fn trig(&self, t: &Trig, s: &str, c: &str) -> String {
        self.sum(&[(t.k, None), (t.s, Some(s.to_string())), (t.c, Some(c.to_string()))])
    }

    /// A form of (u, v, w) with coefficients in an angle, the products distributed
    /// over the terms as the derive writes them.
    fn trig_lin(&self, l: &TrigLin, s: &str, c: &str) -> String {
        self.trig_lin_at(l, s, c, ["u", "v", "w"])
    }

    /// The same form at other arguments (the body acceleration `ud`, `vd`, `wd`).
    fn trig_lin_at(&self, l: &TrigLin, s: &str, c: &str, at: [&str; 3]) -> String {
        let mut terms: Vec<Term2> = Vec::new();
        for (t, x) in [(&l.u, at[0]), (&l.v, at[1]), (&l.w, at[2])] {
            terms.push((t.k, Some(x.to_string())));
            terms.push((t.s, Some(format!("{s} * {x}"))));
            terms.push((t.c, Some(format!("{c} * {x}"))));
        }
        self.sum(&terms)
    }

    /// The steerable wheels (orientable and castor): (index, field).
    fn steerable(&self) -> Vec<(usize, &str)> {
        self.plan
            .wheels()
            .iter()
            .enumerate()
            .filter(|(_, w)| matches!(w.spec.kind, WheelKind::Orientable | WheelKind::Castor))
            .map(|(i, _)| (i, self.fields[i].as_str()))
            .collect()
    }

    /// Fills a template's placeholders (see `helpers`).
    fn fill(&self, text: &str) -> String {
        let f = match self.float {
            FloatType::F64 => "",
            FloatType::F32 => "f",
        };
        text.replace("$FLIP_MARGIN", &self.mag(FLIP_MARGIN))
            .replace("$sqrt(", &format!("{}(", self.m("sqrt")))
            .replace("$sin(", &format!("{}(", self.m("sin")))
            .replace("$cos(", &format!("{}(", self.m("cos")))
            .replace("$fabs(", &format!("{}(", self.m("fabs")))
            .replace("$atan2(", &format!("{}(", self.m("atan2")))
            .replace("$atan(", &format!("{}(", self.m("atan")))
            .replace("$P", &self.p)
            .replace("$U", &self.up)
            .replace("$T", self.ty)
            .replace("$f", f)
    }

    fn header(&self) -> String {
        let up = &self.up;
        let mut s = String::new();
        s.push_str(&self.preamble());
        let _ = write!(
            s,
            "#ifndef {up}_H\n#define {up}_H\n\n#include <math.h>\n#include <stdbool.h>\n#include <stdint.h>\n\n"
        );
        s.push_str(&self.constants());
        s.push_str(&self.types());
        s.push_str(&self.info());
        s.push_str(&self.strerror());
        let (inverse, inverse_helpers) = self.inverse();
        let (acceleration, acceleration_helpers) = self.inverse_acceleration();
        let (forward, forward_helpers) = self.forward();
        let used: BTreeSet<&'static str> =
            inverse_helpers.union(&forward_helpers).chain(&acceleration_helpers).copied().collect();
        s.push_str(
            "/* The runtime helpers generated code calls, translated from wmr's Rust. */\n\n",
        );
        s.push_str(&helpers::print(&used, &|t| self.fill(t)));
        s.push_str(&self.sensed_fns());
        s.push_str(&inverse);
        s.push_str(&acceleration);
        s.push_str(&forward);
        s.push_str(&self.motor_fns());
        let _ = writeln!(s, "#endif /* {up}_H */");
        s
    }

    /// The opening comment: what the robot is, its classification and wheel table.
    fn preamble(&self) -> String {
        let d = &self.model.description;
        let plan = self.plan;
        let t = plan.robot_type;
        let mut s = String::from("/*\n");
        s.push_str(&comment_lines(&format!(
            "{}.h: kinematic controller of `{}`, generated by `wmr generate` from {} (Gracia & Tornero, \"Kinematic control of wheeled mobile robots\"). Do not edit: regenerate from the description.",
            self.p, d.name, self.options.source
        )));
        if let Some(text) = &d.description {
            s.push_str(" *\n");
            s.push_str(&comment_lines(text.trim()));
        }
        s.push_str(" *\n");
        s.push_str(&comment_lines(&format!(
            "Campion type {} (mobility m = {}, steerability s = {}, maneuverability g = {}); {} The planner gives {}; Table 4: {}.",
            t.number(),
            t.mobility(),
            t.steerability(),
            t.maneuverability(),
            match plan.axle {
                AxleCase::NoFixedWheel => "no fixed wheel.",
                AxleCase::OnAxle =>
                    "origin of R on the fixed wheels' axle (omega must be given, eq. 11).",
                AxleCase::OffAxle =>
                    "origin of R off the fixed wheels' axle (omega completed by eq. 12).",
            },
            plan.tracking.references().join(", "),
            plan.tracking
        )));
        s.push_str(" *\n * | wheel | kind | x (m) | y (m) | driven | steered | equations |\n");
        for w in plan.wheels() {
            let _ = writeln!(
                s,
                " * | {} | {} | {} | {} | {} | {} | {} |",
                w.name,
                w.spec.kind.as_str(),
                short(w.spec.position.0),
                short(w.spec.position.1),
                w.spec.driven,
                w.spec.steered,
                Equations(w.equations)
            );
        }
        let _ = write!(
            s,
            " *\n * Header-only C99, also valid C++: <math.h>, <stdint.h>, <stdbool.h> only; no\n * allocation, no global state, no recursion; every function is reentrant. Scalar\n * type: {}. Link with the math library (-lm).\n */\n\n",
            self.ty
        );
        s
    }

    /// The float type's tolerances (wmr's `Float` constants for this type), pi, and the
    /// out-of-line attribute.
    fn constants(&self) -> String {
        let (p, up, ty) = (&self.p, &self.up, self.ty);
        let (tol, standstill, angle, pi) = match self.float {
            FloatType::F64 => (
                self.mag(f64::TOLERANCE),
                self.mag(f64::STANDSTILL),
                self.mag(f64::ANGLE_TOLERANCE),
                self.mag(f64::PI),
            ),
            FloatType::F32 => (
                self.mag(f64::from(f32::TOLERANCE)),
                self.mag(f64::from(f32::STANDSTILL)),
                self.mag(f64::from(f32::ANGLE_TOLERANCE)),
                self.mag(f64::from(f32::PI)),
            ),
        };
        format!(
            r#"/** The controller's scalar type. */
typedef {ty} {p}_real;

/** Relative tolerance of the decisions on rounded numbers: the constraints on the
 *  input velocity (eqs. 11, 12) and the rank of the odometry's least squares. */
#define {up}_TOLERANCE {tol}
/** Below this wheel-plane speed (m/s) a steered wheel holds its previous angle. */
#define {up}_STANDSTILL {standstill}
/** Absolute tolerance of steering-range membership (rad). */
#define {up}_ANGLE_TOLERANCE {angle}
/** Pi in the scalar type. */
#define {up}_PI {pi}

/* Rare branches out of line, where the compiler allows saying so (as the Rust
 * helper's #[inline(never)]). */
#if defined(__GNUC__) || defined(__clang__)
#define {up}_RARE static __attribute__((noinline, unused))
#else
#define {up}_RARE static inline
#endif

"#
        )
    }

    /// The error classes, the input and output types, the command and sensed structs.
    fn types(&self) -> String {
        let (p, up, ty) = (&self.p, &self.up, self.ty);
        let mut s = format!(
            r#"/** What NAME_inverse, NAME_inverse_acceleration and NAME_forward return: OK or the
 *  class of wmr's IkError or FkError that the Rust controller would return on the same
 *  inputs. */
typedef enum {p}_status {{
    /** Success: the output is written. */
    {up}_OK = 0,
    /** An input is NaN or infinite, or an output would be (IkError/FkError::NonFinite). */
    {up}_ERR_NON_FINITE = 1,
    /** Omega must be given (IkError::MissingOmega). */
    {up}_ERR_MISSING_OMEGA = 2,
    /** The given omega breaks the fixed wheels' sliding constraint, eq. (12)
     *  (IkError::OmegaContradicts). */
    {up}_ERR_OMEGA_CONTRADICTS = 3,
    /** Origin on the fixed axle and a velocity along it, eq. (11)
     *  (IkError::LateralVelocity). */
    {up}_ERR_LATERAL_VELOCITY = 4,
    /** The readings do not determine the velocity (FkError::Singular). */
    {up}_ERR_SINGULAR = 5,
    /** Alpha must be given (IkError::MissingAlpha). */
    {up}_ERR_MISSING_ALPHA = 6,
    /** The given alpha breaks the fixed wheels' sliding constraint, eq. (12)
     *  differentiated (IkError::AlphaContradicts). */
    {up}_ERR_ALPHA_CONTRADICTS = 7,
    /** Origin on the fixed axle and an acceleration that would move it along the axle,
     *  eq. (11) differentiated (IkError::LateralAcceleration). */
    {up}_ERR_LATERAL_ACCELERATION = 8
}} {p}_status;

/** Posture p = (x, y, theta) of frame R in the global frame G (m, m, rad). */
typedef struct {p}_posture {{
    {ty} x;
    {ty} y;
    {ty} theta;
}} {p}_posture;

/** Robot velocity in G (m/s, m/s, rad/s); omega is read only where has_omega (types 2
 *  and 4 off the fixed axle complete it by eq. 12 otherwise). */
typedef struct {p}_velocity {{
    {ty} vx;
    {ty} vy;
    {ty} omega;
    bool has_omega;
}} {p}_velocity;

/** A completed robot velocity in G (m/s, m/s, rad/s). */
typedef struct {p}_rates {{
    {ty} vx;
    {ty} vy;
    {ty} omega;
}} {p}_rates;

"#
        );
        let kinds: Vec<WheelKind> =
            [WheelKind::Fixed, WheelKind::Orientable, WheelKind::Castor, WheelKind::Swedish]
                .into_iter()
                .filter(|k| self.plan.wheels().iter().any(|w| w.spec.kind == *k))
                .collect();
        for k in kinds {
            s.push_str(&match k {
                WheelKind::Fixed => format!(
                    "/** Command of a fixed wheel (eq. 10 with beta constant). */\ntypedef struct {p}_fixed_command {{\n    /** Rotation rate (rad/s). */\n    {ty} phi_dot;\n}} {p}_fixed_command;\n\n"
                ),
                WheelKind::Orientable => format!(
                    "/** Command of a centred orientable wheel (eqs. 8, 10 or their particular forms). */\ntypedef struct {p}_orientable_command {{\n    /** Steering angle (rad). */\n    {ty} beta;\n    /** Rotation rate (rad/s). */\n    {ty} phi_dot;\n    /** The angle is outside the steering range: stop and reorient this wheel. */\n    bool reorient;\n}} {p}_orientable_command;\n\n/** A branch beta + k pi of an orientable wheel and its rotation rate. */\ntypedef struct {p}_branch {{\n    {ty} beta;\n    {ty} phi_dot;\n}} {p}_branch;\n\n"
                ),
                WheelKind::Castor => format!(
                    "/** Command of a castor wheel (eqs. 17, 18), for the sensed angle beta. */\ntypedef struct {p}_castor_command {{\n    /** The sensed steering angle the motion was computed for (rad). */\n    {ty} beta;\n    /** Steering rate (rad/s). */\n    {ty} beta_dot;\n    /** Rotation rate (rad/s). */\n    {ty} phi_dot;\n}} {p}_castor_command;\n\n"
                ),
                WheelKind::Swedish => format!(
                    "/** Command of a Swedish wheel (eqs. 19, 20). */\ntypedef struct {p}_swedish_command {{\n    /** Rotation rate (rad/s). */\n    {ty} phi_dot;\n    /** Roller rotation rate (rad/s). */\n    {ty} roller_phi_dot;\n}} {p}_swedish_command;\n\n"
                ),
            });
        }
        let _ = write!(
            s,
            "/** Wheel commands of `{}`, one field per wheel, named as in the description; also\n *  the readings NAME_forward takes. */\ntypedef struct {p}_command {{\n",
            self.model.description.name
        );
        for (w, f) in self.plan.wheels().iter().zip(&self.fields) {
            let _ = writeln!(
                s,
                "    /** Wheel `{}` ({}): eqs. {}. */\n    {p}_{}_command {f};",
                w.name,
                w.spec.kind.as_str(),
                Equations(w.equations),
                w.spec.kind.as_str()
            );
        }
        let _ = write!(s, "}} {p}_command;\n\n");
        s.push_str(
            "/** Sensed castor angles and previous steering angles (NAME_sensed_initial gives the\n *  description's initial angles; NAME_remember keeps the commanded ones). */\n",
        );
        let _ = writeln!(s, "typedef struct {p}_sensed {{");
        let steerable = self.steerable();
        if steerable.is_empty() {
            s.push_str("    /** No steered wheel (C has no empty struct). */\n    char unused;\n");
        }
        for (i, f) in &steerable {
            let w = &self.plan.wheels()[*i];
            let doc = match w.spec.kind {
                WheelKind::Castor => format!("Sensed steering angle of castor `{}` (rad).", w.name),
                _ => format!("Previous steering angle of `{}` (rad), held at standstill.", w.name),
            };
            let _ = writeln!(s, "    /** {doc} */\n    {ty} {f};");
        }
        let _ = write!(s, "}} {p}_sensed;\n\n");
        let _ = write!(
            s,
            "/** The inverse kinematics' answer: the completed velocity and the wheel commands. */\ntypedef struct {p}_solution {{\n    {p}_rates velocity;\n    {p}_command command;\n}} {p}_solution;\n\n/** The odometry's answer: the velocity in G and the norm of the no-slip residual\n *  (zero for consistent readings). */\ntypedef struct {p}_odometry {{\n    {p}_rates velocity;\n    {ty} residual;\n}} {p}_odometry;\n\n"
        );
        s.push_str(&self.acceleration_types());
        s.push_str(&self.actuators());
        s
    }

    /// The acceleration level's types (wmr's Acceleration, RobotAcceleration,
    /// WheelAcceleration, the derive's `<Name>Accelerations`, AccelerationSolution).
    fn acceleration_types(&self) -> String {
        let (p, ty) = (&self.p, self.ty);
        let mut s = format!(
            r#"/** Robot acceleration in G (m/s^2, m/s^2, rad/s^2), the time derivative of a velocity;
 *  alpha is read only where has_alpha (types 2 and 4 off the fixed axle complete it by
 *  eq. 12 differentiated otherwise). */
typedef struct {p}_acceleration {{
    {ty} ax;
    {ty} ay;
    {ty} alpha;
    bool has_alpha;
}} {p}_acceleration;

/** A completed robot acceleration in G (m/s^2, m/s^2, rad/s^2). */
typedef struct {p}_robot_acceleration {{
    {ty} ax;
    {ty} ay;
    {ty} alpha;
}} {p}_robot_acceleration;

/** One wheel's accelerations (the time derivative of its command), the same type for
 *  every kind; a field a kind does not have is zero. */
typedef struct {p}_wheel_acceleration {{
    /** Rotation acceleration (rad/s^2). */
    {ty} phi_ddot;
    /** Steering rate (rad/s): an orientable wheel's (eq. 8 differentiated), a castor's
     *  eq. (17), its command's own. */
    {ty} beta_dot;
    /** Steering acceleration of a castor (rad/s^2, eq. 17 differentiated). */
    {ty} beta_ddot;
    /** Roller acceleration of a Swedish wheel (rad/s^2, eq. 20 differentiated). */
    {ty} roller_phi_ddot;
}} {p}_wheel_acceleration;

{} */
typedef struct {p}_accelerations {{
"#,
            wrap_comment(&format!(
                "Wheel accelerations of `{}`, one field per wheel, named as in the description.",
                self.model.description.name
            ))
        );
        for (w, f) in self.plan.wheels().iter().zip(&self.fields) {
            let _ = writeln!(
                s,
                "    /** Wheel `{}` ({}): eqs. {} differentiated. */\n    {p}_wheel_acceleration {f};",
                w.name,
                w.spec.kind.as_str(),
                Equations(w.equations)
            );
        }
        let _ = write!(
            s,
            "}} {p}_accelerations;\n\n/** The acceleration-level inverse kinematics' answer: NAME_inverse's (the completed\n *  velocity and the commands), the completed acceleration and the wheel accelerations. */\ntypedef struct {p}_acceleration_solution {{\n    {p}_rates velocity;\n    {p}_robot_acceleration acceleration;\n    {p}_command command;\n    {p}_accelerations accelerations;\n}} {p}_acceleration_solution;\n\n"
        );
        s
    }

    /// The wheels with a motor or an encoder (a drive, or a steering axis): (index,
    /// field), in file order, the fields of `NAME_motors` (the derive's `motorized`).
    fn motorized(&self) -> Vec<(usize, &str)> {
        self.plan
            .wheels()
            .iter()
            .enumerate()
            .filter(|(_, w)| w.actuator.has_motor())
            .map(|(i, _)| (i, self.fields[i].as_str()))
            .collect()
    }

    /// `NAME_motor` (wmr's `Motor`) and `NAME_motors`, one field per wheel with a motor
    /// or an encoder, each documented with its conversion. Printed for every robot, as
    /// the derive prints `<Name>Motors`: without an `actuator` block a driven wheel's
    /// drive reads rad/s and a steering axis radians, and the conversions are identities.
    fn actuators(&self) -> String {
        let (p, ty) = (&self.p, self.ty);
        let mut s = format!(
            r#"/** A wheel's motor set-points, or its encoder readings, in the motors' own units (the
 *  description's `actuator`; wmr's Motor). A wheel uses what it has: a fixed or Swedish
 *  wheel only drive; a steered wheel or a castor steer and steer_rate (and drive where
 *  driven). */
typedef struct {p}_motor {{
    /** Drive motor rate (the drive's unit: rad/s, rpm or counts/s). */
    {ty} drive;
    /** Steering motor position (rad, deg or counts). */
    {ty} steer;
    /** Steering motor rate (the steering unit per second). */
    {ty} steer_rate;
}} {p}_motor;

{} */
typedef struct {p}_motors {{
"#,
            wrap_comment(&format!(
                "Motor set-points or encoder readings of `{}`, in the motors' units: one field per wheel with a motor or an encoder, named as in the description.",
                self.model.description.name
            ))
        );
        let motorized = self.motorized();
        if motorized.is_empty() {
            s.push_str(
                "    /** No motor or encoder (C has no empty struct). */\n    char unused;\n",
            );
        }
        for (i, f) in motorized {
            let w = &self.plan.wheels()[i];
            let a = &w.actuator;
            let mut parts = Vec::new();
            if a.drive != 0.0 && a.coupling != 0.0 {
                parts.push(format!("drive = {} (phi_dot - {} beta_dot)", a.drive, a.coupling));
            } else if a.drive != 0.0 {
                parts.push(format!("drive = {} phi_dot", a.drive));
            }
            if a.steer != 0.0 {
                let position = if a.zero != 0.0 {
                    format!("{} (beta - {} rad)", a.steer, a.zero)
                } else {
                    format!("{} beta", a.steer)
                };
                parts.push(format!("steer = {position}, steer_rate = {} beta_dot", a.steer));
            }
            let doc = format!("Wheel `{}`: {}.", w.name, parts.join("; "));
            let _ = writeln!(s, "{}\n    {p}_motor {f};", field_doc(&doc));
        }
        let _ = write!(s, "}} {p}_motors;\n\n");
        s
    }

    /// `NAME_to_motors` and `NAME_from_encoders`: the conversions with their constants
    /// folded, term for term as the derive's `to_motors` and `from_encoders`.
    fn motor_fns(&self) -> String {
        let p = &self.p;
        let zero = self.mag(0.0);
        let motorized = self.motorized();
        let mut to = String::new();
        for &(i, f) in &motorized {
            let w = &self.plan.wheels()[i];
            let a = &w.actuator;
            // A castor's command carries its steering rate; others take the given one.
            let rate = match w.spec.kind {
                WheelKind::Castor => format!("command->{f}.beta_dot"),
                _ => format!("steering_rates->{f}"),
            };
            let drive = if a.drive != 0.0 {
                self.sum(&[
                    (a.drive, Some(format!("command->{f}.phi_dot"))),
                    (-a.drive * a.coupling, Some(rate.clone())),
                ])
            } else {
                zero.clone()
            };
            let (steer, steer_rate) = if a.steer != 0.0 {
                let beta = format!("command->{f}.beta");
                (
                    self.sum(&[(a.steer, Some(beta)), (-a.steer * a.zero, None)]),
                    self.sum(&[(a.steer, Some(rate))]),
                )
            } else {
                (zero.clone(), zero.clone())
            };
            let _ = write!(
                to,
                "    motors->{f}.drive = {};\n    motors->{f}.steer = {};\n    motors->{f}.steer_rate = {};\n",
                wrap(&drive, 22 + f.len(), 8),
                wrap(&steer, 22 + f.len(), 8),
                wrap(&steer_rate, 27 + f.len(), 8)
            );
        }
        if motorized.is_empty() {
            to.push_str("    (void)command;\n    motors->unused = 0;\n");
        }
        let unused_rates =
            if uses(&to, "steering_rates") { "" } else { "    (void)steering_rates;\n" };
        let mut from = String::new();
        for (w, f) in self.plan.wheels().iter().zip(&self.fields) {
            let a = &w.actuator;
            let e = format!("encoders->{f}");
            let (beta, rate) = if a.steer != 0.0 {
                (
                    self.sum(&[(a.zero, None), (1.0 / a.steer, Some(format!("{e}.steer")))]),
                    self.sum(&[(1.0 / a.steer, Some(format!("{e}.steer_rate")))]),
                )
            } else {
                (self.lit(w.spec.initial_angle), zero.clone())
            };
            let phi = if a.drive != 0.0 {
                let mut terms = vec![(1.0 / a.drive, Some(format!("{e}.drive")))];
                if a.steer != 0.0 {
                    terms.push((a.coupling / a.steer, Some(format!("{e}.steer_rate"))));
                }
                self.sum(&terms)
            } else {
                zero.clone()
            };
            let values: Vec<(&str, String)> = match w.spec.kind {
                WheelKind::Fixed => vec![("phi_dot", phi)],
                WheelKind::Swedish => vec![("phi_dot", phi), ("roller_phi_dot", zero.clone())],
                WheelKind::Orientable => {
                    vec![("beta", beta), ("phi_dot", phi), ("reorient", "false".into())]
                }
                WheelKind::Castor => vec![("beta", beta), ("beta_dot", rate), ("phi_dot", phi)],
            };
            for (name, value) in values {
                let first = f.len() + name.len() + 19;
                let _ = writeln!(from, "    readings->{f}.{name} = {};", wrap(&value, first, 8));
            }
        }
        if !uses(&from, "encoders") {
            from.insert_str(0, "    (void)encoders;\n");
        }
        format!(
            r#"/** The motor set-points of a command (the description's `actuator` conversions,
 *  constants folded), in the motors' units: drive = k_d (phi_dot - coupling beta_dot),
 *  steer = k_s (beta - zero), steer_rate = k_s beta_dot (NAME_motors documents each
 *  wheel's numbers). steering_rates holds per steerable wheel its steering rate beta_dot
 *  (rad/s), for the steering rate and the coupling of coaxial modules; a castor's
 *  command carries its own. No finiteness test (NAME_inverse's commands are finite). */
static inline void {p}_to_motors(
    const {p}_command *command,
    const {p}_sensed *steering_rates,
    {p}_motors *motors)
{{
{unused_rates}{to}}}

/** The wheel readings (the input of NAME_forward) of encoder values in the motors'
 *  units, the inverse of NAME_to_motors: phi_dot = drive / k_d + coupling beta_dot,
 *  beta = zero + steer / k_s, beta_dot = steer_rate / k_s. A wheel without a drive
 *  reads phi_dot = 0, one without a steering axis its description's angle. NAME_forward
 *  tests the readings' finiteness. */
static inline void {p}_from_encoders(
    const {p}_motors *encoders, {p}_command *readings)
{{
{from}}}

"#
        )
    }

    /// The robot info as constants, the wheel indices and the wheel table.
    fn info(&self) -> String {
        let (p, up) = (&self.p, &self.up);
        let plan = self.plan;
        let t = plan.robot_type;
        let mut s = format!(
            "/* Robot info (wmr's RobotInfo). */\n\n/** The robot's name. */\n#define {up}_NAME \"{}\"\n/** Campion type, 1 to 5 (paper Table 2). */\n#define {up}_TYPE {}\n/** Mobility degree m. */\n#define {up}_MOBILITY {}\n/** Steerability degree s. */\n#define {up}_STEERABILITY {}\n/** Maneuverability g = m + s (3: full). */\n#define {up}_MANEUVERABILITY {}\n",
            self.model.description.name,
            t.number(),
            t.mobility(),
            t.steerability(),
            t.maneuverability()
        );
        let axle = match plan.axle {
            AxleCase::NoFixedWheel => 0,
            AxleCase::OnAxle => 1,
            AxleCase::OffAxle => 2,
        };
        let _ = write!(
            s,
            "/** The origin of R and the fixed wheels' axle: 0 no fixed wheel, 1 on the axle (omega\n *  must be given, eq. 11), 2 off it (omega completed by eq. 12). Here: {}. */\n#define {up}_AXLE {axle}\n/** How many coordinates the planner gives (Table 4): {}. */\n#define {up}_REFERENCES {}\n/** Length scale of the geometry (m), for tolerances. */\n#define {up}_SCALE {}\n",
            ["no fixed wheel", "on the axle", "off the axle"][axle],
            plan.tracking.references().join(", "),
            plan.tracking.references,
            Self::lit64(plan.scale)
        );
        if let Some(d) = plan.rolling_direction {
            let _ = write!(
                s,
                "/** The angle in R of the only direction the origin can move along (eq. 11). */\n#define {up}_ROLLING_DIRECTION {}\n",
                Self::lit64(d)
            );
        }
        for k in LimitKey::ALL {
            if let Some(x) = plan.limits.get(k) {
                let _ = write!(
                    s,
                    "/** The description's limit `{}` (SI units). */\n#define {up}_LIMIT_{} {}\n",
                    k.name(),
                    k.name().to_ascii_uppercase(),
                    Self::lit64(x)
                );
            }
        }
        let _ = write!(
            s,
            "/** Number of wheels. */\n#define {up}_WHEELS {}\n\n/** Wheel indices, in file order (NAME_wheel_info). */\nenum {{\n",
            plan.wheels().len()
        );
        let n = plan.wheels().len();
        for (i, w) in plan.wheels().iter().enumerate() {
            let comma = if i + 1 < n { "," } else { "" };
            let _ =
                writeln!(s, "    {up}_WHEEL_{} = {i}{comma}", w.name.as_str().to_ascii_uppercase());
        }
        let _ = write!(
            s,
            r#"}};

/** What the description says of one wheel. */
typedef struct {p}_wheel_info {{
    /** Its name in the description. */
    const char *name;
    /** "fixed", "orientable", "castor" or "swedish". */
    const char *kind;
    /** The paper's equations that give its motion. */
    const char *equations;
    /** Whether its rotation is actuated (and sensed, for the odometry). */
    bool driven;
    /** Whether its steering is actuated. */
    bool steered;
    /** Whether its steering range is limited to [range_lo, range_hi] (rad). */
    bool has_range;
    double range_lo;
    double range_hi;
    /** The description's beta: axle angle (fixed, Swedish) or initial angle (rad). */
    double initial_angle;
    /** Position in R (m): the wheel centre, or a castor's steering axis. */
    double x;
    double y;
}} {p}_wheel_info;

/** The wheel of this index: fills *info and returns true, or returns false. */
static inline bool {p}_wheel_info_of(int index, {p}_wheel_info *info)
{{
    switch (index) {{
"#
        );
        for (i, w) in plan.wheels().iter().enumerate() {
            let spec = &w.spec;
            let (has, lo, hi) = match spec.steering_range {
                Some((lo, hi)) => (true, lo, hi),
                None => (false, 0.0, 0.0),
            };
            let _ = write!(
                s,
                "    case {i}:\n        info->name = \"{}\";\n        info->kind = \"{}\";\n        info->equations = \"{}\";\n        info->driven = {};\n        info->steered = {};\n        info->has_range = {has};\n        info->range_lo = {};\n        info->range_hi = {};\n        info->initial_angle = {};\n        info->x = {};\n        info->y = {};\n        return true;\n",
                w.name,
                spec.kind.as_str(),
                Equations(w.equations),
                spec.driven,
                spec.steered,
                Self::lit64(lo),
                Self::lit64(hi),
                Self::lit64(spec.initial_angle),
                Self::lit64(spec.position.0),
                Self::lit64(spec.position.1),
            );
        }
        s.push_str("    default:\n        return false;\n    }\n}\n\n");
        s
    }

    /// `NAME_strerror`: each class's message, in the words of the Rust errors.
    fn strerror(&self) -> String {
        let (p, up) = (&self.p, &self.up);
        let plan = self.plan;
        // Where the fixed wheels complete omega, none is ever missing.
        let missing = match plan.omega {
            Omega::Completed { .. } => "omega must be given",
            _ => missing_omega_message(plan.robot_type, plan.axle),
        };
        let contradicts = match plan.omega {
            Omega::Completed { constraint, .. } => format!(
                "the given omega contradicts the sliding constraint of {constraint} (eq. 12); omit omega to have it completed"
            ),
            _ => "the given omega contradicts the fixed wheels' sliding constraint (eq. 12); omit omega to have it completed".to_string(),
        };
        let lateral = match plan.omega {
            Omega::OnAxle { constraint, .. } => format!(
                "the origin of R is on the axle of {constraint}, so it cannot move along that axle (eq. 11); give a velocity along the rolling direction"
            ),
            _ => "the origin of R is on the fixed wheels' axle, so it cannot move along that axle (eq. 11); give a velocity along the rolling direction".to_string(),
        };
        // The acceleration level's, likewise.
        let missing_alpha = match plan.omega {
            Omega::Completed { .. } => "alpha must be given",
            _ => missing_alpha_message(plan.robot_type, plan.axle),
        };
        let alpha_contradicts = match plan.omega {
            Omega::Completed { constraint, .. } => format!(
                "the given alpha contradicts the sliding constraint of {constraint} (eq. 12 differentiated); omit alpha to have it completed"
            ),
            _ => "the given alpha contradicts the fixed wheels' sliding constraint (eq. 12 differentiated); omit alpha to have it completed".to_string(),
        };
        let lateral_acceleration = match plan.omega {
            Omega::OnAxle { constraint, .. } => format!(
                "the origin of R is on the axle of {constraint}, so its velocity stays along the rolling direction (eq. 11 differentiated): across it the acceleration must be omega times the speed"
            ),
            _ => "the origin of R is on the fixed wheels' axle, so its velocity stays along the rolling direction (eq. 11 differentiated): across it the acceleration must be omega times the speed".to_string(),
        };
        format!(
            r#"/** A message for a status, in the words of wmr's errors. */
static inline const char *{p}_strerror({p}_status status)
{{
    switch (status) {{
    case {up}_OK:
        return "no error";
    case {up}_ERR_NON_FINITE:
        return {};
    case {up}_ERR_MISSING_OMEGA:
        return {};
    case {up}_ERR_OMEGA_CONTRADICTS:
        return {};
    case {up}_ERR_LATERAL_VELOCITY:
        return {};
    case {up}_ERR_SINGULAR:
        return {};
    case {up}_ERR_MISSING_ALPHA:
        return {};
    case {up}_ERR_ALPHA_CONTRADICTS:
        return {};
    case {up}_ERR_LATERAL_ACCELERATION:
        return {};
    }}
    return "unknown status";
}}

"#,
            c_literal(
                "an input is not a finite number, or an output would not be (the velocity or the readings are too large for this geometry)"
            ),
            c_literal(missing),
            c_literal(&contradicts),
            c_literal(&lateral),
            c_literal("the readings do not determine the velocity at this steering configuration"),
            c_literal(missing_alpha),
            c_literal(&alpha_contradicts),
            c_literal(&lateral_acceleration),
        )
    }

    /// `NAME_sensed_initial` and `NAME_remember`.
    fn sensed_fns(&self) -> String {
        let p = &self.p;
        let mut s = format!(
            "/** The description's initial steering angles. */\nstatic inline {p}_sensed {p}_sensed_initial(void)\n{{\n    {p}_sensed s;\n"
        );
        let steerable = self.steerable();
        if steerable.is_empty() {
            s.push_str("    s.unused = 0;\n");
        }
        for (i, f) in &steerable {
            let _ =
                writeln!(s, "    s.{f} = {};", self.lit(self.plan.wheels()[*i].spec.initial_angle));
        }
        s.push_str("    return s;\n}\n\n");
        let _ = write!(
            s,
            "/** Keeps the commanded steering angles as the previous ones of the next call. */\nstatic inline void {p}_remember(\n    {p}_sensed *sensed, const {p}_command *command)\n{{\n"
        );
        let mut any = false;
        for (i, f) in &steerable {
            if self.plan.wheels()[*i].spec.kind == WheelKind::Orientable {
                let _ = writeln!(s, "    sensed->{f} = command->{f}.beta;");
                any = true;
            }
        }
        if !any {
            s.push_str("    (void)sensed;\n    (void)command;\n");
        }
        s.push_str("}\n\n");
        s
    }

    /// The velocity level's statements, shared by `NAME_inverse` and
    /// `NAME_inverse_acceleration` (the derive's `velocity_code`): they bind `st`, `ct`,
    /// `u`, `v` (eq. 4; `v` only where used, or where `need_v`), `w` (eqs. 11, 12, or
    /// given) and `command` (each wheel's equation, the finiteness test, then the
    /// robot's flip decision where the plan makes one).
    fn velocity_level(&self, used: &mut BTreeSet<&'static str>, need_v: bool) -> String {
        let (p, up, ty) = (&self.p, &self.up, self.ty);
        let plan = self.plan;
        let abs_uv = format!("({fabs}(u) + {fabs}(v))", fabs = self.m("fabs"));
        let given = format!(
            "    if (!velocity->has_omega) {{\n        return {up}_ERR_MISSING_OMEGA;\n    }}\n    const {ty} w = velocity->omega;\n"
        );
        let omega = match plan.omega {
            Omega::Completed { constraint, form, inv_scale } => {
                used.insert("check_omega");
                format!(
                    "{}    const {ty} w = {};\n    if (velocity->has_omega) {{\n        const {p}_status status =\n            {p}_check_omega(velocity->omega, w, {abs_uv} * {});\n        if (status != {up}_OK) {{\n            return status;\n        }}\n    }}\n",
                    block_comment(
                        4,
                        &format!(
                            "Eq. (12): the sliding constraint of {constraint} fixes omega; a given one must agree."
                        )
                    ),
                    self.lin(&form),
                    self.lit(inv_scale)
                )
            }
            Omega::OnAxle { constraint, lateral } => {
                used.insert("check_lateral");
                format!(
                    "{}    {{\n        const {p}_status status = {p}_check_lateral({}, {abs_uv});\n        if (status != {up}_OK) {{\n            return status;\n        }}\n    }}\n{given}",
                    block_comment(
                        4,
                        &format!(
                            "Eq. (11): no velocity along the axle of {constraint} at the origin."
                        )
                    ),
                    self.lin(&lateral)
                )
            }
            Omega::Given => given,
        };
        // Steered wheels (libm calls) first, the linear ones after, in the derive's order.
        let mut order: Vec<usize> = (0..plan.wheels().len()).collect();
        order.sort_by_key(|&i| {
            !matches!(plan.wheels()[i].spec.kind, WheelKind::Orientable | WheelKind::Castor)
        });
        let mut wheels = format!("    {p}_command command;\n");
        for &i in &order {
            wheels.push_str(&self.motion_code(i, used));
        }
        // One finiteness test for every input and output: NaN and infinities propagate
        // through the sum (the derive's, term for term).
        let steerable = self.steerable();
        let mut all: Vec<String> = vec!["posture->x".into(), "posture->y".into(), "u".into()];
        if !matches!(plan.omega, Omega::Completed { .. }) {
            all.push("w".into());
        }
        all.extend(steerable.iter().map(|(_, f)| format!("sensed->{f}")));
        for (w, f) in plan.wheels().iter().zip(&self.fields) {
            let parts: &[&str] = match w.spec.kind {
                WheelKind::Fixed => &["phi_dot"],
                WheelKind::Orientable => &["phi_dot", "beta"],
                WheelKind::Castor => &["phi_dot", "beta_dot"],
                WheelKind::Swedish => &["phi_dot", "roller_phi_dot"],
            };
            all.extend(parts.iter().map(|x| format!("command.{f}.{x}")));
        }
        let check = format!(
            "    /* One finiteness test for every input and output (NaN and infinities propagate\n     * through the sum; u covers theta, vx and vy). */\n    if (!isfinite({})) {{\n        return {up}_ERR_NON_FINITE;\n    }}\n",
            wrap(&all.join(" + "), 18, 16)
        );
        let flip = self.flip_code(used);
        let rest = format!("{omega}{wheels}{check}{flip}");
        let (sin, cos) = (self.m("sin"), self.m("cos"));
        let mut head = format!(
            "    /* Eq. (4): the velocity in R. */\n    const {ty} st = {sin}(posture->theta);\n    const {ty} ct = {cos}(posture->theta);\n    const {ty} u = velocity->vx * ct + velocity->vy * st;\n"
        );
        if need_v || uses(&rest, "v") {
            let _ = writeln!(head, "    const {ty} v = velocity->vy * ct - velocity->vx * st;");
        }
        let unused_sensed = if steerable.is_empty() { "    (void)sensed;\n" } else { "" };
        format!("{unused_sensed}{head}{rest}")
    }

    /// The per-wheel part of the inverse's documentation: "`name` (8), (10); ...", and
    /// the robot's flip decision where the plan makes one.
    fn wheels_doc(&self, differentiated: bool) -> String {
        let mut doc = String::new();
        for w in self.plan.wheels() {
            let d = if differentiated { " differentiated" } else { "" };
            let _ = write!(doc, " `{}` {}{d};", w.name, Equations(w.equations));
        }
        doc.pop();
        if self.plan.flip == Flip::Robot {
            doc.push_str("; then one flip decision for the robot's unlimited and wide-ranged wheels (allwpilib #5313)");
        }
        doc
    }

    /// `NAME_inverse`, and the helpers it calls.
    fn inverse(&self) -> (String, BTreeSet<&'static str>) {
        let (p, up) = (&self.p, &self.up);
        let plan = self.plan;
        let mut used = BTreeSet::new();
        let body = self.velocity_level(&mut used, false);
        let output = format!(
            "    out->velocity.vx = velocity->vx;\n    out->velocity.vy = velocity->vy;\n    out->velocity.omega = w;\n    out->command = command;\n    return {up}_OK;\n"
        );
        let mut doc = String::from("Inverse kinematics: the velocity in R (eq. 4)");
        match plan.omega {
            Omega::Completed { constraint, .. } => {
                let _ = write!(doc, ", omega from the sliding constraint of {constraint} (eq. 12)");
            }
            Omega::OnAxle { constraint, .. } => {
                let _ = write!(doc, ", no velocity along the axle of {constraint} (eq. 11)");
            }
            Omega::Given => {}
        }
        doc.push_str(", then per wheel:");
        doc.push_str(&self.wheels_doc(false));
        doc.push_str(". Returns OK and writes *out, or an error class and leaves *out as it was.");
        let doc = comment_safe(&doc);
        let text = format!(
            "{}\n */\nstatic inline {p}_status {p}_inverse(\n    const {p}_posture *posture,\n    const {p}_velocity *velocity,\n    const {p}_sensed *sensed,\n    {p}_solution *out)\n{{\n{body}{output}}}\n\n",
            wrap_comment(&doc)
        );
        (text, used)
    }

    /// `NAME_inverse_acceleration` (the derive's `inverse_acceleration`, the evaluator's
    /// `inverse_acceleration_into`), and the helpers it calls.
    fn inverse_acceleration(&self) -> (String, BTreeSet<&'static str>) {
        let (p, up, ty) = (&self.p, &self.up, self.ty);
        let plan = self.plan;
        let mut used = BTreeSet::new();
        let velocity = self.velocity_level(&mut used, true);
        let fabs = self.m("fabs");
        // The size of (u_dot, v_dot)'s parts, for the tolerances (as the evaluator's).
        let size = format!("({fabs}(ud) + {fabs}(vd) + {fabs}(w) * ({fabs}(u) + {fabs}(v)))");
        let given = format!(
            "    if (!acceleration->has_alpha) {{\n        return {up}_ERR_MISSING_ALPHA;\n    }}\n    const {ty} wd = acceleration->alpha;\n"
        );
        let alpha = match plan.omega {
            Omega::Completed { constraint, form, inv_scale } => {
                used.insert("check_alpha");
                format!(
                    "{}    const {ty} wd = {};\n    if (acceleration->has_alpha) {{\n        const {p}_status status = {p}_check_alpha(\n            {});\n        if (status != {up}_OK) {{\n            return status;\n        }}\n    }}\n",
                    block_comment(
                        4,
                        &format!(
                            "Eq. (12) differentiated: the sliding constraint of {constraint} fixes alpha; a given one must agree."
                        )
                    ),
                    wrap(&self.lin_dot(&form), 20, 8),
                    wrap(
                        &format!("acceleration->alpha, wd, {size} * {}", self.lit(inv_scale)),
                        12,
                        16
                    )
                )
            }
            Omega::OnAxle { constraint, lateral } => {
                used.insert("check_lateral_acceleration");
                format!(
                    "{}    {{\n        const {p}_status status = {p}_check_lateral_acceleration(\n            {});\n        if (status != {up}_OK) {{\n            return status;\n        }}\n    }}\n{given}",
                    block_comment(
                        4,
                        &format!(
                            "Eq. (11) differentiated: the velocity stays along the rolling direction, across the axle of {constraint}."
                        )
                    ),
                    wrap(&format!("{}, {size}", self.lin_dot(&lateral)), 12, 16)
                )
            }
            Omega::Given => given,
        };
        let mut wheels = format!("    {p}_accelerations accelerations;\n");
        for i in 0..plan.wheels().len() {
            wheels.push_str(&self.acceleration_code(i, &mut used));
        }
        // One finiteness test: u_dot and v_dot carry ax and ay (and the velocity level's
        // numbers, already finite), w_dot a given alpha.
        let mut all: Vec<String> = vec!["ud".into(), "vd".into()];
        if !matches!(plan.omega, Omega::Completed { .. }) {
            all.push("wd".into());
        }
        for (w, f) in plan.wheels().iter().zip(&self.fields) {
            let parts: &[&str] = match w.spec.kind {
                WheelKind::Fixed => &["phi_ddot"],
                WheelKind::Orientable => &["phi_ddot", "beta_dot"],
                WheelKind::Castor => &["phi_ddot", "beta_ddot"],
                WheelKind::Swedish => &["phi_ddot", "roller_phi_ddot"],
            };
            all.extend(parts.iter().map(|x| format!("accelerations.{f}.{x}")));
        }
        let check = format!(
            "    /* One finiteness test for the acceleration and every wheel acceleration. */\n    if (!isfinite({})) {{\n        return {up}_ERR_NON_FINITE;\n    }}\n",
            wrap(&all.join(" + "), 18, 16)
        );
        let output = format!(
            "    out->velocity.vx = velocity->vx;\n    out->velocity.vy = velocity->vy;\n    out->velocity.omega = w;\n    out->acceleration.ax = acceleration->ax;\n    out->acceleration.ay = acceleration->ay;\n    out->acceleration.alpha = wd;\n    out->command = command;\n    out->accelerations = accelerations;\n    return {up}_OK;\n"
        );
        let body = format!(
            "    /* Eq. (4) differentiated: the body acceleration (u_dot, v_dot), the time\n     * derivative of (u, v): the acceleration in R plus omega times (v, -u). */\n    const {ty} au = acceleration->ax * ct + acceleration->ay * st;\n    const {ty} av = acceleration->ay * ct - acceleration->ax * st;\n    const {ty} ud = au + w * v;\n    const {ty} vd = av - w * u;\n{alpha}{wheels}{check}{output}"
        );
        let mut doc = String::from(
            "Acceleration-level inverse kinematics: NAME_inverse's commands (the same velocity level), and the time derivative of each: eq. (4) differentiated for the body acceleration",
        );
        match plan.omega {
            Omega::Completed { constraint, .. } => {
                let _ = write!(
                    doc,
                    ", alpha from the sliding constraint of {constraint} (eq. 12 differentiated)"
                );
            }
            Omega::OnAxle { constraint, .. } => {
                let _ = write!(
                    doc,
                    ", the velocity kept along the axle of {constraint} (eq. 11 differentiated)"
                );
            }
            Omega::Given => {}
        }
        doc.push_str(", then per wheel:");
        doc.push_str(&self.wheels_doc(true));
        doc.push_str(". Returns OK and writes *out, or an error class and leaves *out as it was.");
        let text = format!(
            "{}\n */\nstatic inline {p}_status {p}_inverse_acceleration(\n    const {p}_posture *posture,\n    const {p}_velocity *velocity,\n    const {p}_acceleration *acceleration,\n    const {p}_sensed *sensed,\n    {p}_acceleration_solution *out)\n{{\n{velocity}{body}}}\n\n",
            wrap_comment(&comment_safe(&doc))
        );
        (text, used)
    }

    /// One wheel's accelerations (the plan's `MotionDerivative`), into
    /// `accelerations.<field>`.
    fn acceleration_code(&self, i: usize, used: &mut BTreeSet<&'static str>) -> String {
        let (p, ty) = (&self.p, self.ty);
        let w = &self.plan.wheels()[i];
        let f = &self.fields[i];
        let z = self.mag(0.0);
        let head = block_comment(
            4,
            &format!(
                "`{}` ({}): eqs. {} differentiated.",
                w.name,
                w.spec.kind.as_str(),
                Equations(w.equations)
            ),
        );
        let set = |field: &str, value: &str| {
            let first = 24 + f.len() + field.len();
            format!("    accelerations.{f}.{field} = {};\n", wrap(value, first, 8))
        };
        let body = match &w.derivative {
            MotionDerivative::Fixed { phi } => [
                set("phi_ddot", &self.lin_dot(phi)),
                set("beta_dot", &z),
                set("beta_ddot", &z),
                set("roller_phi_ddot", &z),
            ]
            .concat(),
            MotionDerivative::Swedish { phi, roller } => [
                set("phi_ddot", &self.lin_dot(phi)),
                set("beta_dot", &z),
                set("beta_ddot", &z),
                set("roller_phi_ddot", &self.lin_dot(roller)),
            ]
            .concat(),
            MotionDerivative::Orientable { a, b, inv_radius, mid } => {
                used.insert("steer_acceleration");
                format!(
                    "    {{\n        /* Eq. (7) and its derivative: the contact point moves at (-a, b) in R,\n         * at the rate (-a_dot, b_dot). */\n        const {ty} a = {};\n        const {ty} b = {};\n        const {ty} a_dot = {};\n        const {ty} b_dot = {};\n        accelerations.{f} = {p}_steer_acceleration(\n            a, b, a_dot, b_dot, {}, {}, command.{f});\n    }}\n",
                    wrap(&self.lin(a), 24, 12),
                    wrap(&self.lin(b), 24, 12),
                    wrap(&self.lin_dot(a), 28, 12),
                    wrap(&self.lin_dot(b), 28, 12),
                    self.lit(*inv_radius),
                    self.lit(*mid)
                )
            }
            MotionDerivative::Castor { beta_dot, beta_dot_beta, phi, phi_beta } => {
                let at = ["ud", "vd", "wd"];
                let (bb, b1) = (
                    self.trig_lin(beta_dot_beta, "sb", "cb"),
                    self.trig_lin_at(beta_dot, "sb", "cb", at),
                );
                let (pb, p1) =
                    (self.trig_lin(phi_beta, "sb", "cb"), self.trig_lin_at(phi, "sb", "cb", at));
                let exprs = format!("{bb} {b1} {pb} {p1}");
                let mut s = String::from("    {\n");
                if uses(&exprs, "sb") {
                    let _ =
                        writeln!(s, "        const {ty} sb = {}(command.{f}.beta);", self.m("sin"));
                }
                if uses(&exprs, "cb") {
                    let _ =
                        writeln!(s, "        const {ty} cb = {}(command.{f}.beta);", self.m("cos"));
                }
                // The castor's own swing: d/dt of eq. (17)'s and (18)'s forms is their
                // beta-derivative times beta_dot plus the forms at the body acceleration.
                let _ = write!(
                    s,
                    "        const {ty} rate = command.{f}.beta_dot;\n        /* Eqs. (17), (18) differentiated along the castor's own swing. */\n        accelerations.{f}.phi_ddot = {};\n        accelerations.{f}.beta_dot = rate;\n        accelerations.{f}.beta_ddot = {};\n        accelerations.{f}.roller_phi_ddot = {z};\n    }}\n",
                    wrap(&format!("({pb}) * rate + {p1}"), 36 + f.len(), 12),
                    wrap(&format!("({bb}) * rate + {b1}"), 37 + f.len(), 12)
                );
                s
            }
        };
        format!("{head}{body}")
    }

    /// The robot's flip decision over the wheels that may flip (the plan's
    /// `Flip::Robot`), on `command` after the finiteness test, or nothing: the
    /// evaluator's `flip` and the derive's `flip_code`.
    fn flip_code(&self, used: &mut BTreeSet<&'static str>) -> String {
        let (p, ty) = (&self.p, self.ty);
        if self.plan.flip != Flip::Robot {
            return String::new();
        }
        let mut fields = Vec::new();
        let (mut ranged, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
        for (w, f) in self.plan.wheels().iter().zip(&self.fields) {
            if let Motion::Orientable { branch, .. } = w.motion
                && branch.may_flip()
            {
                fields.push(f.as_str());
                let range = branch.range();
                ranged.push(range.is_some().to_string());
                let (l, h) = range.unwrap_or((0.0, 0.0));
                lo.push(self.lit(l));
                hi.push(self.lit(h));
            }
        }
        let k = fields.len();
        if k == 0 {
            return String::new();
        }
        used.insert("flip_robot");
        let list = |xs: Vec<String>| wrap_list(&xs, 44, 12);
        let of = |prefix: &str| list(fields.iter().map(|f| format!("{prefix}{f}")).collect());
        let mut s = format!(
            "    /* One flip decision for the robot (allwpilib #5313): undecided wheels near a\n     * quarter turn all turn the same way. */\n    {{\n        {p}_orientable_command steered[{k}] = {{{}}};\n        const {ty} previous[{k}] = {{{}}};\n        const bool ranged[{k}] = {{{}}};\n        const {ty} lo[{k}] = {{{}}};\n        const {ty} hi[{k}] = {{{}}};\n        {p}_flip_robot(steered, previous, ranged, lo, hi, {k});\n",
            of("command."),
            of("sensed->"),
            list(ranged),
            list(lo),
            list(hi)
        );
        for (j, f) in fields.iter().enumerate() {
            let _ = writeln!(s, "        command.{f} = steered[{j}];");
        }
        s.push_str("    }\n");
        s
    }

    /// One wheel's command, into `command.<field>`.
    fn motion_code(&self, i: usize, used: &mut BTreeSet<&'static str>) -> String {
        let (p, ty) = (&self.p, self.ty);
        let w = &self.plan.wheels()[i];
        let f = &self.fields[i];
        let head = block_comment(
            4,
            &format!("`{}` ({}): eqs. {}.", w.name, w.spec.kind.as_str(), Equations(w.equations)),
        );
        let body = match &w.motion {
            Motion::Fixed { phi } => {
                format!("    command.{f}.phi_dot = {};\n", wrap(&self.lin(phi), 24 + f.len(), 8))
            }
            Motion::Swedish { forms } => format!(
                "    command.{f}.phi_dot = {};\n    command.{f}.roller_phi_dot = {};\n",
                wrap(&self.lin(&forms.form(0)), 24 + f.len(), 8),
                wrap(&self.lin(&forms.form(1)), 31 + f.len(), 8)
            ),
            Motion::Orientable { forms, inv_radius, branch } => {
                let (a, b) = (&forms.form(0), &forms.form(1));
                let inv_r = self.lit(*inv_radius);
                let prev = format!("sensed->{f}");
                let call = match *branch {
                    Branch::Free => {
                        used.insert("steer_free");
                        format!("{p}_steer_free(a, b, {inv_r}, {prev})")
                    }
                    Branch::TwoQuadrant => {
                        used.insert("steer_two_quadrant");
                        format!("{p}_steer_two_quadrant(a, b, {inv_r}, {prev})")
                    }
                    Branch::Narrow { lo, hi, mid, sin_mid, cos_mid } => {
                        used.insert("steer_narrow");
                        format!(
                            "{p}_steer_narrow(\n            a, b, {inv_r}, {}, {}, {},\n            {}, {}, {prev})",
                            self.lit(mid),
                            self.lit(sin_mid),
                            self.lit(cos_mid),
                            self.lit(lo),
                            self.lit(hi)
                        )
                    }
                    Branch::Wide { lo, hi } => {
                        used.insert("steer_wide");
                        format!(
                            "{p}_steer_wide(a, b, {inv_r}, {}, {}, {prev})",
                            self.lit(lo),
                            self.lit(hi)
                        )
                    }
                };
                format!(
                    "    {{\n        /* Eq. (7): the contact point moves at (-a, b) in R. */\n        const {ty} a = {};\n        const {ty} b = {};\n        command.{f} = {call};\n    }}\n",
                    wrap(&self.lin(a), 24, 12),
                    wrap(&self.lin(b), 24, 12)
                )
            }
            Motion::Castor { beta_dot, phi } => {
                let (bd, ph) =
                    (self.trig_lin(beta_dot, "sb", "cb"), self.trig_lin(phi, "sb", "cb"));
                let exprs = format!("{bd} {ph}");
                let mut s = format!("    {{\n        const {ty} beta = sensed->{f};\n");
                if uses(&exprs, "sb") {
                    let _ = writeln!(s, "        const {ty} sb = {}(beta);", self.m("sin"));
                }
                if uses(&exprs, "cb") {
                    let _ = writeln!(s, "        const {ty} cb = {}(beta);", self.m("cos"));
                }
                let _ = write!(
                    s,
                    "        command.{f}.beta = beta;\n        command.{f}.beta_dot = {};\n        command.{f}.phi_dot = {};\n    }}\n",
                    wrap(&bd, 29 + f.len(), 12),
                    wrap(&ph, 28 + f.len(), 12)
                );
                s
            }
        };
        format!("{head}{body}")
    }

    /// `NAME_forward`: the plan's folded least squares, or its rows solved by the least
    /// squares helper.
    fn forward(&self) -> (String, BTreeSet<&'static str>) {
        let (p, up, ty) = (&self.p, &self.up, self.ty);
        let plan = self.plan;
        let fw = &plan.forward;
        let mut used = BTreeSet::new();
        // What every robot reads: driven wheels' rates, steering angles, steered castors'
        // rates.
        let mut checks: Vec<String> = Vec::new();
        for (w, f) in plan.wheels().iter().zip(&self.fields) {
            if w.spec.driven {
                checks.push(format!("readings->{f}.phi_dot"));
            }
            if matches!(w.spec.kind, WheelKind::Orientable | WheelKind::Castor) {
                checks.push(format!("readings->{f}.beta"));
            }
            if w.spec.kind == WheelKind::Castor && w.spec.steered {
                checks.push(format!("readings->{f}.beta_dot"));
            }
        }
        let sum: Vec<String> = std::iter::once("theta".to_string()).chain(checks.clone()).collect();
        let each: Vec<String> = sum.iter().map(|x| format!("!isfinite({x})")).collect();
        let check = format!(
            "    /* One finiteness test on a sum (NaN and infinities propagate); only where it fails\n     * (or huge finite readings overflowed it) is each one tested. */\n    if (!isfinite({})) {{\n        if ({}) {{\n            return {up}_ERR_NON_FINITE;\n        }}\n    }}\n",
            wrap(&sum.join(" + "), 18, 16),
            wrap(&each.join(" || "), 12, 12)
        );
        let solve = match &fw.folded {
            Some(folded) => {
                if folded.n_residual > 0 {
                    used.insert("norm");
                }
                self.folded_code(folded)
            }
            None => {
                used.insert("least_squares_in");
                self.rows_code(fw)
            }
        };
        let mut prelude = String::new();
        for (i, f) in self.fields.iter().enumerate() {
            let name = plan.wheels()[i].name.as_str();
            if uses(&solve, &format!("s_{name}")) {
                let _ = writeln!(
                    prelude,
                    "    const {ty} s_{name} = {}(readings->{f}.beta);",
                    self.m("sin")
                );
            }
            if uses(&solve, &format!("c_{name}")) {
                let _ = writeln!(
                    prelude,
                    "    const {ty} c_{name} = {}(readings->{f}.beta);",
                    self.m("cos")
                );
            }
        }
        let (sin, cos) = (self.m("sin"), self.m("cos"));
        let text = format!(
            r#"/** Odometry: least squares over every read no-slip row (eqs. 1-3), inside the
 *  velocities the fixed wheels allow, folded to constants where the geometry allows
 *  it. Reads each driven wheel's phi_dot, every steering angle beta and the steered
 *  castors' beta_dot of *readings. Returns OK and writes *out, or an error class and
 *  leaves *out as it was. */
static inline {p}_status {p}_forward(
    {ty} theta, const {p}_command *readings, {p}_odometry *out)
{{
{check}{prelude}{solve}    /* The velocity in G (eq. 4 inverted). */
    const {ty} st = {sin}(theta);
    const {ty} ct = {cos}(theta);
    const {ty} vx = u * ct - v * st;
    const {ty} vy = u * st + v * ct;
    /* Finite readings can still overflow the sums. */
    if (!isfinite(vx + vy + w + residual)) {{
        return {up}_ERR_NON_FINITE;
    }}
    out->velocity.vx = vx;
    out->velocity.vy = vy;
    out->velocity.omega = w;
    out->residual = residual;
    return {up}_OK;
}}

"#
        );
        (text, used)
    }

    /// A reading term as an expression.
    fn term_expr(&self, t: Term) -> String {
        let i = t.wheel();
        let (f, name) = (&self.fields[i], self.plan.wheels()[i].name.as_str());
        match t {
            Term::Phi(_) => format!("readings->{f}.phi_dot"),
            Term::SinPhi(_) => format!("s_{name} * readings->{f}.phi_dot"),
            Term::CosPhi(_) => format!("c_{name} * readings->{f}.phi_dot"),
        }
    }

    /// (u, v, w) and the residual as constant combinations of the reading terms.
    fn folded_code(&self, folded: &Folded) -> String {
        let (p, ty) = (&self.p, self.ty);
        let nt = usize::from(folded.n_terms);
        let terms: Vec<String> = folded.terms[..nt].iter().map(|&t| self.term_expr(t)).collect();
        let combine = |row: &[f64]| {
            let parts: Vec<Term2> =
                row[..nt].iter().zip(&terms).map(|(c, t)| (*c, Some(t.clone()))).collect();
            wrap(&self.sum(&parts), 20, 8)
        };
        let mut s = String::from(
            "    /* The folded least squares: (u, v, w) and an orthonormal projection of the\n     * no-slip residual, constant combinations of the readings. */\n",
        );
        for (j, name) in ["u", "v", "w"].iter().enumerate() {
            let _ = writeln!(s, "    const {ty} {name} = {};", combine(&folded.row(j)));
        }
        let nr = usize::from(folded.n_residual);
        if nr == 0 {
            let _ = writeln!(s, "    const {ty} residual = {};", self.mag(0.0));
        } else {
            let parts: Vec<String> = (0..nr).map(|i| combine(&folded.row(3 + i))).collect();
            let _ = write!(
                s,
                "    const {ty} r[{nr}] = {{\n        {}\n    }};\n    /* The norm rescales where the squares overflow (huge finite readings). */\n    const {ty} residual = {p}_norm(r, {nr});\n",
                parts.join(",\n        ")
            );
        }
        s
    }

    /// The rows the usual readings select, solved by the least squares helper.
    fn rows_code(&self, fw: &ForwardPlan) -> String {
        let (p, up, ty) = (&self.p, &self.up, self.ty);
        let wheels = self.plan.wheels();
        let dof = usize::from(fw.dof);
        let mut rows: Vec<String> = Vec::new();
        let mut rhs: Vec<String> = Vec::new();
        for row in &fw.rows[..usize::from(fw.n_rows)] {
            let i = usize::from(row.wheel);
            let w = &wheels[i];
            let beta_dot = w.spec.kind == WheelKind::Castor && w.spec.steered;
            if !row.needs.met(w.spec.driven, beta_dot) {
                continue;
            }
            let (f, name) = (&self.fields[i], w.name.as_str());
            let (sn, cn) = (format!("s_{name}"), format!("c_{name}"));
            let coefs: Vec<String> = row.coef.iter().map(|t| self.trig(t, &sn, &cn)).collect();
            let joined = coefs.join(", ");
            let sep = if joined.len() > 84 { ",\n         " } else { ", " };
            rows.push(format!("{{{}}}", coefs.join(sep)));
            rhs.push(self.sum(&[
                (row.phi, Some(format!("readings->{f}.phi_dot"))),
                (row.beta_dot, Some(format!("readings->{f}.beta_dot"))),
            ]));
        }
        let k = rows.len();
        // C has no empty array: one unused row where no row is read (the least squares
        // then reports rank 0, as the Rust one does on no rows).
        let size = k.max(1);
        if k == 0 {
            rows.push(format!("{{{z}, {z}, {z}}}", z = self.mag(0.0)));
            rhs.push(self.mag(0.0));
        }
        let basis = |part: fn(&Lin) -> f64| {
            let terms: Vec<Term2> = fw.basis[..dof]
                .iter()
                .enumerate()
                .map(|(j, b)| (part(b), Some(format!("z[{j}]"))))
                .collect();
            self.sum(&terms)
        };
        format!(
            "    /* Least squares over the unknowns z of the velocities the robot can have. */\n    {ty} rows[{size}][3] = {{\n        {}\n    }};\n    {ty} rhs[{size}] = {{\n        {}\n    }};\n    {ty} z[3] = {{{zero}, {zero}, {zero}}};\n    {ty} residual = {zero};\n    const {p}_status status = {p}_least_squares_in(rows, rhs, {k}, {dof}, z, &residual);\n    if (status != {up}_OK) {{\n        return status;\n    }}\n    const {ty} u = {};\n    const {ty} v = {};\n    const {ty} w = {};\n",
            rows.join(",\n        "),
            rhs.join(",\n        "),
            basis(|b| b.u),
            basis(|b| b.v),
            basis(|b| b.w),
            zero = self.mag(0.0)
        )
    }
}

/// Whether C code uses the identifier `ident`, outside comments and not as a member
/// (`x.ident`, `x->ident`).
fn uses(code: &str, ident: &str) -> bool {
    let b = code.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'/' && b.get(i + 1) == Some(&b'*') {
            i = code[i + 2..].find("*/").map_or(b.len(), |e| i + 2 + e + 2);
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            let member =
                start > 0 && (b[start - 1] == b'.' || (start > 1 && &b[start - 2..start] == b"->"));
            if !member && &code[start..i] == ident {
                return true;
            }
        } else if c.is_ascii_digit() {
            // A number, with its exponent and suffix (`1e-5f` holds no identifier).
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_alphanumeric()
                    || b[i] == b'.'
                    || ((b[i] == b'-' || b[i] == b'+') && matches!(b[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    false
}

/// A long expression broken before its `+`, `-` and `||` operators so that lines stay
/// under about 96 columns, `first` of them taken on the first line by what precedes it,
/// continued with `indent` spaces.
fn wrap(expr: &str, first: usize, indent: usize) -> String {
    const WIDTH: usize = 96;
    let mut out = String::new();
    let mut line = first;
    for (k, piece) in split_keep(expr).into_iter().enumerate() {
        if k > 0 && line + piece.len() > WIDTH && piece.starts_with(' ') {
            out.push('\n');
            out.push_str(&" ".repeat(indent));
            let p = piece.trim_start();
            out.push_str(p);
            line = indent + p.len();
        } else {
            out.push_str(&piece);
            line += piece.len();
        }
    }
    out
}

/// The items of an initializer list joined by `, `, broken after a comma so that lines
/// stay under about 96 columns, `first` of them taken on the first line, continued
/// with `indent` spaces.
fn wrap_list(items: &[String], first: usize, indent: usize) -> String {
    const WIDTH: usize = 96;
    let mut out = String::new();
    let mut line = first;
    for (k, item) in items.iter().enumerate() {
        if k > 0 {
            if line + 2 + item.len() > WIDTH {
                out.push_str(",\n");
                out.push_str(&" ".repeat(indent));
                line = indent;
            } else {
                out.push_str(", ");
                line += 2;
            }
        }
        out.push_str(item);
        line += item.len();
    }
    out
}

/// Splits before each ` + `, ` - ` and ` || `, keeping the separators with the pieces.
fn split_keep(expr: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut rest = expr;
    while !rest.is_empty() {
        let next = [" + ", " - ", " || "].iter().filter_map(|sep| rest.find(sep)).min();
        match next {
            Some(0) => {
                let sep = [" + ", " - ", " || "].iter().find(|s| rest.starts_with(**s)).copied();
                let len = sep.map_or(1, str::len);
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                cur.push_str(&rest[..len]);
                rest = &rest[len..];
            }
            Some(at) => {
                cur.push_str(&rest[..at]);
                rest = &rest[at..];
            }
            None => {
                cur.push_str(rest);
                rest = "";
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// A documentation comment's text wrapped at about 90 columns, opened with `/**`.
fn wrap_comment(text: &str) -> String {
    let mut out = String::from("/**");
    let mut line = 3;
    for word in text.split_whitespace() {
        if line + 1 + word.len() > 90 {
            out.push_str("\n *");
            line = 2;
        }
        out.push(' ');
        out.push_str(word);
        line += 1 + word.len();
    }
    out
}

/// Words wrapped at about 90 columns as the lines of a block comment (` * ...`).
fn comment_lines(text: &str) -> String {
    let mut out = String::new();
    let mut line = String::from(" *");
    for word in comment_safe(text).split_whitespace() {
        if line.len() + 1 + word.len() > 90 && line.len() > 2 {
            out.push_str(&line);
            out.push('\n');
            line = String::from(" *");
        }
        line.push(' ');
        line.push_str(word);
    }
    out.push_str(&line);
    out.push('\n');
    out
}

/// A `/* ... */` comment indented by `indent`, wrapped at about 90 columns.
fn block_comment(indent: usize, text: &str) -> String {
    let pad = " ".repeat(indent);
    let mut out = format!("{pad}/*");
    let mut len = indent + 2;
    for word in comment_safe(text).split_whitespace() {
        if len + 1 + word.len() > 88 && len > indent + 2 {
            out.push('\n');
            out.push_str(&pad);
            out.push_str(" *");
            len = indent + 2;
        }
        out.push(' ');
        out.push_str(word);
        len += 1 + word.len();
    }
    out.push_str(" */\n");
    out
}

/// A struct field's `/** ... */` documentation comment, indented by 4 spaces and
/// wrapped at about 90 columns.
fn field_doc(text: &str) -> String {
    let mut out = String::from("    /**");
    let mut len = 7;
    for word in comment_safe(text).split_whitespace() {
        if len + 1 + word.len() > 88 && len > 7 {
            out.push_str("\n     *");
            len = 6;
        }
        out.push(' ');
        out.push_str(word);
        len += 1 + word.len();
    }
    out.push_str(" */");
    out
}

/// Text that cannot close a C comment.
fn comment_safe(text: &str) -> String {
    text.replace("*/", "* /")
}

/// A C string literal of `text`, split into adjacent literals of at most about 70
/// characters (C concatenates them), continued on lines indented by 15 spaces.
fn c_literal(text: &str) -> String {
    let mut pieces: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in text.split(' ') {
        if !cur.is_empty() && cur.len() + 1 + word.len() > 70 {
            cur.push(' ');
            pieces.push(std::mem::take(&mut cur));
        } else if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(word);
    }
    pieces.push(cur);
    let quoted: Vec<String> = pieces.iter().map(|p| format!("\"{}\"", c_string(p))).collect();
    quoted.join("\n               ")
}

/// A C string literal's contents (quotes and backslashes escaped, `??` split so that
/// no trigraph forms).
fn c_string(text: &str) -> String {
    text.replace('\\', "\\\\").replace('"', "\\\"").replace("??", "?\\?").replace('\n', "\\n")
}

/// A length for comments: rounded to the nanometre (cos(pi/2) terms print as 0).
fn short(x: f64) -> String {
    let r = (x * 1e9).round() / 1e9;
    format!("{}", if r == 0.0 { 0.0 } else { r })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uses_skips_members_comments_and_numbers() {
        assert!(uses("a * v + 1.0", "v"));
        assert!(!uses("command.v.phi_dot + readings->v.beta", "v"));
        assert!(!uses("/* (u, v, w) */ u", "v"));
        assert!(!uses("1e-5f * u + 2.5e+3 * w", "e"));
        assert!(!uses("1e-5f * u", "f"));
        assert!(uses("x + s_left", "s_left"));
        assert!(!uses("x + s_left2", "s_left"));
    }

    #[test]
    fn prefixes_and_fields() {
        assert!(check_prefix("forklift").is_ok());
        assert!(check_prefix("Robot2").is_ok());
        for bad in ["", "2fast", "fork-lift", "_x", "__x", "é"] {
            assert!(check_prefix(bad).is_err(), "{bad}");
        }
        assert_eq!(field_name("class"), "class_");
        assert_eq!(field_name("int"), "int_");
        assert_eq!(field_name("left"), "left");
    }

    #[test]
    fn wrap_breaks_only_before_operators() {
        let long: Vec<String> = (0..30).map(|i| format!("x{i}")).collect();
        let e = long.join(" + ");
        let w = wrap(&e, 0, 4);
        assert_eq!(w.replace("\n    ", " "), e);
        assert!(w.lines().all(|l| l.len() <= 100), "{w}");
        assert!(w.lines().skip(1).all(|l| l.starts_with("    + ")), "{w}");
    }

    #[test]
    fn helper_names_are_known() {
        for h in ["steer_free", "steer_two_quadrant", "steer_narrow", "steer_wide"] {
            assert!(helpers::exists(h), "{h}");
        }
        for h in ["check_omega", "check_lateral", "norm", "least_squares_in", "flip_robot"] {
            assert!(helpers::exists(h), "{h}");
        }
    }

    #[test]
    fn long_literals_are_split_and_rejoin() {
        let text = "the origin of R is on the axle of fixed wheel \"left\", so it cannot move along that axle (eq. 11); give a velocity along the rolling direction";
        let lit = c_literal(text);
        assert!(lit.lines().count() > 1 && lit.lines().all(|l| l.trim().len() <= 74), "{lit}");
        // C concatenates adjacent literals: the pieces, unquoted, are the text.
        let joined: String =
            lit.lines().map(|l| l.trim().trim_matches('"').replace("\\\"", "\"")).collect();
        assert_eq!(joined, text);
    }

    #[test]
    fn c_strings_escape() {
        assert_eq!(c_string("a \"b\" \\ ??/"), "a \\\"b\\\" \\\\ ?\\?/");
    }
}
