//! nav2 parameters from a wmr model: the MPPI controller's motion model and velocity
//! and acceleration bounds, and the velocity smoother's, such that nav2 never asks for
//! a velocity that wmr's safety layer would scale down.
//!
//! Parameter names are nav2's Jazzy and Kilted releases (ros-navigation/navigation2,
//! branches `jazzy`, `kilted`): `nav2_mppi_controller/src/optimizer.cpp` (`vx_max`,
//! `vx_min`, `vy_max`, `wz_max`, `ax_max`, `ax_min`, `ay_max`, `ay_min`, `az_max`),
//! `nav2_mppi_controller/include/nav2_mppi_controller/motion_models.hpp`
//! (`motion_model: "DiffDrive" | "Omni" | "Ackermann"`,
//! `AckermannConstraints.min_turning_r`), `nav2_velocity_smoother/src/velocity_smoother.cpp`
//! (`max_velocity`, `min_velocity`, `max_accel`, `max_decel`, `velocity_timeout`). Its
//! main branch (after Kilted) loads motion models as plugins instead.

use crate::emit;
use crate::error::ExportError;
use crate::rows::{Rate, rate};
use std::f64::consts::{FRAC_1_SQRT_2, PI};
use wmr_model::{KindParams, Model};
use wmr_runtime::{AxleCase, RobotType};

/// nav2's motion model for a robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MotionModel {
    /// Types 1, 3, 5: (vx, vy, wz) free.
    Omni,
    /// Type 2 (or a type 4 whose steering turns it about the origin of R): vy = 0.
    DiffDrive,
    /// Type 4: vy = 0 and |vx / wz| at least this turning radius (metres).
    Ackermann(f64),
}

/// Bounds on nav2's velocity commands (vx, vy, wz) and their rates of change, each
/// symmetric; `None` where the description sets no bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nav2Bounds {
    /// The motion model.
    pub model: MotionModel,
    /// Largest |vx|, |vy| (0 unless omnidirectional), |wz|.
    pub velocity: [Option<f64>; 3],
    /// Largest change per second of vx, vy, wz.
    pub acceleration: [Option<f64>; 3],
}

fn error(model: &Model, message: String) -> ExportError {
    ExportError { file: model.description.file.clone(), wheel: None, message }
}

/// Computes the motion model and the bounds.
///
/// The rule (so that a velocity nav2 commands inside its bounds is one wmr's safety
/// layer passes unscaled, `wmr-runtime/src/safety.rs`):
///
/// 1. Start from the description's limits: `vx` from `linear_speed` (for an
///    omnidirectional robot `linear_speed / sqrt(2)` for both `vx` and `vy`, the largest
///    square inside wmr's disc |(u, v)| <= `linear_speed`), `wz` from `angular_speed`;
///    where one is missing but `wheel_speed` is given, the largest value of that
///    coordinate alone that keeps every driven wheel within `wheel_speed`.
/// 2. With `wheel_speed`, scale all of them by the largest k <= 1 such that no driven
///    wheel exceeds it anywhere in the set nav2 samples (the box, and for Ackermann
///    also |wz| <= |vx| / `min_turning_r`). Every |phi_dot| is a convex function of the
///    body velocity, homogeneous of degree one (exactly linear for fixed and Swedish
///    wheels, the contact point's speed over r for steered ones, a bound over every
///    angle for castors), so its maximum over the set is at a vertex, and k is the
///    limit over the largest vertex value.
/// 3. Accelerations likewise from `linear_acceleration` (over sqrt(2) per axis when
///    omnidirectional), `angular_acceleration` and `wheel_acceleration` (exact for fixed
///    and Swedish wheels; for steered wheels the same bound holds between two
///    velocities on the same steering branch).
///
/// A skid-steer base (`skid_steer`) is `DiffDrive`, its wheels' rates those of the ICR
/// model (each wheel's lever along the axle scaled by `icr_factor` about the axle's
/// centre), as wmr commands them.
///
/// `min_turning_r` (Ackermann) is the smallest turning radius of the origin of R such
/// that every larger radius, to either side, needs steering angles inside every
/// `steering_range` (one of beta + k pi, as wmr chooses its branch), raised by 1e-6
/// relative so that nav2's single-precision clamp stays inside.
pub fn nav2_bounds(model: &Model) -> Result<Nav2Bounds, ExportError> {
    let d = &model.description;
    let class = &model.class;
    let motion = match class.robot_type {
        RobotType::Type1 | RobotType::Type3 | RobotType::Type5 => MotionModel::Omni,
        RobotType::Type2 | RobotType::Type4 => {
            if class.axle != AxleCase::OnAxle {
                return Err(error(model, "the origin of R is off the fixed wheels' axle, where it moves sideways while turning; nav2's DiffDrive and Ackermann models move their base frame along its X axis only: describe the robot with R on the axle (e.g. import the URDF with --base at a link there)".to_string()));
            }
            let heading = model.rolling_direction().unwrap_or(0.0);
            if heading.sin().abs() > 1e-6 {
                return Err(error(
                    model,
                    format!(
                        "the robot rolls along {:.6} rad in R; nav2's base frame rolls along its X axis: describe the robot X forward",
                        heading
                    ),
                ));
            }
            if class.robot_type == RobotType::Type2 {
                MotionModel::DiffDrive
            } else {
                let r = min_turning_radius(model)?;
                if r == 0.0 { MotionModel::DiffDrive } else { MotionModel::Ackermann(r) }
            }
        }
    };
    // A skid-steer base's wheels turn by the ICR model (its virtual axle), not by their
    // own no-slip rows.
    let skid = model.class.skid.as_ref();
    let rates: Vec<Rate> = d.wheels.iter().filter(|w| w.driven).map(|w| rate(w, skid)).collect();
    let worst = |eta: [f64; 3]| rates.iter().map(|r| r.speed(eta)).fold(0.0, f64::max);
    let omni = motion == MotionModel::Omni;
    let l = &d.limits;
    let split = if omni { FRAC_1_SQRT_2 } else { 1.0 };
    let along = |axis: usize, limit: Option<f64>| -> Option<f64> {
        if axis == 1 && !omni {
            return Some(0.0);
        }
        let limit = limit.map(|x| if axis < 2 { x * split } else { x });
        let mut e = [0.0; 3];
        e[axis] = 1.0;
        let alone = l.wheel_speed.and_then(|ws| (worst(e) > 0.0).then(|| ws / worst(e)));
        limit.or(alone)
    };
    let mut velocity =
        [along(0, l.linear_speed), along(1, l.linear_speed), along(2, l.angular_speed)];
    if let Some(ws) = l.wheel_speed {
        let peak = vertices(motion, velocity).into_iter().map(worst).fold(0.0, f64::max);
        if peak > ws {
            let k = ws / peak;
            for v in velocity.iter_mut().flatten() {
                *v *= k;
            }
        }
    }
    let accel_along = |axis: usize, limit: Option<f64>| -> Option<f64> {
        if axis == 1 && !omni {
            return Some(0.0);
        }
        let limit = limit.map(|x| if axis < 2 { x * split } else { x });
        let mut e = [0.0; 3];
        e[axis] = 1.0;
        let alone = l.wheel_acceleration.and_then(|wa| (worst(e) > 0.0).then(|| wa / worst(e)));
        limit.or(alone)
    };
    let mut acceleration = [
        accel_along(0, l.linear_acceleration),
        accel_along(1, l.linear_acceleration),
        accel_along(2, l.angular_acceleration),
    ];
    if let Some(wa) = l.wheel_acceleration {
        let kind = if omni { MotionModel::Omni } else { MotionModel::DiffDrive };
        let peak = vertices(kind, acceleration).into_iter().map(worst).fold(0.0, f64::max);
        if peak > wa {
            let k = wa / peak;
            for a in acceleration.iter_mut().flatten() {
                *a *= k;
            }
        }
    }
    Ok(Nav2Bounds { model: motion, velocity, acceleration })
}

/// The vertices of the set nav2 samples, unbounded coordinates at 0.
fn vertices(model: MotionModel, b: [Option<f64>; 3]) -> Vec<[f64; 3]> {
    let [u, v, w] = b.map(|x| x.unwrap_or(0.0));
    let mut out = Vec::new();
    for su in [-1.0, 1.0] {
        for sv in [-1.0, 1.0] {
            for sw in [-1.0, 1.0] {
                match model {
                    MotionModel::Omni => out.push([su * u, sv * v, sw * w]),
                    MotionModel::DiffDrive => out.push([su * u, 0.0, sw * w]),
                    MotionModel::Ackermann(r) => {
                        let wmax = if b[2].is_some() { w.min(u / r) } else { u / r };
                        out.push([su * u, 0.0, sw * wmax]);
                        if wmax < u / r {
                            out.push([su * wmax * r, 0.0, sw * wmax]);
                        }
                    }
                }
            }
        }
    }
    out
}

/// Type 4, origin on the fixed axle: the smallest |rho| such that every ICR rho a on
/// the axle line (a its direction) with |rho| >= it is reachable by every orientable
/// wheel's steering range (docs/equations.md, (7)-(8): beta = atan2(A, B) points the axle
/// at the ICR; any beta + k pi serves).
pub(crate) fn min_turning_radius(model: &Model) -> Result<f64, ExportError> {
    let d = &model.description;
    let c = model.class.constraint_wheel.unwrap_or(0);
    let a = (d.wheels[c].beta.cos(), d.wheels[c].beta.sin());
    let ranged: Vec<(usize, f64, f64, (f64, f64))> = d
        .wheels
        .iter()
        .enumerate()
        .filter_map(|(i, w)| match w.params {
            KindParams::Orientable { steering_range: Some(r) } => Some((i, w.x, w.y, r)),
            _ => None,
        })
        .collect();
    // Some beta + k pi in [lo, hi]: the smallest branch at or above lo is at most hi.
    let inside = |theta: f64, (lo, hi): (f64, f64)| {
        let k = ((lo - 1e-12 - theta) / PI).ceil();
        theta + k * PI <= hi + 1e-12
    };
    let feasible = |rho: f64| {
        ranged.iter().all(|&(_, x, y, r)| inside((y - rho * a.1).atan2(x - rho * a.0), r))
    };
    // Straight ahead: every axle along the fixed one.
    let straight = a.1.atan2(a.0);
    if let Some(&(i, _, _, r)) = ranged.iter().find(|&&(_, _, _, r)| !inside(straight, r)) {
        return Err(ExportError {
            file: d.file.clone(),
            wheel: Some(d.wheels[i].name.clone()),
            message: format!(
                "its steering_range [{}, {}] does not reach the straight-ahead angle {} (or that plus a multiple of pi): the robot cannot drive straight",
                emit::angle(r.0),
                emit::angle(r.1),
                emit::angle(straight)
            ),
        });
    }
    // Where a wheel's required angle crosses a range end.
    let mut critical: Vec<f64> = Vec::new();
    for &(_, x, y, (lo, hi)) in &ranged {
        for t in [lo, hi] {
            let (s, c) = t.sin_cos();
            let den = a.0 * s - a.1 * c;
            if den.abs() > 1e-12 {
                critical.push((x * s - y * c) / den);
            }
        }
    }
    critical.retain(|r| r.is_finite());
    critical.sort_by(f64::total_cmp);
    critical.dedup();
    let scale = model.class.scale.max(1e-3);
    let mut radius: f64 = 0.0;
    let mut edges = vec![f64::NEG_INFINITY];
    edges.extend(&critical);
    edges.push(f64::INFINITY);
    for pair in edges.windows(2) {
        let (lo, hi) = (pair[0], pair[1]);
        let probe = match (lo.is_finite(), hi.is_finite()) {
            (true, true) => 0.5 * (lo + hi),
            (false, true) => hi - scale,
            (true, false) => lo + scale,
            (false, false) => 0.0,
        };
        if !feasible(probe) {
            radius = radius.max(lo.abs()).max(hi.abs());
        }
    }
    if !radius.is_finite() {
        return Err(error(
            model,
            "the steering ranges allow no gentle turn to one side".to_string(),
        ));
    }
    Ok(if radius > 0.0 { radius * (1.0 + 1e-6) } else { 0.0 })
}

/// nav2 parameters (YAML): the MPPI controller's `FollowPath` motion model and bounds,
/// and the velocity smoother's, by the rule of [`nav2_bounds`].
pub fn nav2(model: &Model) -> Result<String, ExportError> {
    let b = nav2_bounds(model)?;
    let d = &model.description;
    let mut o = String::new();
    o.push_str(&format!(
        "# nav2 parameters for wmr robot `{}` ({}), written by wmr-urdf.\n",
        d.name,
        emit::comment(&d.file)
    ));
    o.push_str("# Names as in nav2 Jazzy and Kilted: nav2_mppi_controller (optimizer.cpp, motion_models.hpp),\n");
    o.push_str("# nav2_velocity_smoother (velocity_smoother.cpp). Inside these bounds wmr's safety layer scales\n");
    o.push_str("# nothing down (wmr_urdf::nav2_bounds) but for the limits nav2 has no parameter for (below);\n");
    o.push_str("# a bound the description does not set is left to nav2's default.\n");
    let (name, why) = match b.model {
        MotionModel::Omni => {
            ("Omni", format!("type {}: (vx, vy, wz) free", model.class.robot_type.number()))
        }
        MotionModel::DiffDrive if model.plan.skid_steer => (
            "DiffDrive",
            format!(
                "type 2, skid steer (icr_factor {}): along X, turning in place allowed",
                emit::number(d.skid_steer.unwrap_or_default().icr_factor)
            ),
        ),
        MotionModel::DiffDrive => (
            "DiffDrive",
            format!("type {}: along X, turning in place allowed", model.class.robot_type.number()),
        ),
        MotionModel::Ackermann(_) => (
            "Ackermann",
            "type 4: along X, turning radius limited by the steering ranges".to_string(),
        ),
    };
    // ROS parameters are typed: every bound a double (`8.0`, not `8`).
    let num = |x: f64| emit::float(x);
    o.push_str("controller_server:\n  ros__parameters:\n    FollowPath:\n");
    o.push_str("      plugin: \"nav2_mppi_controller::MPPIController\"\n");
    o.push_str(&format!("      motion_model: \"{name}\"  # {why}\n"));
    let line = |o: &mut String, key: &str, v: Option<f64>, sign: f64, what: &str| match v {
        Some(x) => o.push_str(&format!("      {key}: {}\n", num(sign * x))),
        None => o.push_str(&format!("      # {key}: the description sets no {what}\n")),
    };
    line(&mut o, "vx_max", b.velocity[0], 1.0, "linear_speed or wheel_speed");
    line(&mut o, "vx_min", b.velocity[0], -1.0, "linear_speed or wheel_speed");
    if b.model == MotionModel::Omni {
        line(&mut o, "vy_max", b.velocity[1], 1.0, "linear_speed or wheel_speed");
    }
    line(&mut o, "wz_max", b.velocity[2], 1.0, "angular_speed or wheel_speed");
    line(&mut o, "ax_max", b.acceleration[0], 1.0, "linear_acceleration or wheel_acceleration");
    line(&mut o, "ax_min", b.acceleration[0], -1.0, "linear_acceleration or wheel_acceleration");
    if b.model == MotionModel::Omni {
        line(&mut o, "ay_max", b.acceleration[1], 1.0, "linear_acceleration or wheel_acceleration");
        line(
            &mut o,
            "ay_min",
            b.acceleration[1],
            -1.0,
            "linear_acceleration or wheel_acceleration",
        );
    }
    line(&mut o, "az_max", b.acceleration[2], 1.0, "angular_acceleration or wheel_acceleration");
    if let MotionModel::Ackermann(r) = b.model {
        o.push_str(&format!("      AckermannConstraints:\n        min_turning_r: {}  # of the origin of R, from the steering ranges\n", num(r)));
    }
    o.push_str("velocity_smoother:\n  ros__parameters:\n");
    let triple = |v: [Option<f64>; 3], sign: f64| -> Option<String> {
        let [x, y, z] = v;
        Some(format!("[{}, {}, {}]", num(sign * x?), num(sign * y?), num(sign * z?)))
    };
    for (key, v, sign) in [
        ("max_velocity", b.velocity, 1.0),
        ("min_velocity", b.velocity, -1.0),
        ("max_accel", b.acceleration, 1.0),
        ("max_decel", b.acceleration, -1.0),
    ] {
        match triple(v, sign) {
            Some(t) => o.push_str(&format!("    {key}: {t}\n")),
            None => o.push_str(&format!(
                "    # {key}: some coordinate is unbounded in the description\n"
            )),
        }
    }
    if let Some(t) = d.limits.timeout {
        o.push_str(&format!("    velocity_timeout: {}  # limits.timeout\n", num(t)));
    }
    // What nav2 cannot be told: its smoother steps the acceleration, and it knows no
    // steering rate.
    let l = &d.limits;
    for (key, v, unit) in
        [("linear_jerk", l.linear_jerk, "m/s^3"), ("angular_jerk", l.angular_jerk, "rad/s^3")]
    {
        if let Some(j) = v {
            o.push_str(&format!("# limits.{key} ({} {unit}) has no nav2 parameter: wmr's safety layer scales a step of the acceleration to it (at first, jerk x dt of the acceleration asked for).\n", num(j)));
        }
    }
    if let Some(rate) = l.steering_rate {
        o.push_str(&format!("# limits.steering_rate ({} rad/s) has no nav2 parameter: where a change of velocity inside these bounds needs steering faster, wmr's safety layer slows the robot until the wheels catch up.\n", num(rate)));
    }
    if d.wheels
        .iter()
        .any(|w| matches!(w.params, KindParams::Orientable { steering_range: Some(_) }))
        && b.model == MotionModel::Omni
    {
        o.push_str("# Steering ranges: some velocity changes make wmr stop and reorient a wheel (not scaled).\n");
    }
    Ok(o)
}
