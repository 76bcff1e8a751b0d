//! nav2 and ros2_control exports: values derived by hand, and the bounds checked against
//! the no-slip equations written again here from docs/equations.md.

mod common;

use common::*;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
use wmr_model::Model;
use wmr_urdf::{ImportOptions, MotionModel, nav2, nav2_bounds, ros2_control};

const DIFF: &str = "name: diff
wheels:
  - {name: left, kind: fixed, position: {x: 0, y: 0.2}, beta: 1.5707963267948966, radius: 0.1}
  - {name: right, kind: fixed, position: {x: 0, y: -0.2}, beta: 1.5707963267948966, radius: 0.1}
";

fn parse(yaml: &str) -> Model {
    Model::parse("t.yaml", yaml).unwrap_or_else(|e| panic!("{e}"))
}

/// |phi_dot| of a fixed wheel from its rolling equation (docs/equations.md, eq. 2):
/// -s(b) u + c(b) v + l c(b - a) w + r phi_dot = 0.
fn fixed_phi(x: f64, y: f64, b: f64, r: f64, [u, v, w]: [f64; 3]) -> f64 {
    let (l, a) = (x.hypot(y), y.atan2(x));
    ((-b.sin() * u + b.cos() * v + l * (b - a).cos() * w) / r).abs()
}

#[test]
fn diff_drive_bounds_keep_every_wheel_within_wheel_speed() {
    let m = parse(&format!(
        "{DIFF}limits: {{linear_speed: 1.0, angular_speed: 4.0, wheel_speed: 12.0, linear_acceleration: 2.0, angular_acceleration: 3.0}}\n"
    ));
    let b = nav2_bounds(&m).unwrap();
    assert_eq!(b.model, MotionModel::DiffDrive);
    // At the corner (1, 4) a wheel turns (1 + 0.2 * 4) / 0.1 = 18 rad/s > 12: both bounds
    // scale by 12 / 18.
    let (vx, wz) = (b.velocity[0].unwrap(), b.velocity[2].unwrap());
    close(vx, 2.0 / 3.0, "vx_max");
    close(wz, 8.0 / 3.0, "wz_max");
    assert_eq!(b.velocity[1], Some(0.0));
    assert_eq!(b.acceleration, [Some(2.0), Some(0.0), Some(3.0)]);
    // Independently: no vertex of the box makes a wheel exceed 12, one reaches it.
    let mut peak: f64 = 0.0;
    for u in [-vx, vx] {
        for w in [-wz, wz] {
            for (y, name) in [(0.2, "left"), (-0.2, "right")] {
                let phi = fixed_phi(0.0, y, FRAC_PI_2, 0.1, [u, 0.0, w]);
                assert!(phi <= 12.0 * (1.0 + 1e-12), "{name}: {phi}");
                peak = peak.max(phi);
            }
        }
    }
    close(peak, 12.0, "the bound is tight");
    let text = nav2(&m).unwrap();
    let t = tree(&text);
    let p = &t["controller_server"]["ros__parameters"]["FollowPath"];
    assert_eq!(p["motion_model"].as_str(), Some("DiffDrive"));
    close(num(&p["vx_max"]), 2.0 / 3.0, "vx_max in the file");
    close(num(&p["vx_min"]), -2.0 / 3.0, "vx_min");
    close(num(&p["wz_max"]), 8.0 / 3.0, "wz_max");
    close(num(&p["ax_max"]), 2.0, "ax_max");
    close(num(&p["az_max"]), 3.0, "az_max");
    assert!(p.get("vy_max").is_none());
    let s = &t["velocity_smoother"]["ros__parameters"];
    assert_eq!(
        s["max_accel"].as_sequence().map(|v| v.iter().map(num).collect::<Vec<_>>()),
        Some(vec![2.0, 0.0, 3.0])
    );
}

#[test]
fn wheel_speed_alone_bounds_both() {
    // Alone, u may reach 12 * 0.1 = 1.2 and w 12 * 0.1 / 0.2 = 6; together at the corner
    // (1.2 + 0.2 * 6) / 0.1 = 24: half of each.
    let b = nav2_bounds(&parse(&format!("{DIFF}limits: {{wheel_speed: 12.0}}\n"))).unwrap();
    close(b.velocity[0].unwrap(), 0.6, "vx");
    close(b.velocity[2].unwrap(), 3.0, "wz");
    assert_eq!(b.acceleration, [None, Some(0.0), None]);
    let text = nav2(&parse(DIFF)).unwrap();
    assert!(
        text.contains("      # vx_max: the description sets no linear_speed or wheel_speed\n"),
        "{text}"
    );
}

#[test]
fn mecanum_is_omni_with_the_speed_disc_split() {
    let options = ImportOptions {
        gammas: vec![
            ("fl_wheel".into(), FRAC_PI_4),
            ("fr_wheel".into(), -FRAC_PI_4),
            ("rl_wheel".into(), -FRAC_PI_4),
            ("rr_wheel".into(), FRAC_PI_4),
        ],
        ..ImportOptions::default()
    };
    let yaml = imported("mecanum", &options).yaml
        + "limits: {linear_speed: 1.0, angular_speed: 2.0, linear_acceleration: 0.5}\n";
    let m = parse(&yaml);
    let b = nav2_bounds(&m).unwrap();
    assert_eq!(b.model, MotionModel::Omni);
    // The largest square in the disc |(u, v)| <= 1.
    close(b.velocity[0].unwrap(), 1.0 / 2f64.sqrt(), "vx");
    close(b.velocity[1].unwrap(), 1.0 / 2f64.sqrt(), "vy");
    close(b.velocity[2].unwrap(), 2.0, "wz");
    close(b.acceleration[1].unwrap(), 0.5 / 2f64.sqrt(), "ay");
    let t = tree(&nav2(&m).unwrap());
    assert_eq!(
        t["controller_server"]["ros__parameters"]["FollowPath"]["motion_model"].as_str(),
        Some("Omni")
    );

    // ros2_control: mecanum_drive_controller; lx + ly = 0.3 + 0.25, R at the centre.
    let t = tree(&ros2_control(&m).unwrap());
    let p = &t["mecanum_drive_controller"]["ros__parameters"];
    assert_eq!(p["front_left_wheel_command_joint_name"].as_str(), Some("fl_wheel"));
    assert_eq!(p["rear_right_wheel_command_joint_name"].as_str(), Some("rr_wheel"));
    close(num(&p["kinematics"]["wheels_radius"]), 0.05, "radius");
    close(num(&p["kinematics"]["sum_of_robot_center_projection_on_X_Y_axis"]), 0.55, "lx + ly");
    close(num(&p["kinematics"]["base_frame_offset"]["x"]), 0.0, "offset");
    assert_eq!(
        t["controller_manager"]["ros__parameters"]["mecanum_drive_controller"]["type"].as_str(),
        Some("mecanum_drive_controller/MecanumDriveController")
    );

    // The other roller layout (O): its wheel commands are not the controller's.
    let o = ImportOptions {
        gammas: options.gammas.iter().map(|(n, g)| (n.clone(), -g)).collect(),
        ..ImportOptions::default()
    };
    let e = ros2_control(&parse(&imported("mecanum", &o).yaml)).unwrap_err();
    assert!(e.to_string().starts_with("t.yaml: wheel \"fl_wheel\": mecanum_drive_controller would command its joint [20.000000, -20.000000, -11.000000] rad/s per (vx, vy, wz) where wmr's kinematics give [20.000000, 20.000000, "), "{e}");
}

/// Whether an orientable wheel at (x, y) can roll for body velocity eta within `range`
/// (docs/equations.md, (7)-(8): beta = atan2(-u + w y, v + w x), any beta + k pi).
fn reachable(x: f64, y: f64, (lo, hi): (f64, f64), [u, v, w]: [f64; 3]) -> bool {
    let beta = (-u + w * y).atan2(v + w * x);
    (-3..=3).any(|k| {
        let b = beta + k as f64 * std::f64::consts::PI;
        b >= lo - 1e-12 && b <= hi + 1e-12
    })
}

#[test]
fn ackermann_min_turning_radius_is_the_inner_wheels_limit() {
    let out = imported("car", &ImportOptions::default());
    let m = round_trip("car.yaml", &out.yaml);
    let b = nav2_bounds(&m).unwrap();
    // Inner front wheel at (1, 0.3) at its 0.5 rad limit: the ICR at 0.3 + 1 / tan(0.5)
    // from the rear axle's midpoint, R's origin.
    let expected = 0.3 + 1.0 / 0.5f64.tan();
    let MotionModel::Ackermann(r) = b.model else { panic!("{:?}", b.model) };
    close(r, expected * (1.0 + 1e-6), "min_turning_r");
    // Independently: just above it both wheels reach their angles, to both sides; just
    // below, the inner one does not.
    let range = (FRAC_PI_2 - 0.5, FRAC_PI_2 + 0.5);
    for side in [-1.0, 1.0] {
        let turn = |rho: f64| [1.0, 0.0, side / rho];
        assert!(reachable(1.0, 0.3, range, turn(r)) && reachable(1.0, -0.3, range, turn(r)));
        assert!(
            !(reachable(1.0, 0.3, range, turn(expected * 0.999))
                && reachable(1.0, -0.3, range, turn(expected * 0.999)))
        );
    }
    let t = tree(&nav2(&m).unwrap());
    let p = &t["controller_server"]["ros__parameters"]["FollowPath"];
    assert_eq!(p["motion_model"].as_str(), Some("Ackermann"));
    close(num(&p["AckermannConstraints"]["min_turning_r"]), expected * (1.0 + 1e-6), "in the file");

    // ros2_control: ackermann_steering_controller, right then left.
    let t = tree(&ros2_control(&m).unwrap());
    let p = &t["ackermann_steering_controller"]["ros__parameters"];
    let names = |k: &str| {
        p[k].as_sequence()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect::<Vec<_>>()
    };
    assert_eq!(names("traction_joints_names"), ["rear_right_wheel_joint", "rear_left_wheel_joint"]);
    assert_eq!(
        names("steering_joints_names"),
        ["front_right_steering_joint", "front_left_steering_joint"]
    );
    close(num(&p["wheelbase"]), 1.0, "wheelbase");
    close(num(&p["traction_track_width"]), 0.6, "traction track");
    close(num(&p["steering_track_width"]), 0.6, "steering track");
    close(num(&p["traction_wheels_radius"]), 0.2, "radius");
}

#[test]
fn a_tricycle_whose_steering_axis_points_down_is_refused_by_ros2_control() {
    let out = imported("tricycle", &ImportOptions::default());
    let m = round_trip("tricycle.yaml", &out.yaml);
    // Single front wheel at (1.2, 0), range pi/2 + [-0.9, 0.6]: turning left is limited
    // by 0.6 (radius 1.2 / tan 0.6), right by 0.9 (1.2 / tan 0.9, smaller).
    let MotionModel::Ackermann(r) = nav2_bounds(&m).unwrap().model else { panic!() };
    close(r, 1.2 / 0.6f64.tan() * (1.0 + 1e-6), "min_turning_r");
    assert_eq!(
        ros2_control(&m).unwrap_err().to_string(),
        "tricycle.yaml: wheel \"front_wheel_joint\": its steering joint turns clockwise seen from above for a positive position (actuator.steer.inverted: the URDF axis points down); the steering controllers expect positive to the left (REP-103): flip the steering joint's axis in the URDF"
    );
    // Upright, it is tricycle_controller's layout.
    let upright =
        fixture("tricycle").replace("rpy=\"3.141592653589793 0 0\"", "rpy=\"0 0 0\"").replace(
            "<origin rpy=\"1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/>",
            "<origin rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/>",
        );
    let out = wmr_urdf::import("tricycle.urdf", &upright, &ImportOptions::default()).unwrap();
    let t = tree(&ros2_control(&round_trip("tricycle.yaml", &out.yaml)).unwrap());
    let p = &t["tricycle_controller"]["ros__parameters"];
    assert_eq!(p["traction_joint_name"].as_str(), Some("front_wheel_joint"));
    assert_eq!(p["steering_joint_name"].as_str(), Some("steer_joint"));
    close(num(&p["wheelbase"]), 1.2, "wheelbase");
    close(num(&p["wheel_radius"]), 0.15, "radius");
}

#[test]
fn diff_drive_controller_from_the_castor_robot() {
    let m = round_trip("castor.yaml", &imported("castor", &ImportOptions::default()).yaml);
    let text = ros2_control(&m).unwrap();
    assert!(text.contains("# Note: castor `caster_wheel_joint` is passive: not listed.\n"));
    let t = tree(&text);
    let p = &t["diff_drive_controller"]["ros__parameters"];
    assert_eq!(p["left_wheel_names"][0].as_str(), Some("left_wheel_joint"));
    assert_eq!(p["right_wheel_names"][0].as_str(), Some("right_wheel_joint"));
    close(num(&p["wheel_separation"]), 0.4, "separation");
    close(num(&p["wheel_radius"]), 0.1, "radius");
    assert_eq!(num(&p["wheel_separation_multiplier"]), 1.0);
    // A wheel whose joint turns backwards is refused.
    let inverted = DIFF.replace(
        "{name: right, kind: fixed, position: {x: 0, y: -0.2}, beta: 1.5707963267948966",
        "{name: right, kind: fixed, position: {x: 0, y: -0.2}, beta: -1.5707963267948966",
    );
    assert_eq!(
        ros2_control(&parse(&inverted)).unwrap_err().to_string(),
        "t.yaml: wheel \"right\": its joint turns the other way (actuator.drive.inverted, or the URDF joint axis): flip the joint's axis in the URDF"
    );
}

#[test]
fn off_axle_and_swerve_are_refused_with_reasons() {
    let off = DIFF
        .replace("x: 0, y: 0.2", "x: -0.5, y: 0.2")
        .replace("x: 0, y: -0.2", "x: -0.5, y: -0.2");
    assert_eq!(
        nav2(&parse(&off)).unwrap_err().to_string(),
        "t.yaml: the origin of R is off the fixed wheels' axle, where it moves sideways while turning; nav2's DiffDrive and Ackermann models move their base frame along its X axis only: describe the robot with R on the axle (e.g. import the URDF with --base at a link there)"
    );
    let swerve = "name: swerve
wheels:
  - {name: a, kind: orientable, position: {x: 0.3, y: 0.3}, radius: 0.05}
  - {name: b, kind: orientable, position: {x: -0.3, y: 0.3}, radius: 0.05}
  - {name: c, kind: orientable, position: {x: -0.3, y: -0.3}, radius: 0.05}
  - {name: d, kind: orientable, position: {x: 0.3, y: -0.3}, radius: 0.05}
";
    let m = parse(swerve);
    assert_eq!(
        ros2_control(&m).unwrap_err().to_string(),
        "t.yaml: ros2_controllers has no controller for this layout: a type-5 robot (two or more steered wheels, no fixed one: swerve) with 4 wheels (4 orientable, 0 Swedish, 0 castors); it has differential drive, mecanum, omni-wheel and front-steered car-like controllers"
    );
    assert_eq!(nav2_bounds(&m).unwrap().model, MotionModel::Omni);
}

#[test]
fn three_omni_wheels_are_omni_wheel_drive_controller() {
    // Three omni wheels 0.2 m from the centre at 0, 120, 240 degrees, axles radial.
    let mut yaml = String::from("name: omni3\nwheels:\n");
    for (k, name) in ["a", "b", "c"].iter().enumerate() {
        let t = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
        yaml.push_str(&format!(
            "  - {{name: {name}, kind: swedish, position: {{x: {:?}, y: {:?}}}, beta: {:?}, gamma: 1.5707963267948966, radius: 0.04, roller_radius: 0.01}}\n",
            0.2 * t.cos(), 0.2 * t.sin(), t
        ));
    }
    let t = tree(&ros2_control(&parse(&yaml)).unwrap());
    let p = &t["omni_wheel_drive_controller"]["ros__parameters"];
    let names: Vec<&str> =
        p["wheel_names"].as_sequence().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert_eq!(names, ["a", "b", "c"]);
    close(num(&p["robot_radius"]), 0.2, "robot radius");
    close(num(&p["wheel_radius"]), 0.04, "wheel radius");
    close(num(&p["wheel_offset"]), 0.0, "offset");
}

const SKID: &str = "wheels:
  - {name: fl, kind: fixed, position: {x: 0.25, y: 0.3}, beta: 1.5707963267948966, radius: 0.12}
  - {name: fr, kind: fixed, position: {x: 0.25, y: -0.3}, beta: 1.5707963267948966, radius: 0.12}
  - {name: rl, kind: fixed, position: {x: -0.25, y: 0.3}, beta: 1.5707963267948966, radius: 0.12}
  - {name: rr, kind: fixed, position: {x: -0.25, y: -0.3}, beta: 1.5707963267948966, radius: 0.12}
limits: {wheel_speed: 10.0}
";

/// A four-wheel skid-steer base (track 0.6 m, wheelbase 0.5 m, r = 0.12 m).
fn skid_model(chi: f64) -> Model {
    let m = parse(&format!("name: skid\nskid_steer: {{icr_factor: {chi:?}}}\n{SKID}"));
    assert!(m.plan.skid_steer && m.class.robot_type.number() == 2);
    m
}

#[test]
fn skid_steer_is_diff_drive_with_the_icr_factor() {
    let m = skid_model(1.5);
    let t = tree(&ros2_control(&m).unwrap());
    let p = &t["diff_drive_controller"]["ros__parameters"];
    let side = |k: &str| {
        p[k].as_sequence()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_string())
            .collect::<Vec<_>>()
    };
    assert_eq!(side("left_wheel_names"), ["fl", "rl"]);
    assert_eq!(side("right_wheel_names"), ["fr", "rr"]);
    close(num(&p["wheel_separation"]), 0.6, "geometric track");
    close(num(&p["wheel_separation_multiplier"]), 1.5, "icr factor");
    // nav2: each wheel's lever is 1.5 * 0.3 (docs/description.md, "Skid steer"). Alone u
    // may reach 10 * 0.12 = 1.2, w 1.2 / 0.45; the corner doubles: half each.
    let b = nav2_bounds(&m).unwrap();
    assert_eq!(b.model, MotionModel::DiffDrive);
    close(b.velocity[0].unwrap(), 0.6, "vx");
    close(b.velocity[2].unwrap(), 0.6 / 0.45, "wz");
}

/// |phi_dot| of a skid-steer wheel by the ICR model (docs/description.md, "Skid steer";
/// Mandow et al. 2007), written again here: the wheel at lateral y turns at
/// (u - CHI y w) / r about a virtual axle through y = 0.
fn skid_phi(y: f64, chi: f64, r: f64, [u, _, w]: [f64; 3]) -> f64 {
    ((u - chi * y * w) / r).abs()
}

#[test]
fn skid_steer_wheels_facing_either_way_turn_by_the_icr_model() {
    // The right wheels' axles point the other way (beta = -pi/2): the same line, so the
    // same virtual axle; each rolls backwards for phi_dot > 0, which its drive's
    // `inverted` turns forward again for the controller's joints.
    let flipped = SKID
        .replace(
            "{x: 0.25, y: -0.3}, beta: 1.5707963267948966, radius: 0.12}",
            "{x: 0.25, y: -0.3}, beta: -1.5707963267948966, radius: 0.12, actuator: {drive: {inverted: true}}}",
        )
        .replace(
            "{x: -0.25, y: -0.3}, beta: 1.5707963267948966, radius: 0.12}",
            "{x: -0.25, y: -0.3}, beta: -1.5707963267948966, radius: 0.12, actuator: {drive: {inverted: true}}}",
        );
    assert_eq!(flipped.matches("inverted: true").count(), 2);
    let chi = 1.5;
    let m = parse(&format!("name: skid\nskid_steer: {{icr_factor: {chi}}}\n{flipped}"));
    assert!(m.plan.skid_steer);
    let b = nav2_bounds(&m).unwrap();
    assert_eq!(b.model, MotionModel::DiffDrive);
    // As with every axle along +Y: half of u = 1.2 and of w = 1.2 / 0.45 alone.
    let (vx, wz) = (b.velocity[0].unwrap(), b.velocity[2].unwrap());
    close(vx, 0.6, "vx");
    close(wz, 0.6 / 0.45, "wz");
    let mut peak: f64 = 0.0;
    for eta in [[vx, 0.0, wz], [vx, 0.0, -wz], [-vx, 0.0, wz], [-vx, 0.0, -wz]] {
        for y in [0.3, -0.3] {
            peak = peak.max(skid_phi(y, chi, 0.12, eta));
        }
    }
    close(peak, 10.0, "the wheel_speed bound is reached, not exceeded");
    let t = tree(&ros2_control(&m).unwrap());
    let p = &t["diff_drive_controller"]["ros__parameters"];
    assert_eq!(p["left_wheel_names"], tree("[fl, rl]"));
    assert_eq!(p["right_wheel_names"], tree("[fr, rr]"));
    close(num(&p["wheel_separation"]), 0.6, "geometric track");
    close(num(&p["wheel_separation_multiplier"]), chi, "icr factor");
    // Without `inverted`, the right joints would turn backwards under the controller.
    let bare = flipped.replace(", actuator: {drive: {inverted: true}}", "");
    let m = parse(&format!("name: skid\nskid_steer: {{icr_factor: {chi}}}\n{bare}"));
    assert_eq!(
        ros2_control(&m).unwrap_err().to_string(),
        "t.yaml: wheel \"fr\": its joint turns the other way (actuator.drive.inverted, or the URDF joint axis): flip the joint's axis in the URDF"
    );
}

#[test]
fn an_imported_skid_steer_base_with_a_calibrated_icr_factor() {
    // skid.urdf imported, then calibrated as Clearpath calibrates the Husky (1.875).
    let out = imported("skid", &ImportOptions::default());
    let from = "icr_factor: 1  # the ideal model: calibrate it";
    assert!(out.yaml.contains(from), "{}", out.yaml);
    let yaml = out.yaml.replace(from, "icr_factor: 1.875  # measured");
    let m = round_trip("skid.yaml", &yaml);
    assert_eq!(m.description.skid_steer.map(|s| s.icr_factor), Some(1.875));
    let text = ros2_control(&m).unwrap();
    assert!(
        text.contains(
            "# Note: skid steer: wheel_separation_multiplier is the description's icr_factor 1.875.\n"
        ),
        "{text}"
    );
    let t = tree(&text);
    let p = &t["diff_drive_controller"]["ros__parameters"];
    // The URDF's joints (from the import's comments), left = +Y in base_link.
    assert_eq!(p["left_wheel_names"], tree("[front_left_wheel_joint, rear_left_wheel_joint]"));
    assert_eq!(p["right_wheel_names"], tree("[front_right_wheel_joint, rear_right_wheel_joint]"));
    close(num(&p["wheel_separation"]), 0.6, "track: 2 x 0.3");
    close(num(&p["wheel_radius"]), 0.12, "radius");
    close(num(&p["wheel_separation_multiplier"]), 1.875, "icr_factor");
    let nav = nav2(&m).unwrap();
    assert!(
        nav.contains(
            "      motion_model: \"DiffDrive\"  # type 2, skid steer (icr_factor 1.875): along X, turning in place allowed\n"
        ),
        "{nav}"
    );
}

/// A car in degrees (wheelbase 2.6 m, track 1.5 m, steering 90 +/- 35 degrees); `STEER`
/// is replaced by each front wheel's extra keys.
const CAR: &str = "name: car
angles: degrees
wheels:
  - {name: rl, kind: fixed, position: {x: 0, y: 0.75}, beta: 90, radius: 0.31}
  - {name: rr, kind: fixed, position: {x: 0, y: -0.75}, beta: 90, radius: 0.31}
  - {name: fl, kind: orientable, position: {x: 2.6, y: 0.75}, beta: 90, radius: 0.31, steering_range: [55, 125], driven: false FL}
  - {name: fr, kind: orientable, position: {x: 2.6, y: -0.75}, beta: 90, radius: 0.31, steering_range: [55, 125], driven: false FR}
";

fn car(fl: &str, fr: &str) -> Model {
    parse(&CAR.replace(" FL}", &format!("{fl}}}")).replace(" FR}", &format!("{fr}}}")))
}

#[test]
fn steering_joints_follow_the_typed_actuator() {
    // No actuator.steer: the joints are taken as the controllers expect, and said.
    let text = ros2_control(&car("", "")).unwrap();
    assert!(text.contains("# Note: `fl` has no actuator.steer: its steering joint \"fl_steering\" is taken to read 0 straight ahead and positive to the left (REP-103), as the steering controllers expect.\n"), "{text}");
    let t = tree(&text);
    let p = &t["ackermann_steering_controller"]["ros__parameters"];
    assert_eq!(p["steering_joints_names"], tree("[fr_steering, fl_steering]"));
    assert_eq!(p["traction_joints_names"], tree("[rr, rl]"));
    close(num(&p["wheelbase"]), 2.6, "wheelbase");
    close(num(&p["traction_track_width"]), 1.5, "traction track");
    close(num(&p["steering_track_width"]), 1.5, "steering track");
    close(num(&p["traction_wheels_radius"]), 0.31, "radius");
    // zero: 90 (degrees, read as pi/2 by the parser): the joints say so themselves.
    let zero = ", actuator: {steer: {zero: 90}}";
    let text = ros2_control(&car(zero, zero)).unwrap();
    assert!(!text.contains("REP-103"), "{text}");
    assert!(text.contains("# Note: `fl` steers within [-0.610865238198, 0.610865238198] rad of straight ahead; the controller has no steering limit: keep the commands inside.\n"), "{text}");
    // Position 0 at beta = 0 (the axle along X) is not straight ahead.
    assert_eq!(
        ros2_control(&car(", actuator: {steer: {zero: 0}}", zero)).unwrap_err().to_string(),
        "t.yaml: wheel \"fl\": its steering position 0 is beta = 0 (actuator.steer.zero), not straight ahead (pi/2): the steering controllers command 0 to drive straight"
    );
    assert_eq!(
        ros2_control(&car(zero, ", actuator: {steer: {zero: 90, inverted: true}}"))
            .unwrap_err()
            .to_string(),
        "t.yaml: wheel \"fr\": its steering joint turns clockwise seen from above for a positive position (actuator.steer.inverted: the URDF axis points down); the steering controllers expect positive to the left (REP-103): flip the steering joint's axis in the URDF"
    );
    // A gear ratio and a unit are the hardware's: the controller commands the joint.
    let geared = ", actuator: {steer: {zero: 90, ratio: 50, unit: deg}}";
    let text = ros2_control(&car(geared, zero)).unwrap();
    assert!(text.contains("# Note: `fl`'s steering motor turns 50 times its wheel's steering, in deg: the controller commands the steering joint in rad, the hardware interface converts.\n"), "{text}");
    let diff = DIFF.replace(
        "radius: 0.1}\n  - {name: right",
        "radius: 0.1, actuator: {drive: {ratio: 12.5, unit: rpm}}}\n  - {name: right",
    );
    let text = ros2_control(&parse(&diff)).unwrap();
    assert!(text.contains("# Note: `left`'s drive motor turns 12.5 times its wheel, in rpm: the controller commands the wheel joint in rad/s, the hardware interface converts.\n"), "{text}");
}

/// The two steering controllers with one steered wheel, from descriptions without URDF
/// joints (each joint named after its wheel, `<name>_steering` for steering): a bicycle
/// (one rear traction wheel, wheelbase 1.1 m, r = 0.33 m) is
/// `bicycle_steering_controller`; a tricycle with two rear traction wheels (track 0.8 m,
/// wheelbase 1.2 m, r = 0.15 m) is `tricycle_steering_controller`, its traction joints
/// right then left. The origin of R ahead of the axle is said in a note.
#[test]
fn one_steered_wheel_is_bicycle_or_tricycle_steering_controller() {
    let bicycle = parse(
        "name: b\nangles: degrees\nwheels:
  - {name: rear, kind: fixed, position: {x: -0.5, y: 0}, beta: 90, radius: 0.33}
  - {name: front, kind: orientable, position: {x: 0.6, y: 0}, beta: 90, radius: 0.33, driven: false}
",
    );
    let text = ros2_control(&bicycle).unwrap();
    let t = tree(&text);
    assert_eq!(
        t["controller_manager"]["ros__parameters"]["bicycle_steering_controller"]["type"].as_str(),
        Some("bicycle_steering_controller/BicycleSteeringController")
    );
    let p = &t["bicycle_steering_controller"]["ros__parameters"];
    let list = |v: &serde_yaml::Value| -> Vec<String> {
        v.as_sequence().unwrap().iter().map(|x| x.as_str().unwrap().to_string()).collect()
    };
    assert_eq!(list(&p["traction_joints_names"]), ["rear"]);
    assert_eq!(list(&p["steering_joints_names"]), ["front_steering"]);
    close(num(&p["wheelbase"]), 1.1, "bicycle wheelbase");
    close(num(&p["traction_wheel_radius"]), 0.33, "bicycle radius");
    assert!(
        text.contains("# Note: the origin of R is 0.5 m ahead of the fixed axle's midpoint"),
        "{text}"
    );

    let tricycle = parse(
        "name: t\nangles: degrees\nwheels:
  - {name: rl, kind: fixed, position: {x: 0, y: 0.4}, beta: 90, radius: 0.15}
  - {name: rr, kind: fixed, position: {x: 0, y: -0.4}, beta: 90, radius: 0.15}
  - {name: front, kind: orientable, position: {x: 1.2, y: 0}, beta: 90, radius: 0.2, driven: false}
",
    );
    let t = tree(&ros2_control(&tricycle).unwrap());
    let p = &t["tricycle_steering_controller"]["ros__parameters"];
    assert_eq!(list(&p["traction_joints_names"]), ["rr", "rl"]);
    assert_eq!(list(&p["steering_joints_names"]), ["front_steering"]);
    close(num(&p["traction_track_width"]), 0.8, "tricycle track");
    close(num(&p["wheelbase"]), 1.2, "tricycle wheelbase");
    close(num(&p["traction_wheels_radius"]), 0.15, "tricycle radius");
}
