//! The `wmr` command line: inspect and solve robot descriptions at run time.

use clap::{Parser, Subcommand};
use serde::Serialize;
use std::process::ExitCode;
use wmr::analysis::{Break, Planned, analyse};
use wmr::model::{Model, Solution, WheelReading};
use wmr::report;
use wmr::sim::{
    Actuators, DriveDynamics, Noise, Plant, SteerDynamics, Trace, practical_pole_limit, run, sweep,
};
use wmr::{AxleCase, Controller, Posture, Reference, Velocity, WheelKind};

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
        /// Posture X,Y,THETA in G (metres, radians); default 0,0,0, where G and R
        /// coincide and the velocity is the robot's own.
        #[arg(long, allow_hyphen_values = true, value_parser = parse_posture, default_value = "0,0,0")]
        posture: Posture,
        /// Velocity VX,VY[,OMEGA] in G (m/s, rad/s). Omega is completed where the robot
        /// fixes it (types 2 and 4 off axle).
        #[arg(long, allow_hyphen_values = true, value_parser = parse_velocity)]
        velocity: Velocity,
        /// Sensed castor angle or previous steering angle, WHEEL=ANGLE (radians).
        #[arg(long = "beta", allow_hyphen_values = true, value_parser = parse_named)]
        betas: Vec<(String, f64)>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Forward kinematics (odometry): the robot velocity from wheel readings, by least
    /// squares over every no-slip row whose motions are read, with the residual.
    Fk {
        /// The robot description (YAML).
        file: String,
        /// Heading THETA in G (radians); default 0, where the velocity is the robot's own.
        #[arg(long, allow_hyphen_values = true, default_value_t = 0.0)]
        theta: f64,
        /// A wheel's measured rotation rate, WHEEL=RATE (rad/s); wheels without one are
        /// not read.
        #[arg(long = "phi-dot", allow_hyphen_values = true, value_parser = parse_named)]
        rates: Vec<(String, f64)>,
        /// Sensed steering angle of an orientable or castor wheel, WHEEL=ANGLE (radians;
        /// default: the file's initial angle).
        #[arg(long = "beta", allow_hyphen_values = true, value_parser = parse_named)]
        betas: Vec<(String, f64)>,
        /// Measured steering rate of a castor, WHEEL=RATE (rad/s).
        #[arg(long = "beta-dot", allow_hyphen_values = true, value_parser = parse_named)]
        beta_dots: Vec<(String, f64)>,
        /// Print JSON instead of a line.
        #[arg(long)]
        json: bool,
    },
    /// Closed-loop simulation: position control (5), inverse kinematics, and a plant
    /// with optional low-level dynamics.
    Simulate {
        /// The robot description (YAML).
        file: String,
        #[command(flatten)]
        run: RunArgs,
        /// Poles A[,A[,A]] (1/s): one per referenced coordinate, or one for all.
        #[arg(long, default_value = "1", value_parser = parse_poles)]
        poles: Poles,
        /// Insert the stops Table 4 asks for (hold, reorient, continue).
        #[arg(long)]
        plan_stops: bool,
        /// Write the time series here (CSV).
        #[arg(long)]
        csv: Option<String>,
        /// Write plots here (SVG).
        #[arg(long)]
        svg: Option<String>,
    },
    /// The stability study: for each pole, whether the errors converge.
    Sweep {
        /// The robot description (YAML).
        file: String,
        #[command(flatten)]
        run: RunArgs,
        /// Poles FROM:TO:STEP (1/s).
        #[arg(long, value_parser = parse_range)]
        poles: PoleRange,
        /// Convergence is judged on the peak error of the last WINDOW seconds against
        /// the WINDOW before.
        #[arg(long, default_value_t = 10.0)]
        window: f64,
    },
    /// Table 4: where a reference breaks the robot type's tracking condition.
    References {
        /// The robot description (YAML).
        file: String,
        /// The reference (see `simulate --help`).
        #[arg(long)]
        reference: String,
        /// Length of the analysis (s); default: the reference's own.
        #[arg(long)]
        duration: Option<f64>,
        /// Initial heading of a restricted robot (rad).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        theta0: f64,
    },
}

/// What a closed-loop run needs besides the poles.
#[derive(clap::Args, Clone)]
struct RunArgs {
    /// The reference: line:SPEED[,HEADING[,X0,Y0]], circle:RADIUS,SPEED[,CX,CY],
    /// lemniscate:SIZE,SPEED[,CX,CY], polyline:SPEED;X,Y;X,Y[;...], csv:FILE[,SPEED].
    #[arg(long)]
    reference: String,
    /// Simulated time (s); default: the reference's own (60 s for a line).
    #[arg(long)]
    duration: Option<f64>,
    /// Controller sample time (s).
    #[arg(long, default_value_t = 0.001)]
    dt: f64,
    /// Initial posture X,Y,THETA (default 0,0,0, as in the paper).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_posture)]
    start: Option<Posture>,
    /// First-order steering with this 2 % settling time (s); default ideal.
    #[arg(long)]
    steer_settling: Option<f64>,
    /// Steering rate limit (rad/s).
    #[arg(long)]
    steer_rate: Option<f64>,
    /// Second-order traction with this 2 % settling time (s); default ideal.
    #[arg(long)]
    drive_settling: Option<f64>,
    /// Overshoot of the second-order traction (fraction, e.g. 0.15).
    #[arg(long, default_value_t = 0.15)]
    drive_overshoot: f64,
    /// Seeded Gaussian noise on the measured posture (1 cm, 0.01 rad) and sensed angles
    /// (0.01 rad; with --odometry the posture comes from the encoders instead).
    #[arg(long)]
    noise: Option<u64>,
    /// Gaussian noise on every encoder rate (rad/s, drawn each sample; needs --noise).
    #[arg(long)]
    encoder_noise: Option<f64>,
    /// Localize by dead reckoning from the encoders instead of a posture sensor: the
    /// controller sees the odometry's estimate; the summary adds its final drift.
    #[arg(long)]
    odometry: bool,
}

#[derive(Clone, Copy)]
struct Poles([f64; 3], usize);

fn parse_poles(s: &str) -> Result<Poles, String> {
    let v = parse_numbers::<1, 3>(s)?;
    let mut p = [v[0]; 3];
    p[..v.len()].copy_from_slice(&v);
    Ok(Poles(p, v.len()))
}

#[derive(Clone)]
struct PoleRange(Vec<f64>);

fn parse_range(s: &str) -> Result<PoleRange, String> {
    let v: Vec<f64> = s
        .split(':')
        .map(|p| p.trim().parse::<f64>().map_err(|_| format!("`{p}` is not a number")))
        .collect::<Result<_, _>>()?;
    let [from, to, step] = v[..] else {
        return Err("expected FROM:TO:STEP, e.g. 0.5:3:0.1".into());
    };
    if !(from.is_finite()
        && to.is_finite()
        && step.is_finite()
        && step > 0.0
        && from > 0.0
        && to >= from)
    {
        return Err("expected 0 < FROM <= TO and STEP > 0".into());
    }
    let n = ((to - from) / step + 1e-9).floor() as usize;
    if n > 10_000 {
        return Err(format!("{} poles: at most 10000", n + 1));
    }
    Ok(PoleRange((0..=n).map(|k| from + step * k as f64).collect()))
}

/// The actuators a run asks for.
fn actuators(r: &RunArgs) -> Result<Actuators, String> {
    let positive = |x: f64, what: &str| {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(format!("error: {what} must be positive, found {x}"))
        }
    };
    let steer = match r.steer_settling {
        Some(s) => SteerDynamics::FirstOrder { settling: positive(s, "--steer-settling")? },
        None => SteerDynamics::Ideal,
    };
    let drive = match r.drive_settling {
        Some(s) => {
            let os = r.drive_overshoot;
            if !(os.is_finite() && os > 0.0 && os < 1.0) {
                return Err(format!(
                    "error: --drive-overshoot must be between 0 and 1, found {os}"
                ));
            }
            DriveDynamics::SecondOrder { settling: positive(s, "--drive-settling")?, overshoot: os }
        }
        None => DriveDynamics::Ideal,
    };
    let steer_rate_limit = r.steer_rate.map(|x| positive(x, "--steer-rate")).transpose()?;
    let encoder = match (r.encoder_noise, r.noise) {
        (None, _) => 0.0,
        (Some(_), None) => {
            return Err("error: --encoder-noise needs --noise SEED (the generator's seed)".into());
        }
        (Some(x), Some(_)) if x.is_finite() && x >= 0.0 => x,
        (Some(x), Some(_)) => {
            return Err(format!("error: --encoder-noise must be zero or positive, found {x}"));
        }
    };
    let noise = r.noise.map(|seed| Noise { seed, position: 0.01, angle: 0.01, encoder });
    Ok(Actuators { steer, drive, steer_rate_limit, noise })
}

/// Runs one closed loop on the model.
fn closed_loop(
    model: &Model,
    r: &RunArgs,
    reference: &dyn Reference<f64>,
    poles: &[f64],
    duration: f64,
    show_progress: bool,
) -> Result<Trace, String> {
    let act = actuators(r)?;
    if !(r.dt.is_finite() && r.dt > 0.0 && r.dt <= 1.0) {
        return Err(format!("error: --dt must be in (0, 1] s, found {}", r.dt));
    }
    if duration / r.dt > 1.0e8 {
        return Err(format!(
            "error: {duration} s at --dt {:e} s is {:.0e} steps: at most 1e8",
            r.dt,
            duration / r.dt
        ));
    }
    let mut ctrl = Controller::new(model, poles, r.dt).map_err(|e| format!("error: {e}"))?;
    let start = r.start.unwrap_or(Posture::new(0.0, 0.0, 0.0));
    let mut plant = Plant::new(model, act, start);
    if r.odometry {
        plant = plant.with_odometry();
    }
    let steps = (duration / r.dt) as u64;
    let bar = if show_progress && steps > 200_000 {
        let b = indicatif::ProgressBar::new(steps);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {percent}% simulated, {eta} left")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let every = ((0.01 / r.dt).round() as usize).max(1);
    let trace = run(&mut ctrl, &mut plant, reference, duration, every, |t| {
        if let Some(b) = &bar {
            b.set_position((t / r.dt) as u64);
        }
    })
    .map_err(|e| format!("error: {e}"))?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(trace)
}

fn duration_of(r: &RunArgs, reference: &dyn Reference<f64>) -> Result<f64, String> {
    let d = r.duration.unwrap_or_else(|| reference.duration());
    if !(d.is_finite() && d > 0.0 && d <= 1.0e5) {
        return Err(format!("error: duration must be in (0, 1e5] s, found {d}"));
    }
    Ok(d)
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

/// `WHEEL=NUMBER` (an angle or a rate, by flag).
fn parse_named(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s.split_once('=').ok_or("expected WHEEL=NUMBER, e.g. caster=0.3")?;
    let value: f64 = value.trim().parse().map_err(|_| format!("`{value}` is not a number"))?;
    if !value.is_finite() {
        return Err(format!("{value} is not a finite number"));
    }
    Ok((name.trim().to_string(), value))
}

/// Exit status for invalid descriptions and arguments, as clap uses for usage errors.
const INVALID: u8 = 2;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match execute(cli.command) {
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

fn execute(command: Command) -> Result<String, String> {
    match command {
        Command::Inspect { file, json } => {
            let model = load(&file)?;
            Ok(if json { to_json(&InspectJson::new(&model)) } else { inspect_report(&model) })
        }
        Command::Ik { file, posture, velocity, betas, json } => {
            let model = load(&file)?;
            let mut angles = model.initial_angles();
            for (name, angle) in betas {
                angles[steerable_wheel(&model, "--beta", &name)?] = angle;
            }
            let solution =
                model.inverse(&posture, &velocity, &angles).map_err(|e| format!("error: {e}"))?;
            Ok(if json {
                to_json(&solution)
            } else {
                ik_report(&model, &solution, velocity.omega.is_none())
            })
        }
        Command::Fk { file, theta, rates, betas, beta_dots, json } => {
            let model = load(&file)?;
            let wheels = &model.description.wheels;
            let mut readings: Vec<WheelReading> = model
                .initial_angles()
                .into_iter()
                .map(|beta| WheelReading { phi_dot: None, beta, beta_dot: None })
                .collect();
            for (name, rate) in rates {
                readings[wheel_index(&model, "--phi-dot", &name)?].phi_dot = Some(rate);
            }
            for (name, angle) in betas {
                readings[steerable_wheel(&model, "--beta", &name)?].beta = angle;
            }
            for (name, rate) in beta_dots {
                let i = wheel_index(&model, "--beta-dot", &name)?;
                if wheels[i].kind() != WheelKind::Castor {
                    return Err(format!(
                        "error: --beta-dot {name}=...: wheel `{name}` is {}: only a castor's steering rate is read (an orientable wheel's follows from its angle)",
                        wheels[i].kind().as_str()
                    ));
                }
                readings[i].beta_dot = Some(rate);
            }
            let odometry = model.forward(theta, &readings).map_err(|e| format!("error: {e}"))?;
            let v = odometry.velocity;
            Ok(if json {
                to_json(&odometry)
            } else {
                format!(
                    "velocity: vx = {:.6} m/s, vy = {:.6} m/s, omega = {:.6} rad/s\nno-slip residual: {:.3e} m/s\n",
                    v.vx, v.vy, v.omega, odometry.residual
                )
            })
        }
        Command::Simulate { file, run, poles, plan_stops, csv, svg } => {
            let model = load(&file)?;
            let plain = report::parse_reference(&run.reference, run.duration.unwrap_or(60.0))
                .map_err(|e| format!("error: {e}"))?;
            let mut duration = duration_of(&run, plain.as_ref())?;
            let theta0 = run.start.map_or(0.0, |p| p.theta);
            let (reference, stops): (Box<dyn Reference<f64>>, Vec<f64>) = if plan_stops {
                let events = analyse(&&model, plain.as_ref(), duration, theta0);
                let hold = hold_time(&run);
                let planned = Planned::new(plain, &events, hold);
                duration += hold * planned.stops.len() as f64;
                let stops = planned.stops.clone();
                (Box::new(planned), stops)
            } else {
                (plain, Vec::new())
            };
            let trace =
                closed_loop(&model, &run, reference.as_ref(), &poles.0[..poles.1], duration, true)?;
            if let Some(path) = &csv {
                std::fs::write(path, report::csv(&model, &trace))
                    .map_err(|e| format!("error: cannot write {path}: {e}"))?;
            }
            if let Some(path) = &svg {
                let title = format!("{}: {}", model.description.name, run.reference);
                report::svg(&model, &trace, &title, path).map_err(|e| format!("error: {e}"))?;
            }
            Ok(report::summary(&model, &trace, poles.0, &stops))
        }
        Command::Sweep { file, run, poles, window } => {
            let model = load(&file)?;
            let reference = report::parse_reference(&run.reference, run.duration.unwrap_or(60.0))
                .map_err(|e| format!("error: {e}"))?;
            let duration = duration_of(&run, reference.as_ref())?;
            if !(window.is_finite() && window > 0.0 && 2.0 * window < duration) {
                return Err(format!(
                    "error: --window must be positive and less than half the duration ({duration} s)"
                ));
            }
            actuators(&run)?;
            let full = model.class.robot_type.full_maneuverability();
            let mut failure = None;
            let (points, threshold) = sweep(&poles.0, window, full, |a| {
                match closed_loop(&model, &run, reference.as_ref(), &[a], duration, false) {
                    Ok(t) => Some(t),
                    Err(e) => {
                        failure.get_or_insert(e);
                        None
                    }
                }
            });
            if let Some(e) = failure {
                return Err(e);
            }
            use std::fmt::Write as _;
            let mut out = format!(
                "{}: {} over {duration} s\n{:>8} {:>10} {:>16}\n",
                model.description.name, run.reference, "pole", "converges", "late peak [m]"
            );
            for p in &points {
                let yes = if p.converges { "yes" } else { "no" };
                let _ = writeln!(out, "{:>8.3} {:>10} {:>16.3e}", p.pole, yes, p.late_peak);
            }
            let _ = match threshold {
                Some(t) => writeln!(out, "threshold: the errors stop converging at a = {t:.3} 1/s"),
                None => writeln!(out, "threshold: every pole converged"),
            };
            let settlings: Vec<f64> =
                [run.steer_settling, run.drive_settling].into_iter().flatten().collect();
            if !settlings.is_empty() {
                let _ = writeln!(
                    out,
                    "practical criterion (paper V.C): a <= 5 / (2 x {:.3} s) = {:.3} 1/s",
                    settlings.iter().copied().fold(0.0, f64::max),
                    practical_pole_limit(&settlings)
                );
            }
            Ok(out)
        }
        Command::References { file, reference, duration, theta0 } => {
            let model = load(&file)?;
            let r = report::parse_reference(&reference, duration.unwrap_or(60.0))
                .map_err(|e| format!("error: {e}"))?;
            let d = duration.unwrap_or_else(|| r.duration());
            if !(d.is_finite() && d > 0.0 && d <= 1.0e5) {
                return Err(format!("error: duration must be in (0, 1e5] s, found {d}"));
            }
            let events = analyse(&&model, r.as_ref(), d, theta0);
            use std::fmt::Write as _;
            let mut out = format!(
                "{} (type {}): Table 4 condition: {}\n",
                model.description.name,
                model.class.robot_type.number(),
                model.class.reference_condition
            );
            if events.is_empty() {
                let _ = writeln!(out, "{reference}: no break over {d} s: tracked with no error");
            }
            for e in &events {
                let what = match e.what {
                    Break::Posture => "the posture reference jumps".to_string(),
                    Break::TangentAngle => format!("chi jumps by {:.4} rad", e.jump),
                    Break::Curvature => format!("kappa jumps by {:.4} 1/m", e.jump),
                    Break::Derivative => format!("the derivative jumps by {:.4}", e.jump),
                    Break::SteeringRange { wheel } => format!(
                        "wheel \"{}\" needs an angle outside its steering range",
                        model.description.wheels[wheel].name
                    ),
                };
                let _ = writeln!(out, "t = {:.3} s: {what}: {}", e.t, e.manoeuvre.as_str());
            }
            Ok(out)
        }
    }
}

/// How long a planned stop holds: long enough for the steering to settle.
fn hold_time(r: &RunArgs) -> f64 {
    let settle = r.steer_settling.map_or(0.0, |s| 1.5 * s);
    let rate = r.steer_rate.map_or(0.0, |w| std::f64::consts::PI / w);
    settle.max(rate).max(0.5)
}

/// The index of the wheel a `FLAG NAME=...` argument names.
fn wheel_index(model: &Model, flag: &str, name: &str) -> Result<usize, String> {
    let wheels = &model.description.wheels;
    wheels.iter().position(|w| w.name == name).ok_or_else(|| {
        let names: Vec<&str> = wheels.iter().map(|w| w.name.as_str()).collect();
        format!("error: {flag} {name}=...: no wheel named `{name}` (wheels: {})", names.join(", "))
    })
}

/// [`wheel_index`] for an argument that sets a steering angle.
fn steerable_wheel(model: &Model, flag: &str, name: &str) -> Result<usize, String> {
    let i = wheel_index(model, flag, name)?;
    let kind = model.description.wheels[i].kind();
    if matches!(kind, WheelKind::Fixed | WheelKind::Swedish) {
        return Err(format!(
            "error: {flag} {name}=...: wheel `{name}` is {}: its axle angle is constant",
            kind.as_str()
        ));
    }
    Ok(i)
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
