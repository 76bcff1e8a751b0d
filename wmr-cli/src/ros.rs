//! `wmr import urdf` and `wmr export nav2 | ros2-control`: a URDF in, a wmr description
//! out (wmr-urdf's importer), and a description's ROS 2 parameters out (its exports).

use clap::Subcommand;
use wmr::model::Model;
use wmr_urdf::{ImportError, ImportOptions};

/// What `wmr import` reads.
#[derive(Subcommand)]
pub enum Import {
    /// A URDF (xacro expanded): its wheels as a wmr description (YAML, on stdout or
    /// into --out); what was left out, assumed or is to be checked goes to stderr.
    Urdf {
        /// The URDF file.
        file: String,
        /// The link whose frame is R, its origin projected on the ground (default: the
        /// root link).
        #[arg(long, value_name = "LINK")]
        base: Option<String>,
        /// A Swedish wheel's roller angle, JOINT=ANGLE (radians), by the URDF name of
        /// its spin joint: URDF cannot say it, and a wheel given one is Swedish.
        #[arg(long = "gamma", value_name = "JOINT=ANGLE", allow_hyphen_values = true, value_parser = parse_joint_value)]
        gammas: Vec<(String, f64)>,
        /// A wheel's radius, JOINT=R (metres), for a wheel whose link has no collision
        /// cylinder or sphere; it overrides the collision.
        #[arg(long = "radius", value_name = "JOINT=R", value_parser = parse_joint_value)]
        radii: Vec<(String, f64)>,
        /// Leave out a URDF joint (a spin or steering joint that is no wheel's).
        #[arg(long = "ignore", value_name = "JOINT")]
        ignore: Vec<String>,
        /// Import fixed wheels on parallel axles as skid steer even where the URDF
        /// mentions mecanum wheels.
        #[arg(long)]
        skid_steer: bool,
        /// Write the description here instead of stdout.
        #[arg(long, value_name = "FILE")]
        out: Option<String>,
    },
}

/// What `wmr export` writes (YAML, on stdout).
#[derive(Subcommand)]
pub enum Export {
    /// nav2 parameters: the MPPI controller's motion model and velocity and
    /// acceleration bounds, and the velocity smoother's, inside which wmr's safety layer
    /// scales nothing down.
    Nav2 {
        /// The robot description (YAML).
        file: String,
    },
    /// ros2_control parameters of the ros2_controllers controller with the robot's
    /// geometry (diff drive, skid steer, mecanum, omni wheels, bicycle, tricycle,
    /// Ackermann), or why none has it.
    #[command(name = "ros2-control")]
    Ros2Control {
        /// The robot description (YAML).
        file: String,
    },
}

/// `JOINT=VALUE`, split at the last `=` (URDF joint names may hold one).
fn parse_joint_value(s: &str) -> Result<(String, f64), String> {
    let Some((joint, value)) = s.rsplit_once('=') else {
        return Err(format!(
            "expected JOINT=VALUE with a URDF joint's name, e.g. wheel_joint=0.1, found `{s}`"
        ));
    };
    if joint.is_empty() {
        return Err(format!(
            "expected JOINT=VALUE with a URDF joint's name before `=`, found `{s}`"
        ));
    }
    let x: f64 = value.trim().parse().map_err(|_| format!("`{value}` is not a number"))?;
    Ok((joint.to_string(), x))
}

/// `wmr import ...`: the description, or nothing when it went into `--out`; the
/// import's notes on stderr.
pub fn import(what: Import) -> Result<String, String> {
    let Import::Urdf { file, base, gammas, radii, ignore, skid_steer, out } = what;
    let text = std::fs::read_to_string(&file)
        .map_err(|e| format!("error: {file}: cannot read the URDF: {e}"))?;
    let options = ImportOptions { base, gammas, radii, ignore, skid_steer, ..Default::default() };
    let imported = wmr_urdf::import(&file, &text, &options).map_err(|e| with_source(&e))?;
    for note in &imported.notes {
        eprintln!("note: {note}");
    }
    match out {
        None => Ok(imported.yaml),
        Some(path) => {
            std::fs::write(&path, &imported.yaml)
                .map_err(|e| format!("error: cannot write {path}: {e}"))?;
            Ok(String::new())
        }
    }
}

/// `wmr export ...` of a loaded description.
pub fn export(what: &Export, model: &Model) -> Result<String, String> {
    let out = match what {
        Export::Nav2 { .. } => wmr_urdf::nav2(model),
        Export::Ros2Control { .. } => wmr_urdf::ros2_control(model),
    };
    out.map_err(|e| format!("error: {e}"))
}

impl Export {
    /// The description to export.
    pub fn file(&self) -> &str {
        match self {
            Export::Nav2 { file } | Export::Ros2Control { file } => file,
        }
    }
}

/// An import error followed by the URDF line it names and a caret under its column, as
/// `wmr` shows a description's errors.
fn with_source(e: &ImportError) -> String {
    if e.line == 0 { format!("error: {e}") } else { format!("error: {}", e.with_source()) }
}
