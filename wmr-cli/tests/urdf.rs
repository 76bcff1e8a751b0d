//! `wmr import urdf` and `wmr export nav2 | ros2-control`: a fixture of wmr-urdf's tests
//! imported and inspected, an import error, and both exports of catalogue robots checked
//! against their geometry (derived again here from the files' numbers).

mod run;

use run::wmr;
use serde_yaml::Value;
use std::f64::consts::FRAC_PI_4;

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8")
}

/// stdout of a run that must succeed.
fn ok(args: &[&str]) -> String {
    let out = wmr(args);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    text(&out.stdout)
}

/// stderr of a run that must exit with 2, having printed nothing on stdout.
fn fails(args: &[&str]) -> String {
    let out = wmr(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out.stdout));
    assert!(out.stdout.is_empty(), "{args:?}");
    text(&out.stderr)
}

fn yaml(s: &str) -> Value {
    serde_yaml::from_str(s).unwrap_or_else(|e| panic!("{e}\n{s}"))
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v:?}"))
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()), "{what}: {a} != {b}");
}

/// ROS parameters are typed: every number of an export must read as a double.
fn all_doubles(v: &Value, path: &str) {
    match v {
        Value::Number(n) => assert!(n.is_f64(), "{path}: {n} reads as an integer"),
        Value::Sequence(s) => {
            s.iter().enumerate().for_each(|(i, x)| all_doubles(x, &format!("{path}[{i}]")))
        }
        Value::Mapping(m) => {
            for (k, x) in m {
                all_doubles(x, &format!("{path}.{}", k.as_str().unwrap_or("?")));
            }
        }
        _ => {}
    }
}

fn export(which: &str, robot: &str) -> Value {
    let v = yaml(&ok(&["export", which, robot]));
    all_doubles(&v, robot);
    v
}

/// A temporary file's path, removed when dropped.
struct Temp(std::path::PathBuf);

impl Temp {
    fn new(name: &str) -> Temp {
        Temp(std::env::temp_dir().join(format!("wmr-cli-urdf-{}-{name}", std::process::id())))
    }

    fn path(&self) -> &str {
        self.0.to_str().expect("a UTF-8 temporary path")
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

#[test]
fn an_imported_car_inspects_as_type_4() {
    let out = Temp::new("car.yaml");
    let run = wmr(&["import", "urdf", "wmr-urdf/tests/urdf/car.urdf", "--out", out.path()]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(run.stdout.is_empty(), "--out: nothing on stdout");
    // The fixture declares <ros2_control> and every wheel touches the ground: no note.
    assert_eq!(text(&run.stderr), "");
    let written = std::fs::read_to_string(&out.0).unwrap();
    assert_eq!(
        written,
        ok(&["import", "urdf", "wmr-urdf/tests/urdf/car.urdf"]),
        "the same on stdout"
    );
    assert!(written.contains(
        "  - name: front_left_wheel_joint  # urdf: drive \"front_left_wheel_joint\" (continuous, line 16), steer \"front_left_steering_joint\" (revolute, line 14)\n"
    ));
    let report = ok(&["inspect", out.path()]);
    assert!(
        report.contains(
            "type 4: mobility m = 1, steerability s = 1, maneuverability g = 2 (restricted)\n"
        ),
        "{report}"
    );
    assert!(report.contains("axle: origin of R on the fixed wheels' axle"), "{report}");

    // Its exports: the URDF's joints. Front knuckles at x = 1 over the rear axle at
    // x = 0, wheels at y = +/-0.3, r = 0.2 (the fixture's comment and origins).
    let t = yaml(&ok(&["export", "ros2-control", out.path()]));
    let p = &t["ackermann_steering_controller"]["ros__parameters"];
    assert_eq!(p["traction_joints_names"], yaml("[rear_right_wheel_joint, rear_left_wheel_joint]"));
    assert_eq!(
        p["steering_joints_names"],
        yaml("[front_right_steering_joint, front_left_steering_joint]")
    );
    close(num(&p["wheelbase"]), 1.0, "wheelbase");
    close(num(&p["traction_track_width"]), 0.6, "traction track");
    close(num(&p["steering_track_width"]), 0.6, "steering track");
    close(num(&p["traction_wheels_radius"]), 0.2, "radius");
    // nav2: the inner wheel at its 0.5 rad limit turns R about 0.3 + 1 / tan(0.5).
    let t = yaml(&ok(&["export", "nav2", out.path()]));
    let f = &t["controller_server"]["ros__parameters"]["FollowPath"];
    assert_eq!(f["motion_model"].as_str(), Some("Ackermann"));
    close(
        num(&f["AckermannConstraints"]["min_turning_r"]),
        (0.3 + 1.0 / 0.5f64.tan()) * (1.0 + 1e-6),
        "min_turning_r",
    );
}

#[test]
fn gamma_flags_make_the_mecanum_fixture_omnidirectional() {
    let g = |joint: &str, sign: f64| format!("{joint}={}", sign * FRAC_PI_4);
    let (fl, fr, rl, rr) =
        (g("fl_wheel", 1.0), g("fr_wheel", -1.0), g("rl_wheel", -1.0), g("rr_wheel", 1.0));
    let out = Temp::new("mecanum.yaml");
    let run = wmr(&[
        "import",
        "urdf",
        "wmr-urdf/tests/urdf/mecanum.urdf",
        "--gamma",
        &fl,
        "--gamma",
        &fr,
        "--gamma",
        &rl,
        "--gamma",
        &rr,
        "--out",
        out.path(),
    ]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert_eq!(
        text(&run.stderr),
        "note: the URDF has no <ros2_control> or <transmission>: every wheel's spin is assumed driven, castors passive.\n"
    );
    let report = ok(&["inspect", out.path()]);
    assert!(
        report
            .contains("type 1: mobility m = 3, steerability s = 0, maneuverability g = 3 (full)\n"),
        "{report}"
    );
    // Rocker at x = 0.3, rear wheels at x = -0.3, all at y = +/-0.25: lx + ly = 0.55.
    let t = export("ros2-control", out.path());
    let k = &t["mecanum_drive_controller"]["ros__parameters"]["kinematics"];
    close(num(&k["sum_of_robot_center_projection_on_X_Y_axis"]), 0.55, "lx + ly");
    close(num(&k["wheels_radius"]), 0.05, "radius");
    // Without the roller angles, the import says how to give them.
    let e = fails(&["import", "urdf", "wmr-urdf/tests/urdf/mecanum.urdf"]);
    assert!(e.starts_with("error: wmr-urdf/tests/urdf/mecanum.urdf:4:14: the wheels of joints \"fl_wheel\", \"fr_wheel\", \"rl_wheel\", \"rr_wheel\" are fixed wheels on 2 parallel axles, and the URDF mentions mecanum wheels (line 2)"), "{e}");
    // --skid-steer imports them as a skid-steer base instead.
    let skid = ok(&["import", "urdf", "wmr-urdf/tests/urdf/mecanum.urdf", "--skid-steer"]);
    assert!(skid.contains("skid_steer:\n  icr_factor: 1  #"), "{skid}");
}

#[test]
fn an_import_error_names_the_urdf_line_and_exits_2() {
    assert_eq!(
        fails(&["import", "urdf", "wmr-urdf/tests/urdf/mesh_wheel.urdf"]),
        "error: wmr-urdf/tests/urdf/mesh_wheel.urdf:5:3: link \"left\": the wheel of joint \"left_joint\" has no collision cylinder along its axis nor sphere to give its radius (it has a mesh): give it with --radius left_joint=R (metres), or leave the joint out with --ignore left_joint
  |
5 |   <link name=\"left\"><collision><geometry><mesh filename=\"package://x/wheel.stl\"/></geometry></collision></link>
  |   ^
"
    );
    // As the message says.
    let out = ok(&[
        "import",
        "urdf",
        "wmr-urdf/tests/urdf/mesh_wheel.urdf",
        "--radius",
        "left_joint=0.1",
    ]);
    assert!(out.contains("    radius: 0.1  # --radius\n"), "{out}");
    assert_eq!(
        fails(&["import", "urdf", "wmr-urdf/tests/urdf/mesh_wheel.urdf", "--radius", "left_joint=-0.1"]),
        "error: wmr-urdf/tests/urdf/mesh_wheel.urdf:7:3: joint \"left_joint\": --radius left_joint=-0.1: expected a finite, positive number
  |
7 |   <joint name=\"left_joint\" type=\"continuous\"><parent link=\"base_link\"/><child link=\"left\"/><origin xyz=\"0 0.2 0.1\"/><axis xyz=\"0 1 0\"/></joint>
  |   ^
"
    );
    assert_eq!(
        fails(&["import", "urdf", "wmr-urdf/tests/urdf/mesh_wheel.urdf", "--radius", "0.1"]),
        "error: invalid value '0.1' for '--radius <JOINT=R>': expected JOINT=VALUE with a URDF joint's name, e.g. wheel_joint=0.1, found `0.1`\n\nFor more information, try '--help'.\n"
    );
    assert_eq!(
        fails(&["import", "urdf", "wmr-urdf/tests/urdf/malformed.urdf"]),
        "error: wmr-urdf/tests/urdf/malformed.urdf:6:3: invalid XML: expected 'collision' tag, not 'link'
  |
6 |   </link>
  |   ^
"
    );
    let e = fails(&["import", "urdf", "no/such.urdf"]);
    assert!(e.starts_with("error: no/such.urdf: cannot read the URDF: "), "{e}");
}

#[test]
fn the_differential_drive_exports_as_diff_drive() {
    // robots/differential_drive.yaml: wheels at y = +/-0.25, r = 0.1, a passive castor.
    let out = ok(&["export", "ros2-control", "robots/differential_drive.yaml"]);
    assert!(out.contains("# Note: castor `caster` is passive: not listed.\n"), "{out}");
    let t = yaml(&out);
    all_doubles(&t, "differential_drive");
    assert_eq!(
        t["controller_manager"]["ros__parameters"]["diff_drive_controller"]["type"].as_str(),
        Some("diff_drive_controller/DiffDriveController")
    );
    let p = &t["diff_drive_controller"]["ros__parameters"];
    assert_eq!(p["left_wheel_names"], yaml("[left]"));
    assert_eq!(p["right_wheel_names"], yaml("[right]"));
    close(num(&p["wheel_separation"]), 0.5, "separation");
    close(num(&p["wheel_radius"]), 0.1, "radius");
    close(num(&p["wheel_separation_multiplier"]), 1.0, "multiplier");
    // nav2: DiffDrive; the file sets no limits, so no bound is written.
    let out = ok(&["export", "nav2", "robots/differential_drive.yaml"]);
    let t = yaml(&out);
    let f = &t["controller_server"]["ros__parameters"]["FollowPath"];
    assert_eq!(f["motion_model"].as_str(), Some("DiffDrive"));
    assert!(f.get("vx_max").is_none() && f.get("vy_max").is_none(), "{out}");
    assert!(
        out.contains("      # vx_max: the description sets no linear_speed or wheel_speed\n"),
        "{out}"
    );
}

#[test]
fn the_car_exports_as_ackermann_with_bounds_wmr_never_scales() {
    // robots/car.yaml: rear axle at x = 0 (track 1.5), front axle at x = 2.6, steering
    // 90 +/- 35 degrees, r = 0.31; limits: wheel_speed 30, wheel_acceleration 12,
    // linear_speed 8, angular_speed 0.8, linear_acceleration 3, angular_acceleration 1.5,
    // timeout 0.2.
    let t = export("nav2", "robots/car.yaml");
    let f = &t["controller_server"]["ros__parameters"]["FollowPath"];
    assert_eq!(f["motion_model"].as_str(), Some("Ackermann"));
    // The inner front wheel at its 35 degree limit: the ICR 0.75 + 2.6 / tan(35 deg)
    // beside the rear axle's midpoint.
    let rho = 0.75 + 2.6 / 35f64.to_radians().tan();
    close(num(&f["AckermannConstraints"]["min_turning_r"]), rho * (1.0 + 1e-6), "min_turning_r");
    // Speeds: at (8, 0.8) the outer rear wheel turns (8 + 0.75 * 0.8) / 0.31 = 27.7 rad/s,
    // within 30 (the front wheels roll passively): the limits stand as written.
    close(num(&f["vx_max"]), 8.0, "vx_max");
    close(num(&f["vx_min"]), -8.0, "vx_min");
    close(num(&f["wz_max"]), 0.8, "wz_max");
    // Accelerations: at (3, 1.5) the outer rear wheel would need (3 + 0.75 * 1.5) / 0.31
    // = 13.3 rad/s^2 > 12: both scale by 12 / 13.3.
    let k = 12.0 * 0.31 / (3.0 + 0.75 * 1.5);
    close(num(&f["ax_max"]), 3.0 * k, "ax_max");
    close(num(&f["az_max"]), 1.5 * k, "az_max");
    let s = &t["velocity_smoother"]["ros__parameters"];
    assert_eq!(s["max_velocity"], yaml("[8.0, 0.0, 0.8]"));
    close(num(&s["max_accel"][0]), 3.0 * k, "smoother ax");
    close(num(&s["velocity_timeout"]), 0.2, "timeout");

    let out = ok(&["export", "ros2-control", "robots/car.yaml"]);
    // robots/car.yaml reads its steering on the column (16:1, degrees from straight
    // ahead): the controller commands the joint, the hardware interface converts.
    assert!(out.contains("# Note: `front_left`'s steering motor turns 16 times its wheel's steering, in deg: the controller commands the steering joint in rad, the hardware interface converts.\n"), "{out}");
    let t = yaml(&out);
    all_doubles(&t, "car");
    let p = &t["ackermann_steering_controller"]["ros__parameters"];
    assert_eq!(p["traction_joints_names"], yaml("[rear_right, rear_left]"));
    assert_eq!(p["steering_joints_names"], yaml("[front_right_steering, front_left_steering]"));
    close(num(&p["wheelbase"]), 2.6, "wheelbase");
    close(num(&p["traction_track_width"]), 1.5, "traction track");
    close(num(&p["steering_track_width"]), 1.5, "steering track");
    close(num(&p["traction_wheels_radius"]), 0.31, "radius");
}

#[test]
fn the_mecanum_platform_exports_as_omni_and_mecanum_drive() {
    // robots/mecanum.yaml: wheels at (+/-0.25, +/-0.2), r = 0.05, the X roller pattern.
    let t = export("nav2", "robots/mecanum.yaml");
    assert_eq!(
        t["controller_server"]["ros__parameters"]["FollowPath"]["motion_model"].as_str(),
        Some("Omni")
    );
    let t = export("ros2-control", "robots/mecanum.yaml");
    let p = &t["mecanum_drive_controller"]["ros__parameters"];
    for corner in ["front_left", "front_right", "rear_right", "rear_left"] {
        assert_eq!(p[format!("{corner}_wheel_command_joint_name")].as_str(), Some(corner));
    }
    let k = &p["kinematics"];
    close(num(&k["sum_of_robot_center_projection_on_X_Y_axis"]), 0.25 + 0.2, "lx + ly");
    close(num(&k["wheels_radius"]), 0.05, "radius");
    close(num(&k["base_frame_offset"]["x"]), 0.0, "offset x");
    close(num(&k["base_frame_offset"]["y"]), 0.0, "offset y");
}

#[test]
fn swerve_has_no_ros2_controller() {
    assert_eq!(
        fails(&["export", "ros2-control", "robots/swerve.yaml"]),
        "error: robots/swerve.yaml: ros2_controllers has no controller for this layout: a type-5 robot (two or more steered wheels, no fixed one: swerve) with 4 wheels (4 orientable, 0 Swedish, 0 castors); it has differential drive, mecanum, omni-wheel and front-steered car-like controllers\n"
    );
    // nav2 has a model for it: omnidirectional.
    let t = export("nav2", "robots/swerve.yaml");
    assert_eq!(
        t["controller_server"]["ros__parameters"]["FollowPath"]["motion_model"].as_str(),
        Some("Omni")
    );
    // A description that does not load is the loader's error, exit 2.
    let e = fails(&["export", "nav2", "robots/no_such_robot.yaml"]);
    assert!(
        e.starts_with("error: robots/no_such_robot.yaml: cannot read the description: "),
        "{e}"
    );
}
