//! `wmr inspect`, `wmr ik` and `wmr fk`: the model's plan, evaluated on the arguments.

use crate::render;
use wmr::model::Model;
use wmr::{Posture, Velocity, WheelKind, WheelReading};

/// `wmr inspect`: the classification and each wheel's equations.
pub fn inspect(model: &Model, json: bool) -> Result<String, String> {
    Ok(if json {
        render::to_json(&render::InspectJson::new(model))
    } else {
        render::inspect(model)
    })
}

/// `wmr ik`: every wheel's motion for a velocity at a posture.
pub fn ik(
    model: &Model,
    posture: &Posture,
    velocity: &Velocity,
    betas: &[(String, f64)],
    json: bool,
) -> Result<String, String> {
    let mut angles = model.initial_angles();
    for (name, angle) in betas {
        angles[steerable_wheel(model, "--beta", name)?] = *angle;
    }
    let solution = model.inverse(posture, velocity, &angles).map_err(|e| format!("error: {e}"))?;
    Ok(if json {
        render::to_json(&solution)
    } else {
        render::ik(model, &solution, velocity.omega.is_none())
    })
}

/// `wmr fk`: odometry from the readings given.
pub fn fk(
    model: &Model,
    theta: f64,
    rates: &[(String, f64)],
    betas: &[(String, f64)],
    beta_dots: &[(String, f64)],
    json: bool,
) -> Result<String, String> {
    let wheels = &model.description.wheels;
    let mut readings: Vec<WheelReading> = model
        .initial_angles()
        .into_iter()
        .map(|beta| WheelReading { phi_dot: None, beta, beta_dot: None })
        .collect();
    for (name, rate) in rates {
        readings[wheel_index(model, "--phi-dot", name)?].phi_dot = Some(*rate);
    }
    for (name, angle) in betas {
        readings[steerable_wheel(model, "--beta", name)?].beta = *angle;
    }
    for (name, rate) in beta_dots {
        let i = wheel_index(model, "--beta-dot", name)?;
        if wheels[i].kind() != WheelKind::Castor {
            return Err(format!(
                "error: --beta-dot {name}=...: wheel `{name}` is {}: only a castor's steering rate is read (an orientable wheel's follows from its angle)",
                wheels[i].kind().as_str()
            ));
        }
        readings[i].beta_dot = Some(*rate);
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
