//! Parsing the command line's numbers and the options every closed loop takes.

use wmr::control::LowLevel;
use wmr::{Posture, Velocity};
use wmr_sim::{Actuators, DriveDynamics, Noise, SteerDynamics};

/// What a closed-loop run needs besides the poles.
#[derive(clap::Args, Clone)]
pub struct RunArgs {
    /// The reference: line:SPEED[,HEADING[,X0,Y0]], circle:RADIUS,SPEED[,CX,CY],
    /// lemniscate:SIZE,SPEED[,CX,CY], polyline:SPEED;X,Y;X,Y[;...], csv:FILE[,SPEED].
    #[arg(long)]
    pub reference: String,
    /// Simulated time (s); default: the reference's own (60 s for a line).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Controller sample time (s).
    #[arg(long, default_value_t = 0.001)]
    pub dt: f64,
    /// Initial posture X,Y,THETA (default 0,0,0, as in the paper).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_posture)]
    pub start: Option<Posture>,
    /// First-order steering with this 2 % settling time (s); default ideal.
    #[arg(long)]
    pub steer_settling: Option<f64>,
    /// Steering rate limit (rad/s).
    #[arg(long)]
    pub steer_rate: Option<f64>,
    /// Second-order traction with this 2 % settling time (s); default ideal.
    #[arg(long)]
    pub drive_settling: Option<f64>,
    /// Overshoot of the second-order traction (fraction, e.g. 0.15).
    #[arg(long, default_value_t = 0.15)]
    pub drive_overshoot: f64,
    /// Seeded Gaussian noise on the measured posture (1 cm, 0.01 rad) and sensed angles
    /// (0.01 rad; with --odometry the posture comes from the encoders instead).
    #[arg(long)]
    pub noise: Option<u64>,
    /// Gaussian noise on every encoder rate (rad/s, drawn each sample; needs --noise).
    #[arg(long)]
    pub encoder_noise: Option<f64>,
    /// Localize by dead reckoning from the encoders instead of a posture sensor: the
    /// controller sees the odometry's estimate; the summary adds its final drift.
    #[arg(long)]
    pub odometry: bool,
    /// Simulate the plant with another description of the same wheels (another
    /// icr_factor, radius or position): what a model error costs the controller.
    #[arg(long)]
    pub plant: Option<String>,
    /// Compensate the low-level loops: the controller feeds forward the kinematic
    /// commands' derivatives (beta + tau beta_dot; phi_dot + 2 zeta / wn phi_ddot +
    /// phi_dddot / wn^2) for the loops that --steer-settling and --drive-settling give.
    #[arg(long)]
    pub compensate: bool,
    /// With --compensate: the controller's model of the loops K times slower than the
    /// plant's (tau K, wn / K): a model error, e.g. 1.2 or 0.8.
    #[arg(long)]
    pub model_scale: Option<f64>,
    /// Discretize the control velocity over --dt (WPILib's ChassisSpeeds.discretize;
    /// robots of full maneuverability).
    #[arg(long)]
    pub discretize: bool,
    /// Scale each orientable wheel's drive by cos(beta - beta_sensed) while its steering
    /// catches up (WPILib's cosineScale); the plant senses the steering angles.
    #[arg(long)]
    pub cosine_scaling: bool,
}

#[derive(Clone, Copy)]
pub struct Poles(pub [f64; 3], pub usize);

pub fn parse_poles(s: &str) -> Result<Poles, String> {
    let v = parse_numbers::<1, 3>(s)?;
    let mut p = [v[0]; 3];
    p[..v.len()].copy_from_slice(&v);
    Ok(Poles(p, v.len()))
}

#[derive(Clone)]
pub struct PoleRange(pub Vec<f64>);

pub fn parse_range(s: &str) -> Result<PoleRange, String> {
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

/// The low-level model a compensating controller uses, if --compensate: the plant's
/// loops, scaled by --model-scale.
pub fn compensation(r: &RunArgs, act: &Actuators) -> Result<Option<LowLevel<f64>>, String> {
    match (r.compensate, r.model_scale) {
        (false, Some(_)) => Err("error: --model-scale needs --compensate".into()),
        (false, None) => Ok(None),
        (true, Some(k)) if !(k.is_finite() && k > 0.0) => {
            Err(format!("error: --model-scale must be positive, found {k}"))
        }
        (true, k) => Ok(Some(act.low_level().scaled(k.unwrap_or(1.0)))),
    }
}

/// How long a planned stop holds: long enough for the steering to settle.
pub fn hold_time(r: &RunArgs) -> f64 {
    let settle = r.steer_settling.map_or(0.0, |s| 1.5 * s);
    let rate = r.steer_rate.map_or(0.0, |w| std::f64::consts::PI / w);
    settle.max(rate).max(0.5)
}

/// The actuators a run asks for.
pub fn actuators(r: &RunArgs) -> Result<Actuators, String> {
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

pub fn parse_posture(s: &str) -> Result<Posture, String> {
    let v = parse_numbers::<3, 3>(s)?;
    Ok(Posture::new(v[0], v[1], v[2]))
}

pub fn parse_velocity(s: &str) -> Result<Velocity, String> {
    let v = parse_numbers::<2, 3>(s)?;
    Ok(match v[..] {
        [vx, vy, w] => Velocity::new(vx, vy, w),
        _ => Velocity::linear(v[0], v[1]),
    })
}

/// `WHEEL=NUMBER` (an angle or a rate, by flag).
pub fn parse_named(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s.split_once('=').ok_or("expected WHEEL=NUMBER, e.g. caster=0.3")?;
    let value: f64 = value.trim().parse().map_err(|_| format!("`{value}` is not a number"))?;
    if !value.is_finite() {
        return Err(format!("{value} is not a finite number"));
    }
    Ok((name.trim().to_string(), value))
}
