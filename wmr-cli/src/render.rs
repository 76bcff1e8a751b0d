//! What the command line prints: reports for people, JSON for programs.

use serde::Serialize;
use wmr::model::{Model, Solution};
use wmr::{AxleCase, Motor, Odometry, WheelKind};

/// Pretty JSON and a newline.
pub fn to_json<T: Serialize>(value: &T) -> String {
    match serde_json::to_string_pretty(value) {
        Ok(s) => s + "\n",
        Err(e) => format!("{{\"error\": \"{e}\"}}\n"),
    }
}

#[derive(Serialize)]
pub struct InspectJson<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    robot_type: u8,
    mobility: u8,
    steerability: u8,
    maneuverability: u8,
    on_axle: bool,
    references: &'a [&'a str],
    reference_condition: String,
    wheels: Vec<WheelJson<'a>>,
}

#[derive(Serialize)]
struct WheelJson<'a> {
    name: &'a str,
    kind: &'a str,
    equations: Vec<&'static str>,
    driven: bool,
    steered: bool,
}

impl<'a> InspectJson<'a> {
    pub fn new(model: &'a Model) -> Self {
        let p = &model.plan;
        let t = p.robot_type;
        InspectJson {
            name: &model.description.name,
            robot_type: t.number(),
            mobility: t.mobility(),
            steerability: t.steerability(),
            maneuverability: t.maneuverability(),
            on_axle: p.axle == AxleCase::OnAxle,
            references: p.tracking.references(),
            reference_condition: p.tracking.to_string(),
            wheels: p
                .wheels()
                .iter()
                .map(|w| WheelJson {
                    name: w.name.as_str(),
                    kind: w.spec.kind.as_str(),
                    equations: w.equations.iter().map(|e| e.number()).collect(),
                    driven: w.spec.driven,
                    steered: w.spec.steered,
                })
                .collect(),
        }
    }
}

/// `wmr inspect`'s report.
pub fn inspect(model: &Model) -> String {
    use std::fmt::Write;
    let d = &model.description;
    let p = &model.plan;
    let t = p.robot_type;
    let mut out = String::new();
    let _ = writeln!(out, "{} ({})", d.name, d.file);
    if let Some(text) = &d.description {
        let _ = writeln!(out, "  {}", text.trim());
    }
    let g = if t.full_maneuverability() { "full" } else { "restricted" };
    let _ = writeln!(
        out,
        "type {}: mobility m = {}, steerability s = {}, maneuverability g = {} ({g})",
        t.number(),
        t.mobility(),
        t.steerability(),
        t.maneuverability()
    );
    let axle = match p.axle {
        AxleCase::NoFixedWheel => "no fixed wheel".to_string(),
        AxleCase::OnAxle => {
            "origin of R on the fixed wheels' axle (omega must be given: eq. 11)".to_string()
        }
        AxleCase::OffAxle => {
            "origin of R off the fixed wheels' axle (omega completed by eq. 12)".to_string()
        }
    };
    let _ = writeln!(out, "axle: {axle}");
    let _ = writeln!(out, "references: {}", p.tracking.references().join(", "));
    let _ = writeln!(out, "reference condition (Table 4): {}", p.tracking);
    let velocity = p.velocity_equations();
    if !velocity.is_empty() {
        let numbers: Vec<&str> = velocity.iter().map(|e| e.number()).collect();
        let _ = writeln!(out, "robot velocity: eqs. {}", numbers.join(", "));
    }
    let _ = writeln!(
        out,
        "\n{:<14} {:<10} {:>8} {:>8} {:>8} {:>7} {:<7} {:<7} equations",
        "wheel", "kind", "x [m]", "y [m]", "beta", "r [m]", "driven", "steered"
    );
    for (w, plan) in d.wheels.iter().zip(p.wheels()) {
        let yes = |b: bool| if b { "yes" } else { "no" };
        let _ = writeln!(
            out,
            "{:<14} {:<10} {:>8.4} {:>8.4} {:>8.4} {:>7.4} {:<7} {:<7} {}",
            w.name,
            w.kind().as_str(),
            w.x,
            w.y,
            w.beta,
            w.radius,
            yes(w.driven),
            yes(w.steering_actuated()),
            plan.equations.iter().map(|e| e.to_string()).collect::<Vec<_>>().join(" ")
        );
    }
    if let Some(axle) = &model.class.skid {
        let _ = writeln!(
            out,
            "\nskid steer: instantaneous-centre-of-rotation model (Mandow et al. 2007), icr_factor CHI = {}; the wheels' levers are c + CHI (s - c) about c = {:.4} m along the axle",
            axle.icr_factor, axle.centre
        );
    }
    let motors: Vec<String> = p
        .wheels()
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let a = &d.wheels[*i].actuator;
            a.drive.is_some() || a.steer.is_some() || a.coupling != 0.0
        })
        .map(|(i, w)| format!("  {}: {}", w.name, motor_line(w, units(model, i))))
        .collect();
    if !motors.is_empty() {
        let _ = writeln!(out, "\nmotors and encoders:\n{}", motors.join("\n"));
    }
    let trust: Vec<String> = d
        .wheels
        .iter()
        .zip(d.odometry_weights())
        .filter_map(|(w, q)| {
            Some(format!("  {}: {} m/s, weight {:.4}", w.name, w.odometry_deviation?, q?))
        })
        .collect();
    if !trust.is_empty() {
        let _ = writeln!(
            out,
            "\nodometry deviations (each wheel's rows weighted sigma_min / sigma):\n{}",
            trust.join("\n")
        );
    }
    out
}

/// `wmr ik --json`: the solution, with the acceleration level where asked (the
/// completed `acceleration`, and each wheel entry as the runtime serializes it:
/// `phi_ddot`, an orientable wheel's `beta_dot`, a castor's `beta_ddot`, a Swedish
/// wheel's `roller_phi_ddot`), each wheel entry with its motors' set-points where asked
/// (`drive`, and `steer` and `steer_rate` for steered wheels, in their units).
pub struct IkJson(serde_json::Value);

impl IkJson {
    pub fn new(
        model: &Model,
        solution: &Solution,
        accelerations: Option<&crate::kinematics::Accelerations>,
        motors: Option<&[Motor]>,
    ) -> Self {
        let mut v = serde_json::to_value(solution).unwrap_or_default();
        if let Some(acc) = accelerations {
            v["acceleration"] = serde_json::to_value(acc.robot).unwrap_or_default();
            if let Some(wheels) = v["wheels"].as_array_mut() {
                for ((entry, w), a) in wheels.iter_mut().zip(&solution.wheels).zip(&acc.wheels) {
                    let named = wmr::NamedWheelAcceleration(&w.name, w.command, *a);
                    *entry = serde_json::to_value(named).unwrap_or_default();
                }
            }
        }
        if let (Some(motors), Some(wheels)) = (motors, v["wheels"].as_array_mut()) {
            for ((entry, m), w) in wheels.iter_mut().zip(motors).zip(model.plan.wheels()) {
                if w.actuator.drive != 0.0 {
                    entry["drive"] = m.drive.into();
                }
                if w.actuator.steer != 0.0 {
                    entry["steer"] = m.steer.into();
                    entry["steer_rate"] = m.steer_rate.into();
                }
            }
        }
        IkJson(v)
    }
}

impl Serialize for IkJson {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(s)
    }
}

/// The motors of a wheel in words: what one unit of the wheel's motion is for them.
fn motor_line(w: &wmr::plan::WheelPlan, unit: (&str, &str)) -> String {
    let a = &w.actuator;
    let mut parts = Vec::new();
    if a.drive != 0.0 {
        let coupling = if a.coupling != 0.0 {
            format!(" (phi_dot - {:.6} beta_dot)", a.coupling)
        } else {
            String::new()
        };
        parts.push(format!("drive {:.6} {}{coupling} per rad/s", a.drive, unit.0));
    }
    if a.steer != 0.0 {
        parts.push(format!(
            "steering {:.6} {} per rad from beta = {:.6} rad",
            a.steer, unit.1, a.zero
        ));
    }
    parts.join("; ")
}

/// `wmr ik`'s table, and the motors' set-points where asked.
pub fn ik(model: &Model, s: &Solution, completed: bool, motors: Option<&[Motor]>) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let v = s.velocity;
    let how = if completed { " (omega completed by eq. 12)" } else { "" };
    let _ = writeln!(
        out,
        "velocity: vx = {:.6} m/s, vy = {:.6} m/s, omega = {:.6} rad/s{how}",
        v.vx, v.vy, v.omega
    );
    let _ = writeln!(
        out,
        "\n{:<14} {:<10} {:>12} {:>12} {:>12} {:>14}",
        "wheel", "kind", "phi_dot", "beta", "beta_dot", "roller_phi_dot"
    );
    let opt = |o: Option<f64>| o.map_or("-".to_string(), |x| format!("{x:.6}"));
    for w in &s.wheels {
        let c = &w.command;
        let _ = writeln!(
            out,
            "{:<14} {:<10} {:>12.6} {:>12} {:>12} {:>14}",
            w.name,
            c.kind().as_str(),
            c.phi_dot(),
            opt(c.beta()),
            opt(c.beta_dot()),
            opt(c.roller_phi_dot())
        );
    }
    for w in s.wheels.iter().filter(|w| w.command.reorient()) {
        let range =
            model.description.wheels.iter().find(|d| d.name == w.name).and_then(|d| {
                match d.params {
                    wmr::model::KindParams::Orientable { steering_range } => steering_range,
                    _ => None,
                }
            });
        if let Some((lo, hi)) = range {
            let _ = writeln!(
                out,
                "\nwheel \"{}\" must stop and reorient: this velocity needs beta = {:.6} rad, outside its steering range [{lo:.6}, {hi:.6}]",
                w.name,
                w.command.beta().unwrap_or(0.0)
            );
        }
    }
    if let Some(motors) = motors {
        let _ = writeln!(
            out,
            "\nmotor set-points:\n{:<14} {:>22} {:>22} {:>22}",
            "wheel", "drive", "steer", "steer_rate"
        );
        for (i, (w, m)) in model.plan.wheels().iter().zip(motors).enumerate() {
            if !w.actuator.has_motor() {
                continue;
            }
            let (du, su) = units(model, i);
            let show = |on: bool, x: f64, u: &str| {
                if on { format!("{x:.6} {u}") } else { "-".to_string() }
            };
            let _ = writeln!(
                out,
                "{:<14} {:>22} {:>22} {:>22}",
                w.name,
                show(w.actuator.drive != 0.0, m.drive, du),
                show(w.actuator.steer != 0.0, m.steer, su),
                show(w.actuator.steer != 0.0, m.steer_rate, &format!("{su}/s")),
            );
        }
    }
    out
}

/// `wmr ik --acceleration`'s lines after the velocity's: the completed acceleration and
/// each wheel's accelerations ("-" where its kind has none).
pub fn ik_acceleration(
    model: &Model,
    s: &Solution,
    acc: &crate::kinematics::Accelerations,
    completed: bool,
) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let a = acc.robot;
    let how = match model.plan.omega {
        wmr::plan::Omega::Completed { .. } if completed => {
            " (alpha completed by eq. 12 differentiated)"
        }
        _ => "",
    };
    let _ = writeln!(
        out,
        "
acceleration: ax = {:.6} m/s^2, ay = {:.6} m/s^2, alpha = {:.6} rad/s^2{how}",
        a.ax, a.ay, a.alpha
    );
    let _ = writeln!(
        out,
        "
{:<14} {:<10} {:>12} {:>12} {:>12} {:>15}",
        "wheel", "kind", "phi_ddot", "beta_dot", "beta_ddot", "roller_phi_ddot"
    );
    for (w, x) in s.wheels.iter().zip(&acc.wheels) {
        let kind = w.command.kind();
        let show = |on: bool, v: f64| if on { format!("{v:.6}") } else { "-".to_string() };
        let _ = writeln!(
            out,
            "{:<14} {:<10} {:>12.6} {:>12} {:>12} {:>15}",
            w.name,
            kind.as_str(),
            x.phi_ddot,
            show(matches!(kind, WheelKind::Orientable | WheelKind::Castor), x.beta_dot),
            show(kind == WheelKind::Castor, x.beta_ddot),
            show(kind == WheelKind::Swedish, x.roller_phi_ddot),
        );
    }
    out
}

/// The units of wheel `i`'s drive rate and steering position.
fn units(model: &Model, i: usize) -> (&'static str, &'static str) {
    let a = &model.description.wheels[i].actuator;
    (a.drive.unwrap_or_default().unit.name(), a.steer.unwrap_or_default().unit.name())
}

/// `wmr fk`'s line.
pub fn fk(odometry: &Odometry) -> String {
    let v = odometry.velocity;
    format!(
        "velocity: vx = {:.6} m/s, vy = {:.6} m/s, omega = {:.6} rad/s\nno-slip residual: {:.3e} m/s\n",
        v.vx, v.vy, v.omega, odometry.residual
    )
}
