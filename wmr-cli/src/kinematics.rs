//! `wmr inspect`, `wmr ik` and `wmr fk`: the model's plan, evaluated on the arguments.

use crate::render;
use wmr::model::Model;
use wmr::{Kinematics, Motor, Posture, Velocity, WheelCommand, WheelKind, WheelReading};

/// `wmr inspect`: the classification and each wheel's equations.
pub fn inspect(model: &Model, json: bool) -> Result<String, String> {
    Ok(if json {
        render::to_json(&render::InspectJson::new(model))
    } else {
        render::inspect(model)
    })
}

/// `wmr ik`: every wheel's motion for a velocity at a posture; with `steering_rates`
/// (`--actuators`), every motor's set-points too.
pub fn ik(
    model: &Model,
    posture: &Posture,
    velocity: &Velocity,
    betas: &[(String, f64)],
    steering_rates: Option<&[(String, f64)]>,
    json: bool,
) -> Result<String, String> {
    let mut angles = model.initial_angles();
    for (name, angle) in betas {
        angles[steerable_wheel(model, "--beta", name)?] = *angle;
    }
    let solution = model.inverse(posture, velocity, &angles).map_err(|e| format!("error: {e}"))?;
    let motors = match steering_rates {
        Some(given) => {
            let mut rates = vec![0.0; model.description.wheels.len()];
            for (name, rate) in given {
                rates[steerable_wheel(model, "--steering-rate", name)?] = *rate;
            }
            let commands: Vec<WheelCommand> = solution.wheels.iter().map(|w| w.command).collect();
            let mut out = vec![Motor::default(); commands.len()];
            model.motors_into(&commands, &rates, &mut out).map_err(|e| format!("error: {e}"))?;
            Some(out)
        }
        None => None,
    };
    Ok(if json {
        render::to_json(&render::IkJson::new(model, &solution, motors.as_deref()))
    } else {
        render::ik(model, &solution, velocity.omega.is_none(), motors.as_deref())
    })
}

/// What `wmr fk` was given, as WHEEL=VALUE pairs.
pub struct Readings<'a> {
    /// `--phi-dot`.
    pub rates: &'a [(String, f64)],
    /// `--beta`.
    pub betas: &'a [(String, f64)],
    /// `--beta-dot`.
    pub beta_dots: &'a [(String, f64)],
}

/// `wmr fk`: odometry from the readings given; with `encoders`, the readings are the
/// motors' values in their own units, converted back first.
pub fn fk(
    model: &Model,
    theta: f64,
    given: &Readings<'_>,
    encoders: bool,
    json: bool,
) -> Result<String, String> {
    let wheels = &model.description.wheels;
    let mut readings: Vec<WheelReading> = model
        .initial_angles()
        .into_iter()
        .map(|beta| WheelReading { phi_dot: None, beta, beta_dot: None })
        .collect();
    let mut motors = vec![Motor::default(); wheels.len()];
    let mut positions = vec![false; wheels.len()];
    for (name, rate) in given.rates {
        let i = wheel_index(model, "--phi-dot", name)?;
        readings[i].phi_dot = Some(*rate);
        motors[i].drive = *rate;
    }
    for (name, angle) in given.betas {
        let i = steerable_wheel(model, "--beta", name)?;
        readings[i].beta = *angle;
        motors[i].steer = *angle;
        positions[i] = true;
    }
    for (name, rate) in given.beta_dots {
        let i = wheel_index(model, "--beta-dot", name)?;
        if encoders && wheels[i].kind() == WheelKind::Orientable {
            // The steering motor's rate: only its coupling enters the readings.
            motors[i].steer_rate = *rate;
            continue;
        }
        if wheels[i].kind() != WheelKind::Castor {
            return Err(format!(
                "error: --beta-dot {name}=...: wheel `{name}` is {}: only a castor's steering rate is read (an orientable wheel's follows from its angle)",
                wheels[i].kind().as_str()
            ));
        }
        readings[i].beta_dot = Some(*rate);
        motors[i].steer_rate = *rate;
    }
    if encoders {
        // Back to wheel motions by the plan's conversions; what was not given stays
        // unread (and unconverted angles keep the file's initial ones).
        for (i, (w, r)) in model.plan.wheels().iter().zip(readings.iter_mut()).enumerate() {
            let like = WheelCommand::rest(w.spec.kind, w.spec.initial_angle);
            let c = wmr::eval::reading_of_motor(&w.actuator, &motors[i], like);
            r.phi_dot = r.phi_dot.map(|_| c.phi_dot());
            if positions[i] {
                r.beta = c.beta().unwrap_or(r.beta);
            }
            r.beta_dot = r.beta_dot.and(c.beta_dot());
        }
    }
    let odometry = model.forward(theta, &readings).map_err(|e| format!("error: {e}"))?;
    Ok(if json { render::to_json(&odometry) } else { render::fk(&odometry) })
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
