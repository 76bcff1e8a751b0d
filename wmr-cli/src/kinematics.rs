//! `wmr inspect`, `wmr ik` and `wmr fk`: the model's plan, evaluated on the arguments.

use crate::render;
use wmr::model::Model;
use wmr::{Acceleration, Kinematics, Motor, Posture, Velocity, WheelCommand, WheelKind};
use wmr::{RobotAcceleration, WheelAcceleration, WheelReading};

/// `wmr inspect`: the classification and each wheel's equations.
pub fn inspect(model: &Model, json: bool) -> Result<String, String> {
    Ok(if json {
        render::to_json(&render::InspectJson::new(model))
    } else {
        render::inspect(model)
    })
}

/// `--acceleration AX,AY[,ALPHA]`: an acceleration in G, alpha completed where omega is.
pub fn parse_acceleration(s: &str) -> Result<Acceleration, String> {
    let v = crate::args::parse_velocity(s)?;
    Ok(Acceleration { ax: v.vx, ay: v.vy, alpha: v.omega })
}

/// The acceleration level of `wmr ik --acceleration`: the completed acceleration and
/// every wheel's accelerations, in file order.
pub struct Accelerations {
    /// The robot's acceleration, alpha completed.
    pub robot: RobotAcceleration,
    /// Per wheel.
    pub wheels: Vec<WheelAcceleration>,
}

/// `wmr ik`: every wheel's motion for a velocity at a posture; with `acceleration`,
/// every wheel's accelerations (the acceleration level, eqs. 4, 11, 12 and each wheel's
/// equations differentiated); with `steering_rates` (`--actuators`), every motor's
/// set-points too.
pub fn ik(
    model: &Model,
    posture: &Posture,
    velocity: &Velocity,
    acceleration: Option<&Acceleration>,
    betas: &[(String, f64)],
    steering_rates: Option<&[(String, f64)]>,
    json: bool,
) -> Result<String, String> {
    let mut angles = model.initial_angles();
    for (name, angle) in betas {
        angles[steerable_wheel(model, "--beta", name)?] = *angle;
    }
    let solution = model.inverse(posture, velocity, &angles).map_err(|e| format!("error: {e}"))?;
    let accelerations = match acceleration {
        Some(a) => {
            let n = angles.len();
            let mut out = vec![WheelCommand::rest(WheelKind::Fixed, 0.0); n];
            let mut wheels = vec![WheelAcceleration::default(); n];
            let (_, robot) = model
                .inverse_acceleration_into(posture, velocity, a, &angles, &mut out, &mut wheels)
                .map_err(|e| format!("error: {e}"))?;
            Some(Accelerations { robot, wheels })
        }
        None => None,
    };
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
        let acc = accelerations.as_ref();
        render::to_json(&render::IkJson::new(model, &solution, acc, motors.as_deref()))
    } else {
        let mut out = render::ik(model, &solution, velocity.omega.is_none(), motors.as_deref());
        if let (Some(acc), Some(a)) = (&accelerations, acceleration) {
            out.push_str(&render::ik_acceleration(model, &solution, acc, a.alpha.is_none()));
        }
        out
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
    // Under --encoders, a reading with no motor or encoder to convert it is refused, not
    // read as zero.
    let plans = model.plan.wheels();
    let convertible = |flag: &str, name: &str, factor: f64, what: &str| {
        if encoders && factor == 0.0 {
            return Err(format!(
                "error: {flag} {name}=...: with --encoders the reading is a motor's, and wheel `{name}` has no {what}: give its motions in rad and rad/s without --encoders"
            ));
        }
        Ok(())
    };
    const DRIVE: &str = "drive motor (`actuator.drive` is for driven wheels)";
    const STEER: &str = "steering encoder (`actuator.steer`)";
    for (name, rate) in given.rates {
        let i = wheel_index(model, "--phi-dot", name)?;
        convertible("--phi-dot", name, plans[i].actuator.drive, DRIVE)?;
        readings[i].phi_dot = Some(*rate);
        motors[i].drive = *rate;
    }
    for (name, angle) in given.betas {
        let i = steerable_wheel(model, "--beta", name)?;
        convertible("--beta", name, plans[i].actuator.steer, STEER)?;
        readings[i].beta = *angle;
        motors[i].steer = *angle;
        positions[i] = true;
    }
    for (name, rate) in given.beta_dots {
        let i = wheel_index(model, "--beta-dot", name)?;
        if encoders && wheels[i].kind() == WheelKind::Orientable {
            // The steering motor's rate: only its coupling enters the readings.
            convertible("--beta-dot", name, plans[i].actuator.steer, STEER)?;
            motors[i].steer_rate = *rate;
            continue;
        }
        if wheels[i].kind() != WheelKind::Castor {
            let read = if encoders {
                "only a castor's or an orientable wheel's steering motor rate is read"
            } else {
                "only a castor's steering rate is read (an orientable wheel's follows from its angle)"
            };
            return Err(format!(
                "error: --beta-dot {name}=...: wheel `{name}` is {}: {read}",
                wheels[i].kind().as_str()
            ));
        }
        convertible("--beta-dot", name, plans[i].actuator.steer, STEER)?;
        readings[i].beta_dot = Some(*rate);
        motors[i].steer_rate = *rate;
    }
    if encoders {
        // Back to wheel motions by the plan's conversions; what was not given stays
        // unread (and unconverted angles keep the file's initial ones).
        for (i, (w, r)) in plans.iter().zip(readings.iter_mut()).enumerate() {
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

/// `wmr fk --deviation`: the model with these wheels' `odometry_deviation` replaced, each
/// a positive speed (m/s) on a wheel the odometry reads; then every such wheel must have
/// one, as the description's rule asks.
pub fn with_deviations(model: Model, given: &[(String, f64)]) -> Result<Model, String> {
    if given.is_empty() {
        return Ok(model);
    }
    let mut d = model.description.clone();
    for (name, sigma) in given {
        let i = wheel_index(&model, "--deviation", name)?;
        if !(sigma.is_finite() && *sigma > 0.0) {
            return Err(format!(
                "error: --deviation {name}={sigma}: a deviation is a positive speed in m/s (the wheel's readings' standard deviation), e.g. --deviation {name}=0.02"
            ));
        }
        if !d.wheels[i].odometry_reads() {
            return Err(format!(
                "error: --deviation {name}=...: wheel `{name}` is neither driven nor steered, so the odometry reads nothing of it"
            ));
        }
        d.wheels[i].odometry_deviation = Some(*sigma);
    }
    if let Some(w) = d.wheels.iter().find(|w| w.odometry_reads() && w.odometry_deviation.is_none())
    {
        return Err(format!(
            "error: --deviation: wheel `{}` has no deviation (in the description or by --deviation); the odometry weighs every wheel it reads by the inverse of its deviation, so give each of them one: --deviation {}=SIGMA",
            w.name, w.name
        ));
    }
    Model::from_description(d).map_err(|e| format!("error: {e}"))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn model(name: &str) -> Model {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
        Model::load(format!("{root}/robots/{name}.yaml")).unwrap()
    }

    #[test]
    fn acceleration_json_is_the_acceleration_level() {
        // `wmr ik ... --acceleration AX,AY[,ALPHA] --json`: each wheel entry gains
        // phi_ddot, an orientable wheel's beta_dot, a castor's beta_ddot; the top level
        // the completed acceleration. The numbers are the loaded model's (tested against
        // finite differences in tests/acceleration.rs).
        for (name, velocity, acceleration) in [
            ("forklift", "0.2,0.5", "0.1,-0.3"),
            ("swerve", "0.4,-0.2,0.3", "0.5,0.1,-0.2"),
            ("powered_castor", "0.3,0.1,0.2", "0.1,-0.2,0.05"),
            ("mecanum", "0.3,-0.7,0.4", "1,0,0.1"),
        ] {
            let m = model(name);
            let p = Posture::new(1.0, -2.0, 0.4);
            let v = crate::args::parse_velocity(velocity).unwrap();
            let a = parse_acceleration(acceleration).unwrap();
            let out = ik(&m, &p, &v, Some(&a), &[], None, true).unwrap();
            let json: serde_json::Value = serde_json::from_str(&out).unwrap();
            let n = m.description.wheels.len();
            let mut cmds = vec![WheelCommand::rest(WheelKind::Fixed, 0.0); n];
            let mut acc = vec![WheelAcceleration::default(); n];
            let (_, robot) = m
                .inverse_acceleration_into(&p, &v, &a, &m.initial_angles(), &mut cmds, &mut acc)
                .unwrap();
            assert_eq!(json["acceleration"]["alpha"].as_f64(), Some(robot.alpha), "{name}");
            assert_eq!(json["acceleration"]["ax"].as_f64(), Some(a.ax));
            for ((w, c), x) in json["wheels"].as_array().unwrap().iter().zip(&cmds).zip(&acc) {
                assert_eq!(w["phi_dot"].as_f64(), Some(c.phi_dot()), "{name}");
                assert_eq!(w["phi_ddot"].as_f64(), Some(x.phi_ddot), "{name}");
                let key = |k: &str| w.get(k).and_then(serde_json::Value::as_f64);
                match c.kind() {
                    WheelKind::Orientable => assert_eq!(key("beta_dot"), Some(x.beta_dot)),
                    WheelKind::Castor => {
                        assert_eq!(key("beta_ddot"), Some(x.beta_ddot));
                        assert_eq!(key("beta_dot"), c.beta_dot());
                    }
                    WheelKind::Swedish => {
                        assert_eq!(key("roller_phi_ddot"), Some(x.roller_phi_ddot))
                    }
                    WheelKind::Fixed => assert!(w.get("beta_dot").is_none()),
                }
            }
            // Without --acceleration, the JSON is the velocity level's alone.
            let plain = ik(&m, &p, &v, None, &[], None, true).unwrap();
            assert!(!plain.contains("phi_ddot") && !plain.contains("\"acceleration\""));
            // The table shows the same numbers.
            let table = ik(&m, &p, &v, Some(&a), &[], None, false).unwrap();
            assert!(table.contains(&format!("alpha = {:.6} rad/s^2", robot.alpha)), "{table}");
        }
    }

    #[test]
    fn acceleration_errors_are_the_models() {
        let m = model("differential_drive");
        // Along the rolling direction (x in R at theta = 0), turning at 0.5 rad/s.
        let v = crate::args::parse_velocity("1,0,0.5").unwrap();
        // On the axle, with the centripetal part (omega times the speed across): no alpha
        // given.
        let a = parse_acceleration("0.1,0.5").unwrap();
        let e = ik(&m, &Posture::default(), &v, Some(&a), &[], None, false).unwrap_err();
        assert!(e.starts_with("error: the origin of R is on the fixed wheels' axle"), "{e}");
        // A lateral acceleration without its centripetal part.
        let a = parse_acceleration("0.3,0,0.1").unwrap();
        let e = ik(&m, &Posture::default(), &v, Some(&a), &[], None, false).unwrap_err();
        assert!(e.contains("eq. 11 differentiated") && e.contains("0.500000 m/s^2 off"), "{e}");
        let a = parse_acceleration("0.3,0.5,0.1").unwrap();
        assert!(ik(&m, &Posture::default(), &v, Some(&a), &[], None, false).is_ok());
        assert!(parse_acceleration("1").is_err() && parse_acceleration("1,NaN").is_err());
    }
}
