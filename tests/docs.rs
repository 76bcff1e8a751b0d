//! The pages of `docs/` against the code: the format's tables against the parser's key
//! tables and its behaviour (required keys, defaults, limits), every full YAML example
//! against the parser (accepted, or rejected with exactly the error shown), the
//! conventions' worked examples and the equations' corrections of the paper against
//! the model, and every place the pages cite in the code. The command-line examples are
//! run by `wmr-cli/tests/docs.rs`.

#[path = "support/markdown.rs"]
mod markdown;

use markdown::{blocks, code, key, page, table};
use std::collections::BTreeSet;
use wmr::model::Model;
use wmr::model::description::keys::{
    ACTUATOR_KEYS, DRIVE_KEYS, DRIVE_UNITS, KIND_KEYS, SKID_STEER_KEYS, STEER_KEYS, STEER_UNITS,
    TOP_KEYS, WHEEL_KEYS, WHEEL_KINDS,
};
use wmr::model::description::{self, KindParams};
use wmr::{Kinematics, LimitKey, WheelKind};

fn keys_of(rows: &[Vec<String>]) -> Vec<String> {
    rows.iter().map(|r| key(&r[0])).collect()
}

fn own(t: &[&str]) -> Vec<String> {
    t.iter().map(|s| s.to_string()).collect()
}

/// The errors of a rejected text as `wmr inspect` prints them.
fn printed(errors: &wmr::model::Errors) -> String {
    let lines: Vec<String> = errors
        .0
        .iter()
        .map(|d| {
            if d.line == 0 { format!("error: {d}") } else { format!("error: {}", d.with_source()) }
        })
        .collect();
    lines.join("\n") + "\n"
}

#[test]
fn the_top_level_table_is_the_parsers() {
    let rows = table(&page("description.md"), "## The top level");
    assert_eq!(keys_of(&rows), own(TOP_KEYS));
    // Required: those the parser says are missing from an empty mapping.
    let err = description::parse("t.yaml", "{}\n").unwrap_err();
    let missing: BTreeSet<String> = err
        .0
        .iter()
        .filter_map(|d| d.message.strip_prefix("missing key `"))
        .map(|m| m[..m.find('`').unwrap()].to_string())
        .collect();
    for row in &rows {
        assert_eq!(row[1] == "yes", missing.contains(&key(&row[0])), "{row:?}");
    }
    // The unit of angles by default: radians (1.5707963267948966 is a quarter turn).
    let text = "name: t\nwheels:\n  - {name: a, kind: fixed, position: {x: 0, y: 0}, beta: 1.5707963267948966, radius: 0.1}\n";
    let beta = description::parse("t.yaml", text).unwrap().wheels[0].beta;
    assert_eq!(beta, std::f64::consts::FRAC_PI_2);
    assert_eq!(rows[2][2], "`radians`");
}

/// A wheel of `kind` with every key that belongs to it.
fn full_wheel(kind: WheelKind) -> Vec<(&'static str, &'static str)> {
    let mut keys = vec![
        ("name", "w"),
        ("position", "{x: 0.5, y: 0.5}"),
        ("radius", "0.1"),
        ("beta", "0.3"),
        ("driven", "true"),
        ("actuator", "{}"),
    ];
    keys.insert(1, ("kind", kind.as_str()));
    match kind {
        WheelKind::Fixed => {}
        WheelKind::Orientable => keys.push(("steering_range", "[-1, 1]")),
        WheelKind::Castor => {
            keys.extend([("offset", "0.05"), ("delta", "0.1"), ("steered", "true")])
        }
        WheelKind::Swedish => keys.extend([("gamma", "0.7"), ("roller_radius", "0.01")]),
    }
    keys
}

fn wheel_text(keys: &[(&str, &str)]) -> String {
    let entries: Vec<String> = keys.iter().map(|(k, v)| format!("{k}: {v}")).collect();
    format!("name: t\nwheels:\n  - {{{}}}\n", entries.join(", "))
}

/// The keys the parser says are missing when each is left out of a full wheel.
fn required(kind: WheelKind) -> BTreeSet<&'static str> {
    let full = full_wheel(kind);
    assert!(description::parse("t.yaml", &wheel_text(&full)).is_ok(), "{kind:?}");
    full.iter()
        .map(|(k, _)| *k)
        .filter(|k| {
            let without: Vec<_> = full.iter().copied().filter(|(j, _)| j != k).collect();
            let err = description::parse("t.yaml", &wheel_text(&without)).err();
            err.is_some_and(|e| {
                e.0.iter().any(|d| d.message.starts_with(&format!("missing key `{k}`")))
            })
        })
        .collect()
}

fn kinds_of(cell: &str) -> Vec<WheelKind> {
    if cell == "all" {
        return WHEEL_KINDS.to_vec();
    }
    code(cell)
        .iter()
        .map(|k| *WHEEL_KINDS.iter().find(|w| w.as_str() == k).unwrap_or_else(|| panic!("{k}")))
        .collect()
}

#[test]
fn the_wheel_table_is_the_parsers() {
    let rows = table(&page("description.md"), "## Wheels");
    assert_eq!(keys_of(&rows), own(WHEEL_KEYS));
    let required: Vec<(WheelKind, BTreeSet<&str>)> =
        WHEEL_KINDS.iter().map(|&k| (k, required(k))).collect();
    for row in &rows {
        let k = key(&row[0]);
        // Kinds: KIND_KEYS for the keys of some kinds, every kind for the others.
        let kinds = kinds_of(&row[1]);
        let want = KIND_KEYS
            .iter()
            .find(|(key, _, _)| *key == k)
            .map_or(WHEEL_KINDS.to_vec(), |(_, kinds, _)| kinds.to_vec());
        assert_eq!(kinds, want, "{k}: kinds");
        // Required: `yes` (by every kind it belongs to), `no`, or the kinds that need it.
        let needs: Vec<WheelKind> = required
            .iter()
            .filter(|(_, r)| r.contains(k.as_str()))
            .map(|(kind, _)| *kind)
            .collect();
        let shown = match row[2].as_str() {
            "yes" => kinds.clone(),
            "no" => Vec::new(),
            cell => kinds_of(cell),
        };
        assert_eq!(shown, needs, "{k}: required");
        // A default exactly where some kind may leave the key out.
        assert_eq!(row[3] != "-", needs.len() < kinds.len(), "{k}: default {:?}", row[3]);
    }
}

fn one_wheel(wheel: &str) -> description::Wheel {
    let text = format!(
        "name: t\nangles: degrees\nwheels:\n  - {{name: w, position: {{x: 0.5, y: 0.5}}, radius: 0.1, {wheel}}}\n"
    );
    description::parse("t.yaml", &text).unwrap_or_else(|e| panic!("{e}")).wheels.remove(0)
}

/// The defaults the wheel table states, as the parser applies them.
#[test]
fn the_wheel_defaults_are_the_parsers() {
    let rows = table(&page("description.md"), "## Wheels");
    let default = |k: &str| rows.iter().find(|r| key(&r[0]) == k).unwrap()[3].clone();
    assert_eq!(code(&default("beta")), ["0"]);
    assert_eq!(one_wheel("kind: orientable").beta, 0.0);
    assert_eq!(one_wheel("kind: castor, offset: 0.04").beta, 0.0);
    assert!(rows.iter().any(|r| key(&r[0]) == "beta" && r[4].contains("starts at its middle")));
    assert_eq!(one_wheel("kind: orientable, steering_range: [10, 30]").beta, 20f64.to_radians());
    assert_eq!(code(&default("delta")), ["0"]);
    assert!(matches!(
        one_wheel("kind: castor, offset: 0.04").params,
        KindParams::Castor { delta: 0.0, steered: false, .. }
    ));
    assert_eq!(code(&default("steered")), ["false"]);
    assert_eq!(default("steering_range"), "unlimited");
    assert!(matches!(
        one_wheel("kind: orientable").params,
        KindParams::Orientable { steering_range: None }
    ));
    assert_eq!(code(&default("driven")), ["true", "false"]);
    assert!(default("driven").contains("(castors: `false`)"));
    for kind in [
        "kind: fixed, beta: 0",
        "kind: orientable",
        "kind: swedish, beta: 0, gamma: 45, roller_radius: 0.01",
    ] {
        assert!(one_wheel(kind).driven, "{kind}");
    }
    assert!(!one_wheel("kind: castor, offset: 0.04").driven);
    assert_eq!(default("actuator"), "none");
    assert_eq!(one_wheel("kind: fixed, beta: 0").actuator, description::Actuator::default());
}

#[test]
fn the_actuator_tables_are_the_parsers() {
    let doc = page("description.md");
    let rows = table(&doc, "## Actuators and encoders");
    assert_eq!(keys_of(&rows), own(ACTUATOR_KEYS));
    let drive = table(&doc, "`drive` takes these keys:");
    assert_eq!(keys_of(&drive), own(DRIVE_KEYS));
    let steer = table(&doc, "`steer` takes these keys:");
    assert_eq!(keys_of(&steer), own(STEER_KEYS));
    // The units, the default first; the defaults as the parser applies them.
    for (rows, units) in [(&drive, DRIVE_UNITS), (&steer, STEER_UNITS)] {
        let unit = rows.iter().find(|r| key(&r[0]) == "unit").unwrap();
        assert_eq!(code(&unit[1]), [units[0]]);
        assert_eq!(code(&unit[2]), own(units));
        let cpr = rows.iter().find(|r| key(&r[0]) == "counts_per_rev").unwrap();
        assert!(
            cpr[2].contains(&format!("required with `unit: {}`", units.last().unwrap())),
            "{cpr:?}"
        );
    }
    let d = description::DriveActuator::default();
    let s = description::SteerActuator::default();
    let values = |rows: &[Vec<String>]| -> Vec<(String, String)> {
        rows.iter().map(|r| (key(&r[0]), r[1].clone())).collect()
    };
    assert_eq!(
        values(&drive),
        [
            ("inverted", format!("`{}`", d.inverted)),
            ("ratio", format!("`{}`", d.ratio)),
            ("unit", format!("`{}`", d.unit.name())),
            ("counts_per_rev", "none".into())
        ]
        .map(|(k, v)| (k.to_string(), v))
    );
    assert_eq!(
        values(&steer),
        [
            ("inverted", format!("`{}`", s.inverted)),
            ("zero", format!("`{}`", s.zero)),
            ("ratio", format!("`{}`", s.ratio)),
            ("unit", format!("`{}`", s.unit.name())),
            ("counts_per_rev", "none".into())
        ]
        .map(|(k, v)| (k.to_string(), v))
    );
}

/// The conversions the page states, on the MK4i-class module of its swerve example: the
/// drive at 6.75 x 2048 / 2 pi counts/s per rad/s, the steering at 150/7 x 2048 / 2 pi
/// counts per radian from 90 degrees, the coupling subtracted.
#[test]
fn the_stated_conversions_are_the_models() {
    let swerve = blocks(&page("description.md"))
        .into_iter()
        .find(|b| b.body.starts_with("# swerve.yaml"))
        .unwrap();
    let m = Model::parse("swerve.yaml", &swerve.body).unwrap();
    let a = m.description.wheels[0].actuator;
    let counts = 2048.0 / std::f64::consts::TAU;
    let (k, c) = a.drive_conversion();
    assert!((k - 6.75 * counts).abs() < 1e-9 && c == 0.5291005291005291, "{k} {c}");
    let (ks, zero) = a.steer_conversion();
    assert!((ks - 150.0 / 7.0 * counts).abs() < 1e-9 && zero == std::f64::consts::FRAC_PI_2);
    // phi_dot = 28.28 rad/s at beta = 135 degrees, steering still: what `wmr ik` shows.
    let (phi_dot, beta) = (2f64.sqrt() / 0.05, 135f64.to_radians());
    assert!((k * phi_dot - 62229.863773).abs() < 1e-6);
    assert!((ks * (beta - zero) - 5485.714286).abs() < 1e-6);
}

#[test]
fn the_limits_table_is_limit_key_all() {
    let rows = table(&page("description.md"), "## Limits");
    let want: Vec<Vec<String>> = LimitKey::ALL
        .iter()
        .map(|k| vec![format!("`{}`", k.name()), k.unit().to_string(), k.meaning().to_string()])
        .collect();
    assert_eq!(rows, want);
    // The parser's own list of limits, read from its message for a key it does not know.
    let text = "name: t\nlimits: {zzzzzzzzzzzzzzzz: 1}\nwheels:\n  - {name: a, kind: castor, position: {x: 0, y: 0}, offset: 0.1, radius: 0.1}\n";
    let err = description::parse("t.yaml", text).unwrap_err().0;
    let listed = err[0].message.split("expected one of ").nth(1).unwrap();
    assert_eq!(code(listed), keys_of(&rows));
}

#[test]
fn the_skid_steer_table_is_the_parsers() {
    let rows = table(&page("description.md"), "## Skid steer");
    assert_eq!(keys_of(&rows), own(SKID_STEER_KEYS));
    assert_eq!(rows[0][1], format!("`{}`", description::SkidSteer::default().icr_factor));
    let text = "name: t\nskid_steer: {}\nwheels:\n  - {name: a, kind: fixed, position: {x: 0, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: b, kind: fixed, position: {x: 0, y: -0.3}, beta: 1.5707963267948966, radius: 0.1}\n";
    assert_eq!(
        description::parse("t.yaml", text).unwrap().skid_steer,
        Some(description::SkidSteer { icr_factor: 1.0 })
    );
}

/// Every full YAML example of every page is accepted, or, when a `text` block of errors
/// follows it, rejected with exactly those errors.
#[test]
fn every_yaml_example_is_judged_as_shown() {
    let (mut accepted, mut rejected) = (0, 0);
    for (name, doc) in markdown::pages() {
        let all = blocks(&doc);
        for (i, b) in all.iter().enumerate() {
            match b.info.as_str() {
                "yaml" => {}
                "yaml fragment" => {
                    // A part of a description: valid YAML at least.
                    if let Err(e) = Model::parse("robot.yaml", &b.body) {
                        assert!(
                            !e.0.iter().any(|d| d.message.starts_with("invalid YAML")),
                            "{name}:{}: {e}",
                            b.line
                        );
                    }
                    continue;
                }
                _ => continue,
            }
            let shown =
                all.get(i + 1).filter(|n| n.info == "text" && n.body.starts_with("error: "));
            match (Model::parse("robot.yaml", &b.body), shown) {
                (Ok(_), None) => accepted += 1,
                (Err(e), Some(errors)) => {
                    assert_eq!(printed(&e), errors.body, "{name}:{}", b.line);
                    rejected += 1;
                }
                (Ok(_), Some(_)) => {
                    panic!("{name}:{}: accepted, but the page shows errors", b.line)
                }
                (Err(e), None) => panic!("{name}:{}: rejected:\n{}", b.line, printed(&e)),
            }
        }
    }
    assert!(accepted >= 5 && rejected >= 7, "{accepted} accepted, {rejected} rejected");
}

/// What the worked examples say of themselves.
#[test]
fn the_worked_examples_are_what_they_say() {
    let doc = page("description.md");
    let file = |name: &str| -> Model {
        let b = blocks(&doc)
            .into_iter()
            .find(|b| b.body.starts_with(&format!("# {name}\n")))
            .unwrap_or_else(|| panic!("{name}"));
        Model::parse(name, &b.body).unwrap()
    };
    let forklift = file("forklift.yaml");
    assert_eq!(forklift.class.robot_type.number(), 4);
    assert_eq!(forklift.class.axle, wmr::AxleCase::OffAxle);
    assert!(forklift.plan.wheels()[2].equations.contains(&wmr::Equation::E43));
    let catalogue = Model::load(markdown::root().join("robots/forklift.yaml")).unwrap();
    // The catalogue's forklift, the same wheels (wherever they stand in the file).
    let placed = |m: &Model| -> Vec<wmr::model::Wheel> {
        m.description.wheels.iter().map(|w| wmr::model::Wheel { at: (0, 0), ..w.clone() }).collect()
    };
    assert_eq!(placed(&forklift), placed(&catalogue));
    assert_eq!(file("differential.yaml").class.robot_type.number(), 2);
    assert_eq!(file("swerve.yaml").class.robot_type.number(), 5);
    assert_eq!(file("mecanum.yaml").class.robot_type.number(), 1);
    let skid = file("skid.yaml");
    assert_eq!(skid.class.robot_type.number(), 2);
    assert_eq!(skid.description.skid_steer.unwrap().icr_factor, 1.5);
}

// ---- conventions.md ------------------------------------------------------------------

fn template(name: &str) -> Model {
    Model::load(markdown::root().join("wmr-cli/templates").join(format!("{name}.yaml"))).unwrap()
}

fn ik(m: &Model, theta: f64, v: wmr::Velocity) -> wmr::model::Solution {
    m.inverse(&wmr::Posture::new(0.0, 0.0, theta), &v, &m.initial_angles()).unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

/// "phi_dot r (sin beta, -cos beta)": the velocity of every fixed and orientable wheel's
/// centre, on every robot of the catalogue that has them, in R (theta = 0).
#[test]
fn a_positive_phi_dot_rolls_towards_beta_minus_90_degrees() {
    let mut checked = 0;
    for entry in std::fs::read_dir(markdown::root().join("robots")).unwrap() {
        let m = Model::load(entry.unwrap().path()).unwrap();
        if m.description.skid_steer.is_some() {
            continue; // its wheels skid by design
        }
        for (vx, vy, w) in [(1.0, 0.0, 0.0), (0.3, -0.7, 0.4), (-0.5, 0.2, -1.1)] {
            let v = match m.class.robot_type.full_maneuverability() {
                true => wmr::Velocity::new(vx, vy, w),
                false => match m.rolling_direction() {
                    // On the axle: along the rolling direction only, omega given.
                    Some(dir) => wmr::Velocity::new(vx * dir.cos(), vx * dir.sin(), w),
                    None => wmr::Velocity::linear(vx, vy),
                },
            };
            let sol = ik(&m, 0.0, v);
            let omega = sol.velocity.omega;
            for (wheel, s) in m.description.wheels.iter().zip(&sol.wheels) {
                let beta = match wheel.kind() {
                    WheelKind::Fixed => wheel.beta,
                    WheelKind::Orientable => s.command.beta().unwrap(),
                    _ => continue,
                };
                let centre = (sol.velocity.vx - omega * wheel.y, sol.velocity.vy + omega * wheel.x);
                let rolled = (
                    s.command.phi_dot() * wheel.radius * beta.sin(),
                    -s.command.phi_dot() * wheel.radius * beta.cos(),
                );
                assert!(
                    (centre.0 - rolled.0).abs() < 1e-12 && (centre.1 - rolled.1).abs() < 1e-12,
                    "{}: {}: {centre:?} {rolled:?}",
                    m.description.name,
                    wheel.name
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 50, "{checked}");
}

#[test]
fn an_x_forward_differential_drive_turns_its_wheels_forward_at_plus_one_over_r() {
    for m in [
        Model::load(markdown::root().join("robots/differential_drive.yaml")).unwrap(),
        template("differential"),
    ] {
        let sol = ik(&m, 0.0, wmr::Velocity::new(1.0, 0.0, 0.0));
        for wheel in &sol.wheels[..2] {
            assert_eq!(wheel.command.phi_dot(), 1.0 / 0.1, "{}", wheel.name);
        }
    }
}

/// A ros2_controllers steering angle is beta - 90 degrees: the Ackermann angles of the
/// car template turning on a 5 m radius, and its steering positions.
#[test]
fn a_ros_steering_angle_is_beta_minus_90_degrees() {
    let car = template("car");
    let sol = ik(&car, 0.0, wmr::Velocity::new(1.0, 0.0, 0.2));
    let (wheelbase, half_track, radius) = (2.5f64, 0.75, 5.0);
    let want =
        [(wheelbase / (radius - half_track)).atan(), (wheelbase / (radius + half_track)).atan()];
    let commands: Vec<wmr::WheelCommand> = sol.wheels.iter().map(|w| w.command).collect();
    let mut motors = vec![wmr::Motor::default(); 4];
    car.motors_into(&commands, &[], &mut motors).unwrap();
    for (i, want) in [2, 3].into_iter().zip(want) {
        let beta = sol.wheels[i].command.beta().unwrap();
        assert!(close(beta - std::f64::consts::FRAC_PI_2, want), "{beta} {want}");
        assert!(close(motors[i].steer, want.to_degrees()), "{}", motors[i].steer);
    }
    // As the page shows them.
    assert!((want[0].to_degrees() - 30.465545).abs() < 5e-7, "{}", want[0].to_degrees());
    assert!((want[1].to_degrees() - 23.498566).abs() < 5e-7, "{}", want[1].to_degrees());
}

/// WPILib's module states, computed here as WPILib does (each module's velocity
/// v + omega x r_i, robot-relative after `fromFieldRelativeSpeeds`), against the swerve
/// template's steering positions and phi_dot r, up to `optimize`'s half turn.
#[test]
fn wpilib_module_states_are_steering_positions_and_phi_dot_r() {
    let swerve = template("swerve");
    let cases = [
        (1.0, 1.0, 0.0, 0.0),
        (1.0, 1.0, 0.0, std::f64::consts::FRAC_PI_2),
        (0.0, 0.0, 1.0, 0.0),
        (0.4, -1.3, 0.7, -2.1),
        (-0.8, 0.1, -0.3, 3.0),
    ];
    for (vx, vy, omega, heading) in cases {
        let sol = ik(&swerve, heading, wmr::Velocity::new(vx, vy, omega));
        let commands: Vec<wmr::WheelCommand> = sol.wheels.iter().map(|w| w.command).collect();
        let mut motors = vec![wmr::Motor::default(); 4];
        swerve.motors_into(&commands, &[], &mut motors).unwrap();
        // ChassisSpeeds.fromFieldRelativeSpeeds: the field velocity rotated by -heading.
        let (s, c) = heading.sin_cos();
        let (rx, ry) = (vx * c + vy * s, -vx * s + vy * c);
        for ((wheel, motor), command) in
            swerve.description.wheels.iter().zip(&motors).zip(&commands)
        {
            let (mx, my) = (rx - omega * wheel.y, ry + omega * wheel.x);
            let (angle, speed) = (my.atan2(mx).to_degrees(), mx.hypot(my));
            let got_speed = command.phi_dot() * wheel.radius;
            let turn = (motor.steer - angle).rem_euclid(360.0);
            let same = !(1e-9..=360.0 - 1e-9).contains(&turn) && close(got_speed, speed);
            let optimized = (turn - 180.0).abs() < 1e-9 && close(got_speed, -speed);
            assert!(
                same || optimized,
                "{}: ({}, {got_speed}) against WPILib's ({angle}, {speed})",
                wheel.name,
                motor.steer
            );
        }
    }
}

/// WPILib's MecanumDriveKinematics (its inverse rows fl: vx - vy - (x + y) omega,
/// fr: vx + vy + (x - y) omega, rl: vx + vy + (x - y) omega, rr: vx - vy - (x + y) omega,
/// with each wheel's own x and y) against the mecanum template's phi_dot r.
#[test]
fn wpilib_mecanum_wheel_speeds_are_phi_dot_r() {
    let m = template("mecanum");
    for (vx, vy, omega) in [(1.0, 0.5, 0.2), (-0.3, 1.1, -0.9), (0.0, 0.0, 1.0)] {
        let sol = ik(&m, 0.0, wmr::Velocity::new(vx, vy, omega));
        let w = &m.description.wheels;
        let (fl, fr, rl, rr) = (&w[0], &w[1], &w[2], &w[3]);
        let want = [
            vx - vy - (fl.x + fl.y) * omega,
            vx + vy + (fr.x - fr.y) * omega,
            vx + vy + (rl.x - rl.y) * omega,
            vx - vy - (rr.x + rr.y) * omega,
        ];
        for ((s, wheel), want) in sol.wheels.iter().zip(w).zip(want) {
            assert!(
                close(s.command.phi_dot() * wheel.radius, want),
                "{}: {} {want}",
                wheel.name,
                s.command.phi_dot() * wheel.radius
            );
        }
    }
}

// ---- equations.md --------------------------------------------------------------------

/// Every place a page cites in the code: in a table's cells, a code span naming a file
/// (`dir/file.rs`) must exist, and the spans after it up to the next file must be names
/// defined or used in that file.
#[test]
fn every_cited_place_in_the_code_exists() {
    let mut cited = 0;
    for (name, doc) in markdown::pages() {
        for line in doc.lines().filter(|l| l.starts_with('|')) {
            let mut file: Option<(String, String)> = None;
            for span in code(line) {
                if span.ends_with(".rs") && span.contains('/') {
                    let path = markdown::root().join(&span);
                    let text = std::fs::read_to_string(&path)
                        .unwrap_or_else(|e| panic!("{name}: `{span}`: {e}"));
                    file = Some((span, text));
                    cited += 1;
                } else if let Some((path, text)) = &file
                    && span.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                {
                    let defined = ["fn ", "struct ", "enum ", "trait ", "const "]
                        .iter()
                        .any(|d| text.contains(&format!("{d}{span}")));
                    assert!(defined, "{name}: `{span}` is not defined in {path}");
                    cited += 1;
                }
            }
        }
    }
    assert!(cited > 60, "{cited}");
}

/// Every equation of the plan (an exhaustive match: a new one must be added here and on
/// the page) is on the page, as (N).
#[test]
fn every_equation_of_the_plan_is_on_the_page() {
    use wmr::Equation::{self, *};
    let all = [
        E4, E7, E8, E10, E11, E12, E13, E14, E15, E16, E17, E18, E19, E20, E28, E29, E33, E34, E35,
        E36, E37, E43, Icr,
    ];
    for e in all {
        match e {
            E4 | E7 | E8 | E10 | E11 | E12 | E13 | E14 | E15 | E16 | E17 | E18 | E19 | E20
            | E28 | E29 | E33 | E34 | E35 | E36 | E37 | E43 | Icr => {}
        }
    }
    let doc = page("equations.md");
    let shown = |n: u32| {
        doc.contains(&format!("({n})"))
            || (1..=n).any(|a| {
                (n..=n + 5).any(|b| doc.contains(&format!("({a})-({b})")) && a <= n && n <= b)
            })
    };
    for e in all {
        let ok = match e {
            Icr => doc.contains("instantaneous-centre-of-rotation"),
            e => shown(e.number().parse().unwrap()),
        };
        assert!(ok, "({}) is not on equations.md", Equation::number(e));
    }
}

fn residuals(m: &Model, sol: &wmr::model::Solution, theta: f64) -> Vec<[f64; 2]> {
    let (u, v) = wmr::to_robot(theta.sin_cos(), sol.velocity.vx, sol.velocity.vy);
    let eta = [u, v, sol.velocity.omega];
    m.description
        .wheels
        .iter()
        .zip(&sol.wheels)
        .map(|(w, s)| {
            let c = s.command;
            let motion = wmr::model::constraints::Motion {
                phi_dot: c.phi_dot(),
                beta: c.beta().unwrap_or(w.beta),
                beta_dot: c.beta_dot().unwrap_or(0.0),
                roller_phi_dot: c.roller_phi_dot().unwrap_or(0.0),
            };
            wmr::model::constraints::residuals(w, eta, &motion)
        })
        .collect()
}

/// (11) as printed, u = v tan(beta), against the sliding row of a differential drive
/// whose axle is turned by beta = 0.4 rad, R on the axle: it leaves 2 v sin(beta); the
/// corrected u = -v tan(beta) leaves nothing, and only it is accepted by the model.
#[test]
fn the_printed_eq_11_moves_along_the_axle() {
    let beta = 0.4f64;
    let text = format!(
        "name: turned\nwheels:\n  - {{name: a, kind: fixed, position: {{l: 0.25, alpha: {beta}}}, beta: {beta}, radius: 0.1}}\n  - {{name: b, kind: fixed, position: {{l: 0.25, alpha: {}}}, beta: {beta}, radius: 0.1}}\n",
        beta + std::f64::consts::PI
    );
    let m = Model::parse("t.yaml", &text).unwrap();
    assert_eq!(m.class.axle, wmr::AxleCase::OnAxle);
    let sliding = wmr::model::constraints::sliding(0.0, 0.0, beta);
    let v = 1.0;
    let printed = [v * beta.tan(), v, 0.0];
    let corrected = [-v * beta.tan(), v, 0.0];
    let row = |eta: [f64; 3]| wmr::model::constraints::dot(sliding, eta);
    // The printed relation leaves 2 v sin(beta) = 0.78 m/s across the wheels.
    assert!((row(printed) - 2.0 * v * beta.sin()).abs() < 1e-12);
    assert!(row(corrected).abs() < 1e-15);
    let p = wmr::Posture::new(0.0, 0.0, 0.0);
    let at = |eta: [f64; 3]| {
        m.inverse(&p, &wmr::Velocity::new(eta[0], eta[1], 0.3), &m.initial_angles())
    };
    assert!(matches!(at(printed), Err(wmr::IkError::LateralVelocity { .. })));
    let sol = at(corrected).unwrap();
    assert!(residuals(&m, &sol, 0.0).iter().all(|r| r[0].abs() < 1e-12 && r[1].abs() < 1e-12));
}

/// (20) as printed, with the wheel's radius: on the mecanum template (r = 0.05 m,
/// r_r = 0.01 m) the second Swedish row keeps a residual; the model's rollers turn
/// (20) with r_r and leave none.
#[test]
fn the_printed_eq_20_slips_on_its_rollers() {
    let m = template("mecanum");
    let sol = ik(&m, 0.3, wmr::Velocity::new(0.7, -0.4, 0.5));
    let theta = 0.3;
    for (r, (wheel, s)) in
        residuals(&m, &sol, theta).iter().zip(m.description.wheels.iter().zip(&sol.wheels))
    {
        assert!(r[0].abs() < 1e-12 && r[1].abs() < 1e-12, "{}: {r:?}", wheel.name);
        let KindParams::Swedish { gamma, roller_radius } = wheel.params else { unreachable!() };
        let (u, v) = wmr::to_robot(theta.sin_cos(), 0.7, -0.4);
        let lever = wheel.x * wheel.beta.sin() - wheel.y * wheel.beta.cos();
        let numerator = wheel.beta.cos() * u + wheel.beta.sin() * v + lever * 0.5;
        let corrected = numerator / (roller_radius * gamma.sin());
        assert!(close(s.command.roller_phi_dot().unwrap(), corrected), "{}", wheel.name);
        let printed = numerator / (wheel.radius * gamma.sin());
        let with_printed = wmr::model::constraints::Motion {
            phi_dot: s.command.phi_dot(),
            beta: wheel.beta,
            beta_dot: 0.0,
            roller_phi_dot: printed,
        };
        let r = wmr::model::constraints::residuals(wheel, [u, v, 0.5], &with_printed);
        assert!(r[1].abs() > 0.1, "{}: {r:?}", wheel.name);
    }
}

/// Section II.B's type 4 sentence repeats type 3's: one orientable wheel among castors
/// is (m, s) = (2, 1), type 3; with a fixed wheel it is (1, 1), type 4, as the paper's
/// table of types has it.
#[test]
fn type_4_has_a_fixed_wheel_type_3_none() {
    let load = |f: &str| Model::load(markdown::root().join(f)).unwrap();
    let synchro = load("robots/steered_castors.yaml");
    assert_eq!(
        synchro.description.wheels.iter().filter(|w| w.kind() == WheelKind::Fixed).count(),
        0
    );
    let t = synchro.class.robot_type;
    assert_eq!((t.number(), t.mobility(), t.steerability()), (3, 2, 1));
    for f in ["robots/forklift.yaml", "robots/bicycle.yaml", "robots/car.yaml"] {
        let m = load(f);
        assert!(m.description.wheels.iter().any(|w| w.kind() == WheelKind::Fixed), "{f}");
        let t = m.class.robot_type;
        assert_eq!((t.number(), t.mobility(), t.steerability()), (4, 1, 1), "{f}");
    }
}

/// (42) as printed, with the drive wheels' r for the steering wheel: the forklift's
/// steering wheel (r3 = 0.19 m against 0.229 m) keeps a residual in its rolling row.
#[test]
fn the_printed_eq_42_slips_with_unequal_radii() {
    let m = Model::load(markdown::root().join("robots/forklift.yaml")).unwrap();
    let (e, l3, r) = (1.45f64, 2.70, 0.229);
    let (theta, vx, vy) = (0.3f64, 0.4, 0.9);
    let sol = ik(&m, theta, wmr::Velocity::linear(vx, vy));
    let (s, c) = theta.sin_cos();
    let (fwd, lat) = (vx * c + vy * s, -vx * s + vy * c);
    let magnitude = (((l3 - e) / e).powi(2) * fwd * fwd + lat * lat).sqrt();
    let steer = &m.description.wheels[2];
    assert_eq!(steer.radius, 0.19);
    // (43): the two-quadrant sign; the model's rate is the corrected (42).
    let corrected = -lat.signum() * magnitude / steer.radius;
    assert!(close(sol.wheels[2].command.phi_dot(), corrected));
    let (u, v) = wmr::to_robot((s, c), vx, vy);
    let eta = [u, v, sol.velocity.omega];
    let motion = |phi_dot: f64| wmr::model::constraints::Motion {
        phi_dot,
        beta: sol.wheels[2].command.beta().unwrap(),
        beta_dot: 0.0,
        roller_phi_dot: 0.0,
    };
    let good = wmr::model::constraints::residuals(steer, eta, &motion(corrected));
    let printed =
        wmr::model::constraints::residuals(steer, eta, &motion(-lat.signum() * magnitude / r));
    assert!(good[1].abs() < 1e-12, "{good:?}");
    assert!(printed[1].abs() > 0.1, "{printed:?}");
}

// ---- the README and the repository ---------------------------------------------------

/// The README's catalogue table lists every file of `robots/`, with its type and axle.
#[test]
fn the_readmes_catalogue_is_robots() {
    let readme = std::fs::read_to_string(markdown::root().join("README.md")).unwrap();
    let rows = table(&readme, "## Descriptions");
    let mut listed: Vec<String> = keys_of(&rows);
    listed.sort();
    let mut files: Vec<String> = std::fs::read_dir(markdown::root().join("robots"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".yaml"))
        .collect();
    files.sort();
    assert_eq!(listed, files);
    for row in &rows {
        let m = Model::load(markdown::root().join("robots").join(key(&row[0]))).unwrap();
        assert_eq!(row[2], m.class.robot_type.number().to_string(), "{row:?}");
        let axle = match m.class.axle {
            wmr::AxleCase::OnAxle => "on",
            wmr::AxleCase::OffAxle => "off",
            wmr::AxleCase::NoFixedWheel => "-",
        };
        assert_eq!(row[3], axle, "{row:?}");
    }
}

/// Nothing in the repository points outside it (the developers' notes beside the
/// checkout are no user's), except `.ci/run`'s smoke test of real URDFs, which skips
/// without them.
#[test]
fn nothing_cites_files_outside_the_repository() {
    // Spelt in pieces, so that this file does not match itself.
    let outside = [
        ["..", "/shared"].concat(),
        ["shared", "/design"].concat(),
        ["shared", "/seed"].concat(),
        ["robot-", "description.md"].concat(),
    ];
    let mut found = Vec::new();
    let mut seen = 0;
    let mut stack = vec![markdown::root()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            if path.is_dir() {
                if !matches!(name.as_str(), "target" | ".git") {
                    stack.push(path);
                }
                continue;
            }
            let rel =
                path.strip_prefix(markdown::root()).unwrap().to_string_lossy().replace('\\', "/");
            if rel == ".ci/run" {
                continue;
            }
            let Ok(text) = std::fs::read_to_string(&path) else { continue };
            seen += 1;
            // The pages link each other by file name; elsewhere the page is docs/equations.md
            // (this file names its pages to `page`).
            let linked = rel.starts_with("docs/") || rel == "tests/docs.rs";
            for (i, line) in text.lines().enumerate() {
                let bare = !linked
                    && line
                        .match_indices("equations.md")
                        .any(|(at, _)| !line[..at].ends_with("docs/"));
                if outside.iter().any(|o| line.contains(o.as_str())) || bare {
                    found.push(format!("{rel}:{}: {line}", i + 1));
                }
            }
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
    assert!(seen > 100, "{seen} files read");
}

/// `wmr::docs` renders the pages with their links to each other made rustdoc links to
/// the pages' modules (the build script's copies; `cargo doc -D warnings` in CI checks
/// they resolve): undone, each copy is its page byte for byte, and all six links moved.
#[test]
fn the_rendered_pages_link_each_other_as_modules() {
    let pages = ["description", "conventions", "equations"];
    let mut moved = 0;
    for page in pages {
        let rendered =
            std::fs::read_to_string(format!("{}/docs/{page}.md", env!("OUT_DIR"))).unwrap();
        let mut undone = rendered.clone();
        for other in pages {
            moved += rendered.matches(&format!("](crate::docs::{other}")).count();
            undone = undone.replace(&format!("](crate::docs::{other}"), &format!("]({other}.md"));
        }
        assert_eq!(undone, markdown::page(&format!("{page}.md")), "{page}");
        assert!(pages.iter().all(|o| !rendered.contains(&format!("]({o}.md"))), "{page}");
    }
    assert_eq!(moved, 6);
}
