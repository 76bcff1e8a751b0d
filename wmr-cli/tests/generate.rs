//! `wmr generate --lang c` against the Rust generic model. For every catalogue and test
//! robot and both scalar types, a driver generated here includes the header and is
//! compiled as C99 and as C++17 with every warning an error; both builds run seeded
//! cases through it and print the same bytes:
//! 10 000 inverse, 10 000 acceleration-level and 10 000 forward kinematics cases
//! (admissible ones and every error class), 5 000 motor and 5 000 encoder conversions,
//! and direct calls of each runtime helper the header translates. Every answer must be
//! the Rust model's on the same inputs (`wmr::eval` on the robot's plan, in f64 or cast
//! to f32): the same status, values within 1e-12 (double) or 1e-5 (float) of the size of
//! the problem, the output left as it was on an error, the angles NAME_remember keeps,
//! the robot info. A case whose answer differs (libm and the C library's math.h an ulp
//! apart at a branch's threshold, or, in float, an ulp of sin(theta) that an
//! ill-conditioned chain amplifies past the tolerance) is excluded only where nudging
//! one input by a few ulps (or, for a steering rule called directly, turning its contact
//! direction by a few ulps) gives the Rust model the C answer, and counted.
//! The C drivers also run 10 000 other cases of each kind (and as many conversions and
//! helper calls) under `-fsanitize=address,undefined`. `--lang rust` and the command
//! line's errors are at the end.

#[path = "../../tests/common/mod.rs"]
mod common;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use wmr::eval;
use wmr::model::Model;
use wmr::plan::{Branch, Flip, Motion, Omega, Plan};
use wmr::{
    FkError, Float, IkError, Posture, Rates, Velocity, WheelCommand, WheelKind,
    missing_omega_message,
};
use wmr_sim::sim::Rng;

/// Cases of each of the inverse and forward kinematics per robot and scalar type.
const CASES: usize = 10_000;
/// Direct calls of each helper the header holds.
const HELPER_CASES: usize = 2_000;

fn wmr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("wmr runs")
}

/// A fresh scratch folder for this test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wmr-generate-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// The C and C++ compilers (`CC`, `CXX`, default `cc`, `c++`).
fn compiler(cxx: bool) -> String {
    let (var, default) = if cxx { ("CXX", "c++") } else { ("CC", "cc") };
    std::env::var(var).unwrap_or_else(|_| default.to_string())
}

/// Runs a compiler; its diagnostics on failure.
fn compile(cxx: bool, args: &[&str]) {
    let out = Command::new(compiler(cxx)).args(args).output().unwrap_or_else(|e| {
        panic!("{} is needed for these tests (.ci/run installs gcc): {e}", compiler(cxx))
    });
    assert!(
        out.status.success(),
        "{} {}:\n{}",
        compiler(cxx),
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

const C_FLAGS: &[&str] = &["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"];
const CXX_FLAGS: &[&str] = &["-std=c++17", "-Wall", "-Wextra", "-Werror", "-pedantic"];

// ---------------------------------------------------------------------------------------
// The scalar types, their bits and their tolerances.

/// f32 or f64 as the driver exchanges it: exact bit patterns in hex.
trait Scalar: Float + std::fmt::Display {
    /// `double` or `float`, as `--float` spells it.
    const NAME: &'static str;
    /// The comparison tolerance relative to the size of the problem.
    const TOL: f64;
    /// log10 of the largest finite value.
    const MAX_EXP: f64;
    fn hex(self) -> String;
    fn parse(s: &str) -> Self;
    /// `k` ulps away (k may be negative).
    fn nudge(self, k: i32) -> Self;
    /// The plan in this type.
    fn plan(p: &Plan) -> Plan<Self>;
}

impl Scalar for f64 {
    const NAME: &'static str = "double";
    const TOL: f64 = 1e-12;
    const MAX_EXP: f64 = 308.2;
    fn hex(self) -> String {
        format!("{:016x}", self.to_bits())
    }
    fn parse(s: &str) -> Self {
        f64::from_bits(u64::from_str_radix(s, 16).expect("hex bits"))
    }
    fn nudge(self, k: i32) -> Self {
        (0..k.unsigned_abs()).fold(self, |x, _| if k > 0 { x.next_up() } else { x.next_down() })
    }
    fn plan(p: &Plan) -> Plan<f64> {
        p.clone()
    }
}

impl Scalar for f32 {
    const NAME: &'static str = "float";
    const TOL: f64 = 1e-5;
    const MAX_EXP: f64 = 38.5;
    fn hex(self) -> String {
        format!("{:08x}", self.to_bits())
    }
    fn parse(s: &str) -> Self {
        f32::from_bits(u32::from_str_radix(s, 16).expect("hex bits"))
    }
    fn nudge(self, k: i32) -> Self {
        (0..k.unsigned_abs()).fold(self, |x, _| if k > 0 { x.next_up() } else { x.next_down() })
    }
    fn plan(p: &Plan) -> Plan<f32> {
        p.cast()
    }
}

// ---------------------------------------------------------------------------------------
// One robot's driver: what it reads and prints.

/// A robot under test.
struct Robot {
    stem: String,
    path: PathBuf,
    model: Model,
    /// The C field of each wheel.
    fields: Vec<String>,
}

impl Robot {
    fn kinds(&self) -> Vec<WheelKind> {
        self.model.plan.wheels().iter().map(|w| w.spec.kind).collect()
    }

    /// Indices of the wheels with a motor or an encoder, the fields of NAME_motors in
    /// order: by the description, the driven wheels and every wheel with a steering
    /// axis (orientable, castor: a castor's angle is always sensed).
    fn motorized(&self) -> Vec<usize> {
        self.model
            .plan
            .wheels()
            .iter()
            .enumerate()
            .filter(|(_, w)| {
                w.spec.driven || matches!(w.spec.kind, WheelKind::Orientable | WheelKind::Castor)
            })
            .map(|(i, _)| i)
            .collect()
    }

    /// Indices of the wheels with a sensed angle (orientable, castor), the sensed
    /// struct's fields in order.
    fn steerable(&self) -> Vec<usize> {
        self.kinds()
            .iter()
            .enumerate()
            .filter(|(_, k)| matches!(k, WheelKind::Orientable | WheelKind::Castor))
            .map(|(i, _)| i)
            .collect()
    }
}

/// The fields of one wheel's command, in the order the driver reads and prints them
/// (`true`: a flag, printed 0 or 1).
fn parts(kind: WheelKind) -> &'static [(&'static str, bool)] {
    match kind {
        WheelKind::Fixed => &[("phi_dot", false)],
        WheelKind::Orientable => &[("beta", false), ("phi_dot", false), ("reorient", true)],
        WheelKind::Castor => &[("beta", false), ("beta_dot", false), ("phi_dot", false)],
        WheelKind::Swedish => &[("phi_dot", false), ("roller_phi_dot", false)],
    }
}

/// A command's fields as the driver orders them; flags as 0 or 1.
fn flatten<F: Scalar>(c: &WheelCommand<F>) -> Vec<F> {
    let b = |x: bool| if x { F::ONE } else { F::ZERO };
    match c {
        WheelCommand::Fixed(c) => vec![c.phi_dot],
        WheelCommand::Orientable(c) => vec![c.beta, c.phi_dot, b(c.reorient)],
        WheelCommand::Castor(c) => vec![c.beta, c.beta_dot, c.phi_dot],
        WheelCommand::Swedish(c) => vec![c.phi_dot, c.roller_phi_dot],
    }
}

/// The inverse of [`flatten`].
fn unflatten<F: Scalar>(kind: WheelKind, x: &[F]) -> WheelCommand<F> {
    use wmr::{CastorCommand, FixedCommand, OrientableCommand, SwedishCommand};
    match kind {
        WheelKind::Fixed => WheelCommand::Fixed(FixedCommand { phi_dot: x[0] }),
        WheelKind::Orientable => WheelCommand::Orientable(OrientableCommand {
            beta: x[0],
            phi_dot: x[1],
            reorient: x[2] != F::ZERO,
        }),
        WheelKind::Castor => {
            WheelCommand::Castor(CastorCommand { beta: x[0], beta_dot: x[1], phi_dot: x[2] })
        }
        WheelKind::Swedish => {
            WheelCommand::Swedish(SwedishCommand { phi_dot: x[0], roller_phi_dot: x[1] })
        }
    }
}

/// Which helpers the header translates (each gets direct calls).
#[derive(Clone, Copy, Default)]
struct Helpers {
    free: bool,
    two_quadrant: bool,
    narrow: bool,
    wide: bool,
    least_squares: bool,
    norm: bool,
    flip: bool,
    steer_acceleration: bool,
}

impl Helpers {
    fn of(header: &str, p: &str) -> Helpers {
        let has = |name: &str| header.contains(&format!(" {p}_{name}(\n"));
        Helpers {
            free: has("steer_free"),
            two_quadrant: has("steer_two_quadrant"),
            narrow: has("steer_narrow"),
            wide: has("steer_wide"),
            least_squares: has("least_squares_in"),
            norm: header.contains(&format!(" {p}_norm(const")),
            flip: has("flip_robot"),
            steer_acceleration: has("steer_acceleration"),
        }
    }
}

/// The driver's source: it reads tagged records of hex bit patterns on standard input
/// and prints each answer on a line. No global or static variable (checked with nm).
fn driver_source<F: Scalar>(r: &Robot, p: &str, h: Helpers) -> String {
    let up = p.to_ascii_uppercase();
    let (bits, fmt, width) = if F::NAME == "double" {
        ("uint64_t", "%016llx", "unsigned long long")
    } else {
        ("uint32_t", "%08llx", "unsigned long long")
    };
    let mut s = format!(
        r#"#include "{p}.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef {p}_real real;

static real get(void)
{{
    char tok[40];
    {bits} b;
    real x;
    if (scanf("%39s", tok) != 1) {{
        exit(3);
    }}
    b = ({bits})strtoull(tok, NULL, 16);
    memcpy(&x, &b, sizeof x);
    return x;
}}

static void put(real x)
{{
    {bits} b;
    memcpy(&b, &x, sizeof b);
    printf(" {fmt}", ({width})b);
}}

static void flag(bool x)
{{
    printf(" %d", x ? 1 : 0);
}}

static void putd(double x)
{{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    printf(" %016llx", (unsigned long long)b);
}}

int main(void)
{{
    char tag[8];
    int s;
    (void)flag; /* not every robot prints a flag */
    for (s = 0; s <= 9; ++s) {{
        printf("E %d %s\n", s, {p}_strerror(({p}_status)s));
    }}
    /* The robot info: its constants, then each wheel's, and one index past them. */
    printf("I %s %d %d %d %d %d %d %d", {up}_NAME, {up}_WHEELS, {up}_TYPE, {up}_MOBILITY,
           {up}_STEERABILITY, {up}_MANEUVERABILITY, {up}_AXLE, {up}_REFERENCES);
    putd({up}_SCALE);
    printf("\n");
    for (s = 0; s <= {up}_WHEELS; ++s) {{
        {p}_wheel_info w;
        if (!{p}_wheel_info_of(s, &w)) {{
            printf("W none\n");
            continue;
        }}
        printf("W %s|%s|%s|%d|%d|%d|", w.name, w.kind, w.equations, w.driven, w.steered,
               w.has_range);
        putd(w.range_lo);
        putd(w.range_hi);
        putd(w.initial_angle);
        putd(w.x);
        putd(w.y);
        printf("\n");
    }}
    printf("N");
"#
    );
    for w in r.model.plan.wheels() {
        let _ = writeln!(
            s,
            "    printf(\" %d\", {up}_WHEEL_{});",
            w.name.as_str().to_ascii_uppercase()
        );
    }
    s.push_str("    printf(\"\\n\");\n    while (scanf(\"%7s\", tag) == 1) {\n");
    // Inverse: posture, velocity, has_omega, sensed angles.
    let _ = write!(
        s,
        "        if (strcmp(tag, \"i\") == 0) {{\n            {p}_posture p;\n            {p}_velocity v;\n            {p}_sensed z = {p}_sensed_initial();\n            {p}_solution out, before;\n            {p}_status st;\n            p.x = get();\n            p.y = get();\n            p.theta = get();\n            v.vx = get();\n            v.vy = get();\n            v.omega = get();\n            v.has_omega = get() != 0;\n"
    );
    for i in r.steerable() {
        let _ = writeln!(s, "            z.{} = get();", r.fields[i]);
    }
    let _ = write!(
        s,
        "            memset(&out, 0xA5, sizeof out);\n            before = out;\n            st = {p}_inverse(&p, &v, &z, &out);\n            printf(\"%d\", (int)st);\n            if (st == {up}_OK) {{\n                put(out.velocity.vx);\n                put(out.velocity.vy);\n                put(out.velocity.omega);\n"
    );
    for (f, k) in r.fields.iter().zip(r.kinds()) {
        for (part, is_flag) in parts(k) {
            let call = if *is_flag { "flag" } else { "put" };
            let _ = writeln!(s, "                {call}(out.command.{f}.{part});");
        }
    }
    // What the next call's sensed angles become.
    s.push_str("                {p}_remember(&z, &out.command);\n".replace("{p}", p).as_str());
    for i in r.steerable() {
        let _ = writeln!(s, "                put(z.{});", r.fields[i]);
    }
    let _ = write!(
        s,
        "            }} else {{\n                printf(\" %d\", memcmp(&out, &before, sizeof out) == 0);\n            }}\n            printf(\"\\n\");\n        }}\n"
    );
    // Forward: theta and every field of the readings.
    let _ = write!(
        s,
        "        else if (strcmp(tag, \"f\") == 0) {{\n            {p}_command c;\n            {p}_odometry o, before;\n            {p}_status st;\n            real theta = get();\n"
    );
    for (f, k) in r.fields.iter().zip(r.kinds()) {
        for (part, is_flag) in parts(k) {
            let get = if *is_flag { "get() != 0" } else { "get()" };
            let _ = writeln!(s, "            c.{f}.{part} = {get};");
        }
    }
    let _ = write!(
        s,
        "            memset(&o, 0x5A, sizeof o);\n            before = o;\n            st = {p}_forward(theta, &c, &o);\n            printf(\"%d\", (int)st);\n            if (st == {up}_OK) {{\n                put(o.velocity.vx);\n                put(o.velocity.vy);\n                put(o.velocity.omega);\n                put(o.residual);\n            }} else {{\n                printf(\" %d\", memcmp(&o, &before, sizeof o) == 0);\n            }}\n            printf(\"\\n\");\n        }}\n"
    );
    // Motors: every field of a command and the steering rates, to NAME_to_motors.
    let _ = write!(
        s,
        "        else if (strcmp(tag, \"m\") == 0) {{\n            {p}_command c;\n            {p}_sensed rates = {p}_sensed_initial();\n            {p}_motors m;\n"
    );
    for (f, k) in r.fields.iter().zip(r.kinds()) {
        for (part, is_flag) in parts(k) {
            let get = if *is_flag { "get() != 0" } else { "get()" };
            let _ = writeln!(s, "            c.{f}.{part} = {get};");
        }
    }
    for i in r.steerable() {
        let _ = writeln!(s, "            rates.{} = get();", r.fields[i]);
    }
    s.push_str("            memset(&m, 0xA5, sizeof m);\n");
    let _ = writeln!(s, "            {p}_to_motors(&c, &rates, &m);\n            printf(\"0\");");
    for i in r.motorized() {
        for part in ["drive", "steer", "steer_rate"] {
            let _ = writeln!(s, "            put(m.{}.{part});", r.fields[i]);
        }
    }
    s.push_str("            printf(\"\\n\");\n        }\n");
    // Encoders: every motorized wheel's three values, to NAME_from_encoders.
    let _ = write!(
        s,
        "        else if (strcmp(tag, \"e\") == 0) {{\n            {p}_motors m;\n            {p}_command c;\n            memset(&m, 0, sizeof m);\n"
    );
    for i in r.motorized() {
        for part in ["drive", "steer", "steer_rate"] {
            let _ = writeln!(s, "            m.{}.{part} = get();", r.fields[i]);
        }
    }
    let _ = writeln!(
        s,
        "            memset(&c, 0xA5, sizeof c);\n            {p}_from_encoders(&m, &c);\n            printf(\"0\");"
    );
    for (f, k) in r.fields.iter().zip(r.kinds()) {
        for (part, is_flag) in parts(k) {
            let call = if *is_flag { "flag" } else { "put" };
            let _ = writeln!(s, "            {call}(c.{f}.{part});");
        }
    }
    s.push_str("            printf(\"\\n\");\n        }\n");
    // Acceleration level: an inverse case's inputs, then the acceleration.
    let _ = write!(
        s,
        "        else if (strcmp(tag, \"a\") == 0) {{\n            {p}_posture p;\n            {p}_velocity v;\n            {p}_acceleration a;\n            {p}_sensed z = {p}_sensed_initial();\n            {p}_acceleration_solution out, before;\n            {p}_status st;\n            p.x = get();\n            p.y = get();\n            p.theta = get();\n            v.vx = get();\n            v.vy = get();\n            v.omega = get();\n            v.has_omega = get() != 0;\n            a.ax = get();\n            a.ay = get();\n            a.alpha = get();\n            a.has_alpha = get() != 0;\n"
    );
    for i in r.steerable() {
        let _ = writeln!(s, "            z.{} = get();", r.fields[i]);
    }
    let _ = write!(
        s,
        "            memset(&out, 0xA5, sizeof out);\n            before = out;\n            st = {p}_inverse_acceleration(&p, &v, &a, &z, &out);\n            printf(\"%d\", (int)st);\n            if (st == {up}_OK) {{\n                put(out.velocity.vx);\n                put(out.velocity.vy);\n                put(out.velocity.omega);\n                put(out.acceleration.ax);\n                put(out.acceleration.ay);\n                put(out.acceleration.alpha);\n"
    );
    for (f, k) in r.fields.iter().zip(r.kinds()) {
        for (part, is_flag) in parts(k) {
            let call = if *is_flag { "flag" } else { "put" };
            let _ = writeln!(s, "                {call}(out.command.{f}.{part});");
        }
    }
    for f in &r.fields {
        for part in ACCELERATION_PARTS {
            let _ = writeln!(s, "                put(out.accelerations.{f}.{part});");
        }
    }
    let _ = write!(
        s,
        "            }} else {{\n                printf(\" %d\", memcmp(&out, &before, sizeof out) == 0);\n            }}\n            printf(\"\\n\");\n        }}\n"
    );
    // The helpers, called directly.
    let steer = |name: &str, args: &str, call: &str| {
        format!(
            "        else if (strcmp(tag, \"{name}\") == 0) {{\n            real {args};\n{}            {p}_orientable_command c;\n            c = {call};\n            printf(\"0\");\n            put(c.beta);\n            put(c.phi_dot);\n            flag(c.reorient);\n            printf(\"\\n\");\n        }}\n",
            args.split(", ").map(|a| format!("            {a} = get();\n")).collect::<String>()
        )
    };
    if h.free {
        s.push_str(&steer("free", "a, b, inv, prev", &format!("{p}_steer_free(a, b, inv, prev)")));
    }
    if h.two_quadrant {
        let call = format!("{p}_steer_two_quadrant(a, b, inv, prev)");
        s.push_str(&steer("two", "a, b, inv, prev", &call));
    }
    if h.narrow {
        let call = format!("{p}_steer_narrow(a, b, inv, mid, sm, cm, lo, hi, prev)");
        s.push_str(&steer("narrow", "a, b, inv, mid, sm, cm, lo, hi, prev", &call));
    }
    if h.wide {
        let call = format!("{p}_steer_wide(a, b, inv, lo, hi, prev)");
        s.push_str(&steer("wide", "a, b, inv, lo, hi, prev", &call));
    }
    if h.least_squares {
        let _ = write!(
            s,
            "        else if (strcmp(tag, \"lsq\") == 0) {{\n            real rows[8][3];\n            real rhs[8];\n            real eta[3];\n            real residual;\n            int n, cols, i, j;\n            {p}_status st;\n            if (scanf(\"%d %d\", &n, &cols) != 2 || n < 0 || n > 8) {{\n                return 3;\n            }}\n            for (i = 0; i < n; ++i) {{\n                for (j = 0; j < 3; ++j) {{\n                    rows[i][j] = get();\n                }}\n                rhs[i] = get();\n            }}\n            st = {p}_least_squares_in(rows, rhs, n, cols, eta, &residual);\n            printf(\"%d\", (int)st);\n            if (st == {up}_OK) {{\n                put(eta[0]);\n                put(eta[1]);\n                put(eta[2]);\n                put(residual);\n            }}\n            printf(\"\\n\");\n        }}\n"
        );
    }
    if h.norm {
        let _ = write!(
            s,
            "        else if (strcmp(tag, \"norm\") == 0) {{\n            real xs[8];\n            int n, i;\n            if (scanf(\"%d\", &n) != 1 || n < 0 || n > 8) {{\n                return 3;\n            }}\n            for (i = 0; i < n; ++i) {{\n                xs[i] = get();\n            }}\n            printf(\"0\");\n            put({p}_norm(xs, n));\n            printf(\"\\n\");\n        }}\n"
        );
    }
    if h.steer_acceleration {
        let _ = write!(
            s,
            "        else if (strcmp(tag, \"sacc\") == 0) {{\n            real a = get(), b = get(), ad = get(), bd = get(), inv = get(), mid = get();\n            {p}_orientable_command c;\n            {p}_wheel_acceleration x;\n            c.beta = get();\n            c.phi_dot = get();\n            c.reorient = false;\n            x = {p}_steer_acceleration(a, b, ad, bd, inv, mid, c);\n            printf(\"0\");\n            put(x.phi_ddot);\n            put(x.beta_dot);\n            put(x.beta_ddot);\n            put(x.roller_phi_ddot);\n            printf(\"\\n\");\n        }}\n"
        );
    }
    if h.flip {
        let _ = write!(
            s,
            "        else if (strcmp(tag, \"flip\") == 0) {{\n            {p}_orientable_command c[8];\n            real prev[8], lo[8], hi[8];\n            bool ranged[8];\n            int n, i;\n            if (scanf(\"%d\", &n) != 1 || n < 0 || n > 8) {{\n                return 3;\n            }}\n            for (i = 0; i < n; ++i) {{\n                c[i].beta = get();\n                c[i].phi_dot = get();\n                c[i].reorient = get() != 0;\n                prev[i] = get();\n                ranged[i] = get() != 0;\n                lo[i] = get();\n                hi[i] = get();\n            }}\n            {p}_flip_robot(c, prev, ranged, lo, hi, n);\n            printf(\"0\");\n            for (i = 0; i < n; ++i) {{\n                put(c[i].beta);\n                put(c[i].phi_dot);\n                flag(c[i].reorient);\n            }}\n            printf(\"\\n\");\n        }}\n"
        );
    }
    s.push_str("        else {\n            return 4;\n        }\n    }\n    return 0;\n}\n");
    s
}

// ---------------------------------------------------------------------------------------
// The cases and the Rust answers.

/// An inverse kinematics case, in the scalar type.
#[derive(Clone, Debug)]
struct Ik<F> {
    posture: Posture<F>,
    velocity: Velocity<F>,
    /// Per wheel (file order): the previous or sensed angle; others ignored.
    angles: Vec<F>,
}

/// A forward kinematics case: the heading and every wheel's command read as readings.
#[derive(Clone, Debug)]
struct Fk<F> {
    theta: F,
    wheels: Vec<WheelCommand<F>>,
}

/// What the driver answered, or the model: a status and its numbers.
#[derive(Clone, Debug, PartialEq)]
struct Answer {
    status: i32,
    values: Vec<f64>,
    /// The output struct was left as it was (errors only).
    untouched: bool,
}

fn ik_status(e: &IkError) -> i32 {
    match e {
        IkError::NonFinite(_) => 1,
        IkError::MissingOmega(_) => 2,
        IkError::OmegaContradicts { .. } => 3,
        IkError::LateralVelocity { .. } => 4,
        IkError::MissingAlpha(_) => 6,
        IkError::AlphaContradicts { .. } => 7,
        IkError::LateralAcceleration { .. } => 8,
        other => panic!("unexpected error class {other:?}"),
    }
}

fn fk_status(e: &FkError) -> i32 {
    match e {
        FkError::NonFinite(_) => 1,
        FkError::Singular { .. } => 5,
        other => panic!("unexpected error class {other:?}"),
    }
}

/// The Rust model's inverse kinematics (the plan evaluator, as `Model::inverse`).
fn ik_answer<F: Scalar>(plan: &Plan<F>, case: &Ik<F>) -> (Answer, Option<IkError>) {
    let n = plan.wheels().len();
    let mut out: Vec<WheelCommand<F>> =
        plan.wheels().iter().map(|w| WheelCommand::rest(w.spec.kind, F::ZERO)).collect();
    match eval::inverse_into(plan, &case.posture, &case.velocity, &case.angles, &mut out[..n]) {
        Ok(Rates { vx, vy, omega }) => {
            let mut values: Vec<f64> = [vx, vy, omega].iter().map(|x| x.to_f64()).collect();
            values.extend(out.iter().flat_map(flatten).map(Float::to_f64));
            // NAME_remember: an orientable wheel's next previous angle is its command's;
            // a castor's sensed angle stays.
            for (c, a) in out.iter().zip(&case.angles) {
                match c {
                    WheelCommand::Orientable(o) => values.push(o.beta.to_f64()),
                    WheelCommand::Castor(_) => values.push(a.to_f64()),
                    _ => {}
                }
            }
            (Answer { status: 0, values, untouched: false }, None)
        }
        Err(e) => (Answer { status: ik_status(&e), values: vec![], untouched: true }, Some(e)),
    }
}

/// The Rust model's forward kinematics from commands (the folded plan where there is
/// one, as the derived controllers).
fn fk_answer<F: Scalar>(plan: &Plan<F>, case: &Fk<F>) -> (Answer, Option<FkError>) {
    match eval::forward_from(plan, case.theta, &case.wheels) {
        Ok(o) => {
            let v = [o.velocity.vx, o.velocity.vy, o.velocity.omega, o.residual];
            (
                Answer {
                    status: 0,
                    values: v.iter().map(|x| x.to_f64()).collect(),
                    untouched: false,
                },
                None,
            )
        }
        Err(e) => (Answer { status: fk_status(&e), values: vec![], untouched: true }, Some(e)),
    }
}

/// Whether two answers agree: the same status, and values within the tolerance of
/// `size` (the magnitude of the problem).
fn agree<F: Scalar>(c: &Answer, r: &Answer, size: f64) -> bool {
    c.status == r.status
        && c.untouched == r.untouched
        && c.values.len() == r.values.len()
        && c.values.iter().zip(&r.values).all(|(a, b)| {
            a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= F::TOL * (1.0 + b.abs() + size)
        })
}

fn uniform(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.uniform()
}

/// A value of a random sign and magnitude between 10^lo and 10^hi.
fn magnitude(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    let m = 10f64.powf(uniform(rng, lo, hi));
    if rng.uniform() < 0.5 { -m } else { m }
}

/// A non-finite value.
fn bad(rng: &mut Rng) -> f64 {
    [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][(rng.uniform() * 3.0) as usize % 3]
}

/// An admissible velocity from three free numbers: the full velocity for full
/// maneuverability, (vx, vy) with omega left to complete off the fixed axle, and on it
/// a velocity along the direction the plan's eq. (11) leaves free (a fixed wheel's
/// rolling direction, or a skid-steer base's), with a free omega.
fn admissible(m: &Model, theta: f64, a: f64, b: f64, w: f64) -> Velocity {
    match m.plan.omega {
        Omega::Given => Velocity::new(a, b, w),
        Omega::Completed { .. } => Velocity::linear(a, b),
        Omega::OnAxle { lateral, .. } => {
            // lateral.u u + lateral.v v = 0 along (-lateral.v, lateral.u).
            let n = lateral.u.hypot(lateral.v);
            let (u, v) = (-a * lateral.v / n, a * lateral.u / n);
            let (s, c) = theta.sin_cos();
            Velocity::new(u * c - v * s, u * s + v * c, w)
        }
    }
}

/// The 10 000 inverse cases of a robot, in f64: a mix, by case number, of admissible
/// velocities, standstill and motions along the steered axles, non-finite inputs, a
/// missing omega, a contradicting omega, a velocity across the fixed axle, huge
/// velocities and angles far out of range.
fn ik_cases(m: &Model, max_exp: f64, rng: &mut Rng) -> Vec<Ik<f64>> {
    let plan = &m.plan;
    let ranges: Vec<Option<(f64, f64)>> =
        plan.wheels().iter().map(|w| w.spec.steering_range).collect();
    (0..CASES)
        .map(|case| {
            let theta = uniform(rng, -7.0, 7.0);
            let posture = Posture::new(uniform(rng, -20.0, 20.0), uniform(rng, -20.0, 20.0), theta);
            let (a, b, w) =
                (uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0), uniform(rng, -1.5, 1.5));
            let mut velocity = admissible(m, theta, a, b, w);
            let mut angles = m.initial_angles();
            for (i, w) in plan.wheels().iter().enumerate() {
                angles[i] = match (w.spec.kind, ranges[i]) {
                    (WheelKind::Orientable, Some((lo, hi))) => uniform(rng, lo, hi),
                    (WheelKind::Orientable | WheelKind::Castor, _) => uniform(rng, -4.0, 4.0),
                    _ => angles[i],
                };
            }
            let mut posture = posture;
            match case % 20 {
                14 => {
                    // One non-finite input.
                    let steer: Vec<usize> = (0..angles.len())
                        .filter(|&i| {
                            matches!(
                                plan.wheels()[i].spec.kind,
                                WheelKind::Orientable | WheelKind::Castor
                            )
                        })
                        .collect();
                    let slots = 6 + steer.len();
                    let pick = (rng.uniform() * slots as f64) as usize % slots;
                    let x = bad(rng);
                    match pick {
                        0 => posture.x = x,
                        1 => posture.y = x,
                        2 => posture.theta = x,
                        3 => velocity.vx = x,
                        4 => velocity.vy = x,
                        5 => velocity.omega = Some(x),
                        k => angles[steer[k - 6]] = x,
                    }
                }
                15 => {
                    // Omega left out, or (where it is completed) given as completed.
                    velocity.omega = None;
                    if let Omega::Completed { .. } = plan.omega {
                        let (answer, _) =
                            ik_answer(plan, &Ik { posture, velocity, angles: angles.clone() });
                        if answer.status == 0 {
                            velocity.omega =
                                Some(answer.values[2] * (1.0 + 1e-12 * uniform(rng, -1.0, 1.0)));
                        }
                    }
                }
                16 => {
                    // A full velocity whatever the robot: contradicts eq. (12) off axle,
                    // eq. (11) on it.
                    velocity = Velocity::new(a, b, w);
                }
                17 => {
                    // Huge: finite or overflowing motions.
                    // 1e300 or 1.7e308 in double, 1e30 or 3.3e38 in float.
                    let k = 10f64.powf(max_exp - if rng.uniform() < 0.5 { 8.0 } else { 0.0 });
                    velocity = admissible(m, theta, k * a.signum(), k * b.signum(), w);
                }
                18 => {
                    // Standstill, a crawl, or a motion along R's x axis (v = 0 exactly).
                    match case % 3 {
                        0 => {
                            velocity =
                                Velocity { vx: 0.0, vy: 0.0, omega: velocity.omega.map(|_| 0.0) }
                        }
                        1 => {
                            let t = magnitude(rng, -14.0, -8.0);
                            velocity = admissible(m, theta, t * a, t * b, t * w);
                        }
                        _ => {
                            posture.theta = 0.0;
                            velocity = admissible(m, 0.0, a, 0.0, w);
                        }
                    }
                }
                19 => {
                    // Previous angles far out of range, or at its ends.
                    for (i, w) in plan.wheels().iter().enumerate() {
                        if w.spec.kind == WheelKind::Orientable {
                            angles[i] = match (ranges[i], case % 3) {
                                (Some((lo, _)), 0) => lo,
                                (Some((_, hi)), 1) => hi,
                                _ => uniform(rng, -20.0, 20.0),
                            };
                        }
                    }
                }
                _ => {}
            }
            Ik { posture, velocity, angles }
        })
        .collect()
}

/// Steering configurations at which a robot's least squares is singular: every
/// combination of twelfth turns of its steered wheels, kept where moving any angle by
/// 1e-13 leaves it singular (not a threshold case).
fn singular_configs(m: &Model) -> Vec<Vec<f64>> {
    let plan = &*m.plan;
    if plan.forward.folded.is_some() {
        return vec![];
    }
    let steer: Vec<usize> = plan
        .wheels()
        .iter()
        .enumerate()
        .filter(|(_, w)| matches!(w.spec.kind, WheelKind::Orientable | WheelKind::Castor))
        .map(|(i, _)| i)
        .collect();
    let grid: Vec<f64> = (-6..6).map(|k| k as f64 * std::f64::consts::PI / 6.0).collect();
    let singular = |b: &[f64]| {
        matches!(
            eval::forward_from(plan, 0.3, &readings_at(m, b, 1.0).wheels),
            Err(FkError::Singular { .. })
        )
    };
    let mut found = Vec::new();
    for combo in 0..grid.len().pow(steer.len() as u32) {
        let mut betas = m.initial_angles();
        let mut rest = combo;
        for &i in &steer {
            betas[i] = grid[rest % grid.len()];
            rest /= grid.len();
        }
        let robust = || {
            steer.iter().all(|&i| {
                [-1e-13, 1e-13].iter().all(|d| {
                    let mut b = betas.clone();
                    b[i] += d;
                    singular(&b)
                })
            })
        };
        if singular(&betas) && robust() {
            found.push(betas);
        }
    }
    found
}

/// Readings with these steering angles and every rate `rate`.
fn readings_at(m: &Model, betas: &[f64], rate: f64) -> Fk<f64> {
    use wmr::{CastorCommand, FixedCommand, OrientableCommand, SwedishCommand};
    let wheels = m
        .plan
        .wheels()
        .iter()
        .zip(betas)
        .map(|(w, &beta)| match w.spec.kind {
            WheelKind::Fixed => WheelCommand::Fixed(FixedCommand { phi_dot: rate }),
            WheelKind::Orientable => {
                WheelCommand::Orientable(OrientableCommand { beta, phi_dot: rate, reorient: false })
            }
            WheelKind::Castor => {
                WheelCommand::Castor(CastorCommand { beta, beta_dot: rate, phi_dot: rate })
            }
            WheelKind::Swedish => {
                WheelCommand::Swedish(SwedishCommand { phi_dot: rate, roller_phi_dot: rate })
            }
        })
        .collect();
    Fk { theta: 0.3, wheels }
}

/// The 10 000 forward cases: the wheel motions of inverse solutions, consistent or
/// slipping, fully random readings, non-finite read (and unread) fields, huge readings,
/// and the singular configurations.
fn fk_cases(
    m: &Model,
    solutions: &[(f64, Vec<WheelCommand<f64>>)],
    max_exp: f64,
    rng: &mut Rng,
) -> Vec<Fk<f64>> {
    let singular = singular_configs(m);
    let plan = &m.plan;
    (0..CASES)
        .map(|case| {
            let (theta, base) = &solutions[case % solutions.len()];
            let mut fk = Fk { theta: *theta, wheels: base.clone() };
            let scale_rates = |fk: &mut Fk<f64>, f: &mut dyn FnMut(f64) -> f64| {
                for (c, w) in fk.wheels.iter_mut().zip(plan.wheels()) {
                    let mut x = flatten(c);
                    let steered = matches!(w.spec.kind, WheelKind::Orientable | WheelKind::Castor);
                    for (k, v) in x.iter_mut().enumerate() {
                        // Angles (field 0 of steered wheels) and flags stay.
                        let angle = steered && k == 0;
                        let flag = w.spec.kind == WheelKind::Orientable && k == 2;
                        if !(angle || flag) {
                            *v = f(*v);
                        }
                    }
                    *c = unflatten(w.spec.kind, &x);
                }
            };
            match case % 10 {
                0..=4 => {}
                5 => scale_rates(&mut fk, &mut |x| x * (1.0 + 0.05 * (2.0 * rng.uniform() - 1.0))),
                6 => {
                    // Random readings, random angles.
                    fk.theta = uniform(rng, -7.0, 7.0);
                    for (c, w) in fk.wheels.iter_mut().zip(plan.wheels()) {
                        let x: Vec<f64> =
                            flatten(c).iter().map(|_| uniform(rng, -30.0, 30.0)).collect();
                        let mut x = x;
                        if w.spec.kind == WheelKind::Orientable {
                            x[2] = 0.0;
                        }
                        *c = unflatten(w.spec.kind, &x);
                    }
                }
                7 => {
                    // A non-finite theta or field (read or not: unread ones change nothing).
                    let i = (rng.uniform() * fk.wheels.len() as f64) as usize % fk.wheels.len();
                    let mut x = flatten(&fk.wheels[i]);
                    let k = (rng.uniform() * x.len() as f64) as usize % x.len();
                    if rng.uniform() < 0.2 {
                        fk.theta = bad(rng);
                    } else if !(fk.wheels[i].kind() == WheelKind::Orientable && k == 2) {
                        x[k] = bad(rng);
                        fk.wheels[i] = unflatten(fk.wheels[i].kind(), &x);
                    }
                }
                8 => {
                    let k = 10f64.powf(max_exp - if case % 20 == 8 { 8.0 } else { 0.0 });
                    scale_rates(&mut fk, &mut |x| if x == 0.0 { 0.0 } else { k * x.signum() });
                }
                _ => {
                    if !singular.is_empty() {
                        let betas = &singular[case / 10 % singular.len()];
                        fk = readings_at(m, betas, uniform(rng, -3.0, 3.0));
                        fk.theta = *theta;
                    }
                }
            }
            fk
        })
        .collect()
}

fn cast_ik<F: Scalar>(c: &Ik<f64>) -> Ik<F> {
    let f = F::from_f64;
    Ik {
        posture: Posture::new(f(c.posture.x), f(c.posture.y), f(c.posture.theta)),
        velocity: Velocity {
            vx: f(c.velocity.vx),
            vy: f(c.velocity.vy),
            omega: c.velocity.omega.map(f),
        },
        angles: c.angles.iter().map(|&a| f(a)).collect(),
    }
}

fn cast_fk<F: Scalar>(c: &Fk<f64>) -> Fk<F> {
    Fk {
        theta: F::from_f64(c.theta),
        wheels: c
            .wheels
            .iter()
            .map(|w| {
                unflatten(w.kind(), &flatten(w).iter().map(|&x| F::from_f64(x)).collect::<Vec<F>>())
            })
            .collect(),
    }
}

/// The driver's record of an inverse case.
fn ik_record<F: Scalar>(r: &Robot, c: &Ik<F>) -> String {
    let v = &c.velocity;
    let mut xs =
        vec![c.posture.x, c.posture.y, c.posture.theta, v.vx, v.vy, v.omega.unwrap_or(F::ZERO)];
    xs.push(if v.omega.is_some() { F::ONE } else { F::ZERO });
    xs.extend(r.steerable().iter().map(|&i| c.angles[i]));
    record("i", &xs)
}

fn fk_record<F: Scalar>(c: &Fk<F>) -> String {
    let mut xs = vec![c.theta];
    xs.extend(c.wheels.iter().flat_map(flatten));
    record("f", &xs)
}

fn record<F: Scalar>(tag: &str, xs: &[F]) -> String {
    let mut s = tag.to_string();
    for x in xs {
        s.push(' ');
        s.push_str(&x.hex());
    }
    s
}

/// Parses a driver's answer line: a status, then values (hex) and flags, as `layout`
/// says (`true`: a flag); on an error, whether the output was left as it was.
fn parse_answer<F: Scalar>(line: &str, layout: &[bool]) -> Answer {
    let mut t = line.split_whitespace();
    let status: i32 = t.next().expect("status").parse().expect("status number");
    if status != 0 {
        let untouched = t.next() == Some("1");
        return Answer { status, values: vec![], untouched };
    }
    let values = layout
        .iter()
        .map(|&is_flag| {
            let tok = t.next().expect("a value per field");
            if is_flag { tok.parse::<f64>().expect("flag") } else { F::parse(tok).to_f64() }
        })
        .collect();
    Answer { status, values, untouched: false }
}

// ---------------------------------------------------------------------------------------
// Nudging: where the C and Rust answers differ, whether an ulp at a threshold explains it.

/// Whether some input of an inverse case, moved by 1 to 4 ulps, gives the Rust model the
/// C answer.
fn ik_explained<F: Scalar>(plan: &Plan<F>, c: &Ik<F>, answer: &Answer, size: f64) -> bool {
    let slots = 5 + c.angles.len();
    (0..slots).any(|s| {
        [-4, -3, -2, -1, 1, 2, 3, 4].iter().any(|&k| {
            let mut n = c.clone();
            match s {
                0 => n.posture.theta = n.posture.theta.nudge(k),
                1 => n.velocity.vx = n.velocity.vx.nudge(k),
                2 => n.velocity.vy = n.velocity.vy.nudge(k),
                3 => n.velocity.omega = n.velocity.omega.map(|w| w.nudge(k)),
                4 => n.posture.x = n.posture.x.nudge(k),
                i => n.angles[i - 5] = n.angles[i - 5].nudge(k),
            }
            agree::<F>(answer, &ik_answer(plan, &n).0, size)
        })
    })
}

/// The same for a forward case: theta or one reading nudged.
fn fk_explained<F: Scalar>(plan: &Plan<F>, c: &Fk<F>, answer: &Answer, size: f64) -> bool {
    let mut slots: Vec<(usize, usize)> = vec![(usize::MAX, 0)];
    for (i, w) in c.wheels.iter().enumerate() {
        slots.extend((0..flatten(w).len()).map(|k| (i, k)));
    }
    slots.iter().any(|&(i, k)| {
        [-4, -3, -2, -1, 1, 2, 3, 4].iter().any(|&d| {
            let mut n = c.clone();
            if i == usize::MAX {
                n.theta = n.theta.nudge(d);
            } else {
                let mut x = flatten(&n.wheels[i]);
                x[k] = x[k].nudge(d);
                n.wheels[i] = unflatten(n.wheels[i].kind(), &x);
            }
            agree::<F>(answer, &fk_answer(plan, &n).0, size)
        })
    })
}

// ---------------------------------------------------------------------------------------
// The helpers, called directly.

/// The Rust original of a helper, on the call's inputs.
type RustHelper<F> = Box<dyn Fn(&[F]) -> Answer>;

/// A helper call: its record, and the Rust answer for the same inputs (nudged).
struct HelperCase<F> {
    record: String,
    layout: Vec<bool>,
    rust: RustHelper<F>,
    inputs: Vec<F>,
    /// The call reaches the rare path it was built for (the robot-wide flip decision
    /// turning some wheel, an orientable wheel's held acceleration), by the Rust
    /// original.
    rare: bool,
}

fn orientable_answer<F: Scalar>(c: wmr::OrientableCommand<F>) -> Answer {
    let flag = if c.reorient { 1.0 } else { 0.0 };
    Answer { status: 0, values: vec![c.beta.to_f64(), c.phi_dot.to_f64(), flag], untouched: false }
}

/// A contact velocity component: mostly ordinary, sometimes zero, at rounding level or
/// near the standstill and angle-tolerance thresholds.
fn component(rng: &mut Rng) -> f64 {
    match (rng.uniform() * 10.0) as usize {
        0 => 0.0,
        1 => magnitude(rng, -17.0, -15.0),
        2 => magnitude(rng, -12.0, -8.0),
        3 => magnitude(rng, -6.0, -4.0),
        _ => uniform(rng, -3.0, 3.0),
    }
}

fn helper_cases<F: Scalar + 'static>(h: Helpers, rng: &mut Rng) -> Vec<HelperCase<F>> {
    let f = F::from_f64;
    let mut out = Vec::new();
    let steer_layout = vec![false, false, true];
    for _ in 0..HELPER_CASES {
        if h.flip {
            out.push(flip_case(rng));
        }
        if h.steer_acceleration {
            out.push(steer_acceleration_case(rng));
        }
        let (a, b) = (f(component(rng)), f(component(rng)));
        let inv = f(uniform(rng, 1.0, 25.0));
        let prev = f(uniform(rng, -10.0, 10.0));
        let lo = uniform(rng, -7.0, 7.0);
        let narrow_hi = lo + uniform(rng, 0.1, 3.0);
        let wide_hi = lo + uniform(rng, 3.2, 9.0);
        if h.free {
            let inputs = vec![a, b, inv, prev];
            out.push(HelperCase {
                record: record("free", &inputs),
                layout: steer_layout.clone(),
                rust: Box::new(|x: &[F]| {
                    orientable_answer(wmr::steer::steer_free(x[0], x[1], x[2], x[3]))
                }),
                inputs,
                rare: false,
            });
        }
        if h.two_quadrant {
            let inputs = vec![a, b, inv, prev];
            out.push(HelperCase {
                record: record("two", &inputs),
                layout: steer_layout.clone(),
                rust: Box::new(|x: &[F]| {
                    orientable_answer(wmr::steer::steer_two_quadrant(x[0], x[1], x[2], x[3]))
                }),
                inputs,
                rare: false,
            });
        }
        if h.narrow {
            let mid = 0.5 * (lo + narrow_hi);
            let inputs =
                vec![a, b, inv, f(mid), f(mid.sin()), f(mid.cos()), f(lo), f(narrow_hi), prev];
            out.push(HelperCase {
                record: record("narrow", &inputs),
                layout: steer_layout.clone(),
                rust: Box::new(|x: &[F]| {
                    orientable_answer(wmr::steer::steer_narrow(
                        x[0],
                        x[1],
                        x[2],
                        x[3],
                        (x[4], x[5]),
                        x[6],
                        x[7],
                        x[8],
                    ))
                }),
                inputs,
                rare: false,
            });
        }
        if h.wide {
            let inputs = vec![a, b, inv, f(lo), f(wide_hi), prev];
            out.push(HelperCase {
                record: record("wide", &inputs),
                layout: steer_layout.clone(),
                rust: Box::new(|x: &[F]| {
                    orientable_answer(wmr::steer::steer_wide(x[0], x[1], x[2], (x[3], x[4]), x[5]))
                }),
                inputs,
                rare: false,
            });
        }
        if h.least_squares {
            let n = (rng.uniform() * 7.0) as usize;
            let cols = 1 + (rng.uniform() * 3.0) as usize % 3;
            let mut inputs: Vec<F> = Vec::new();
            let dup = rng.uniform() < 0.2;
            for _ in 0..n {
                let mut row =
                    [uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0)];
                if dup {
                    row[1] = 2.0 * row[0]; // rank deficient
                }
                inputs.extend(row.iter().map(|&x| f(x)));
                inputs.push(f(uniform(rng, -5.0, 5.0)));
            }
            let mut rec = format!("lsq {n} {cols}");
            for x in &inputs {
                let _ = write!(rec, " {}", x.hex());
            }
            out.push(HelperCase {
                record: rec,
                layout: vec![false; 4],
                rust: Box::new(move |x: &[F]| {
                    let mut rows: Vec<[F; 3]> = x.chunks(4).map(|r| [r[0], r[1], r[2]]).collect();
                    let mut rhs: Vec<F> = x.chunks(4).map(|r| r[3]).collect();
                    match wmr::lsq::least_squares_in(&mut rows, &mut rhs, cols) {
                        Ok((z, res)) => Answer {
                            status: 0,
                            values: [z[0], z[1], z[2], res].iter().map(|v| v.to_f64()).collect(),
                            untouched: false,
                        },
                        Err(e) => {
                            Answer { status: fk_status(&e), values: vec![], untouched: false }
                        }
                    }
                }),
                inputs,
                rare: false,
            });
        }
        if h.norm {
            let n = (rng.uniform() * 6.0) as usize;
            let huge = rng.uniform() < 0.3;
            let inputs: Vec<F> = (0..n)
                .map(|_| {
                    f(if huge {
                        magnitude(rng, F::MAX_EXP - 8.0, F::MAX_EXP)
                    } else {
                        uniform(rng, -5.0, 5.0)
                    })
                })
                .collect();
            let mut rec = format!("norm {n}");
            for x in &inputs {
                let _ = write!(rec, " {}", x.hex());
            }
            out.push(HelperCase {
                record: rec,
                layout: vec![false],
                rust: Box::new(|x: &[F]| Answer {
                    status: 0,
                    values: vec![wmr::lsq::norm(x).to_f64()],
                    untouched: false,
                }),
                inputs,
                rare: false,
            });
        }
    }
    out
}

/// The Rust robot-wide flip decision on a flattened call: per wheel (beta, phi_dot,
/// reorient, previous, ranged, lo, hi), the flags as 0 or 1.
fn flip_rust<F: Scalar>(x: &[F]) -> Vec<wmr::OrientableCommand<F>> {
    let wheels: Vec<&[F]> = x.chunks(7).collect();
    let mut commands: Vec<wmr::OrientableCommand<F>> = wheels
        .iter()
        .map(|w| wmr::OrientableCommand { beta: w[0], phi_dot: w[1], reorient: w[2] != F::ZERO })
        .collect();
    let previous: Vec<F> = wheels.iter().map(|w| w[3]).collect();
    let ranges: Vec<Option<(F, F)>> =
        wheels.iter().map(|w| (w[4] != F::ZERO).then_some((w[5], w[6]))).collect();
    wmr::steer::flip_robot(&mut commands, &previous, &ranges);
    commands
}

/// A direct call of the robot-wide flip decision: 1 to 6 wheels, most of them turned by
/// about a quarter turn either way from their previous angles (inside and around the
/// margin, and exactly at its ends), some at standstill or flagged, some with a wide
/// steering range that may not reach the other branch.
fn flip_case<F: Scalar + 'static>(rng: &mut Rng) -> HelperCase<F> {
    use std::f64::consts::FRAC_PI_2;
    let f = F::from_f64;
    let n = 1 + (rng.uniform() * 6.0) as usize % 6;
    let mut inputs: Vec<F> = Vec::new();
    for _ in 0..n {
        let prev = uniform(rng, -4.0, 4.0);
        let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
        let d = match (rng.uniform() * 10.0) as usize {
            0 => uniform(rng, -1.2, 1.2),
            1 => uniform(rng, -3.3, 3.3),
            2 => {
                let end = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
                sign * (FRAC_PI_2 + end * wmr::steer::FLIP_MARGIN)
            }
            _ => sign * (FRAC_PI_2 + uniform(rng, -0.35, 0.35)),
        };
        let phi_dot = if rng.uniform() < 0.1 { 0.0 } else { uniform(rng, -30.0, 30.0) };
        let reorient = if rng.uniform() < 0.08 { 1.0 } else { 0.0 };
        let (ranged, lo, hi) = if rng.uniform() < 0.4 {
            let lo = prev - uniform(rng, 0.0, 3.5);
            (1.0, lo, lo + uniform(rng, 3.2, 7.0))
        } else {
            (0.0, 0.0, 0.0)
        };
        inputs.extend([prev + d, phi_dot, reorient, prev, ranged, lo, hi].map(f));
    }
    let mut rec = format!("flip {n}");
    for x in &inputs {
        let _ = write!(rec, " {}", x.hex());
    }
    let before: Vec<F> = inputs.chunks(7).map(|w| w[0]).collect();
    let rare = flip_rust(&inputs).iter().zip(&before).any(|(c, b)| c.beta != *b);
    HelperCase {
        record: rec,
        layout: [false, false, true].repeat(n),
        rust: Box::new(|x: &[F]| Answer {
            status: 0,
            values: flip_rust(x)
                .iter()
                .flat_map(|c| flatten(&WheelCommand::Orientable(*c)))
                .map(Float::to_f64)
                .collect(),
            untouched: false,
        }),
        inputs,
        rare,
    }
}

/// A direct call of the orientable wheel's acceleration rule: a contact velocity (a, b)
/// (zero, at rounding level, near the standstill threshold, ordinary), its rate, and the
/// velocity level's command for it (`steer_free` from a random previous angle:
/// phi_dot zero exactly at standstill, the held rule's case).
fn steer_acceleration_case<F: Scalar + 'static>(rng: &mut Rng) -> HelperCase<F> {
    let f = F::from_f64;
    let (a, b) = (f(component(rng)), f(component(rng)));
    let (ad, bd) = (f(uniform(rng, -5.0, 5.0)), f(uniform(rng, -5.0, 5.0)));
    let inv = f(uniform(rng, 1.0, 25.0));
    let mid = f(if rng.uniform() < 0.5 { 0.0 } else { uniform(rng, -3.0, 3.0) });
    let c = wmr::steer::steer_free(a, b, inv, f(uniform(rng, -10.0, 10.0)));
    let inputs = vec![a, b, ad, bd, inv, mid, c.beta, c.phi_dot];
    HelperCase {
        record: record("sacc", &inputs),
        layout: vec![false; 4],
        rust: Box::new(|x: &[F]| {
            let c = wmr::OrientableCommand { beta: x[6], phi_dot: x[7], reorient: false };
            let r = wmr::steer::steer_acceleration((x[0], x[1]), (x[2], x[3]), x[4], x[5], &c);
            Answer {
                status: 0,
                values: acceleration_values(&r).iter().map(|v| v.to_f64()).collect(),
                untouched: false,
            }
        }),
        // The held rule (out of line) is the rare path.
        rare: c.phi_dot == F::ZERO,
        inputs,
    }
}

// ---------------------------------------------------------------------------------------
// The acceleration level.

/// The fields of a wheel's accelerations, in the order the driver prints them.
const ACCELERATION_PARTS: [&str; 4] = ["phi_ddot", "beta_dot", "beta_ddot", "roller_phi_ddot"];

fn acceleration_values<F: Scalar>(a: &wmr::WheelAcceleration<F>) -> [F; 4] {
    [a.phi_ddot, a.beta_dot, a.beta_ddot, a.roller_phi_ddot]
}

/// An acceleration-level case: an inverse case and the robot's acceleration.
#[derive(Clone, Debug)]
struct AccelerationCase<F> {
    ik: Ik<F>,
    acceleration: wmr::Acceleration<F>,
}

/// An admissible acceleration from three free numbers, for a velocity in G at heading
/// theta: the full acceleration for full maneuverability, (ax, ay) with alpha left to
/// complete off the fixed axle, and on it a body acceleration (u_dot, v_dot) along the
/// direction eq. (11) leaves free (with eq. 4 differentiated, the acceleration in R is
/// (u_dot - w v, v_dot + w u)), with a free alpha.
fn admissible_acceleration(
    m: &Model,
    theta: f64,
    velocity: &Velocity,
    (a, b, alpha): (f64, f64, f64),
) -> wmr::Acceleration {
    match m.plan.omega {
        Omega::Given => wmr::Acceleration::new(a, b, alpha),
        Omega::Completed { .. } => wmr::Acceleration::linear(a, b),
        Omega::OnAxle { lateral, .. } => {
            let n = lateral.u.hypot(lateral.v);
            let (ud, vd) = (-a * lateral.v / n, a * lateral.u / n);
            let (s, c) = theta.sin_cos();
            let (u, v) = (velocity.vx * c + velocity.vy * s, velocity.vy * c - velocity.vx * s);
            let w = velocity.omega.unwrap_or(0.0);
            let (au, av) = (ud - w * v, vd + w * u);
            wmr::Acceleration::new(au * c - av * s, au * s + av * c, alpha)
        }
    }
}

/// The acceleration-level cases: each inverse case (every class of the velocity level)
/// with, drawn at random, an admissible acceleration, alpha left out, alpha given as
/// the completed one, a full acceleration whatever the robot (contradicts eq. 12
/// differentiated off the axle, eq. 11 differentiated on it), a non-finite component,
/// huge, zero and tiny accelerations.
fn acceleration_cases(
    m: &Model,
    ik: &[Ik<f64>],
    max_exp: f64,
    rng: &mut Rng,
) -> Vec<AccelerationCase<f64>> {
    ik.iter()
        .map(|c| {
            let theta = c.posture.theta;
            let (a, b, alpha) =
                (uniform(rng, -3.0, 3.0), uniform(rng, -3.0, 3.0), uniform(rng, -2.0, 2.0));
            let admissible =
                |k: f64| admissible_acceleration(m, theta, &c.velocity, (k * a, k * b, k * alpha));
            let acceleration = match (rng.uniform() * 20.0) as usize {
                11 => wmr::Acceleration { alpha: None, ..admissible(1.0) },
                12 => {
                    let mut x = admissible(1.0);
                    if let Omega::Completed { .. } = m.plan.omega {
                        let case = AccelerationCase { ik: c.clone(), acceleration: x };
                        let (answer, _) = acceleration_answer(&m.plan, &case);
                        if answer.status == 0 {
                            x.alpha =
                                Some(answer.values[5] * (1.0 + 1e-12 * uniform(rng, -1.0, 1.0)));
                        }
                    }
                    x
                }
                13 => wmr::Acceleration::new(a, b, alpha),
                14 => {
                    let mut x = admissible(1.0);
                    match (rng.uniform() * 3.0) as usize {
                        0 => x.ax = bad(rng),
                        1 => x.ay = bad(rng),
                        _ => x.alpha = Some(bad(rng)),
                    }
                    x
                }
                15 => {
                    // Huge, as the inverse cases' (1e300 or 1.7e308 in double, 1e30 or
                    // 3.3e38 in float): every output finite, or the body acceleration
                    // already overflowing. Not in between, where a sum of finite wheel
                    // accelerations overflows or not by how the finiteness test groups
                    // it (the evaluator wheel by wheel, the derive and the C field by
                    // field).
                    let k = 10f64.powf(max_exp - if rng.uniform() < 0.5 { 8.0 } else { 0.0 });
                    let signs = (a.signum(), b.signum(), alpha.signum());
                    admissible_acceleration(
                        m,
                        theta,
                        &c.velocity,
                        (k * signs.0, k * signs.1, k * signs.2),
                    )
                }
                16 => admissible(0.0),
                17 => admissible(magnitude(rng, -14.0, -8.0)),
                _ => admissible(1.0),
            };
            AccelerationCase { ik: c.clone(), acceleration }
        })
        .collect()
}

/// The Rust model's acceleration level (`eval::inverse_acceleration_into`): the
/// completed velocity and acceleration, the commands, every wheel's accelerations.
fn acceleration_answer<F: Scalar>(
    plan: &Plan<F>,
    case: &AccelerationCase<F>,
) -> (Answer, Option<IkError>) {
    let n = plan.wheels().len();
    let mut out: Vec<WheelCommand<F>> =
        plan.wheels().iter().map(|w| WheelCommand::rest(w.spec.kind, F::ZERO)).collect();
    let mut accelerations = vec![wmr::WheelAcceleration::<F>::ZERO; n];
    let c = &case.ik;
    match eval::inverse_acceleration_into(
        plan,
        &c.posture,
        &c.velocity,
        &case.acceleration,
        &c.angles,
        &mut out[..n],
        &mut accelerations,
    ) {
        Ok((Rates { vx, vy, omega }, a)) => {
            let mut values: Vec<f64> =
                [vx, vy, omega, a.ax, a.ay, a.alpha].iter().map(|x| x.to_f64()).collect();
            values.extend(out.iter().flat_map(flatten).map(Float::to_f64));
            values.extend(accelerations.iter().flat_map(acceleration_values).map(Float::to_f64));
            (Answer { status: 0, values, untouched: false }, None)
        }
        Err(e) => (Answer { status: ik_status(&e), values: vec![], untouched: true }, Some(e)),
    }
}

fn cast_acceleration_case<F: Scalar>(c: &AccelerationCase<f64>) -> AccelerationCase<F> {
    let f = F::from_f64;
    let a = &c.acceleration;
    AccelerationCase {
        ik: cast_ik(&c.ik),
        acceleration: wmr::Acceleration { ax: f(a.ax), ay: f(a.ay), alpha: a.alpha.map(f) },
    }
}

/// The driver's record of an acceleration-level case.
fn acceleration_record<F: Scalar>(r: &Robot, c: &AccelerationCase<F>) -> String {
    let (p, v, a) = (&c.ik.posture, &c.ik.velocity, &c.acceleration);
    let flag = |x: bool| if x { F::ONE } else { F::ZERO };
    let mut xs = vec![p.x, p.y, p.theta, v.vx, v.vy, v.omega.unwrap_or(F::ZERO)];
    xs.push(flag(v.omega.is_some()));
    xs.extend([a.ax, a.ay, a.alpha.unwrap_or(F::ZERO), flag(a.alpha.is_some())]);
    xs.extend(r.steerable().iter().map(|&i| c.ik.angles[i]));
    record("a", &xs)
}

/// The size of the castors' swing terms in an acceleration-level answer: eqs. (17),
/// (18) differentiated multiply a castor's own steering rate beta_dot (the velocity
/// level's) by the beta-derivatives of its forms at (u, v, w), products that can cancel
/// to a small beta_ddot or phi_ddot. Per castor, |beta_dot| times the forms' terms
/// bounded by their coefficients' magnitudes at |u|, |v|, |w| (from the plan's f64
/// numbers); zero on an error.
fn swing_size<F: Scalar>(r: &Robot, c: &AccelerationCase<F>, rust: &Answer) -> f64 {
    if rust.status != 0 {
        return 0.0;
    }
    let (s, co) = c.ik.posture.theta.to_f64().sin_cos();
    let (vx, vy) = (c.ik.velocity.vx.to_f64(), c.ik.velocity.vy.to_f64());
    let (u, v, w) = ((vx * co + vy * s).abs(), (vy * co - vx * s).abs(), rust.values[2].abs());
    let bound = |l: &wmr::plan::TrigLin| {
        let t = |t: &wmr::plan::Trig| t.k.abs() + t.s.abs() + t.c.abs();
        t(&l.u) * u + t(&l.v) * v + t(&l.w) * w
    };
    let commands: usize = r.kinds().iter().map(|&k| parts(k).len()).sum();
    let mut size = 0.0;
    for (i, wp) in r.model.plan.wheels().iter().enumerate() {
        if let wmr::plan::MotionDerivative::Castor { beta_dot_beta, phi_beta, .. } = &wp.derivative
        {
            let rate = rust.values[6 + commands + 4 * i + 1].abs();
            size += rate * (bound(beta_dot_beta) + bound(phi_beta));
        }
    }
    size
}

/// Whether some input of an acceleration case, moved by 1 to 4 ulps, gives the Rust
/// model the C answer.
fn acceleration_explained<F: Scalar>(
    plan: &Plan<F>,
    c: &AccelerationCase<F>,
    answer: &Answer,
    size: f64,
) -> bool {
    let slots = 8 + c.ik.angles.len();
    (0..slots).any(|s| {
        [-4, -3, -2, -1, 1, 2, 3, 4].iter().any(|&k| {
            let mut n = c.clone();
            let (ik, a) = (&mut n.ik, &mut n.acceleration);
            match s {
                0 => ik.posture.theta = ik.posture.theta.nudge(k),
                1 => ik.velocity.vx = ik.velocity.vx.nudge(k),
                2 => ik.velocity.vy = ik.velocity.vy.nudge(k),
                3 => ik.velocity.omega = ik.velocity.omega.map(|w| w.nudge(k)),
                4 => ik.posture.x = ik.posture.x.nudge(k),
                5 => a.ax = a.ax.nudge(k),
                6 => a.ay = a.ay.nudge(k),
                7 => a.alpha = a.alpha.map(|x| x.nudge(k)),
                i => ik.angles[i - 8] = ik.angles[i - 8].nudge(k),
            }
            agree::<F>(answer, &acceleration_answer(plan, &n).0, size)
        })
    })
}

// ---------------------------------------------------------------------------------------
// Motors and encoders.

/// Cases of each of NAME_to_motors and NAME_from_encoders per robot and scalar type.
const MOTOR_CASES: usize = 5_000;

/// A NAME_to_motors case: every wheel's command and every steerable wheel's steering
/// rate (per wheel, file order; others ignored).
#[derive(Clone, Debug)]
struct ToMotors<F> {
    wheels: Vec<WheelCommand<F>>,
    rates: Vec<F>,
}

/// The motor set-points by the Rust model (`eval::motor`, the plan's conversions
/// unfolded), flattened as the driver prints them: per motorized wheel drive, steer,
/// steer_rate; with each value the size of its terms, |k_d phi_dot| + |k_d coupling
/// beta_dot|, |k_s beta| + |k_s zero|, |k_s beta_dot|, from the plan's f64 numbers.
fn motors_rust<F: Scalar>(r: &Robot, plan: &Plan<F>, c: &ToMotors<F>) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for i in r.motorized() {
        let m = eval::motor(&plan.wheels()[i].actuator, &c.wheels[i], c.rates[i]);
        let a = &r.model.plan.wheels()[i].actuator;
        let cmd = &c.wheels[i];
        let phi = cmd.phi_dot().to_f64();
        let rate = cmd.beta_dot().unwrap_or(c.rates[i]).to_f64();
        let beta = cmd.beta().map_or(0.0, Float::to_f64);
        let sizes = [
            (a.drive * phi).abs() + (a.drive * a.coupling * rate).abs(),
            (a.steer * beta).abs() + (a.steer * a.zero).abs(),
            (a.steer * rate).abs(),
        ];
        out.extend([m.drive, m.steer, m.steer_rate].iter().map(|x| x.to_f64()).zip(sizes));
    }
    out
}

/// The readings by the Rust model (`eval::reading_of_motor`, each wheel like its rest
/// command at the description's angle; a wheel without motors reads zero encoders),
/// flattened as the driver prints them, with the size of each value's terms:
/// |zero| + |steer / k_s|, |steer_rate / k_s|, |drive / k_d| + |coupling steer_rate / k_s|.
fn readings_rust<F: Scalar>(r: &Robot, plan: &Plan<F>, e: &[wmr::Motor<F>]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for (i, w) in plan.wheels().iter().enumerate() {
        let like = WheelCommand::rest(w.spec.kind, w.spec.initial_angle);
        let reading = eval::reading_of_motor(&w.actuator, &e[i], like);
        let a = &r.model.plan.wheels()[i].actuator;
        let (drive, steer, rate) =
            (e[i].drive.to_f64(), e[i].steer.to_f64(), e[i].steer_rate.to_f64());
        let (beta_size, rate_size) = if a.steer != 0.0 {
            (a.zero.abs() + (steer / a.steer).abs(), (rate / a.steer).abs())
        } else {
            (0.0, 0.0)
        };
        let phi_size = if a.drive != 0.0 {
            (drive / a.drive).abs()
                + if a.steer != 0.0 { (a.coupling * rate / a.steer).abs() } else { 0.0 }
        } else {
            0.0
        };
        let sizes: &[f64] = match w.spec.kind {
            WheelKind::Fixed => &[phi_size],
            WheelKind::Orientable => &[beta_size, phi_size, 0.0],
            WheelKind::Castor => &[beta_size, rate_size, phi_size],
            WheelKind::Swedish => &[phi_size, 0.0],
        };
        out.extend(flatten(&reading).iter().map(|x| x.to_f64()).zip(sizes.iter().copied()));
    }
    out
}

/// The driver's record of a NAME_to_motors case.
fn motors_record<F: Scalar>(r: &Robot, c: &ToMotors<F>) -> String {
    let mut xs: Vec<F> = c.wheels.iter().flat_map(flatten).collect();
    xs.extend(r.steerable().iter().map(|&i| c.rates[i]));
    record("m", &xs)
}

/// The driver's record of a NAME_from_encoders case: the motorized wheels' encoders.
fn encoders_record<F: Scalar>(r: &Robot, e: &[wmr::Motor<F>]) -> String {
    let xs: Vec<F> =
        r.motorized().iter().flat_map(|&i| [e[i].drive, e[i].steer, e[i].steer_rate]).collect();
    record("e", &xs)
}

/// The to_motors cases, in f64: the inverse solutions with random steering rates,
/// random commands, huge ones, and standstill at the encoders' zero (every rate zero,
/// every angle the zero's: set-points exactly zero). No non-finite values: the
/// conversions test nothing, and a term with a zero coefficient (no coupling, no
/// motor), which the derive and the C drop, the evaluator multiplies by zero, the same
/// on finite inputs only.
fn motor_cases(
    r: &Robot,
    solutions: &[(f64, Vec<WheelCommand<f64>>)],
    max_exp: f64,
    rng: &mut Rng,
) -> Vec<ToMotors<f64>> {
    let n = r.model.plan.wheels().len();
    assert!(!solutions.is_empty());
    (0..MOTOR_CASES)
        .map(|case| {
            let mut wheels = solutions[case % solutions.len()].1.clone();
            let mut rates: Vec<f64> = (0..n).map(|_| uniform(rng, -3.0, 3.0)).collect();
            match case % 10 {
                0..=5 => {}
                6 | 7 => {
                    for c in &mut wheels {
                        let mut x: Vec<f64> =
                            flatten(c).iter().map(|_| uniform(rng, -30.0, 30.0)).collect();
                        if c.kind() == WheelKind::Orientable {
                            x[2] = 0.0;
                        }
                        *c = unflatten(c.kind(), &x);
                    }
                }
                8 => {
                    let k = 10f64.powf(max_exp - 8.0);
                    for c in &mut wheels {
                        let mut x = flatten(c);
                        let flag = usize::from(c.kind() == WheelKind::Orientable);
                        let last = x.len() - flag;
                        for v in &mut x[..last] {
                            *v = magnitude(rng, -3.0, 0.0) * k;
                        }
                        *c = unflatten(c.kind(), &x);
                    }
                    rates.iter_mut().for_each(|v| *v = magnitude(rng, -3.0, 0.0) * k);
                }
                _ => {
                    for (c, w) in wheels.iter_mut().zip(r.model.plan.wheels()) {
                        *c = WheelCommand::rest(c.kind(), w.actuator.zero);
                    }
                    rates.iter_mut().for_each(|v| *v = 0.0);
                }
            }
            ToMotors { wheels, rates }
        })
        .collect()
}

/// The from_encoders cases, in f64: the set-points of the to_motors cases (consistent
/// encoders), random encoder values of a few thousand counts, huge ones, zeros. Wheels
/// without motors read zero.
fn encoder_cases(
    r: &Robot,
    motors: &[ToMotors<f64>],
    max_exp: f64,
    rng: &mut Rng,
) -> Vec<Vec<wmr::Motor<f64>>> {
    let plan = &r.model.plan;
    let n = plan.wheels().len();
    let motorized = r.motorized();
    (0..MOTOR_CASES)
        .map(|case| {
            let c = &motors[case % motors.len()];
            let mut e: Vec<wmr::Motor<f64>> = (0..n)
                .map(|i| eval::motor(&plan.wheels()[i].actuator, &c.wheels[i], c.rates[i]))
                .collect();
            let mut each = |f: &mut dyn FnMut(&mut Rng) -> f64| {
                for &i in &motorized {
                    e[i] = wmr::Motor { drive: f(rng), steer: f(rng), steer_rate: f(rng) };
                }
            };
            match case % 10 {
                0..=5 => {}
                6 | 7 => each(&mut |rng| uniform(rng, -5000.0, 5000.0)),
                8 => {
                    let k = 10f64.powf(max_exp - 8.0);
                    each(&mut |rng| magnitude(rng, -3.0, 0.0) * k);
                }
                _ => each(&mut |_| 0.0),
            }
            for (i, m) in e.iter_mut().enumerate() {
                if !motorized.contains(&i) {
                    *m = wmr::Motor::default();
                }
            }
            e
        })
        .collect()
}

fn cast_motors<F: Scalar>(c: &ToMotors<f64>) -> ToMotors<F> {
    let wheels = c
        .wheels
        .iter()
        .map(|w| {
            unflatten(w.kind(), &flatten(w).iter().map(|&x| F::from_f64(x)).collect::<Vec<F>>())
        })
        .collect();
    ToMotors { wheels, rates: c.rates.iter().map(|&x| F::from_f64(x)).collect() }
}

fn cast_encoders<F: Scalar>(e: &[wmr::Motor<f64>]) -> Vec<wmr::Motor<F>> {
    let f = F::from_f64;
    e.iter()
        .map(|m| wmr::Motor { drive: f(m.drive), steer: f(m.steer), steer_rate: f(m.steer_rate) })
        .collect()
}

/// The driver's values against the Rust model's: each equal (NaN to NaN), or within
/// the tolerance of its own size, |c - r| <= TOL (|r| + size). Returns the largest
/// |c - r| / (|r| + size) of the finite ones.
fn motor_agree<F: Scalar>(what: &str, c: &Answer, rust: &[(f64, f64)]) -> f64 {
    assert_eq!(c.status, 0, "{what}");
    assert_eq!(c.values.len(), rust.len(), "{what}: the number of values");
    let mut worst = 0f64;
    for (k, (a, &(b, size))) in c.values.iter().zip(rust).enumerate() {
        if *a == b || (a.is_nan() && b.is_nan()) {
            continue;
        }
        let rel = (a - b).abs() / (b.abs() + size);
        assert!(rel <= F::TOL, "{what}, value {k}: C {a:e}, Rust {b:e} (size {size:e}): {c:?}");
        worst = worst.max(rel);
    }
    worst
}

// ---------------------------------------------------------------------------------------
// The run.

/// What one robot's run found.
#[derive(Default)]
struct Tally {
    /// Per status, inverse and forward answers seen.
    ik: BTreeMap<i32, usize>,
    fk: BTreeMap<i32, usize>,
    helpers: usize,
    /// Per status, acceleration-level answers seen.
    acc: BTreeMap<i32, usize>,
    /// The largest |C - Rust| / (1 + |Rust| + size) of the agreeing acceleration-level
    /// answers (the tolerance is 1e-12 or 1e-5 of it).
    worst_acc: f64,
    /// NAME_to_motors and NAME_from_encoders cases, and the largest relative difference
    /// of each.
    motor_cases: usize,
    worst_motors: f64,
    worst_encoders: f64,
    /// Per helper, the calls that reach the rare path they were built for (the
    /// robot-wide flip turning a wheel, the held rule of the acceleration level).
    rare: BTreeMap<String, usize>,
    /// Inverse cases whose answer the robot-wide flip decision changed (the Rust model
    /// with and without it).
    flipped: usize,
    /// Inverse and forward cases excluded as ulp-level branch flips.
    excluded: usize,
    /// Helper calls excluded likewise (their inputs crowd the thresholds on purpose:
    /// zero and rounding-level contact velocities, equidistant branches).
    excluded_helpers: usize,
}

/// Two descriptions besides the catalogue: a skid-steer base (its virtual axle fixes
/// omega, the ICR model) and wheels named after C and C++ keywords (their fields get a
/// `_`).
const EXTRA: &[(&str, &str)] = &[
    (
        "skid",
        "name: skid
angles: degrees
skid_steer: {icr_factor: 1.5}
wheels:
  - {name: fl, kind: fixed, position: {x: 0.3, y: 0.3}, beta: 90, radius: 0.1}
  - {name: fr, kind: fixed, position: {x: 0.3, y: -0.3}, beta: 270, radius: 0.1}
  - {name: rl, kind: fixed, position: {x: -0.3, y: 0.3}, beta: 90, radius: 0.1}
  - {name: rr, kind: fixed, position: {x: -0.3, y: -0.3}, beta: -90, radius: 0.1}
",
    ),
    (
        "keywords",
        "name: keywords
wheels:
  - {name: class, kind: orientable, position: {x: 0.3, y: 0.2}, radius: 0.05}
  - {name: int, kind: orientable, position: {x: -0.3, y: -0.2}, radius: 0.05, steering_range: [-2, 2]}
  - {name: new, kind: castor, position: {x: -0.3, y: 0.25}, offset: 0.04, radius: 0.04, driven: true}
",
    ),
];

/// Every catalogue and test robot, and [`EXTRA`] (written into `dir`).
fn robots(dir: &Path) -> Vec<Robot> {
    let mut all = common::catalogue();
    for (stem, text) in EXTRA {
        let path = dir.join(format!("{stem}.yaml"));
        std::fs::write(&path, text).unwrap();
        let model = Model::load(&path).unwrap_or_else(|e| panic!("{stem}: {e}"));
        all.push((path, model));
    }
    all.into_iter()
        .map(|(path, model)| {
            let stem = path.file_stem().unwrap().to_string_lossy().to_string();
            let fields = model
                .plan
                .wheels()
                .iter()
                .map(|w| wmr_codegen::c::field_name(w.name.as_str()))
                .collect();
            Robot { stem, path, model, fields }
        })
        .collect()
}

/// Generates the header through the command line into `dir`, as NAME.h.
fn generate(r: &Robot, float: &str, prefix: &str, dir: &Path) -> String {
    let file = r.path.to_string_lossy().to_string();
    let out = wmr(&[
        "generate",
        &file,
        "--lang",
        "c",
        "--float",
        float,
        "--prefix",
        prefix,
        "--out",
        &dir.to_string_lossy(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let path = dir.join(format!("{prefix}.h"));
    assert_eq!(String::from_utf8_lossy(&out.stdout), format!("wrote {}\n", path.display()));
    std::fs::read_to_string(path).expect("the header")
}

/// Runs a robot's driver in scalar type F and compares every answer with the model's.
fn run<F: Scalar + 'static>(r: &Robot, dir: &Path, sanitize: bool, cases: usize) -> Tally {
    let prefix = format!("{}_{}", r.stem, F::NAME);
    let header = generate(r, F::NAME, &prefix, dir);
    let helpers = Helpers::of(&header, &prefix);
    let src = dir.join(format!("{prefix}_driver.c"));
    std::fs::write(&src, driver_source::<F>(r, &prefix, helpers)).unwrap();
    let bin = dir.join(format!("{prefix}_driver{}", if sanitize { "_san" } else { "" }));
    let cxx_bin = dir.join(format!("{prefix}_driver_cxx"));
    let (src_s, bin_s) = (src.to_string_lossy().to_string(), bin.to_string_lossy().to_string());
    if sanitize {
        let mut args: Vec<&str> = C_FLAGS.to_vec();
        args.extend(["-O1", "-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all"]);
        args.extend(["-o", &bin_s, &src_s, "-lm"]);
        compile(false, &args);
    } else {
        // The driver's object, without any global or static data, linked; then the
        // same source as C++17, compiled, checked and linked alike, run below on the
        // same records (its answers must be the C driver's byte for byte). The driver
        // is written in the common subset of C99 and C++17 (no designated initializer,
        // compound literal, implicit conversion from void * or other C-only construct),
        // so nothing is rewritten for C++: C++ code includes the header and calls its
        // functions as the C code does.
        for (cxx, out) in [(false, &bin), (true, &cxx_bin)] {
            let obj = dir.join(format!("{prefix}{}.o", if cxx { "_cxx" } else { "" }));
            let (obj_s, out_s) =
                (obj.to_string_lossy().to_string(), out.to_string_lossy().to_string());
            let mut args: Vec<&str> = if cxx { CXX_FLAGS } else { C_FLAGS }.to_vec();
            args.extend(["-O2", "-c", "-o", &obj_s]);
            args.extend(if cxx { &["-x", "c++"][..] } else { &[] });
            args.push(&src_s);
            compile(cxx, &args);
            let nm = Command::new("nm").arg(&obj).output().expect("nm runs");
            let data: Vec<String> = String::from_utf8_lossy(&nm.stdout)
                .lines()
                .filter(|l| l.split_whitespace().nth(1).is_some_and(|t| "bBdDcCgGsS".contains(t)))
                .map(str::to_string)
                .collect();
            assert!(data.is_empty(), "{prefix} ({}): data symbols {data:?}", compiler(cxx));
            compile(cxx, &["-o", &out_s, &obj_s, "-lm"]);
        }
    }

    let model = &r.model;
    let plan: Plan<F> = F::plan(&model.plan);
    let mut rng = Rng::new(0xC0DE ^ (r.stem.len() as u64 * 7919) ^ u64::from(sanitize));
    let ik64: Vec<Ik<f64>> =
        ik_cases(model, F::MAX_EXP, &mut rng).into_iter().take(cases).collect();
    let ik: Vec<Ik<F>> = ik64.iter().map(cast_ik).collect();
    let ik_rust: Vec<(Answer, Option<IkError>)> = ik.iter().map(|c| ik_answer(&plan, c)).collect();
    // Where the robot decides the flips, how many answers that decision changed.
    let flipped = if plan.flip == Flip::Robot {
        let per_wheel = Plan { flip: Flip::PerWheel, ..plan.clone() };
        ik.iter().zip(&ik_rust).filter(|(c, (a, _))| ik_answer(&per_wheel, c).0 != *a).count()
    } else {
        0
    };
    // Forward cases from the (f64) solutions.
    let solutions: Vec<(f64, Vec<WheelCommand<f64>>)> = ik64
        .iter()
        .filter_map(|c| {
            let n = model.plan.wheels().len();
            let mut out: Vec<WheelCommand<f64>> =
                model.plan.wheels().iter().map(|w| WheelCommand::rest(w.spec.kind, 0.0)).collect();
            eval::inverse_into(&model.plan, &c.posture, &c.velocity, &c.angles, &mut out[..n])
                .ok()
                .filter(|_| out.iter().all(|w| w.is_finite()) && c.velocity.vx.abs() < 1e10)
                .map(|_| (c.posture.theta, out))
        })
        .collect();
    let fk: Vec<Fk<F>> =
        fk_cases(model, &solutions, F::MAX_EXP, &mut rng).iter().take(cases).map(cast_fk).collect();
    let fk_rust: Vec<(Answer, Option<FkError>)> = fk.iter().map(|c| fk_answer(&plan, c)).collect();
    let hc = helper_cases::<F>(helpers, &mut rng);
    let mc64 = motor_cases(r, &solutions, F::MAX_EXP, &mut rng);
    let ec: Vec<Vec<wmr::Motor<F>>> =
        encoder_cases(r, &mc64, F::MAX_EXP, &mut rng).iter().map(|e| cast_encoders(e)).collect();
    let mc: Vec<ToMotors<F>> = mc64.iter().map(cast_motors).collect();
    let ac: Vec<AccelerationCase<F>> = acceleration_cases(model, &ik64, F::MAX_EXP, &mut rng)
        .iter()
        .map(cast_acceleration_case)
        .collect();

    let mut input = String::new();
    for c in &ik {
        input.push_str(&ik_record(r, c));
        input.push('\n');
    }
    for c in &fk {
        input.push_str(&fk_record(c));
        input.push('\n');
    }
    for c in &hc {
        input.push_str(&c.record);
        input.push('\n');
    }
    for c in &mc {
        input.push_str(&motors_record(r, c));
        input.push('\n');
    }
    for e in &ec {
        input.push_str(&encoders_record(r, e));
        input.push('\n');
    }
    for c in &ac {
        input.push_str(&acceleration_record(r, c));
        input.push('\n');
    }
    let input_path = dir.join(format!("{prefix}_input.txt"));
    std::fs::write(&input_path, input).unwrap();
    let text = run_driver(&bin, &input_path, &prefix);
    if !sanitize {
        let cxx_text = run_driver(&cxx_bin, &input_path, &format!("{prefix} (C++)"));
        // Byte for byte: every status, bit pattern and message (measured identical for
        // every robot in both types with gcc and g++ 12; the header calls the float
        // functions by their C names, sinf, sqrtf, so C++'s overloads choose nothing).
        if text != cxx_text {
            let (i, (c, cxx)) = text
                .lines()
                .zip(cxx_text.lines())
                .enumerate()
                .find(|(_, (a, b))| a != b)
                .unwrap_or((0, ("(a prefix of the other)", "")));
            panic!(
                "{prefix}: the C++ driver answers otherwise than the C one, first at line {i}:\nC   {c}\nC++ {cxx}\n({} and {} lines)",
                text.lines().count(),
                cxx_text.lines().count()
            );
        }
    }
    let mut lines = text.lines();

    // strerror: every class has its message; MISSING_OMEGA's is the Rust one.
    let mut messages = BTreeMap::new();
    for s in 0..=9 {
        let line = lines.next().expect("strerror line");
        let rest = line.strip_prefix(&format!("E {s} ")).expect("strerror record");
        messages.insert(s, rest.to_string());
    }
    assert_eq!(messages[&0], "no error");
    assert_eq!(messages[&9], "unknown status");
    let distinct: std::collections::BTreeSet<&String> = messages.values().collect();
    assert_eq!(distinct.len(), 10, "{messages:?}");

    check_info(r, &mut lines);

    let mut tally = Tally { flipped, ..Tally::default() };
    let scale = model.plan.scale;
    let mut ik_layout = vec![false; 3];
    for k in r.kinds() {
        ik_layout.extend(parts(k).iter().map(|(_, f)| *f));
    }
    // Then the sensed angles after NAME_remember.
    ik_layout.extend(r.steerable().iter().map(|_| false));
    for (i, (c, (rust, err))) in ik.iter().zip(&ik_rust).enumerate() {
        let answer = parse_answer::<F>(lines.next().expect("an inverse answer"), &ik_layout);
        let v = &c.velocity;
        let size = v.vx.to_f64().abs()
            + v.vy.to_f64().abs()
            + rust.values.get(2).map_or(0.0, |w| w.abs()) * scale;
        if !agree::<F>(&answer, rust, size) {
            assert!(
                ik_explained(&plan, c, &answer, size),
                "{prefix} inverse case {i}: C {answer:?}\nRust {rust:?} ({err:?})\ninputs {c:?}"
            );
            eprintln!("{prefix}: inverse case {i} excluded: C {answer:?}, Rust {rust:?}");
            tally.excluded += 1;
        }
        if let Some(IkError::MissingOmega(m)) = err {
            assert_eq!(&messages[&2], m, "{prefix}: the missing omega message");
            assert_eq!(*m, missing_omega_message(model.plan.robot_type, model.plan.axle));
        }
        if let Some(e @ IkError::OmegaContradicts { constraint, .. }) = err {
            let phrase = format!("contradicts the sliding constraint of {constraint} (eq. 12)");
            assert!(e.to_string().contains(&phrase) && messages[&3].contains(&phrase));
        }
        if let Some(e @ IkError::LateralVelocity { constraint, .. }) = err {
            let phrase = format!(
                "the origin of R is on the axle of {constraint}, so it cannot move along that axle (eq. 11)"
            );
            assert!(e.to_string().contains(&phrase) && messages[&4].contains(&phrase));
        }
        *tally.ik.entry(answer.status).or_default() += 1;
    }
    let fk_layout = vec![false; 4];
    for (i, (c, (rust, err))) in fk.iter().zip(&fk_rust).enumerate() {
        let answer = parse_answer::<F>(lines.next().expect("a forward answer"), &fk_layout);
        let size = rust.values.iter().take(2).map(|x| x.abs()).sum::<f64>()
            + rust.values.get(2).map_or(0.0, |w| w.abs()) * scale
            + rust.values.get(3).copied().unwrap_or(0.0);
        if !agree::<F>(&answer, rust, size) {
            assert!(
                fk_explained(&plan, c, &answer, size),
                "{prefix} forward case {i}: C {answer:?}\nRust {rust:?} ({err:?})\ninputs {c:?}"
            );
            eprintln!("{prefix}: forward case {i} excluded: C {answer:?}, Rust {rust:?}");
            tally.excluded += 1;
        }
        *tally.fk.entry(answer.status).or_default() += 1;
    }
    for (i, c) in hc.iter().enumerate() {
        let answer = parse_answer::<F>(lines.next().expect("a helper answer"), &c.layout);
        let rust = (c.rust)(&c.inputs);
        let size = c.inputs.iter().map(|x| x.to_f64().abs()).filter(|x| x.is_finite()).sum::<f64>();
        if !agree::<F>(&answer, &rust, size) {
            // An input a few ulps away, or for the steering rules the contact direction
            // (a, b) turned by a few ulps of its angle: what an ulp of atan2 in one
            // library and not the other amounts to.
            let steering =
                ["free ", "two ", "narrow ", "wide "].iter().any(|t| c.record.starts_with(t));
            let explained = (0..c.inputs.len() + usize::from(steering)).any(|s| {
                [-4, -3, -2, -1, 1, 2, 3, 4].iter().any(|&k| {
                    let mut x = c.inputs.clone();
                    if s < c.inputs.len() {
                        x[s] = x[s].nudge(k);
                    } else {
                        let (a, b) = (x[0].to_f64(), x[1].to_f64());
                        let d = f64::from(k) * F::EPSILON.to_f64() * a.atan2(b).abs().max(1.0);
                        x[0] = F::from_f64(a * d.cos() + b * d.sin());
                        x[1] = F::from_f64(b * d.cos() - a * d.sin());
                    }
                    agree::<F>(&answer, &(c.rust)(&x), size)
                })
            });
            assert!(
                explained,
                "{prefix} helper case {i} `{}`: C {answer:?}, Rust {rust:?}",
                c.record
            );
            eprintln!("{prefix}: helper case {i} excluded: C {answer:?}, Rust {rust:?}");
            tally.excluded_helpers += 1;
        }
        tally.helpers += 1;
        if c.rare {
            *tally.rare.entry(c.record.split(' ').next().unwrap_or("").to_string()).or_default() +=
                1;
        }
    }
    let motor_layout = vec![false; 3 * r.motorized().len()];
    for (i, c) in mc.iter().enumerate() {
        let answer = parse_answer::<F>(lines.next().expect("a motors answer"), &motor_layout);
        let worst = motor_agree::<F>(
            &format!("{prefix} to_motors case {i}"),
            &answer,
            &motors_rust(r, &plan, c),
        );
        tally.worst_motors = tally.worst_motors.max(worst);
        tally.motor_cases += 1;
    }
    let mut reading_layout = Vec::new();
    for k in r.kinds() {
        reading_layout.extend(parts(k).iter().map(|(_, f)| *f));
    }
    for (i, e) in ec.iter().enumerate() {
        let answer = parse_answer::<F>(lines.next().expect("an encoders answer"), &reading_layout);
        let rust = readings_rust(r, &plan, e);
        let worst = motor_agree::<F>(&format!("{prefix} from_encoders case {i}"), &answer, &rust);
        tally.worst_encoders = tally.worst_encoders.max(worst);
    }
    let mut acc_layout = vec![false; 6];
    for k in r.kinds() {
        acc_layout.extend(parts(k).iter().map(|(_, f)| *f));
    }
    acc_layout.extend(std::iter::repeat_n(false, 4 * r.kinds().len()));
    for (i, c) in ac.iter().enumerate() {
        let answer = parse_answer::<F>(lines.next().expect("an acceleration answer"), &acc_layout);
        let (rust, err) = acceleration_answer(&plan, c);
        let (v, a) = (&c.ik.velocity, &c.acceleration);
        let omega = rust.values.get(2).map_or(0.0, |w| w.abs());
        let linear = v.vx.to_f64().abs() + v.vy.to_f64().abs();
        // The velocity's size, the acceleration's, the centripetal part omega |v|, and
        // the castors' swing terms.
        let size = linear
            + omega * scale
            + a.ax.to_f64().abs()
            + a.ay.to_f64().abs()
            + rust.values.get(5).map_or(0.0, |x| x.abs()) * scale
            + omega * linear
            + swing_size(r, c, &rust);
        if agree::<F>(&answer, &rust, size) {
            for (x, y) in answer.values.iter().zip(&rust.values) {
                if x.is_finite() && y.is_finite() {
                    tally.worst_acc = tally.worst_acc.max((x - y).abs() / (1.0 + y.abs() + size));
                }
            }
        } else {
            assert!(
                acceleration_explained(&plan, c, &answer, size),
                "{prefix} acceleration case {i}: C {answer:?}\nRust {rust:?} ({err:?})\ninputs {c:?}"
            );
            eprintln!("{prefix}: acceleration case {i} excluded: C {answer:?}, Rust {rust:?}");
            tally.excluded += 1;
        }
        if let Some(IkError::MissingAlpha(m)) = err {
            assert_eq!(&messages[&6], m, "{prefix}: the missing alpha message");
        }
        if let Some(e @ IkError::AlphaContradicts { constraint, .. }) = err {
            let phrase = format!(
                "contradicts the sliding constraint of {constraint} (eq. 12 differentiated)"
            );
            assert!(e.to_string().contains(&phrase) && messages[&7].contains(&phrase));
        }
        if let Some(e @ IkError::LateralAcceleration { constraint, .. }) = err {
            let phrase = format!(
                "the origin of R is on the axle of {constraint}, so its velocity stays along the rolling direction (eq. 11 differentiated): across it the acceleration must be omega times the speed"
            );
            assert!(e.to_string().contains(&phrase) && messages[&8].contains(&phrase));
        }
        *tally.acc.entry(answer.status).or_default() += 1;
    }
    assert_eq!(lines.next(), None, "{prefix}: more answers than cases");
    tally
}

/// Runs a driver on the records in `input`; what it prints.
fn run_driver(bin: &Path, input: &Path, what: &str) -> String {
    let out = Command::new(bin)
        .stdin(Stdio::from(std::fs::File::open(input).unwrap()))
        .output()
        .expect("the driver runs");
    assert!(
        out.status.success(),
        "{what} driver: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("ASCII")
}

/// The driver's robot info lines against the model: the constants, each wheel's
/// `NAME_wheel_info_of` (false past the last), the wheel index enum.
fn check_info<'a>(r: &Robot, lines: &mut impl Iterator<Item = &'a str>) {
    let plan = &r.model.plan;
    let t = plan.robot_type;
    let axle = match plan.axle {
        wmr::AxleCase::NoFixedWheel => 0,
        wmr::AxleCase::OnAxle => 1,
        wmr::AxleCase::OffAxle => 2,
    };
    let n = plan.wheels().len();
    let info = format!(
        "I {} {n} {} {} {} {} {axle} {} {}",
        r.model.description.name,
        t.number(),
        t.mobility(),
        t.steerability(),
        t.maneuverability(),
        plan.tracking.references,
        plan.scale.hex()
    );
    assert_eq!(lines.next(), Some(info.as_str()), "{}", r.stem);
    for w in plan.wheels() {
        let spec = &w.spec;
        let (lo, hi) = spec.steering_range.unwrap_or((0.0, 0.0));
        let b = |x: bool| u8::from(x);
        let line = format!(
            "W {}|{}|{}|{}|{}|{}| {} {} {} {} {}",
            w.name,
            spec.kind.as_str(),
            wmr::Equations(w.equations),
            b(spec.driven),
            b(spec.steered),
            b(spec.steering_range.is_some()),
            lo.hex(),
            hi.hex(),
            spec.initial_angle.hex(),
            spec.position.0.hex(),
            spec.position.1.hex()
        );
        assert_eq!(lines.next(), Some(line.as_str()), "{}", r.stem);
    }
    assert_eq!(lines.next(), Some("W none"), "{}", r.stem);
    let indices: String = (0..n).map(|i| format!(" {i}")).collect();
    assert_eq!(lines.next(), Some(format!("N{indices}").as_str()), "{}", r.stem);
}

/// Per robot and scalar type, every class the plan can return, returned.
fn check_classes(r: &Robot, float: &str, t: &Tally, singular: bool) {
    let plan = &r.model.plan;
    let name = format!("{} ({float})", r.stem);
    let ik = |s: i32| t.ik.get(&s).copied().unwrap_or(0);
    let fk = |s: i32| t.fk.get(&s).copied().unwrap_or(0);
    assert!(ik(0) > CASES / 2, "{name}: {:?}", t.ik);
    assert!(ik(1) > 0 && fk(1) > 0, "{name}: NON_FINITE {:?} {:?}", t.ik, t.fk);
    assert!(fk(0) > CASES / 2, "{name}: {:?}", t.fk);
    match plan.omega {
        Omega::Completed { .. } => {
            assert!(ik(3) > 0, "{name}: OMEGA_CONTRADICTS {:?}", t.ik);
            assert_eq!(ik(2) + ik(4), 0, "{name}: {:?}", t.ik);
        }
        Omega::OnAxle { .. } => assert!(ik(2) > 0 && ik(4) > 0, "{name}: {:?}", t.ik),
        Omega::Given => {
            assert!(ik(2) > 0, "{name}: MISSING_OMEGA {:?}", t.ik);
            assert_eq!(ik(3) + ik(4), 0, "{name}: {:?}", t.ik);
        }
    }
    if singular {
        assert!(fk(5) > 0, "{name}: SINGULAR {:?}", t.fk);
    }
    // The acceleration level: mostly answered, every class its plan can return.
    let acc = |s: i32| t.acc.get(&s).copied().unwrap_or(0);
    assert!(acc(0) > CASES / 2 && acc(1) > 0, "{name}: acceleration {:?}", t.acc);
    match plan.omega {
        Omega::Completed { .. } => {
            assert!(acc(7) > 0, "{name}: ALPHA_CONTRADICTS {:?}", t.acc);
            assert_eq!(acc(6) + acc(8), 0, "{name}: {:?}", t.acc);
        }
        Omega::OnAxle { .. } => assert!(acc(6) > 0 && acc(8) > 0, "{name}: {:?}", t.acc),
        Omega::Given => {
            assert!(acc(6) > 0, "{name}: MISSING_ALPHA {:?}", t.acc);
            assert_eq!(acc(7) + acc(8), 0, "{name}: {:?}", t.acc);
        }
    }
    if plan.flip == Flip::Robot {
        // The cases reach the robot-wide flip decision, through the inverse and directly.
        assert!(t.flipped > 0, "{name}: no inverse case flipped by the robot");
        let flips = t.rare.get("flip").copied().unwrap_or(0);
        assert!(flips * 20 >= HELPER_CASES, "{name}: {flips} flip calls");
    }
    if plan.wheels().iter().any(|w| w.spec.kind == WheelKind::Orientable) {
        // The held rule of the acceleration level, called directly.
        let held = t.rare.get("sacc").copied().unwrap_or(0);
        assert!(held * 50 >= HELPER_CASES, "{name}: {held} held calls");
    }
    // Ulp-level branch flips are rare.
    assert!(t.excluded * 1000 <= 2 * CASES, "{name}: {} cases excluded", t.excluded);
    assert!(t.excluded_helpers * 50 <= t.helpers, "{name}: {} calls excluded", t.excluded_helpers);
}

#[test]
fn c_controllers_agree_with_the_rust_model() {
    let dir = scratch("agree");
    let (mut excluded, mut excluded_helpers, mut calls) = (0, 0, 0);
    let (mut worst_acc, mut worst_acc32) = (0f64, 0f64);
    let mut classes: BTreeMap<i32, usize> = BTreeMap::new();
    let mut kinds_of_branch = std::collections::BTreeSet::new();
    let all = robots(&dir);
    assert!(all.len() >= 18, "every catalogue and test robot, and the extra two");
    let keywords = all.iter().find(|r| r.stem == "keywords").unwrap();
    assert_eq!(keywords.fields, ["class_", "int_", "new_"]);
    assert!(all.iter().any(|r| r.model.plan.skid_steer));
    for r in &all {
        for w in r.model.plan.wheels() {
            if let Motion::Orientable { branch, .. } = w.motion {
                kinds_of_branch.insert(match branch {
                    Branch::Free => "free",
                    Branch::TwoQuadrant => "two-quadrant",
                    Branch::Narrow { .. } => "narrow",
                    Branch::Wide { .. } => "wide",
                });
            }
        }
        let singular = !singular_configs(&r.model).is_empty();
        let t = run::<f64>(r, &dir, false, CASES);
        check_classes(r, "double", &t, singular);
        let t32 = run::<f32>(r, &dir, false, CASES);
        check_classes(r, "float", &t32, singular);
        worst_acc = worst_acc.max(t.worst_acc);
        worst_acc32 = worst_acc32.max(t32.worst_acc);
        for t in [&t, &t32] {
            excluded += t.excluded;
            excluded_helpers += t.excluded_helpers;
            calls += t.helpers;
            for (s, n) in t.ik.iter().chain(&t.fk).chain(&t.acc) {
                *classes.entry(*s).or_default() += n;
            }
        }
        eprintln!(
            "{}: inverse {:?}, forward {:?}, acceleration {:?}; float inverse {:?}, forward {:?}, acceleration {:?}; {} helper calls; flipped by the robot {} + {} cases, {} + {} calls; excluded {} + {} cases, {} + {} calls; motors {} + {} cases each way, worst relative {:.1e} {:.1e} (to), {:.1e} {:.1e} (from)",
            r.stem,
            t.ik,
            t.fk,
            t.acc,
            t32.ik,
            t32.fk,
            t32.acc,
            t.helpers + t32.helpers,
            t.flipped,
            t32.flipped,
            t.rare.get("flip").copied().unwrap_or(0),
            t32.rare.get("flip").copied().unwrap_or(0),
            t.excluded,
            t32.excluded,
            t.excluded_helpers,
            t32.excluded_helpers,
            t.motor_cases,
            t32.motor_cases,
            t.worst_motors,
            t32.worst_motors,
            t.worst_encoders,
            t32.worst_encoders
        );
    }
    eprintln!(
        "every robot: statuses {classes:?}; excluded as ulp-level differences: {excluded} cases, {excluded_helpers} of {calls} helper calls; acceleration level, worst relative difference {worst_acc:.1e} (double), {worst_acc32:.1e} (float)"
    );
    assert_eq!(kinds_of_branch.len(), 4, "every steering rule is exercised: {kinds_of_branch:?}");
    for s in 0..=8 {
        assert!(classes.get(&s).is_some_and(|&n| n > 0), "status {s} never returned: {classes:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The full 10 000 cases of each kind in both types (other seeds than the test above),
/// under AddressSanitizer and UndefinedBehaviorSanitizer. Measured on the 2-core host
/// (gcc 12, 19 robots, three runs each, alternated): this test alone took 38-41 s with
/// 2 000 (double) and 1 000 (float) cases and takes 55-56 s with 10 000; the whole file,
/// its tests in parallel, 54-62 s before and 63-69 s after, the C++ builds and runs
/// above included (88-106 s and 104-120 s while other work kept both cores busy):
/// within the 30 s this was allowed to cost, so the count was not cut.
#[test]
fn c_drivers_run_clean_under_address_and_undefined_behaviour_sanitizers() {
    let dir = scratch("sanitize");
    for r in robots(&dir) {
        run::<f64>(&r, &dir, true, CASES);
        run::<f32>(&r, &dir, true, CASES);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// NAME_to_motors and NAME_from_encoders in the motors' units, against values computed
/// here from the descriptions' gear ratios and units: the swerve's MK4i modules (drive
/// 6.75:1 and steering 150/7:1 in Falcon counts, 2048 per motor revolution, zero at
/// beta = 90 degrees, coupling (50/14) / 6.75 wheel revolutions per steering
/// revolution) and the car (rear hub motors 10:1 in rpm, steering column 16:1 in
/// degrees from straight ahead).
#[test]
fn c_motor_conversions_in_the_motors_units() {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};
    let dir = scratch("motors");
    // (robot, C statements setting the inputs, the outputs printed, their values here)
    let counts = 2048.0;
    let (ratio_d, ratio_s, coupling) = (6.75, 150.0 / 7.0, (50.0 / 14.0) / 6.75);
    let (k_d, k_s) = (ratio_d * counts / TAU, ratio_s * counts / TAU);
    let swerve_beta = FRAC_PI_2 + 0.5;
    let swerve = (
        "swerve",
        format!(
            "c.front_left.beta = {swerve_beta:?};\n    c.front_left.phi_dot = 10.0;\n    rates.front_left = 2.0;\n    e.front_left.drive = {:?};\n    e.front_left.steer = {:?};\n    e.front_left.steer_rate = {:?};\n",
            ratio_d * counts,
            ratio_s * counts / 4.0,
            ratio_s * counts
        ),
        [
            "m.front_left.drive",
            "m.front_left.steer",
            "m.front_left.steer_rate",
            "r.front_left.phi_dot",
            "r.front_left.beta",
        ],
        [
            // 10 rad/s of the wheel less the coupling's share of 2 rad/s of steering.
            k_d * (10.0 - coupling * 2.0),
            // Half a radian past the zero, in counts.
            k_s * 0.5,
            k_s * 2.0,
            // One wheel revolution a second from the drive, and one steering revolution
            // a second, which turns the wheel by the coupling too.
            TAU * (1.0 + coupling),
            // A quarter turn of the wheel past the zero at 90 degrees.
            PI,
        ],
    );
    let rpm = 60.0 / TAU;
    let deg = 180.0 / PI;
    let car = (
        "car",
        format!(
            "c.rear_left.phi_dot = 10.0;\n    c.front_left.beta = {:?};\n    rates.front_left = 0.1;\n    e.rear_left.drive = 1000.0;\n    e.front_left.steer = -320.0;\n",
            FRAC_PI_2 + 10.0 / deg
        ),
        [
            "m.rear_left.drive",
            "m.front_left.steer",
            "m.front_left.steer_rate",
            "r.rear_left.phi_dot",
            "r.front_left.beta",
        ],
        [
            10.0 * 10.0 * rpm,
            // 10 degrees left of straight ahead on a 16:1 column.
            160.0,
            16.0 * 0.1 * deg,
            1000.0 / rpm / 10.0,
            // 320 degrees of the column to the right: 20 degrees of the wheel.
            FRAC_PI_2 - 20.0 / deg,
        ],
    );
    for (stem, inputs, outputs, expected) in [swerve, car] {
        let prints: String =
            outputs.iter().map(|o| format!("    printf(\"%.17g\\n\", {o});\n")).collect();
        let body = format!(
            "    {stem}_command c, r;\n    {stem}_sensed rates;\n    {stem}_motors m, e;\n    memset(&c, 0, sizeof c);\n    memset(&rates, 0, sizeof rates);\n    memset(&e, 0, sizeof e);\n    {inputs}    {stem}_to_motors(&c, &rates, &m);\n    {stem}_from_encoders(&e, &r);\n{prints}"
        );
        let got = run_c(&dir, stem, &body);
        assert_eq!(got.len(), expected.len(), "{stem}");
        for ((o, g), x) in outputs.iter().zip(&got).zip(&expected) {
            assert!((g - x).abs() <= 1e-12 * x.abs(), "{stem} {o}: C {g}, expected {x}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Compiles a C program using the header of robots/STEM.yaml (double, prefix STEM),
/// whose `main` runs `body`, and returns the numbers it prints, one a line.
fn run_c(dir: &Path, stem: &str, body: &str) -> Vec<f64> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let path = root.join(format!("robots/{stem}.yaml"));
    let model = Model::load(&path).unwrap();
    let fields = model.plan.wheels().iter().map(|w| w.name.as_str().to_string()).collect();
    let r = Robot { stem: stem.to_string(), path, model, fields };
    generate(&r, "double", stem, dir);
    let src = format!(
        "#include \"{stem}.h\"\n#include <stdio.h>\n#include <string.h>\n\nint main(void)\n{{\n{body}    return 0;\n}}\n"
    );
    let (src_path, bin) = (dir.join(format!("{stem}_main.c")), dir.join(format!("{stem}_main")));
    std::fs::write(&src_path, src).unwrap();
    let (src_s, bin_s) =
        (src_path.to_string_lossy().to_string(), bin.to_string_lossy().to_string());
    let mut args: Vec<&str> = C_FLAGS.to_vec();
    args.extend(["-O2", "-o", &bin_s, &src_s, "-lm"]);
    compile(false, &args);
    let out = Command::new(&bin).output().expect("the program runs");
    assert!(out.status.success(), "{stem}: {:?}", out.status);
    String::from_utf8(out.stdout).unwrap().lines().map(|l| l.parse().expect("a number")).collect()
}

/// NAME_inverse_acceleration against what the motions imply, derived here: a swerve
/// translating without turning has every module's contact point moving at the robot's
/// velocity v, so each module's angle turns at the rate the velocity's direction does,
/// (v x a) / |v|^2, and its wheel speeds up at phi_dot (v . a) / |v|^2; a differential
/// drive speeding up straight ahead, or turning on the spot ever faster, speeds each
/// wheel up at phi_dot a / v, or phi_dot alpha / omega.
#[test]
fn c_acceleration_level_by_hand() {
    let dir = scratch("acceleration");
    let (theta, vx, vy, ax, ay) = (0.3, 1.0, 0.5, 0.2, 0.7);
    let body = format!(
        "    swerve_posture p;\n    swerve_velocity v;\n    swerve_acceleration a;\n    swerve_sensed z = swerve_sensed_initial();\n    swerve_acceleration_solution out;\n    memset(&out, 0, sizeof out);\n    p.x = 1.0;\n    p.y = 2.0;\n    p.theta = {theta:?};\n    v.vx = {vx:?};\n    v.vy = {vy:?};\n    v.omega = 0.0;\n    v.has_omega = true;\n    a.ax = {ax:?};\n    a.ay = {ay:?};\n    a.alpha = 0.0;\n    a.has_alpha = true;\n    printf(\"%d\\n\", (int)swerve_inverse_acceleration(&p, &v, &a, &z, &out));\n{}",
        ["front_left", "front_right", "rear_left", "rear_right"]
            .iter()
            .map(|f| format!("    printf(\"%.17g\\n%.17g\\n%.17g\\n\", out.command.{f}.phi_dot, out.accelerations.{f}.phi_ddot, out.accelerations.{f}.beta_dot);\n"))
            .collect::<String>()
    );
    let got = run_c(&dir, "swerve", &body);
    assert_eq!(got.len(), 13);
    assert_eq!(got[0], 0.0, "status OK");
    let v2 = vx * vx + vy * vy;
    let (turn, speed_up) = ((vx * ay - vy * ax) / v2, (vx * ax + vy * ay) / v2);
    for m in got[1..].chunks(3) {
        let (phi_dot, phi_ddot, beta_dot) = (m[0], m[1], m[2]);
        // |phi_dot| = |v| / r with r = 0.05 m.
        assert!((phi_dot.abs() - v2.sqrt() / 0.05).abs() <= 1e-12 * phi_dot.abs(), "{m:?}");
        assert!((phi_ddot - phi_dot * speed_up).abs() <= 1e-12 * phi_ddot.abs(), "{m:?}");
        assert!((beta_dot - turn).abs() <= 1e-12 * turn.abs(), "{m:?}");
    }
    // The differential drive (origin on the axle: alpha given): straight ahead at 1 m/s
    // speeding up at 0.5 m/s^2, then on the spot at 1 rad/s speeding up at 2 rad/s^2.
    let body = [(1.0, 0.0, 0.5, 0.0), (0.0, 1.0, 0.0, 2.0)]
        .iter()
        .map(|(v, w, a, alpha)| {
            format!(
                "    {{\n        differential_drive_posture p;\n        differential_drive_velocity v;\n        differential_drive_acceleration a;\n        differential_drive_sensed z = differential_drive_sensed_initial();\n        differential_drive_acceleration_solution out;\n        memset(&out, 0, sizeof out);\n        p.x = 0.0;\n        p.y = 0.0;\n        p.theta = 0.0;\n        v.vx = {v:?};\n        v.vy = 0.0;\n        v.omega = {w:?};\n        v.has_omega = true;\n        a.ax = {a:?};\n        a.ay = 0.0;\n        a.alpha = {alpha:?};\n        a.has_alpha = true;\n        printf(\"%d\\n\", (int)differential_drive_inverse_acceleration(&p, &v, &a, &z, &out));\n        printf(\"%.17g\\n%.17g\\n\", out.command.left.phi_dot, out.accelerations.left.phi_ddot);\n        printf(\"%.17g\\n%.17g\\n\", out.command.right.phi_dot, out.accelerations.right.phi_ddot);\n    }}\n"
            )
        })
        .collect::<String>();
    let got = run_c(&dir, "differential_drive", &body);
    assert_eq!(got.len(), 10);
    for (case, ratio) in got.chunks(5).zip([0.5, 2.0]) {
        assert_eq!(case[0], 0.0, "status OK");
        for w in case[1..].chunks(2) {
            assert!(w[0] != 0.0 && (w[1] - ratio * w[0]).abs() <= 1e-12 * w[1].abs(), "{case:?}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------------------------------
// `--lang rust` and the command line's errors.

/// `wmr generate --lang rust` writes what `wmr_codegen::rust_file` prints (tested token
/// for token against the derive in wmr-codegen's tests), named after the robot.
#[test]
fn rust_files_are_the_printers() {
    for (file, name, float, flag) in [
        ("robots/forklift.yaml", "Forklift", wmr_codegen::FloatType::F64, "double"),
        ("tests/robots/castor_delta.yaml", "CastorDelta", wmr_codegen::FloatType::F32, "f32"),
    ] {
        let out = wmr(&["generate", file, "--lang", "rust", "--float", flag, "--out", "-"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let model =
            Model::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(file)).unwrap();
        let expected = wmr_codegen::rust_file(&model, name, float, file).unwrap();
        assert_eq!(String::from_utf8(out.stdout).unwrap(), expected);
        assert!(expected.contains(&format!("pub struct {name};")));
    }
}

/// The plain Rust files compile on their own against the `wmr` crate (no proc-macro)
/// and answer as the model does.
#[test]
fn rust_files_compile_without_the_derive() {
    let dir = scratch("rust");
    let file = "robots/forklift.yaml";
    let out = wmr(&["generate", file, "--lang", "rust", "--out", &dir.to_string_lossy()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let main = r#"include!("forklift.rs");
fn main() {
    use wmr::{Commands, Posture, Robot, Velocity};
    for i in 0..50 {
        let t = i as f64 * 0.37;
        let p = Posture::new(t.sin(), t.cos(), 0.3 * t);
        let v = Velocity::linear(0.5 * t.cos(), 0.5 + 0.2 * t.sin());
        let s = Forklift::inverse(&p, &v, &ForkliftSensed::default()).unwrap();
        let mut line = format!("{:016x}", s.velocity.omega.to_bits());
        for (_, c) in s.command.wheels() {
            line += &format!(" {:016x}", c.phi_dot().to_bits());
            if let Some(b) = c.beta() {
                line += &format!(" {:016x}", b.to_bits());
            }
        }
        println!("{line}");
    }
}
"#;
    std::fs::write(dir.join("main.rs"), main).unwrap();
    // The `wmr` library this test was built with sits beside it; of several builds
    // (other feature sets), the one rustc accepts with its dependencies is taken.
    let deps = std::env::current_exe().unwrap().parent().unwrap().to_path_buf();
    let mut rlibs: Vec<PathBuf> = std::fs::read_dir(&deps)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy();
            n.starts_with("libwmr-") && n.ends_with(".rlib")
        })
        .collect();
    rlibs.sort_by_key(|p| std::cmp::Reverse(p.metadata().and_then(|m| m.modified()).ok()));
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let bin = dir.join("forklift_rs");
    let mut errors = String::new();
    let built = rlibs.iter().any(|rlib| {
        let out = Command::new(&rustc)
            .args(["--edition", "2024", "-O", "-o"])
            .arg(&bin)
            .arg("-L")
            .arg(format!("dependency={}", deps.display()))
            .arg("--extern")
            .arg(format!("wmr={}", rlib.display()))
            .arg(dir.join("main.rs"))
            .output()
            .expect("rustc runs");
        errors += &String::from_utf8_lossy(&out.stderr);
        out.status.success()
    });
    assert!(built, "no build of wmr compiles the generated file:\n{errors}");
    let out = Command::new(&bin).output().unwrap();
    assert!(out.status.success());
    let model = Model::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(file)).unwrap();
    let lines: Vec<String> =
        String::from_utf8(out.stdout).unwrap().lines().map(str::to_string).collect();
    assert_eq!(lines.len(), 50);
    for (i, line) in lines.iter().enumerate() {
        let t = i as f64 * 0.37;
        let p = Posture::new(t.sin(), t.cos(), 0.3 * t);
        let v = Velocity::linear(0.5 * t.cos(), 0.5 + 0.2 * t.sin());
        let s = model.inverse(&p, &v, &model.initial_angles()).unwrap();
        let mut expected = vec![s.velocity.omega];
        for w in &s.wheels {
            expected.push(w.command.phi_dot());
            expected.extend(w.command.beta());
        }
        let got: Vec<f64> = line.split(' ').map(f64::parse).collect();
        assert_eq!(got.len(), expected.len());
        for (a, b) in got.iter().zip(&expected) {
            assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "case {i}: {got:?} vs {expected:?}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn generate_reports_bad_arguments() {
    let bad = |args: &[&str], message: &str| {
        let out = wmr(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(message), "{args:?}: {err}");
    };
    let f = "robots/forklift.yaml";
    bad(
        &["generate", f, "--lang", "c", "--prefix", "2fast", "--out", "-"],
        "error: --prefix: prefix `2fast` is not a C identifier",
    );
    bad(
        &["generate", f, "--lang", "rust", "--prefix", "_x", "--out", "-"],
        "error: --prefix: prefix `_x` starts with `_`",
    );
    bad(
        &["generate", f, "--lang", "c", "--out", "no/such/folder"],
        "error: --out no/such/folder: not a directory",
    );
    bad(&["generate", f, "--lang", "fortran"], "invalid value 'fortran' for '--lang <LANG>'");
    bad(
        &["generate", f, "--lang", "c", "--float", "half"],
        "invalid value 'half' for '--float <FLOAT>'",
    );
    bad(&["generate", "robots/none.yaml", "--lang", "c"], "cannot read the description");
    // The aliases of --float, and the default prefix and folder.
    let dir = scratch("cli");
    let out = Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args([
            "generate",
            concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/swerve.yaml"),
            "--lang",
            "c",
            "--float",
            "f32",
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout), "wrote ./swerve.h\n");
    let h = std::fs::read_to_string(dir.join("swerve.h")).unwrap();
    assert!(h.contains("typedef float swerve_real;") && h.contains("#define SWERVE_WHEELS 4"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Whether `text` calls a function named `name` (the name alone, not inside a longer
/// identifier such as `steer_free`, followed by `(`).
fn calls_named(text: &str, name: &str) -> bool {
    let ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    text.match_indices(name).any(|(at, _)| {
        let before = text[..at].chars().next_back().is_none_or(|c| !ident(c));
        let after = &text[at + name.len()..];
        before && !after.starts_with(ident) && after.trim_start().starts_with('(')
    })
}

/// A cycle of calls in a call graph, if there is one (depth-first search with the path
/// on a stack).
fn cycle(graph: &[(String, Vec<String>)]) -> Option<Vec<String>> {
    fn visit(
        f: &str,
        graph: &[(String, Vec<String>)],
        path: &mut Vec<String>,
        done: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        if done.iter().any(|d| d == f) {
            return None;
        }
        if path.iter().any(|p| p == f) {
            path.push(f.to_string());
            return Some(path.clone());
        }
        path.push(f.to_string());
        for (_, called) in graph.iter().filter(|(n, _)| n == f) {
            for c in called {
                if let Some(found) = visit(c, graph, path, done) {
                    return Some(found);
                }
            }
        }
        path.pop();
        done.push(f.to_string());
        None
    }
    let mut done = Vec::new();
    graph.iter().find_map(|(f, _)| visit(f, graph, &mut Vec::new(), &mut done))
}

#[test]
fn the_call_graph_finds_recursion() {
    let direct = "static inline int p_a(int x)\n{\n    return x ? p_a(x - 1) : 0;\n}\n";
    assert_eq!(cycle(&call_graph(direct, "p")), Some(vec!["p_a".to_string(), "p_a".to_string()]));
    let mutual = "static inline int p_b(void);\nstatic inline int p_a(void)\n{\n    return p_b();\n}\nP_RARE int p_b(void)\n{\n    return p_a() + p_steer_free(1);\n}\n";
    let graph = call_graph(mutual, "p");
    let s = |x: &str| x.to_string();
    assert_eq!(graph, [(s("p_a"), vec![s("p_b")]), (s("p_b"), vec![s("p_a")])]);
    assert!(cycle(&graph).is_some());
    let chain = "static inline int p_a(void)\n{\n    return p_b();\n}\nstatic inline int p_b(void)\n{\n    return 1;\n}\n";
    assert_eq!(cycle(&call_graph(chain, "p")), None);
    assert!(calls_named("x = free (p);", "free") && !calls_named("p_steer_free(a)", "free"));
}

/// The functions a header defines (a line opening with `static inline` or the header's
/// `RARE` macro, the name its first `PREFIX_...(`), each with the header's functions
/// its body calls (up to the closing `}` in column 0).
fn call_graph(header: &str, prefix: &str) -> Vec<(String, Vec<String>)> {
    let rare = format!("{}_RARE", prefix.to_uppercase());
    // Every `prefix_name(` in a text, in order.
    let calls = |text: &str| -> Vec<String> {
        let mut out = Vec::new();
        let mut rest = text;
        while let Some(at) = rest.find(&format!("{prefix}_")) {
            let tail = &rest[at..];
            let end =
                tail.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(tail.len());
            let before = rest[..at].chars().next_back();
            let ident_start = before.is_none_or(|c| !(c.is_ascii_alphanumeric() || c == '_'));
            if ident_start && tail[end..].trim_start().starts_with('(') {
                out.push(tail[..end].to_string());
            }
            rest = &tail[end..];
        }
        out
    };
    let mut functions: Vec<(String, String)> = Vec::new();
    let mut current: Option<(String, String)> = None;
    for line in header.lines() {
        if let Some((_, body)) = &mut current {
            body.push_str(line);
            body.push('\n');
            if line == "}" {
                functions.push(current.take().unwrap());
            }
        } else if (line.starts_with("static inline ") || line.starts_with(&rare))
            && !line.trim_end().ends_with(';')
        {
            // A definition (a prototype ends with `;`).
            if let Some(name) = calls(line).into_iter().next() {
                current = Some((name, String::new()));
            }
        }
    }
    let names: Vec<String> = functions.iter().map(|(n, _)| n.clone()).collect();
    functions
        .into_iter()
        .map(|(n, body)| {
            let mut called: Vec<String> =
                calls(&body).into_iter().filter(|c| names.contains(c)).collect();
            called.sort();
            called.dedup();
            (n, called)
        })
        .collect()
}

/// The header's promise, checked on every robot in both float types: no allocation,
/// no recursion, no state (reentrant). Its text names no allocator and includes only
/// <math.h>, <stdbool.h> and <stdint.h>; its functions' call graph has no cycle (a
/// depth-first search); and compiled with every function kept (their addresses taken),
/// the object's only undefined symbols are the C library's math functions and it has
/// no data symbol.
#[test]
fn c_headers_allocate_nothing_keep_no_state_and_never_recurse() {
    let dir = scratch("promise");
    let math = [
        "sin", "cos", "sincos", "atan2", "atan", "sqrt", "hypot", "fabs", "floor", "sinf", "cosf",
        "sincosf", "atan2f", "atanf", "sqrtf", "hypotf", "fabsf", "floorf",
    ];
    let mut edges = 0;
    for r in robots(&dir) {
        for float in ["double", "float"] {
            let prefix = format!("{}_{}", r.stem, float);
            let header = generate(&r, float, &prefix, &dir);
            for f in ["malloc", "calloc", "realloc", "free", "alloca"] {
                assert!(!calls_named(&header, f), "{prefix}: calls `{f}`");
            }
            for word in ["static int", "static double", "static float"] {
                assert!(!header.contains(word), "{prefix}: `{word}`");
            }
            let includes: Vec<&str> =
                header.lines().filter(|l| l.starts_with("#include")).collect();
            assert_eq!(
                includes,
                ["#include <math.h>", "#include <stdbool.h>", "#include <stdint.h>"],
                "{prefix}"
            );
            // No cycle: depth-first search with the path on a stack.
            let graph = call_graph(&header, &prefix);
            assert!(graph.len() >= 5, "{prefix}: {} functions", graph.len());
            assert_eq!(cycle(&graph), None, "{prefix}: recursion");
            edges += graph.iter().map(|(_, c)| c.len()).sum::<usize>();
            // Every function kept: a table of their addresses.
            let table: Vec<String> =
                graph.iter().map(|(f, _)| format!("(void (*)(void)){f}")).collect();
            let src = dir.join(format!("{prefix}_all.c"));
            let obj = dir.join(format!("{prefix}_all.o"));
            std::fs::write(
                &src,
                format!(
                    "#include \"{prefix}.h\"\nvoid (*const {prefix}_every_function[])(void) = {{\n    {}\n}};\n",
                    table.join(",\n    ")
                ),
            )
            .unwrap();
            let (src_s, obj_s) =
                (src.to_string_lossy().to_string(), obj.to_string_lossy().to_string());
            compile(false, &["-std=c99", "-O2", "-c", "-o", &obj_s, &src_s]);
            let nm = Command::new("nm").arg(&obj).output().expect("nm runs");
            let symbols = String::from_utf8_lossy(&nm.stdout).to_string();
            for l in symbols.lines() {
                let mut parts = l.split_whitespace().rev();
                let (name, kind) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
                match kind {
                    "U" => assert!(math.contains(&name), "{prefix}: calls `{name}`"),
                    // The address table itself is the one datum, read-only.
                    "R" | "r" => assert!(
                        name.ends_with("every_function") || name.starts_with('.'),
                        "{prefix}: {l}"
                    ),
                    k if "bBdDcCgGsS".contains(k) && !k.is_empty() => {
                        assert!(name.ends_with("every_function"), "{prefix}: data symbol {l}")
                    }
                    _ => {}
                }
            }
        }
    }
    assert!(edges > 200, "{edges} calls between the headers' functions");
}
