//! ros2_controllers parameters from a wmr model, for the layouts it has a controller
//! for. Parameter names as in ros-controls/ros2_controllers (Jazzy and later, whose
//! steering controllers take `traction_joints_names` / `steering_joints_names`):
//! `diff_drive_controller/src/diff_drive_controller_parameter.yaml`,
//! `mecanum_drive_controller/src/mecanum_drive_controller.yaml`,
//! `omni_wheel_drive_controller/src/omni_wheel_drive_controller_parameters.yaml`
//! (Kilted and later), `steering_controllers_library/src/steering_controllers_library.yaml`
//! with `bicycle_steering_controller`, `tricycle_steering_controller` and
//! `ackermann_steering_controller/src/*.yaml`, and
//! `tricycle_controller/src/tricycle_controller_parameter.yaml`.
//!
//! Every controller's wheel commands are checked against wmr's own (docs/equations.md,
//! "Inverse kinematics") for the body velocities (1, 0, 0), (0, 1, 0), (0, 0, 1): a joint that
//! turns backwards, a base frame off the controller's centre, a roller angle the
//! controller does not assume, each is an error naming the wheel.

use crate::emit;
use crate::error::ExportError;
use crate::joints::{self, Joints};
use crate::rows::{Rate, rate};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};
use wmr_model::description::{DriveUnit, SteerUnit};
use wmr_model::{Description, KindParams, Model, Wheel};
use wmr_runtime::{AxleCase, RobotType};

struct Cx<'a> {
    model: &'a Model,
    /// Per wheel, the URDF joints of its `# urdf:` comment.
    joints: Vec<Option<Joints>>,
    scale: f64,
}

impl<'a> Cx<'a> {
    fn err(&self, wheel: Option<&Wheel>, message: String) -> ExportError {
        ExportError {
            file: self.model.description.file.clone(),
            wheel: wheel.map(|w| w.name.clone()),
            message,
        }
    }

    fn joints(&self, i: usize) -> Joints {
        self.joints.get(i).cloned().flatten().unwrap_or_default()
    }

    /// The URDF joint that spins wheel `i` (the import's comment, else its name).
    fn drive_joint(&self, i: usize) -> String {
        self.joints(i).drive.unwrap_or_else(|| self.model.description.wheels[i].name.clone())
    }

    /// The URDF joint that steers wheel `i` (the import's comment, else `<name>_steering`).
    fn steer_joint(&self, i: usize) -> String {
        self.joints(i)
            .steer
            .unwrap_or_else(|| format!("{}_steering", self.model.description.wheels[i].name))
    }

    /// Whether wheel `i`'s drive joint turns against `phi_dot`
    /// (`actuator.drive.inverted`).
    fn drive_inverted(&self, i: usize) -> bool {
        self.model.description.wheels[i].actuator.drive.is_some_and(|a| a.inverted)
    }

    /// Joint velocity per body velocity: the drive joint's sign times phi_dot's row (a
    /// skid-steer base's by the ICR model).
    fn joint_rate(&self, i: usize) -> Option<[f64; 3]> {
        let w = &self.model.description.wheels[i];
        let s = if self.drive_inverted(i) { -1.0 } else { 1.0 };
        match rate(w, self.model.class.skid.as_ref()) {
            Rate::Linear(r) => Some(r.map(|x| s * x)),
            Rate::Point { .. } => None,
        }
    }

    /// Checks the controller's command of wheel `i` against wmr's.
    fn same(
        &self,
        i: usize,
        wmr: [f64; 3],
        ros: [f64; 3],
        controller: &str,
    ) -> Result<(), ExportError> {
        let w = &self.model.description.wheels[i];
        // Compare per unit of body velocity, with omega scaled by the robot's size.
        let k = [1.0, 1.0, 1.0 / self.scale];
        let off = (0..3).map(|j| ((wmr[j] - ros[j]) * k[j]).abs()).fold(0.0, f64::max);
        let size = (0..3).map(|j| (wmr[j] * k[j]).abs()).fold(0.0, f64::max);
        if off > 1e-6 * size.max(1e-12) {
            let what = if (wmr[0] + ros[0]).abs() * k[0] < 1e-6 * size && wmr[0].abs() > 0.0 {
                "its joint turns the other way (actuator.drive.inverted, or the URDF joint axis): flip the joint's axis in the URDF".to_string()
            } else {
                format!(
                    "{controller} would command its joint {} rad/s per (vx, vy, wz) where wmr's kinematics give {}: the layout is not the one {controller} assumes",
                    fmt3(ros),
                    fmt3(wmr)
                )
            };
            return Err(self.err(Some(w), what));
        }
        Ok(())
    }
}

fn fmt3(v: [f64; 3]) -> String {
    format!("[{:.6}, {:.6}, {:.6}]", v[0], v[1], v[2])
}

fn names(list: &[String]) -> String {
    let q: Vec<String> = list.iter().map(|n| emit::quoted(n)).collect();
    format!("[{}]", q.join(", "))
}

fn header(model: &Model, controller: &str, kind: &str, notes: &[String]) -> String {
    let d = &model.description;
    let mut o = format!(
        "# ros2_control parameters for wmr robot `{}` ({}), written by wmr-urdf:\n# {controller} (ros-controls/ros2_controllers, {kind}), the same geometry as the description.\n",
        d.name,
        emit::comment(&d.file)
    );
    for n in notes {
        o.push_str(&format!("# Note: {}\n", emit::comment(n)));
    }
    o.push_str(&format!(
        "controller_manager:\n  ros__parameters:\n    {controller}:\n      type: {}\n{controller}:\n  ros__parameters:\n",
        match controller {
            "diff_drive_controller" => "diff_drive_controller/DiffDriveController",
            "mecanum_drive_controller" => "mecanum_drive_controller/MecanumDriveController",
            "omni_wheel_drive_controller" => "omni_wheel_drive_controller/OmniWheelDriveController",
            "bicycle_steering_controller" => "bicycle_steering_controller/BicycleSteeringController",
            "tricycle_steering_controller" => "tricycle_steering_controller/TricycleSteeringController",
            "ackermann_steering_controller" => "ackermann_steering_controller/AckermannSteeringController",
            _ => "tricycle_controller/TricycleController",
        }
    ));
    o
}

/// The ros2_controllers parameter file (YAML) of the controller whose geometry is the
/// robot's: `diff_drive_controller` (differential drive and skid steer, with
/// `wheel_separation_multiplier` the skid-steer ICR factor), `mecanum_drive_controller`,
/// `omni_wheel_drive_controller`, `tricycle_controller` (one steered driven wheel),
/// `bicycle_steering_controller`, `tricycle_steering_controller`,
/// `ackermann_steering_controller` (front steering, rear traction). Layouts none of
/// them has (swerve, driven castors, synchro drive, ...) are an error that says so.
///
/// Joint names are those the import wrote in each wheel's comment; a wheel without one
/// uses its own name for the drive joint and `<name>_steering` for the steering joint.
pub fn ros2_control(model: &Model) -> Result<String, ExportError> {
    let d = &model.description;
    let cx = Cx { model, joints: joints::read(d), scale: model.class.scale.max(1e-3) };
    let ty = model.class.robot_type;
    let count = |f: fn(&KindParams) -> bool| d.wheels.iter().filter(|w| f(&w.params)).count();
    let swedish = count(|p| matches!(p, KindParams::Swedish { .. }));
    let orientable = count(|p| matches!(p, KindParams::Orientable { .. }));
    for w in &d.wheels {
        if let KindParams::Castor { steered, .. } = w.params
            && (steered || w.driven)
        {
            return Err(cx.err(
                Some(w),
                "a driven or steered castor: ros2_controllers has no controller for castor modules"
                    .to_string(),
            ));
        }
    }
    match ty {
        RobotType::Type2 if swedish == 0 && orientable == 0 => diff_drive(&cx),
        RobotType::Type1 if swedish == d.wheels.len() => omnidirectional(&cx),
        RobotType::Type4 if swedish == 0 => steering(&cx),
        _ => Err(cx.err(None, format!(
            "ros2_controllers has no controller for this layout: a type-{} robot ({}) with {} wheels ({} orientable, {} Swedish, {} castors); it has differential drive, mecanum, omni-wheel and front-steered car-like controllers",
            ty.number(),
            match ty {
                RobotType::Type1 => "omnidirectional",
                RobotType::Type2 => "differential drive",
                RobotType::Type3 => "one steered wheel and omnidirectional ones",
                RobotType::Type4 => "car-like",
                RobotType::Type5 => "two or more steered wheels, no fixed one: swerve",
            },
            d.wheels.len(),
            orientable,
            swedish,
            count(|p| matches!(p, KindParams::Castor { .. })),
        ))),
    }
}

fn diff_drive(cx: &Cx) -> Result<String, ExportError> {
    let d = &cx.model.description;
    // A skid-steer base: the controller's wheel_separation_multiplier is the ICR factor
    // (the effective track over the geometric one), which is how Clearpath configures
    // its skid-steer bases.
    let skid = d.skid_steer.filter(|_| cx.model.plan.skid_steer);
    let chi = skid.map_or(1.0, |s| s.icr_factor);
    let mut notes = transmission_notes(d);
    let mut left: Vec<(usize, f64)> = Vec::new();
    let mut right: Vec<(usize, f64)> = Vec::new();
    for (i, w) in d.wheels.iter().enumerate() {
        match w.params {
            KindParams::Fixed if w.driven => {
                if w.beta.cos().abs() > 1e-6 {
                    return Err(cx.err(Some(w), format!("its axle is at beta = {}; diff_drive_controller's wheels roll along the base frame's X axis (beta = pi/2)", emit::angle(w.beta))));
                }
                // The wheel's lateral coordinate as the controller sees it: its signed
                // distance along its axle (beta = +/-pi/2), on the base frame's Y.
                let e = w.beta.sin() * (w.x * w.beta.cos() + w.y * w.beta.sin());
                if e > 0.0 { left.push((i, e)) } else { right.push((i, e)) }
            }
            KindParams::Fixed => notes
                .push(format!("fixed wheel `{}` is passive (driven: false): not listed.", w.name)),
            _ => notes.push(format!("castor `{}` is passive: not listed.", w.name)),
        }
    }
    let (Some(&(l0, el)), Some(&(r0, er))) = (left.first(), right.first()) else {
        return Err(cx.err(
            None,
            "diff_drive_controller needs driven wheels on both sides of the base frame's X axis"
                .to_string(),
        ));
    };
    for &(i, e) in left.iter().chain(&right) {
        let reference = if e > 0.0 { el } else { er };
        if (e - reference).abs() > 1e-6 * cx.scale {
            return Err(cx.err(Some(&d.wheels[i]), format!("its track ({} m from R's X axis) differs from the other wheels on its side ({} m): diff_drive_controller takes one wheel separation", emit::length(e.abs()), emit::length(reference.abs()))));
        }
    }
    if (el + er).abs() > 1e-6 * cx.scale {
        return Err(cx.err(None, format!("the origin of R is {} m off the midpoint between the left and right wheels, where diff_drive_controller puts its base frame: describe the robot with R there", emit::length(0.5 * (el + er)))));
    }
    let separation = el - er;
    let (rl, rr) = (d.wheels[l0].radius, d.wheels[r0].radius);
    for &(i, _) in left.iter().chain(&right) {
        let reference = if left.iter().any(|&(j, _)| j == i) { rl } else { rr };
        if (d.wheels[i].radius - reference).abs() > 1e-9 * reference {
            return Err(cx.err(Some(&d.wheels[i]), "its radius differs from the other wheels on its side: diff_drive_controller takes one radius per side".to_string()));
        }
    }
    let right_multiplier = rr / rl;
    for &(i, e) in left.iter().chain(&right) {
        let side_r = if e > 0.0 { 1.0 } else { right_multiplier };
        let ros =
            [1.0 / (rl * side_r), 0.0, -(e.signum() * separation * chi / 2.0) / (rl * side_r)];
        let wmr = cx.joint_rate(i).unwrap_or([0.0; 3]);
        cx.same(i, wmr, ros, "diff_drive_controller")?;
    }
    if cx.model.class.axle == AxleCase::OffAxle && skid.is_none() {
        notes.push("the origin of R is off the wheels' axle: the controller's odometry is that of the point on the axle below it; publish base_frame_id there.".to_string());
    }
    if skid.is_some() {
        notes.push(format!(
            "skid steer: wheel_separation_multiplier is the description's icr_factor {}.",
            emit::number(chi)
        ));
    }
    let mut o =
        header(cx.model, "diff_drive_controller", "diff_drive_controller_parameter.yaml", &notes);
    let joints =
        |l: &[(usize, f64)]| names(&l.iter().map(|&(i, _)| cx.drive_joint(i)).collect::<Vec<_>>());
    o.push_str(&format!("    left_wheel_names: {}\n", joints(&left)));
    o.push_str(&format!("    right_wheel_names: {}\n", joints(&right)));
    o.push_str(&format!("    wheel_separation: {}\n", emit::float_length(separation)));
    o.push_str(&format!("    wheel_radius: {}\n", emit::float_length(rl)));
    o.push_str(&format!("    wheel_separation_multiplier: {}\n", emit::float(chi)));
    o.push_str("    left_wheel_radius_multiplier: 1.0\n");
    o.push_str(&format!("    right_wheel_radius_multiplier: {}\n", emit::float(right_multiplier)));
    Ok(o)
}

/// Notes for the wheels whose `actuator` has a gear ratio or a unit: the controllers
/// command and read the URDF's wheel and steering joints (rad/s, rad), and the motors
/// behind them are the hardware interface's.
fn transmission_notes(d: &Description) -> Vec<String> {
    let mut notes = Vec::new();
    for w in &d.wheels {
        if let Some(a) = w.actuator.drive
            && (a.ratio != 1.0 || a.unit != DriveUnit::RadPerSecond)
        {
            notes.push(format!("`{}`'s drive motor turns {} times its wheel, in {}: the controller commands the wheel joint in rad/s, the hardware interface converts.", w.name, emit::number(a.ratio), a.unit.name()));
        }
        if let Some(a) = w.actuator.steer
            && (a.ratio != 1.0 || a.unit != SteerUnit::Radian)
        {
            notes.push(format!("`{}`'s steering motor turns {} times its wheel's steering, in {}: the controller commands the steering joint in rad, the hardware interface converts.", w.name, emit::number(a.ratio), a.unit.name()));
        }
    }
    notes
}

fn omnidirectional(cx: &Cx) -> Result<String, ExportError> {
    let d = &cx.model.description;
    let n = d.wheels.len();
    if let Some(w) = d.wheels.iter().find(|w| !w.driven) {
        return Err(cx.err(Some(w), "a passive Swedish wheel: ros2_controllers' omnidirectional controllers drive every wheel".to_string()));
    }
    let gammas: Vec<f64> = d
        .wheels
        .iter()
        .map(|w| match w.params {
            KindParams::Swedish { gamma, .. } => gamma,
            _ => 0.0,
        })
        .collect();
    let near = |g: f64, t: f64| (g.abs() - t).abs() < 1e-6;
    let r0 = d.wheels[0].radius;
    if let Some(w) = d.wheels.iter().find(|w| (w.radius - r0).abs() > 1e-9 * r0) {
        return Err(cx.err(
            Some(w),
            "its radius differs from the other wheels': the controller takes one radius"
                .to_string(),
        ));
    }
    if n == 4 && gammas.iter().all(|&g| near(g, FRAC_PI_4) || near(g, 3.0 * FRAC_PI_4)) {
        let cxm = d.wheels.iter().map(|w| w.x).sum::<f64>() / 4.0;
        let cym = d.wheels.iter().map(|w| w.y).sum::<f64>() / 4.0;
        let mut slot: [Option<usize>; 4] = [None; 4]; // FL, FR, RR, RL
        for (i, w) in d.wheels.iter().enumerate() {
            let k = match (w.x > cxm, w.y > cym) {
                (true, true) => 0,
                (true, false) => 1,
                (false, false) => 2,
                (false, true) => 3,
            };
            if slot[k].replace(i).is_some() {
                return Err(cx.err(Some(w), "mecanum_drive_controller needs one wheel at each corner (front/rear, left/right) of the wheels' centre".to_string()));
            }
        }
        let slot = slot.map(|s| s.unwrap_or(0));
        let lx = d.wheels.iter().map(|w| (w.x - cxm).abs()).sum::<f64>() / 4.0;
        let ly = d.wheels.iter().map(|w| (w.y - cym).abs()).sum::<f64>() / 4.0;
        let sum = lx + ly;
        // mecanum_drive_controller.cpp: centre velocity (vx + off_y wz, vy - off_x wz),
        // off = the base frame in the centre's frame = -centre.
        let (ox, oy) = (-cxm, -cym);
        let signs = [(-1.0, -1.0), (1.0, 1.0), (-1.0, 1.0), (1.0, -1.0)]; // (vy, wz) per FL, FR, RR, RL
        for (k, &i) in slot.iter().enumerate() {
            let (sv, sw) = signs[k];
            let ros = [1.0 / r0, sv / r0, (oy + sv * -ox + sw * sum) / r0];
            let wmr = cx.joint_rate(i).unwrap_or([0.0; 3]);
            cx.same(i, wmr, ros, "mecanum_drive_controller")?;
        }
        let mut o = header(
            cx.model,
            "mecanum_drive_controller",
            "mecanum_drive_controller.yaml",
            &transmission_notes(d),
        );
        for (k, key) in ["front_left", "front_right", "rear_right", "rear_left"].iter().enumerate()
        {
            o.push_str(&format!(
                "    {key}_wheel_command_joint_name: {}\n",
                emit::quoted(&cx.drive_joint(slot[k]))
            ));
        }
        o.push_str("    kinematics:\n");
        o.push_str(&format!(
            "      base_frame_offset: {{x: {}, y: {}, theta: 0.0}}\n",
            emit::float_length(ox),
            emit::float_length(oy)
        ));
        o.push_str(&format!("      wheels_radius: {}\n", emit::float_length(r0)));
        o.push_str(&format!(
            "      sum_of_robot_center_projection_on_X_Y_axis: {}\n",
            emit::float_length(sum)
        ));
        return Ok(o);
    }
    if n >= 3 && gammas.iter().all(|&g| near(g, FRAC_PI_2)) {
        let step = TAU / n as f64;
        let mut order: Vec<(usize, f64)> =
            d.wheels.iter().enumerate().map(|(i, w)| (i, w.y.atan2(w.x).rem_euclid(TAU))).collect();
        order.sort_by(|a, b| a.1.total_cmp(&b.1));
        let offset = order[0].1;
        let radius = d.wheels[order[0].0].x.hypot(d.wheels[order[0].0].y);
        for (k, &(i, _)) in order.iter().enumerate() {
            let theta = offset + step * k as f64;
            // omni_wheel_drive_controller.cpp: (sin(theta) vx - cos(theta) vy - R wz) / r.
            let ros = [theta.sin() / r0, -theta.cos() / r0, -radius / r0];
            let wmr = cx.joint_rate(i).unwrap_or([0.0; 3]);
            cx.same(i, wmr, ros, "omni_wheel_drive_controller")?;
        }
        let mut o = header(
            cx.model,
            "omni_wheel_drive_controller",
            "omni_wheel_drive_controller_parameters.yaml, Kilted and later",
            &transmission_notes(d),
        );
        o.push_str(&format!(
            "    wheel_names: {}\n",
            names(&order.iter().map(|&(i, _)| cx.drive_joint(i)).collect::<Vec<_>>())
        ));
        o.push_str(&format!("    wheel_offset: {}\n", emit::float(offset)));
        o.push_str(&format!("    robot_radius: {}\n", emit::float_length(radius)));
        o.push_str(&format!("    wheel_radius: {}\n", emit::float_length(r0)));
        return Ok(o);
    }
    Err(cx.err(None, format!(
        "ros2_controllers has controllers for four mecanum wheels (gamma = +/-pi/4) and for omni wheels (gamma = pi/2) evenly spaced on a circle; this robot's {n} Swedish wheels have gamma {}",
        gammas.iter().map(|g| emit::angle(*g)).collect::<Vec<_>>().join(", ")
    )))
}

fn steering(cx: &Cx) -> Result<String, ExportError> {
    let d = &cx.model.description;
    let mut notes = transmission_notes(d);
    let fixed: Vec<usize> =
        (0..d.wheels.len()).filter(|&i| matches!(d.wheels[i].params, KindParams::Fixed)).collect();
    let steered: Vec<usize> = (0..d.wheels.len())
        .filter(|&i| matches!(d.wheels[i].params, KindParams::Orientable { .. }))
        .collect();
    for w in d.wheels.iter().filter(|w| matches!(w.params, KindParams::Castor { .. })) {
        notes.push(format!("castor `{}` is passive: not listed.", w.name));
    }
    for &i in &fixed {
        if d.wheels[i].beta.cos().abs() > 1e-6 {
            return Err(cx.err(Some(&d.wheels[i]), "its axle is not along the base frame's Y axis: the steering controllers drive along X".to_string()));
        }
    }
    let mx = fixed.iter().map(|&i| d.wheels[i].x).sum::<f64>() / fixed.len() as f64;
    let my = fixed.iter().map(|&i| d.wheels[i].y).sum::<f64>() / fixed.len() as f64;
    if my.abs() > 1e-6 * cx.scale {
        return Err(cx.err(None, format!("the fixed wheels' midpoint is {} m off R's X axis; the steering controllers' base frame is on it", emit::length(my))));
    }
    if mx.abs() > 1e-6 * cx.scale {
        notes.push(format!("the origin of R is {} m ahead of the fixed axle's midpoint, where these controllers put base_frame_id: their odometry is that point's.", emit::length(-mx)));
    }
    // Each steered wheel: straight ahead at steering position 0, positive to the left.
    let mut wheelbase: Option<f64> = None;
    for &i in &steered {
        let w = &d.wheels[i];
        // The steering joint's position q turns the wheel to beta = zero + q (inverted:
        // zero - q). A wheel without `actuator.steer` has no URDF joint behind it (its
        // joint is named after it): it is taken as the controllers expect it.
        let (zero, inverted) = match w.actuator.steer {
            Some(a) => (a.zero, a.inverted),
            None => {
                notes.push(format!(
                    "`{}` has no actuator.steer: its steering joint \"{}\" is taken to read 0 straight ahead and positive to the left (REP-103), as the steering controllers expect.",
                    w.name,
                    cx.steer_joint(i)
                ));
                (FRAC_PI_2, false)
            }
        };
        if (zero - FRAC_PI_2).rem_euclid(PI).min(PI - (zero - FRAC_PI_2).rem_euclid(PI)) > 2e-3 {
            return Err(cx.err(Some(w), format!(
                "its steering position 0 is beta = {} (actuator.steer.zero), not straight ahead (pi/2): the steering controllers command 0 to drive straight",
                emit::angle(zero)
            )));
        }
        if inverted {
            return Err(cx.err(Some(w), "its steering joint turns clockwise seen from above for a positive position (actuator.steer.inverted: the URDF axis points down); the steering controllers expect positive to the left (REP-103): flip the steering joint's axis in the URDF".to_string()));
        }
        if w.driven && zero.sin() * if cx.drive_inverted(i) { -1.0 } else { 1.0 } < 0.0 {
            return Err(cx.err(Some(w), "its joint turns backwards when the wheel rolls forward: flip the joint's axis in the URDF".to_string()));
        }
        let l = w.x - mx;
        if l <= 0.0 {
            return Err(cx.err(
                Some(w),
                "it steers behind the fixed axle: the steering controllers steer the front wheels"
                    .to_string(),
            ));
        }
        match wheelbase {
            Some(b) if (b - l).abs() > 1e-6 * cx.scale => {
                return Err(cx.err(Some(w), "the steered wheels are not on one axle".to_string()));
            }
            _ => wheelbase = Some(l),
        }
        if let KindParams::Orientable { steering_range: Some((lo, hi)) } = w.params {
            notes.push(format!("`{}` steers within [{}, {}] rad of straight ahead; the controller has no steering limit: keep the commands inside.", w.name, emit::length(lo - zero), emit::length(hi - zero)));
        }
    }
    let wheelbase = wheelbase.unwrap_or(0.0);
    let traction: Vec<usize> = fixed.iter().copied().filter(|&i| d.wheels[i].driven).collect();
    for &i in &traction {
        let w = &d.wheels[i];
        let ros = [1.0 / w.radius, 0.0, -w.y / w.radius];
        cx.same(i, cx.joint_rate(i).unwrap_or([0.0; 3]), ros, "the steering controller")?;
    }
    let driven_steered: Vec<usize> =
        steered.iter().copied().filter(|&i| d.wheels[i].driven).collect();
    let right_left = |list: &[usize]| -> Vec<usize> {
        let mut v = list.to_vec();
        v.sort_by(|&a, &b| d.wheels[a].y.total_cmp(&d.wheels[b].y));
        v
    };
    let radius_of = |list: &[usize]| -> Result<f64, ExportError> {
        let r = d.wheels[list[0]].radius;
        match list.iter().find(|&&i| (d.wheels[i].radius - r).abs() > 1e-9 * r) {
            Some(&i) => Err(cx.err(
                Some(&d.wheels[i]),
                "its radius differs from the other traction wheel's: the controller takes one"
                    .to_string(),
            )),
            None => Ok(r),
        }
    };
    let on_axis = |i: usize| -> Result<(), ExportError> {
        if d.wheels[i].y.abs() > 1e-6 * cx.scale {
            return Err(cx.err(
                Some(&d.wheels[i]),
                "a single steered wheel must be on the base frame's X axis".to_string(),
            ));
        }
        Ok(())
    };
    // One actuator through <mimic> for all traction, one for all steering: the
    // bicycle model of those two joints (ros2_control_demos' CarlikeBot).
    let leader = |list: &[usize], drive: bool| -> Option<String> {
        let l: Vec<Option<String>> = list
            .iter()
            .map(|&i| {
                let j = cx.joints(i);
                if drive { j.drive_mimics } else { j.steer_mimics }
            })
            .collect();
        let first = l.first()?.clone()?;
        l.iter().all(|x| x.as_deref() == Some(first.as_str())).then_some(first)
    };
    if driven_steered.is_empty()
        && !traction.is_empty()
        && traction.len() + steered.len() > 2
        && let (Some(t), Some(s)) = (leader(&traction, true), leader(&steered, false))
    {
        notes.push(format!("the traction joints mimic \"{t}\" and the steering joints \"{s}\": the controller commands those two."));
        let mut o = header(
            cx.model,
            "bicycle_steering_controller",
            "bicycle_steering_controller.yaml",
            &notes,
        );
        o.push_str(&format!("    traction_joints_names: {}\n", names(&[t])));
        o.push_str(&format!("    steering_joints_names: {}\n", names(&[s])));
        o.push_str(&format!("    wheelbase: {}\n", emit::float_length(wheelbase)));
        o.push_str(&format!(
            "    traction_wheel_radius: {}\n",
            emit::float_length(radius_of(&traction)?)
        ));
        return Ok(o);
    }
    match (steered.len(), driven_steered.len(), traction.len()) {
        (1, 1, 0) => {
            let i = steered[0];
            on_axis(i)?;
            let mut o = header(cx.model, "tricycle_controller", "tricycle_controller_parameter.yaml", &notes);
            o.push_str(&format!("    traction_joint_name: {}\n", emit::quoted(&cx.drive_joint(i))));
            o.push_str(&format!("    steering_joint_name: {}\n", emit::quoted(&cx.steer_joint(i))));
            o.push_str(&format!("    wheelbase: {}\n", emit::float_length(wheelbase)));
            o.push_str(&format!("    wheel_radius: {}\n", emit::float_length(d.wheels[i].radius)));
            Ok(o)
        }
        (1, 0, 1) => {
            on_axis(steered[0])?;
            on_axis(traction[0])?;
            let mut o = header(cx.model, "bicycle_steering_controller", "bicycle_steering_controller.yaml", &notes);
            o.push_str(&format!("    traction_joints_names: {}\n", names(&[cx.drive_joint(traction[0])])));
            o.push_str(&format!("    steering_joints_names: {}\n", names(&[cx.steer_joint(steered[0])])));
            o.push_str(&format!("    wheelbase: {}\n", emit::float_length(wheelbase)));
            o.push_str(&format!("    traction_wheel_radius: {}\n", emit::float_length(d.wheels[traction[0]].radius)));
            Ok(o)
        }
        (1, 0, 2) => {
            on_axis(steered[0])?;
            let t = right_left(&traction);
            let mut o = header(cx.model, "tricycle_steering_controller", "tricycle_steering_controller.yaml", &notes);
            o.push_str(&format!("    traction_joints_names: {}  # right, left\n", names(&t.iter().map(|&i| cx.drive_joint(i)).collect::<Vec<_>>())));
            o.push_str(&format!("    steering_joints_names: {}\n", names(&[cx.steer_joint(steered[0])])));
            o.push_str(&format!("    traction_track_width: {}\n", emit::float_length(d.wheels[t[1]].y - d.wheels[t[0]].y)));
            o.push_str(&format!("    wheelbase: {}\n", emit::float_length(wheelbase)));
            o.push_str(&format!("    traction_wheels_radius: {}\n", emit::float_length(radius_of(&t)?)));
            Ok(o)
        }
        (2, 0, 2) => {
            let t = right_left(&traction);
            let s = right_left(&steered);
            if (d.wheels[s[0]].y + d.wheels[s[1]].y).abs() > 1e-6 * cx.scale {
                return Err(cx.err(Some(&d.wheels[s[0]]), "the steered wheels are not symmetric about the base frame's X axis".to_string()));
            }
            let mut o = header(cx.model, "ackermann_steering_controller", "ackermann_steering_controller.yaml", &notes);
            o.push_str(&format!("    traction_joints_names: {}  # right, left\n", names(&t.iter().map(|&i| cx.drive_joint(i)).collect::<Vec<_>>())));
            o.push_str(&format!("    steering_joints_names: {}  # right, left\n", names(&s.iter().map(|&i| cx.steer_joint(i)).collect::<Vec<_>>())));
            o.push_str(&format!("    traction_track_width: {}\n", emit::float_length(d.wheels[t[1]].y - d.wheels[t[0]].y)));
            o.push_str(&format!("    steering_track_width: {}\n", emit::float_length(d.wheels[s[1]].y - d.wheels[s[0]].y)));
            o.push_str(&format!("    wheelbase: {}\n", emit::float_length(wheelbase)));
            o.push_str(&format!("    traction_wheels_radius: {}\n", emit::float_length(radius_of(&t)?)));
            Ok(o)
        }
        (s, ds, t) => Err(cx.err(None, format!(
            "ros2_controllers' steering controllers take front steering with one or two steered wheels and one or two driven rear wheels (or one steered driven wheel and passive rear wheels); this robot has {s} steered wheels ({ds} driven) and {t} driven fixed wheels"
        ))),
    }
}
