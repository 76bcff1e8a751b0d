//! The `wmr` command line: inspect, solve and simulate robot descriptions at run time.
//! One module per group of subcommands; what they print is `render`'s.

mod args;
mod estimate;
mod generate;
mod kinematics;
mod new;
mod render;
mod ros;
mod schema;
mod simulate;

use args::{
    PoleRange, Poles, RunArgs, parse_named, parse_poles, parse_posture, parse_range, parse_velocity,
};
use clap::{Parser, Subcommand};
use std::process::ExitCode;
use wmr::model::Model;
use wmr::{Posture, Velocity};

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
        /// Acceleration AX,AY[,ALPHA] in G (m/s^2, rad/s^2): also every wheel's
        /// accelerations (phi_ddot; beta_dot of orientable wheels, beta_ddot of castors).
        /// Alpha is completed where omega is; on the fixed axle it must be given and the
        /// acceleration must keep the velocity along the rolling direction.
        #[arg(long, allow_hyphen_values = true, value_parser = kinematics::parse_acceleration)]
        acceleration: Option<wmr::Acceleration>,
        /// Sensed castor angle or previous steering angle, WHEEL=ANGLE (radians).
        #[arg(long = "beta", allow_hyphen_values = true, value_parser = parse_named)]
        betas: Vec<(String, f64)>,
        /// Also print every motor's set-points in its own units (the description's
        /// `actuator`): drive rates, steering positions and rates.
        #[arg(long)]
        actuators: bool,
        /// With --actuators: an orientable wheel's steering rate, WHEEL=RATE (rad/s),
        /// for the coupling of a coaxial module (default 0).
        #[arg(long = "steering-rate", allow_hyphen_values = true, value_parser = parse_named)]
        steering_rates: Vec<(String, f64)>,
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
        /// Measured steering rate of a castor, WHEEL=RATE (rad/s); with --encoders, of
        /// any steered wheel's steering motor.
        #[arg(long = "beta-dot", allow_hyphen_values = true, value_parser = parse_named)]
        beta_dots: Vec<(String, f64)>,
        /// Read --phi-dot, --beta and --beta-dot as encoder values in the motors' own
        /// units (the description's `actuator`): drive rate, steering position and rate.
        #[arg(long)]
        encoders: bool,
        /// A wheel's odometry deviation for this run, WHEEL=SIGMA (m/s), in place of the
        /// description's `odometry_deviation`: the fit weighs each wheel by its inverse.
        #[arg(long = "deviation", allow_hyphen_values = true, value_parser = parse_named)]
        deviations: Vec<(String, f64)>,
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
        #[command(flatten)]
        estimator: estimate::EstimatorArgs,
    },
    /// Odometry calibration (UMBmark's spirit): the wheel radii and the geometry scale
    /// that make a logged run's wheel readings reproduce its logged postures.
    Calibrate {
        /// The robot description (YAML).
        file: String,
        /// The run: the CSV of `wmr simulate --csv` (x, y, theta: the measured posture,
        /// x and y empty for a gyro-only log; NAME_phi_dot and NAME_beta: the readings).
        #[arg(long)]
        log: String,
        /// Length of the dead-reckoning windows fitted (s).
        #[arg(long, default_value_t = 2.0)]
        window: f64,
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
        /// Convergence is judged on the error's envelope, its peaks over quarters of
        /// WINDOW seconds: its decay rate over the run's second half and its last level
        /// against the first WINDOW's.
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
        /// Initial heading of a restricted robot (rad), starting on the reference.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        theta0: f64,
        /// Start posture X,Y,THETA at rest, off the reference or on it: the start is
        /// analysed too, and the path connecting it (eq. 6 with --poles).
        #[arg(long, allow_hyphen_values = true, value_parser = parse_posture)]
        start: Option<Posture>,
        /// Poles A[,A[,A]] (1/s) of the connection from --start.
        #[arg(long, default_value = "1", value_parser = parse_poles)]
        poles: Poles,
    },
    /// Import a robot description from another format (URDF).
    Import {
        #[command(subcommand)]
        from: ros::Import,
    },
    /// Export a description's parameters for ROS 2 (nav2, ros2_control).
    Export {
        #[command(subcommand)]
        to: ros::Export,
    },
    /// The controller as a header-only C99 file (NAME.h) or as the derive's expansion in
    /// a plain Rust file (NAME.rs), printed from the same kinematic plan.
    Generate {
        /// The robot description (YAML).
        file: String,
        /// The language.
        #[arg(long, value_enum)]
        lang: generate::Lang,
        /// The scalar type.
        #[arg(long, value_enum, default_value = "double")]
        float: generate::Scalar,
        /// Prefix of every C name (NAME_inverse, NAME.h), or the Rust struct's name
        /// (camel-cased); default: the robot's name.
        #[arg(long)]
        prefix: Option<String>,
        /// Folder to write NAME.h or NAME.rs into; `-` prints it instead.
        #[arg(long, default_value = ".")]
        out: String,
    },
    /// Print a JSON Schema of the description, for editors: save it and start a robot
    /// file with `# yaml-language-server: $schema=FILE`.
    Schema,
    /// Write a commented starting description of a common layout, which `wmr inspect`
    /// accepts as it is.
    New {
        /// The layout.
        #[arg(long, value_enum, value_name = "KIND")]
        template: new::Template,
        /// The robot's name (an identifier such as `my_robot`).
        name: String,
        /// Where to write it (default NAME.yaml; `-`: standard output). An existing
        /// file is never overwritten.
        #[arg(long, value_name = "FILE")]
        out: Option<String>,
    },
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

/// Loads a description; every diagnostic on its own line, with the offending line.
pub(crate) fn load(file: &str) -> Result<Model, String> {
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

/// Runs one subcommand; its output, or the message of an exit with status 2.
fn execute(command: Command) -> Result<String, String> {
    match command {
        Command::Inspect { file, json } => kinematics::inspect(&load(&file)?, json),
        Command::Ik {
            file,
            posture,
            velocity,
            acceleration,
            betas,
            actuators,
            steering_rates,
            json,
        } => {
            let rates = actuators.then_some(steering_rates.as_slice());
            let acc = acceleration.as_ref();
            kinematics::ik(&load(&file)?, &posture, &velocity, acc, &betas, rates, json)
        }
        Command::Fk { file, theta, rates, betas, beta_dots, encoders, deviations, json } => {
            let read = kinematics::Readings { rates: &rates, betas: &betas, beta_dots: &beta_dots };
            let model = kinematics::with_deviations(load(&file)?, &deviations)?;
            kinematics::fk(&model, theta, &read, encoders, json)
        }
        Command::Simulate { file, run, poles, plan_stops, csv, svg, estimator } => {
            simulate::simulate(
                &load(&file)?,
                &run,
                poles,
                plan_stops,
                csv.as_deref(),
                svg.as_deref(),
                &estimator,
            )
        }
        Command::Calibrate { file, log, window } => {
            estimate::calibrate(&load(&file)?, &log, window)
        }
        Command::Sweep { file, run, poles, window } => {
            simulate::sweep(&load(&file)?, &run, &poles, window)
        }
        Command::References { file, reference, duration, theta0, start, poles } => {
            simulate::references(&load(&file)?, &reference, duration, theta0, start, poles)
        }
        Command::Import { from } => ros::import(from),
        Command::Export { to } => ros::export(&to, &load(to.file())?),
        Command::Generate { file, lang, float, prefix, out } => {
            let request = generate::Request {
                file: &file,
                lang,
                float,
                prefix: prefix.as_deref(),
                out: &out,
            };
            generate::generate(&load(&file)?, &request)
        }
        Command::Schema => Ok(schema::text()),
        Command::New { template, name, out } => new::new(template, &name, out.as_deref()),
    }
}
