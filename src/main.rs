//! The `wmr` command line: inspect and solve robot descriptions at run time.

use clap::{Parser, Subcommand};
use serde::Serialize;
use std::process::ExitCode;
use wmr::model::{Model, Solution};
use wmr::{AxleCase, Posture, Velocity, WheelKind};

#[derive(Parser)]
#[command(name = "wmr", version, about = "Inspect and solve wheeled mobile robot descriptions")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Classify a description and show the equations each wheel uses.
    Inspect {
        /// The robot description (YAML).
        file: String,
        /// Print JSON instead of a report.
        #[arg(long)]
        json: bool,
    },
    /// Inverse kinematics: every wheel's motion for a robot velocity at a posture.
    Ik {
        /// The robot description (YAML).
        file: String,
        /// Posture X,Y,THETA in G (metres, radians).
        #[arg(long, allow_hyphen_values = true, value_parser = parse_posture)]
        posture: Posture,
        /// Velocity VX,VY[,OMEGA] in G (m/s, rad/s). Omega is completed where the robot
        /// fixes it (types 2 and 4 off axle).
        #[arg(long, allow_hyphen_values = true, value_parser = parse_velocity)]
        velocity: Velocity,
        /// Sensed castor angle or previous steering angle, WHEEL=ANGLE (radians).
        #[arg(long = "beta", allow_hyphen_values = true, value_parser = parse_beta)]
        betas: Vec<(String, f64)>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
}

fn parse_numbers<const MIN: usize, const MAX: usize>(s: &str) -> Result<Vec<f64>, String> {
    let values: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|_| format!("`{p}` is not a number")))
        .collect::<Result<_, _>>()?;
    if values.len() < MIN || values.len() > MAX {
        let want = if MIN == MAX { format!("{MIN}") } else { format!("{MIN} or {MAX}") };
        return Err(format!("expected {want} comma-separated numbers, found {}", values.len()));
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(format!("{v} is not a finite number"));
    }
    Ok(values)
}

fn parse_posture(s: &str) -> Result<Posture, String> {
    let v = parse_numbers::<3, 3>(s)?;
    Ok(Posture::new(v[0], v[1], v[2]))
}

fn parse_velocity(s: &str) -> Result<Velocity, String> {
    let v = parse_numbers::<2, 3>(s)?;
    Ok(match v[..] {
        [vx, vy, w] => Velocity::new(vx, vy, w),
        _ => Velocity::linear(v[0], v[1]),
    })
}

fn parse_beta(s: &str) -> Result<(String, f64), String> {
    let (name, angle) = s.split_once('=').ok_or("expected WHEEL=ANGLE, e.g. caster=0.3")?;
    let angle: f64 = angle.trim().parse().map_err(|_| format!("`{angle}` is not a number"))?;
    if !angle.is_finite() {
        return Err(format!("{angle} is not a finite angle"));
    }
    Ok((name.trim().to_string(), angle))
}

/// Exit status for invalid descriptions and arguments, as clap uses for usage errors.
const INVALID: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(msg) => {
            eprintln!("{msg}");
            ExitCode::from(INVALID)
        }
    }
}

fn load(file: &str) -> Result<Model, String> {
    Model::load(file).map_err(|errors| {
        let shown: Vec<String> = errors
            .0
            .iter()
            .map(|d| {
                if d.line == 0 {
                    format!("error: {d}")
                } else {
                    format!("error: {}", d.with_source())
                }
            })
            .collect();
        shown.join("\n")
    })
}

fn run(command: Command) -> Result<String, String> {
    match command {
        Command::Inspect { file, json } => {
            let model = load(&file)?;
            Ok(if json { to_json(&InspectJson::new(&model)) } else { inspect_report(&model) })
        }
        Command::Ik { file, posture, velocity, betas, json } => {
            let model = load(&file)?;
            let mut angles = model.initial_angles();
            for (name, angle) in betas {
                let wheels = &model.description.wheels;
                let i = wheels.iter().position(|w| w.name == name).ok_or_else(|| {
                    let names: Vec<&str> = wheels.iter().map(|w| w.name.as_str()).collect();
                    format!(
                        "error: --beta {name}=...: no wheel named `{name}` (wheels: {})",
                        names.join(", ")
                    )
                })?;
                if matches!(wheels[i].kind(), WheelKind::Fixed | WheelKind::Swedish) {
                    return Err(format!(
                        "error: --beta {name}=...: wheel `{name}` is {}: its axle angle is constant",
                        wheels[i].kind().as_str()
                    ));
                }
                angles[i] = angle;
            }
            let solution =
                model.inverse(&posture, &velocity, &angles).map_err(|e| format!("error: {e}"))?;
            Ok(if json {
                to_json(&solution)
            } else {
                ik_report(&model, &solution, velocity.omega.is_none())
            })
        }
    }
}

fn to_json<T: Serialize>(value: &T) -> String {
    match serde_json::to_string_pretty(value) {
        Ok(s) => s + "\n",
        Err(e) => format!("{{\"error\": \"{e}\"}}\n"),
    }
}

#[derive(Serialize)]
struct InspectJson<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    robot_type: u8,
    mobility: u8,
    steerability: u8,
    maneuverability: u8,
    on_axle: bool,
    references: &'a [&'a str],
    reference_condition: &'a str,
    wheels: Vec<WheelJson<'a>>,
}

#[derive(Serialize)]
struct WheelJson<'a> {
    name: &'a str,
    kind: &'a str,
    equations: &'a [&'a str],
    driven: bool,
    steered: bool,
}

impl<'a> InspectJson<'a> {
    fn new(model: &'a Model) -> Self {
        let c = &model.class;
        let t = c.robot_type;
        InspectJson {
            name: &model.description.name,
            robot_type: t.number(),
            mobility: t.mobility(),
            steerability: t.steerability(),
            maneuverability: t.maneuverability(),
            on_axle: c.axle == AxleCase::OnAxle,
            references: c.references,
            reference_condition: c.reference_condition,
            wheels: model
                .description
                .wheels
                .iter()
                .zip(&c.wheel_equations)
                .map(|(w, eqs)| WheelJson {
                    name: &w.name,
                    kind: w.kind().as_str(),
                    equations: eqs,
                    driven: w.driven,
                    steered: w.steering_actuated(),
                })
                .collect(),
        }
    }
}

fn inspect_report(model: &Model) -> String {
    use std::fmt::Write;
    let d = &model.description;
    let c = &model.class;
    let t = c.robot_type;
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
    let axle = match c.axle {
        AxleCase::NoFixedWheel => "no fixed wheel".to_string(),
        AxleCase::OnAxle => {
            "origin of R on the fixed wheels' axle (omega must be given: eq. 11)".to_string()
        }
        AxleCase::OffAxle => {
            "origin of R off the fixed wheels' axle (omega completed by eq. 12)".to_string()
        }
    };
    let _ = writeln!(out, "axle: {axle}");
    let _ = writeln!(out, "references: {}", c.references.join(", "));
    let _ = writeln!(out, "reference condition (Table 4): {}", c.reference_condition);
    if !c.velocity_equations.is_empty() {
        let _ = writeln!(out, "robot velocity: eqs. {}", c.velocity_equations.join(", "));
    }
    let _ = writeln!(
        out,
        "\n{:<14} {:<10} {:>8} {:>8} {:>8} {:>7} {:<7} {:<7} equations",
        "wheel", "kind", "x [m]", "y [m]", "beta", "r [m]", "driven", "steered"
    );
    for (w, eqs) in d.wheels.iter().zip(&c.wheel_equations) {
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
            eqs.iter().map(|e| format!("({e})")).collect::<Vec<_>>().join(" ")
        );
    }
    out
}

fn ik_report(model: &Model, s: &Solution, completed: bool) -> String {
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
    out
}
