//! Each fixture imported and checked against geometry derived by hand from its joint
//! chain (the derivation is in the comment of each test), read back with serde_yaml and
//! round-tripped through `Model::parse`.

mod common;

use common::*;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use wmr_model::KindParams;
use wmr_runtime::AxleCase;
use wmr_urdf::{ImportOptions, import};

#[test]
fn wheels_two_and_three_links_down_through_turned_and_tilted_frames() {
    let out = imported("deep_chain", &ImportOptions::default());
    let t = tree(&out.yaml);
    assert_eq!(t["name"].as_str(), Some("deep_chain_bot"));
    assert!(t.get("angles").is_none(), "angles are radians, the default");
    // base_footprint is the root and so R. chassis: (0.05, 0, 0.1), turned Rz(pi/2), so
    // chassis +X is base +Y. left_suspension: chassis (0.2, 0, 0) = base (0.05, 0.2,
    // 0.1), prismatic at zero. left_wheel_joint: 0.02 lower, turned Rz(-pi/2): its frame
    // is the base's, axis +Y. Its collision is 0.01 along the axis (+Y): the tyre is at
    // y = 0.21. Axis +Y: beta = pi/2, positive rotation rolls forward.
    let left = wheel(&t, "left_wheel_joint");
    assert_eq!(left["kind"].as_str(), Some("fixed"));
    close(num(&left["position"]["x"]), 0.05, "left x");
    close(num(&left["position"]["y"]), 0.21, "left y");
    close(num(&left["beta"]), FRAC_PI_2, "left beta");
    close(num(&left["radius"]), 0.08, "left radius");
    assert!(left.get("actuator").is_none());
    // right_arm: chassis (-0.2, 0, 0) = base (0.05, -0.2, 0.1). right_pivot: 0.01 lower,
    // pitched 0.02 about the arm's Y, which is base -X: the hub is Rx(-0.02) of the base.
    // right_wheel_joint: (0, 0, -0.01) in the hub, i.e. Rz(pi/2) (-0.01 sin 0.02, 0,
    // -0.01 cos 0.02) = (0, -0.01 sin 0.02, -0.01 cos 0.02) in the base; turned back by
    // Rz(-pi/2). Axis -Y of the wheel frame: Rx(-0.02)(0, -1, 0) = (0, -cos 0.02,
    // sin 0.02), on the ground exactly -Y: beta = pi/2 with the drive inverted.
    let right = wheel(&t, "right_wheel_joint");
    close(num(&right["position"]["x"]), 0.05, "right x");
    close(num(&right["position"]["y"]), -0.2 - 0.01 * 0.02f64.sin(), "right y");
    close(num(&right["beta"]), FRAC_PI_2, "right beta");
    assert_eq!(right["actuator"]["drive"]["inverted"].as_bool(), Some(true));
    // The comment names the joint.
    assert!(
        out.yaml.contains(
            "- name: right_wheel_joint  # urdf: drive \"right_wheel_joint\" (continuous, line 53)\n"
        ),
        "{}",
        out.yaml
    );
    assert!(out.notes.iter().any(|n| n.contains("no <ros2_control> or <transmission>")));
    // Read back by wmr: a differential drive whose axle is 0.05 ahead of R (off axle),
    // the right wheel's joint turning against phi_dot (its axis is -Y): the drive
    // conversion is -1, so a wheel rolling forward turns its joint negatively.
    let m = round_trip("deep_chain.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 2);
    assert_eq!(m.class.axle, AxleCase::OffAxle);
    assert_eq!(names(&m), ["left_wheel_joint", "right_wheel_joint"]);
    let (l, r) = (model_wheel(&m, "left_wheel_joint"), model_wheel(&m, "right_wheel_joint"));
    close(l.x, 0.05, "left x");
    close(l.y, 0.21, "left y");
    close(r.y, -0.2 - 0.01 * 0.02f64.sin(), "right y");
    close(l.radius, 0.08, "left radius");
    actuator(l, None, None);
    actuator(r, Some(true), None);
    assert_eq!(r.actuator.drive_conversion(), (-1.0, 0.0));
    assert_eq!(m.description.skid_steer, None);
}

#[test]
fn a_castor_swivel_with_an_offset_wheel_is_a_castor_at_its_swivel() {
    let out = imported("castor", &ImportOptions::default());
    let t = tree(&out.yaml);
    assert_eq!(t["name"].as_str(), Some("castor_bot_2"));
    // caster_swivel at (-0.3, 0), turned 0.5 rad; the wheel 0.03 behind along the
    // swivel's -X: D = 0.03 (-cos 0.5, -sin 0.5); its axle Rz(0.5) Rx(-pi/2) Z =
    // (-sin 0.5, cos 0.5, 0).
    let c = wheel(&t, "caster_wheel_joint");
    assert_eq!(c["kind"].as_str(), Some("castor"));
    let (px, py) = (num(&c["position"]["x"]), num(&c["position"]["y"]));
    close(px, -0.3, "castor x (its steering axis)");
    close(py, 0.0, "castor y");
    let d = num(&c["offset"]);
    close(d, 0.03, "offset");
    let beta = num(&c["beta"]);
    let delta = c.get("delta").map_or(0.0, num);
    // The definition (eq. 1 of docs/equations.md, paper Fig. 1): the steering link points at
    // beta + pi/2, from the axis to the wheel centre; the wheel's axle is at beta + delta.
    let centre = (px + d * (beta + FRAC_PI_2).cos(), py + d * (beta + FRAC_PI_2).sin());
    close(centre.0, -0.3 - 0.03 * 0.5f64.cos(), "castor wheel centre x");
    close(centre.1, -0.03 * 0.5f64.sin(), "castor wheel centre y");
    let axle = ((beta + delta).cos(), (beta + delta).sin());
    close(
        axle.0 * 0.5f64.cos() + axle.1 * 0.5f64.sin(),
        0.0,
        "axle across (-sin 0.5, cos 0.5)? cross",
    );
    close(
        -axle.0 * 0.5f64.sin() + axle.1 * 0.5f64.cos(),
        1.0,
        "axle along the joint axis, not inverted",
    );
    assert!(c.get("driven").is_none() && c.get("steered").is_none(), "passive: the defaults");
    assert!(c.get("actuator").is_none());
    // The ball castor on a fixed joint is left out, and said.
    assert!(out.notes.iter().any(|n| n.starts_with("link \"front_ball\" (a sphere of radius 0.02 at x = 0.3, y = 0, on a fixed joint) touches the ground")));
    assert!(out.yaml.contains("# Note: link \"front_ball\""));
    assert_eq!(t["wheels"].as_sequence().map(Vec::len), Some(3));
    let m = round_trip("castor.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 2);
    assert_eq!(m.class.axle, AxleCase::OnAxle, "both drive wheels at x = 0");
    assert_eq!(names(&m), ["left_wheel_joint", "right_wheel_joint", "caster_wheel_joint"]);
    let c = model_wheel(&m, "caster_wheel_joint");
    let KindParams::Castor { offset, delta, steered } = c.params else { panic!("{:?}", c.params) };
    close(offset, 0.03, "typed offset");
    assert_eq!((delta, steered, c.driven), (0.0, false, false));
    // The steering link points from the swivel to the wheel, at pi + 0.5: beta = that
    // minus pi/2.
    close(c.beta, FRAC_PI_2 + 0.5, "typed beta");
    // Joints (0, 0, 1) after Rx(-pi/2): +Y, rolling forward with phi_dot > 0.
    for w in &m.description.wheels {
        actuator(w, None, None);
    }
}

#[test]
fn a_limited_steering_joint_whose_axis_points_down() {
    let out = imported("tricycle", &ImportOptions::default());
    let t = tree(&out.yaml);
    // steer_joint: frame Rx(pi) at (1.2, 0, 0.15), axis Z -> base -Z: a positive joint
    // position turns the wheel clockwise, beta = zero - q. The wheel's frame Rx(pi)
    // Rx(pi/2) = Rx(-pi/2) turns its axis Z into +Y: beta = pi/2 at q = 0, so
    // steer.zero = pi/2 and the range is pi/2 - [-0.6, 0.9] = [pi/2 - 0.9, pi/2 + 0.6].
    let f = wheel(&t, "front_wheel_joint");
    assert_eq!(f["kind"].as_str(), Some("orientable"));
    close(num(&f["position"]["x"]), 1.2, "x");
    close(num(&f["position"]["y"]), 0.0, "y");
    close(num(&f["beta"]), FRAC_PI_2, "initial beta");
    let range = f["steering_range"].as_sequence().unwrap();
    close(num(&range[0]), FRAC_PI_2 - 0.9, "range min");
    close(num(&range[1]), FRAC_PI_2 + 0.6, "range max");
    assert_eq!(f["actuator"]["steer"]["inverted"].as_bool(), Some(true));
    close(num(&f["actuator"]["steer"]["zero"]), FRAC_PI_2, "steer zero");
    assert!(f["actuator"].get("drive").is_none(), "the wheel's axis is +Y: not inverted");
    assert!(f.get("driven").is_none(), "commanded in <ros2_control>: driven, the default");
    // The rear wheels have no interface: passive.
    assert_eq!(wheel(&t, "rear_left_joint")["driven"].as_bool(), Some(false));
    assert!(out.yaml.contains("steer \"steer_joint\" (revolute, line 18)"));
    let m = round_trip("tricycle.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 4);
    assert_eq!(names(&m), ["rear_left_joint", "rear_right_joint", "front_wheel_joint"]);
    let f = model_wheel(&m, "front_wheel_joint");
    let KindParams::Orientable { steering_range: Some((lo, hi)) } = f.params else {
        panic!("{:?}", f.params)
    };
    close(lo, FRAC_PI_2 - 0.9, "typed range min");
    close(hi, FRAC_PI_2 + 0.6, "typed range max");
    assert!(f.driven);
    actuator(f, None, Some((true, FRAC_PI_2)));
    // The steering conversion maps the range's ends back to the joint's URDF limits:
    // beta = pi/2 - q, so the range's min is q = 0.9 (upper) and its max q = -0.6.
    let (k, zero) = f.actuator.steer_conversion();
    close(k * (lo - zero), 0.9, "range min at the upper limit");
    close(k * (hi - zero), -0.6, "range max at the lower limit");
    for rear in ["rear_left_joint", "rear_right_joint"] {
        assert!(!model_wheel(&m, rear).driven, "{rear}");
        actuator(model_wheel(&m, rear), None, None);
    }
}

#[test]
fn a_car_with_limited_steering_joints_above_its_front_wheels() {
    let out = imported("car", &ImportOptions::default());
    let m = round_trip("car.yaml", &out.yaml);
    // Rear wheels at (0, +/-0.3), their joints commanded: driven. Front knuckles at
    // (1, +/-0.3), axes up: beta = pi/2 + q, so the limits +/-0.5 are the range
    // pi/2 +/- 0.5 and the steering zero is pi/2; their spin joints have no interface:
    // rolling passively.
    assert_eq!(m.class.robot_type.number(), 4);
    assert_eq!(m.class.axle, AxleCase::OnAxle);
    assert_eq!(
        names(&m),
        [
            "rear_left_wheel_joint",
            "rear_right_wheel_joint",
            "front_left_wheel_joint",
            "front_right_wheel_joint"
        ]
    );
    for (name, x, y) in [("rear_left_wheel_joint", 0.0, 0.3), ("rear_right_wheel_joint", 0.0, -0.3)]
    {
        let w = model_wheel(&m, name);
        assert!(w.driven && matches!(w.params, KindParams::Fixed), "{name}");
        close(w.x, x, name);
        close(w.y, y, name);
        actuator(w, None, None);
    }
    for (name, y) in [("front_left_wheel_joint", 0.3), ("front_right_wheel_joint", -0.3)] {
        let w = model_wheel(&m, name);
        let KindParams::Orientable { steering_range: Some((lo, hi)) } = w.params else {
            panic!("{name}: {:?}", w.params)
        };
        close(lo, FRAC_PI_2 - 0.5, name);
        close(hi, FRAC_PI_2 + 0.5, name);
        close(w.x, 1.0, name);
        close(w.y, y, name);
        close(w.radius, 0.2, name);
        assert!(!w.driven, "{name}");
        actuator(w, None, Some((false, FRAC_PI_2)));
    }
    assert!(out.yaml.contains(
        "- name: front_left_wheel_joint  # urdf: drive \"front_left_wheel_joint\" (continuous, line 16), steer \"front_left_steering_joint\" (revolute, line 14)\n"
    ));
}

#[test]
fn skid_steer_base_under_a_turned_chassis() {
    let out = imported("skid", &ImportOptions::default());
    let t = tree(&out.yaml);
    assert_eq!(t["name"].as_str(), Some("skid_4"));
    assert_eq!(num(&t["skid_steer"]["icr_factor"]), 1.0);
    assert!(out.yaml.contains("icr_factor: 1  # the ideal model: calibrate it"));
    // chassis_link is Rz(pi): the joint at chassis (-0.25, -0.3) is base (0.25, 0.3),
    // and the joint axis -Y is base +Y.
    let fl = wheel(&t, "front_left_wheel_joint");
    close(num(&fl["position"]["x"]), 0.25, "fl x");
    close(num(&fl["position"]["y"]), 0.3, "fl y");
    close(num(&fl["beta"]), FRAC_PI_2, "fl beta");
    assert!(fl.get("actuator").is_none());
    let rr = wheel(&t, "rear_right_wheel_joint");
    close(num(&rr["position"]["x"]), -0.25, "rr x");
    close(num(&rr["position"]["y"]), -0.3, "rr y");
    assert!(out.notes.iter().any(|n| n.contains("on 2 parallel axles: a skid-steer robot") && n.contains("--gamma")));
    // wmr reads it as a skid-steer base: type 2 by the ICR model, its virtual axle
    // along Y through the wheels' centre (0, 0), the origin on it.
    let m = round_trip("skid.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 2);
    assert_eq!(m.description.skid_steer.map(|s| s.icr_factor), Some(1.0));
    assert!(m.plan.skid_steer);
    let axle = m.class.skid.expect("the virtual axle");
    close(axle.beta, FRAC_PI_2, "virtual axle angle");
    close(axle.centre, 0.0, "virtual axle centre");
    assert_eq!(m.class.axle, AxleCase::OnAxle);
    assert_eq!(
        names(&m),
        [
            "front_left_wheel_joint",
            "front_right_wheel_joint",
            "rear_left_wheel_joint",
            "rear_right_wheel_joint"
        ]
    );
    // Every axis -Y of a chassis turned by pi: +Y, none inverted.
    for w in &m.description.wheels {
        assert!(w.driven && matches!(w.params, KindParams::Fixed), "{}", w.name);
        close(w.radius, 0.12, &w.name);
        actuator(w, None, None);
    }
}

fn mecanum_gammas() -> ImportOptions {
    ImportOptions {
        gammas: vec![
            ("fl_wheel".into(), FRAC_PI_4),
            ("fr_wheel".into(), -FRAC_PI_4),
            ("rl_wheel".into(), -FRAC_PI_4),
            ("rr_wheel".into(), FRAC_PI_4),
        ],
        ..ImportOptions::default()
    }
}

#[test]
fn a_mecanum_base_needs_its_roller_angles() {
    let text = fixture("mecanum");
    let e = import("mecanum.urdf", &text, &ImportOptions::default()).unwrap_err();
    assert_eq!((e.line, e.column), (4, 14), "at <robot name>");
    assert_eq!(
        e.to_string(),
        "mecanum.urdf:4:14: the wheels of joints \"fl_wheel\", \"fr_wheel\", \"rl_wheel\", \"rr_wheel\" are fixed wheels on 2 parallel axles, and the URDF mentions mecanum wheels (line 2): URDF cannot express a roller angle. For mecanum wheels give each one's roller angle in radians, e.g. --gamma fl_wheel=0.7853981633974483 --gamma fr_wheel=-0.7853981633974483 --gamma rl_wheel=-0.7853981633974483 --gamma rr_wheel=0.7853981633974483 (the usual X layout, with the wheels' axles along Y); to import them as skid steer instead, pass --skid-steer"
    );
    // --skid-steer overrides the hint.
    let skid = import(
        "mecanum.urdf",
        &text,
        &ImportOptions { skid_steer: true, ..ImportOptions::default() },
    )
    .unwrap();
    assert!(skid.yaml.contains("skid_steer:\n  icr_factor: 1"));
    let m = round_trip("mecanum.yaml", &skid.yaml);
    assert_eq!(m.class.robot_type.number(), 2);
    assert!(m.plan.skid_steer);
    // The rocker at x = 0.3 and the rear wheels at -0.3: the wheels' centre is R.
    close(m.class.skid.expect("the virtual axle").centre, 0.0, "centre");
}

#[test]
fn mecanum_wheels_on_a_rocker_with_gamma() {
    let out = imported("mecanum", &mecanum_gammas());
    let t = tree(&out.yaml);
    // front_rocker at (0.3, 0, 0.05), at zero; the front wheels 0.25 to either side.
    let fl = wheel(&t, "fl_wheel");
    assert_eq!(fl["kind"].as_str(), Some("swedish"));
    close(num(&fl["position"]["x"]), 0.3, "fl x");
    close(num(&fl["position"]["y"]), 0.25, "fl y");
    close(num(&fl["gamma"]), FRAC_PI_4, "fl gamma");
    close(num(&fl["roller_radius"]), 0.05 * wmr_urdf::DEFAULT_ROLLER_FRACTION, "roller radius");
    // The assumed radius is said where it is written.
    let said = "  # assumed: 0.25 of the wheel radius (the URDF has no rollers); only the roller's rate depends on it";
    assert_eq!(
        out.yaml.lines().filter(|l| l.contains("roller_radius:") && l.ends_with(said)).count(),
        4
    );
    close(num(&wheel(&t, "rr_wheel")["position"]["x"]), -0.3, "rr x");
    let m = round_trip("mecanum.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 1);
    assert_eq!(names(&m), ["fl_wheel", "fr_wheel", "rl_wheel", "rr_wheel"]);
    for (name, g, x, y) in [
        ("fl_wheel", FRAC_PI_4, 0.3, 0.25),
        ("fr_wheel", -FRAC_PI_4, 0.3, -0.25),
        ("rl_wheel", -FRAC_PI_4, -0.3, 0.25),
        ("rr_wheel", FRAC_PI_4, -0.3, -0.25),
    ] {
        let w = model_wheel(&m, name);
        let KindParams::Swedish { gamma, roller_radius } = w.params else { panic!("{name}") };
        assert_eq!(gamma, g, "{name}: the --gamma given");
        close(roller_radius, 0.0125, name);
        close(w.x, x, name);
        close(w.y, y, name);
        close(w.beta, FRAC_PI_2, name);
        actuator(w, None, None);
    }
    assert_eq!(m.description.skid_steer, None);
}

#[test]
fn a_mesh_wheel_asks_for_its_radius() {
    let text = fixture("mesh_wheel");
    let e = import("mesh_wheel.urdf", &text, &ImportOptions::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "mesh_wheel.urdf:5:3: link \"left\": the wheel of joint \"left_joint\" has no collision cylinder along its axis nor sphere to give its radius (it has a mesh): give it with --radius left_joint=R (metres), or leave the joint out with --ignore left_joint"
    );
    let options =
        ImportOptions { radii: vec![("left_joint".into(), 0.1)], ..ImportOptions::default() };
    let out = import("mesh_wheel.urdf", &text, &options).unwrap();
    let t = tree(&out.yaml);
    close(num(&wheel(&t, "left_joint")["radius"]), 0.1, "given radius");
    assert!(out.yaml.contains("radius: 0.1  # --radius"));
    let m = round_trip("mesh_wheel.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 2);
    close(model_wheel(&m, "left_joint").radius, 0.1, "--radius");
    close(model_wheel(&m, "right_joint").radius, 0.1, "collision cylinder");
    // A radius for a joint that does not exist is refused.
    let bad = ImportOptions { radii: vec![("nope".into(), 0.1)], ..ImportOptions::default() };
    assert_eq!(
        import("mesh_wheel.urdf", &text, &bad).unwrap_err().to_string(),
        "mesh_wheel.urdf: --radius names joint \"nope\", which this URDF does not define"
    );
}

#[test]
fn malformed_xml_names_its_line() {
    let e = import("malformed.urdf", &fixture("malformed"), &ImportOptions::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "malformed.urdf:6:3: invalid XML: expected 'collision' tag, not 'link'"
    );
}

#[test]
fn malformed_numbers_and_references_name_their_line_and_joint() {
    let text = fixture("castor");
    let cases = [
        (
            "xyz=\"0 0.2 0.1\"",
            "xyz=\"0 nan 0.1\"",
            "castor.urdf:13:18: joint \"left_wheel_joint\": `xyz`: `nan` is not a finite number",
        ),
        (
            "xyz=\"0 0.2 0.1\"",
            "xyz=\"0 0.2\"",
            "castor.urdf:13:18: joint \"left_wheel_joint\": `xyz=\"0 0.2\"` must hold 3 numbers, found 2",
        ),
        (
            "<axis xyz=\"0 0 1\"/>\n  </joint>\n  <joint name=\"right",
            "<axis xyz=\"0 0 0\"/>\n  </joint>\n  <joint name=\"right",
            "castor.urdf:13:71: joint \"left_wheel_joint\": the axis is the zero vector: give its direction, e.g. `0 1 0`",
        ),
        (
            "<child link=\"left_wheel\"/>",
            "<child link=\"lft\"/>",
            "castor.urdf:12:44: joint \"left_wheel_joint\": <child> names link \"lft\", which this file does not define",
        ),
        (
            "<sphere radius=\"0.03\"/>",
            "<sphere radius=\"-0.03\"/>",
            "castor.urdf:9:66: link \"caster_wheel\": `radius` must be positive, found -0.03",
        ),
        (
            "type=\"continuous\">\n    <parent link=\"base_link\"/><child link=\"left_wheel\"/>",
            "type=\"wheel\">\n    <parent link=\"base_link\"/><child link=\"left_wheel\"/>",
            "castor.urdf:11:40: joint \"left_wheel_joint\": unknown joint type `wheel`: expected fixed, continuous, revolute, prismatic, floating or planar",
        ),
    ];
    // Columns are those of the attribute's value (1-based), counted in the fixture.
    for (from, to, message) in cases {
        assert!(text.contains(from), "{from}");
        let broken = text.replacen(from, to, 1);
        let e = import("castor.urdf", &broken, &ImportOptions::default()).unwrap_err();
        assert_eq!(e.to_string(), message);
    }
}

#[test]
fn names_become_wmr_identifiers() {
    // A robot and joint names that are no identifiers, one a Rust keyword.
    let text = fixture("castor")
        .replace("Castor-Bot 2", "9 Lives")
        .replace("\"left_wheel_joint\"", "\"Move\"");
    let out = import("x.urdf", &text, &ImportOptions::default()).unwrap();
    let t = tree(&out.yaml);
    assert_eq!(t["name"].as_str(), Some("robot_9_lives"));
    assert_eq!(t["wheels"][0]["name"].as_str(), Some("move_wheel"));
    assert!(out.yaml.contains("- name: move_wheel  # urdf: drive \"Move\""));
    assert!(out.notes.iter().any(|n| n == "joint \"Move\" is wheel `move_wheel` (wmr names are [a-z][a-z0-9_]*, unique, no Rust keyword)."));
    let m = round_trip("x.yaml", &out.yaml);
    assert_eq!(m.description.name, "robot_9_lives");
    assert_eq!(names(&m), ["move_wheel", "right_wheel_joint", "caster_wheel_joint"]);
}

#[test]
fn another_base_moves_r() {
    // With the base at left_suspension only the left wheel is below it: a single fixed
    // wheel, which wmr rejects (too few actuated wheels); the error says so and carries
    // the import's notes.
    let text = fixture("deep_chain");
    let e = import(
        "deep_chain.urdf",
        &text,
        &ImportOptions { base: Some("left_suspension".into()), ..ImportOptions::default() },
    )
    .unwrap_err();
    // Only one wheel is below that link, which no robot is; the message says what wmr
    // finds wrong, the import's notes follow.
    assert!(
        e.to_string()
            .starts_with("deep_chain.urdf: the imported wheels make no robot wmr accepts: "),
        "{e}"
    );
    assert!(
        e.to_string().contains(
            "joint \"right_wheel_joint\" is not below the base link \"left_suspension\": left out."
        ),
        "{e}"
    );
    let unknown = import(
        "deep_chain.urdf",
        &text,
        &ImportOptions { base: Some("nope".into()), ..ImportOptions::default() },
    )
    .unwrap_err();
    assert!(unknown.to_string().starts_with(
        "deep_chain.urdf: --base names link \"nope\", which this URDF does not define"
    ));
}

#[test]
fn a_wheel_hanging_on_its_steering_joint_and_virtual_wheels() {
    // Like ros2_control_demos' CarlikeBot: the front wheel's link hangs on the revolute
    // steering joint, no spin joint; a visual-only wheel has no collision.
    let text = fixture("car")
        .replace("<joint name=\"front_left_wheel_joint\" type=\"continuous\"><parent link=\"fl_knuckle\"/><child link=\"fl\"/><axis xyz=\"0 1 0\"/></joint>", "")
        .replace("<link name=\"fl_knuckle\"/>", "<link name=\"fl_knuckle\"><collision><origin rpy=\"1.5707963267948966 0 0\"/><geometry><cylinder radius=\"0.2\" length=\"0.1\"/></geometry></collision></link><link name=\"ghost\"/><joint name=\"ghost_joint\" type=\"continuous\"><parent link=\"base_link\"/><child link=\"ghost\"/><origin xyz=\"0 0 0.2\"/><axis xyz=\"0 1 0\"/></joint>")
        .replace("<link name=\"fl\"><collision><origin rpy=\"1.5707963267948966 0 0\"/><geometry><cylinder radius=\"0.2\" length=\"0.1\"/></geometry></collision></link>", "");
    let out =
        import("car.urdf", &text, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let t = tree(&out.yaml);
    let fl = wheel(&t, "front_left_steering_joint");
    assert_eq!(fl["kind"].as_str(), Some("orientable"));
    assert_eq!(fl["driven"].as_bool(), Some(false));
    close(num(&fl["position"]["x"]), 1.0, "x");
    close(num(&fl["position"]["y"]), 0.3, "y");
    assert!(out.yaml.contains(
        "# urdf: steer \"front_left_steering_joint\" (revolute, line 14), no spin joint"
    ));
    assert!(out.notes.iter().any(|n| {
        n.starts_with("continuous joint \"ghost_joint\": link \"ghost\" has no collision")
    }));
    assert!(
        t["wheels"]
            .as_sequence()
            .unwrap()
            .iter()
            .all(|w| w["name"].as_str() != Some("ghost_joint"))
    );
    // A car whose left front wheel rolls passively: type 4 with four wheels; both
    // steering joints' axes up (not inverted), at pi/2 at zero.
    let m = round_trip("car.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 4);
    assert_eq!(
        names(&m),
        [
            "rear_left_wheel_joint",
            "rear_right_wheel_joint",
            "front_left_steering_joint",
            "front_right_wheel_joint"
        ]
    );
    let fl = model_wheel(&m, "front_left_steering_joint");
    assert!(!fl.driven);
    actuator(fl, None, Some((false, FRAC_PI_2)));
    actuator(model_wheel(&m, "front_right_wheel_joint"), None, Some((false, FRAC_PI_2)));
}

#[test]
fn a_steered_castor_drives_delta_and_inversion_from_its_axle() {
    // The castor wheel's axle turned to -Y of the swivel (axis 0 0 -1 of its frame):
    // the same line, opposite sense: drive inverted (when driven), delta still 0; and a
    // commanded swivel is `steered`, with its steering zero.
    let text = fixture("castor")
        .replace("<origin xyz=\"-0.03 0 -0.02\" rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/>", "<origin xyz=\"-0.03 0 -0.02\" rpy=\"-1.5707963267948966 0 0\"/><axis xyz=\"0 0 -1\"/>")
        .replace("</ros2_control>", "<joint name=\"caster_swivel\"><command_interface name=\"position\"/></joint><joint name=\"caster_wheel_joint\"><command_interface name=\"velocity\"/></joint></ros2_control>");
    let out =
        import("castor.urdf", &text, &ImportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let t = tree(&out.yaml);
    let c = wheel(&t, "caster_wheel_joint");
    close(num(&c["beta"]), FRAC_PI_2 + 0.5, "beta: link at beta + pi/2 = pi + 0.5");
    assert!(c.get("delta").is_none());
    assert_eq!(c["steered"].as_bool(), Some(true));
    assert_eq!(c["driven"].as_bool(), Some(true));
    assert_eq!(c["actuator"]["drive"]["inverted"].as_bool(), Some(true));
    close(num(&c["actuator"]["steer"]["zero"]), FRAC_PI_2 + 0.5, "steer zero");
    assert_eq!(c["actuator"]["steer"]["inverted"].as_bool(), Some(false));
    // wmr reads the same: a steered, driven castor whose drive turns against phi_dot.
    let m = round_trip("castor.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 2);
    let c = model_wheel(&m, "caster_wheel_joint");
    assert!(c.driven && c.steering_actuated());
    close(c.beta, PI / 2.0 + 0.5, "typed beta");
    actuator(c, Some(true), Some((false, FRAC_PI_2 + 0.5)));
}

#[test]
fn an_axle_a_hair_off_a_quarter_turn_is_kept_and_said() {
    // The steering frame Rz(0.001) Rx(pi) (yaw last, about R's Z): the wheel's axle
    // Rz(0.001) Rx(pi) Rx(pi/2) Z = Rz(0.001) (0, 1, 0), at pi/2 + 0.001; not snapped.
    let text = fixture("tricycle")
        .replace("rpy=\"3.141592653589793 0 0\"", "rpy=\"3.141592653589793 0 0.001\"");
    let out = import("tricycle.urdf", &text, &ImportOptions::default()).unwrap();
    close(num(&wheel(&tree(&out.yaml), "front_wheel_joint")["beta"]), FRAC_PI_2 + 0.001, "beta");
    let m = round_trip("tricycle.yaml", &out.yaml);
    assert_eq!(m.class.robot_type.number(), 4);
    let f = model_wheel(&m, "front_wheel_joint");
    close(f.beta, FRAC_PI_2 + 0.001, "typed beta");
    actuator(f, None, Some((true, FRAC_PI_2 + 0.001)));
    assert!(
        out.notes.iter().any(|n| n.starts_with(
            "the axle of joint \"front_wheel_joint\" is 0.001 rad off a quarter turn"
        )),
        "{:?}",
        out.notes
    );
    // Yawing one of two fixed wheels instead puts them on two axles: wmr's own message.
    let text = fixture("car")
        .replace("<origin xyz=\"0 0.3 0.2\"/>", "<origin xyz=\"0 0.3 0.2\" rpy=\"0 0 0.001\"/>");
    let e = import("car.urdf", &text, &ImportOptions::default()).unwrap_err().to_string();
    assert!(e.starts_with("car.urdf: the imported wheels make no robot wmr accepts: wheel \"rear_right_wheel_joint\": this fixed wheel's axle is not the axle of fixed wheel \"rear_left_wheel_joint\""), "{e}");
    assert!(e.contains("(import notes: the axle of joint \"rear_left_wheel_joint\" is 0.001 rad off a quarter turn"), "{e}");
}

/// Gazebo's hint: wheels whose links have no friction along their first direction
/// (`<mu1>0</mu1>`, how Gazebo models mecanum rollers) make a base of parallel fixed
/// wheels a question about roller angles, as the word "mecanum" does; with friction it
/// stays a skid-steer base.
#[test]
fn frictionless_wheels_in_gazebo_ask_for_roller_angles() {
    let with = |mu: &str| {
        fixture("skid").replace(
            "</robot>",
            &format!("  <gazebo reference=\"fl\"><mu1>{mu}</mu1></gazebo>\n  <gazebo reference=\"rr\"><mu1>{mu}</mu1></gazebo>\n</robot>"),
        )
    };
    let e = import("skid.urdf", &with("0"), &ImportOptions::default()).unwrap_err().to_string();
    assert!(e.contains("parallel axles, and their links are frictionless in Gazebo (mu1 = 0: fl, rr): URDF cannot express a roller angle"), "{e}");
    let skid = import("skid.urdf", &with("0.8"), &ImportOptions::default()).unwrap();
    assert!(skid.yaml.contains("skid_steer:"), "{}", skid.yaml);
}
