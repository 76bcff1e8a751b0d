//! Every rejection rule of docs/description.md, with its exact message and location.

use wmr::model::Model;

/// The diagnostics of a rejected text, as printed (`file:line:col: subject: message`).
fn errors(text: &str) -> Vec<String> {
    match Model::parse("x.yaml", text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.0.iter().map(ToString::to_string).collect(),
    }
}

/// The one diagnostic of a text rejected for one reason.
fn error(text: &str) -> String {
    let all = errors(text);
    assert_eq!(all.len(), 1, "{all:#?}");
    all.into_iter().next().unwrap_or_default()
}

/// `x.yaml:LINE:COL` where COL is found by searching the line for `needle`: an
/// independent check of the positions the YAML locator reports.
fn at(text: &str, line: usize, needle: &str) -> String {
    let l = text.lines().nth(line - 1).unwrap_or_default();
    let col = l.find(needle).map_or(0, |c| c + 1);
    format!("x.yaml:{line}:{col}")
}

const FIXED_A: &str =
    "  - {name: a, kind: fixed, position: {x: 0, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}\n";
const FIXED_B: &str = "  - {name: b, kind: fixed, position: {x: 0, y: -0.3}, beta: 1.5707963267948966, radius: 0.1}\n";

/// A valid differential drive with one more wheel entry appended.
fn with_wheel(extra: &str) -> String {
    format!("name: t\nwheels:\n{FIXED_A}{FIXED_B}{extra}")
}

#[test]
fn yaml_syntax() {
    assert_eq!(
        error("name: t\nwheels:\n  - name: a\n    kind: [fixed\n"),
        "x.yaml:5:1: invalid YAML: did not find expected ',' or ']'"
    );
    assert_eq!(
        error("name: t\n  bad: indent\n"),
        "x.yaml:2:6: invalid YAML: mapping values are not allowed in this context"
    );
}

#[test]
fn not_a_mapping() {
    assert_eq!(
        error("- 1\n- 2\n"),
        "x.yaml:1:1: a description is a mapping with keys `name` and `wheels` (and optional `description`, `angles`, `limits`), found a list"
    );
}

#[test]
fn unknown_keys() {
    assert_eq!(
        errors(&format!("name: t\nwheel:\n{FIXED_A}")),
        vec![
            "x.yaml:1:1: missing key `wheels`: the list of 1 to 16 wheels",
            "x.yaml:2:1: unknown key `wheel`: did you mean `wheels`?"
        ]
    );
    let t = format!("name: t\ncolour: red\nwheels:\n{FIXED_A}{FIXED_B}");
    assert_eq!(
        error(&t),
        "x.yaml:2:1: unknown key `colour`: expected one of `name`, `description`, `angles`, `wheels`, `limits`, `skid_steer`"
    );
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: 0}, ofset: 0.1, offset: 0.1, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": unknown key `ofset`: did you mean `offset`?", at(&t, 5, "ofset"))
    );
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: 0, z: 1}, offset: 0.1, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": unknown key `z`: expected one of `x`, `y`", at(&t, 5, "z:"))
    );
}

#[test]
fn missing_keys() {
    assert_eq!(
        error(&format!("wheels:\n{FIXED_A}{FIXED_B}")),
        "x.yaml:1:1: missing key `name`: the robot's identifier, e.g. `name: my_robot`"
    );
    assert_eq!(error("name: t\n"), "x.yaml:1:1: missing key `wheels`: the list of 1 to 16 wheels");
    let t =
        with_wheel("  - {kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.05}\n");
    assert_eq!(
        error(&t),
        "x.yaml:5:5: wheel 3: missing key `name`: a unique identifier, e.g. `name: left`"
    );
    let t = with_wheel("  - {name: c, position: {x: -0.3, y: 0}, radius: 0.05}\n");
    assert_eq!(
        error(&t),
        "x.yaml:5:5: wheel \"c\": missing key `kind`: one of `fixed`, `orientable`, `castor` or `swedish`"
    );
    let t = with_wheel("  - {name: c, kind: orientable, radius: 0.05}\n");
    assert_eq!(
        error(&t),
        "x.yaml:5:5: wheel \"c\": missing key `position`: polar `{l: L, alpha: A}` or Cartesian `{x: X, y: Y}`, in frame R, metres"
    );
    let t = with_wheel("  - {name: c, kind: orientable, position: {x: 1, y: 0}}\n");
    assert_eq!(
        error(&t),
        "x.yaml:5:5: wheel \"c\": missing key `radius`: the wheel radius r > 0, in metres"
    );
    let t = with_wheel("  - {name: c, kind: fixed, position: {x: 0, y: 0.5}, radius: 0.1}\n");
    assert_eq!(
        error(&t),
        "x.yaml:5:5: wheel \"c\": missing key `beta`: a fixed wheel needs its constant axle angle"
    );
    let t = with_wheel("  - {name: c, kind: castor, position: {x: -0.3, y: 0}, radius: 0.05}\n");
    assert_eq!(
        error(&t),
        "x.yaml:5:5: wheel \"c\": missing key `offset`: the steering-link length d != 0 (paper Fig. 1)"
    );
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 1e-9}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": the wheel radius r = 1e-9 m is too small: at least 1e-6 m (radii are metres)",
            at(&t, 5, "1e-9")
        )
    );
    let t = "name: t\nwheels:\n  - {name: s, kind: swedish, position: {x: 0, y: 0}, beta: 0, radius: 0.1}\n";
    assert_eq!(
        errors(t),
        vec![
            "x.yaml:3:5: wheel \"s\": missing key `gamma`: the roller angle (45 degrees: mecanum, 90 degrees: omni)",
            "x.yaml:3:5: wheel \"s\": missing key `roller_radius`: the roller radius r_r > 0, in metres",
        ]
    );
    let t = with_wheel("  - {name: c, kind: orientable, position: {x: 1}, radius: 0.1}\n");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": missing key `y`: a position is `{{x: .., y: ..}}`",
            at(&t, 5, "{x: 1}")
        )
    );
}

#[test]
fn keys_of_another_kind() {
    let t = with_wheel(
        "  - {name: c, kind: fixed, position: {x: 0, y: 0.5}, beta: 1.5707963267948966, radius: 0.1, offset: 0.1}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `offset` does not belong to a fixed wheel: only castor wheels have a steering-link offset; remove it or change `kind`",
            at(&t, 5, "offset")
        )
    );
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.05, steering_range: [0, 1]}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `steering_range` does not belong to a castor wheel: only orientable wheels have a steering range; remove it or change `kind`",
            at(&t, 5, "steering_range")
        )
    );
    let t = with_wheel(
        "  - {name: c, kind: orientable, position: {x: 1, y: 0}, radius: 0.05, gamma: 1}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `gamma` does not belong to a orientable wheel: only Swedish wheels have rollers; remove it or change `kind`",
            at(&t, 5, "gamma")
        )
    );
}

#[test]
fn names() {
    let t = with_wheel(
        "  - {name: a, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        "x.yaml:5:12: wheel 3: name `a` is already used by wheel 1 (line 3); wheel names must be unique"
    );
    let t = with_wheel(
        "  - {name: Rear-Castor, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        "x.yaml:5:12: wheel \"Rear-Castor\": wheel name `Rear-Castor` is malformed: use a lowercase letter followed by lowercase letters, digits or `_`, e.g. `rear_castor`"
    );
    let t = with_wheel(
        "  - {name: 3, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        "x.yaml:5:12: wheel 3: wheel name must be an identifier like `left_wheel`, found the number 3"
    );
    let t = with_wheel(
        "  - {name: loop, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        "x.yaml:5:12: wheel \"loop\": wheel name `loop` is a Rust keyword and cannot name a field of generated code: use e.g. `loop_wheel`"
    );
    let t = format!("name: 9lives\nwheels:\n{FIXED_A}{FIXED_B}");
    assert_eq!(
        error(&t),
        "x.yaml:1:7: robot name `9lives` is malformed: use a lowercase letter followed by lowercase letters, digits or `_`, e.g. `w9lives`"
    );
}

#[test]
fn numbers() {
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: .nan}, offset: 0.1, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": `y` must be a finite number, found .nan", at(&t, 5, ".nan"))
    );
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: .inf, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": `offset` must be a finite number, found .inf", at(&t, 5, ".inf"))
    );
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: abc}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `radius` must be a number, found the text `abc`",
            at(&t, 5, "abc")
        )
    );
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: 1e300, y: 0}, offset: 0.1, radius: 0.05}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `x` = 1e300 m is out of range: lengths are metres, at most 1e6 in magnitude",
            at(&t, 5, "1e300")
        )
    );
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.05, driven: yes}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `driven` must be `true` or `false`, found the text `yes`",
            at(&t, 5, "yes")
        )
    );
}

#[test]
fn radii() {
    let t = with_wheel(
        "  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.0}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": the wheel radius r must be positive, found 0; give it in metres, e.g. `radius: 0.1`",
            at(&t, 5, "0.0}")
        )
    );
    let t = "name: t\nwheels:\n  - {name: s, kind: swedish, position: {x: 0, y: 0}, beta: 0, radius: 0.1, gamma: 0.7, roller_radius: -0.01}\n";
    assert_eq!(
        error(t),
        format!(
            "{}: wheel \"s\": the roller radius r_r must be positive, found -0.01; give it in metres, e.g. `roller_radius: 0.1`",
            at(t, 3, "-0.01")
        )
    );
}

#[test]
fn castor_offset_and_delta() {
    let t = "name: t\nwheels:\n  - name: caster\n    kind: castor\n    position: {x: 0, y: 0}\n    offset: 0\n    radius: 0.1\n";
    assert_eq!(
        error(t),
        "x.yaml:6:13: wheel \"caster\": offset must be non-zero (a castor with d = 0 is a centred orientable wheel: use kind: orientable)"
    );
    let t = "name: t\nangles: degrees\nwheels:\n  - {name: c, kind: castor, position: {x: 0, y: 0}, offset: 0.1, delta: -90, radius: 0.1}\n";
    assert_eq!(
        error(t),
        format!(
            "{}: wheel \"c\": cos(delta) must be non-zero: with delta = +/-90 degrees the wheel cannot roll in its steering direction (eqs. 17, 18 divide by cos(delta)); use a delta between -90 and 90 degrees",
            at(t, 4, "-90")
        )
    );
}

#[test]
fn swedish_gamma() {
    let t = "name: t\nangles: degrees\nwheels:\n  - {name: s, kind: swedish, position: {x: 0, y: 0}, beta: 0, radius: 0.1, gamma: 180, roller_radius: 0.01}\n";
    assert_eq!(
        error(t),
        format!(
            "{}: wheel \"s\": sin(gamma) must be non-zero: rollers parallel to the wheel make it a plain fixed wheel (eqs. 19, 20 divide by sin(gamma)); use e.g. 45 degrees (mecanum) or 90 degrees (omni), or kind: fixed",
            at(t, 4, "180")
        )
    );
}

#[test]
fn steering_ranges() {
    let t = with_wheel(
        "  - {name: c, kind: orientable, position: {x: 1, y: 0}, radius: 0.1, steering_range: [0.5, 0.2]}\n",
    );
    assert_eq!(
        error(&t),
        "x.yaml:5:86: wheel \"c\": `steering_range` [0.5, 0.2] has min > max: give `[min, max]` with min < max (a wheel that cannot steer is kind: fixed)"
    );
    let t = with_wheel(
        "  - {name: c, kind: orientable, position: {x: 1, y: 0}, radius: 0.1, steering_range: [0.5, 0.5]}\n",
    );
    assert_eq!(
        error(&t),
        "x.yaml:5:86: wheel \"c\": `steering_range` [0.5, 0.5] is empty: give `[min, max]` with min < max (a wheel that cannot steer is kind: fixed)"
    );
    let t = with_wheel(
        "  - {name: c, kind: orientable, position: {x: 1, y: 0}, radius: 0.1, steering_range: []}\n",
    );
    assert_eq!(
        error(&t),
        "x.yaml:5:86: wheel \"c\": `steering_range` must be `[min, max]`, found a list"
    );
    let t = with_wheel(
        "  - {name: c, kind: orientable, position: {x: 1, y: 0}, radius: 0.1, beta: 2, steering_range: [-1, 1]}\n",
    );
    assert_eq!(
        error(&t),
        "x.yaml:5:76: wheel \"c\": initial angle beta = 2 rad is outside steering_range [-1, 1] rad: give a `beta` inside the range"
    );
}

#[test]
fn positions() {
    let t = with_wheel("  - {name: c, kind: orientable, position: {x: 1, l: 1}, radius: 0.1}\n");
    assert_eq!(
        error(&t),
        "x.yaml:5:43: wheel \"c\": `position` mixes polar (`l`, `alpha`) and Cartesian (`x`, `y`) keys: use `{l: L, alpha: A}` or `{x: X, y: Y}`"
    );
    let t =
        with_wheel("  - {name: c, kind: orientable, position: {l: -1, alpha: 0}, radius: 0.1}\n");
    assert_eq!(
        error(&t),
        "x.yaml:5:47: wheel \"c\": `l` is a distance and must be >= 0, found -1; turn `alpha` by half a turn instead"
    );
}

#[test]
fn wheel_count_and_units() {
    assert_eq!(
        error("name: t\nwheels: []\n"),
        "x.yaml:2:9: `wheels` lists 0 wheels; a robot has 1 to 16"
    );
    let many: String = (0..17)
        .map(|i| format!("  - {{name: s{i}, kind: swedish, position: {{l: 1, alpha: {i}}}, beta: {i}, gamma: 1, radius: 0.1, roller_radius: 0.01}}\n"))
        .collect();
    assert_eq!(
        error(&format!("name: t\nwheels:\n{many}")),
        "x.yaml:3:3: `wheels` lists 17 wheels; a robot has 1 to 16"
    );
    let t = format!("name: t\nangles: gradians\nwheels:\n{FIXED_A}{FIXED_B}");
    assert_eq!(
        error(&t),
        "x.yaml:2:9: `angles` must be `degrees` or `radians`, found the text `gradians`"
    );
}

#[test]
fn all_errors_of_a_file_at_once() {
    let t = "name: Bad\nwheels:\n  - {name: c, kind: castor, position: {x: 0, y: 0}, offset: 0, radius: -1}\n  - {name: c, kind: fixed, position: {x: 0, y: 1}, radius: 0.1}\n";
    assert_eq!(
        errors(t),
        vec![
            "x.yaml:1:7: robot name `Bad` is malformed: use a lowercase letter followed by lowercase letters, digits or `_`, e.g. `bad`",
            "x.yaml:3:61: wheel \"c\": offset must be non-zero (a castor with d = 0 is a centred orientable wheel: use kind: orientable)",
            "x.yaml:3:72: wheel \"c\": the wheel radius r must be positive, found -1; give it in metres, e.g. `radius: 0.1`",
            "x.yaml:4:5: wheel \"c\": missing key `beta`: a fixed wheel needs its constant axle angle",
            "x.yaml:4:12: wheel 2: name `c` is already used by wheel 1 (line 3); wheel names must be unique",
        ]
    );
}

#[test]
fn none_of_the_five_types() {
    let t = "name: t\nwheels:\n  - {name: a, kind: fixed, position: {x: 0, y: 1}, beta: 0, radius: 0.1}\n  - {name: b, kind: fixed, position: {x: 1, y: 0}, beta: 0, radius: 0.1}\n  - {name: c, kind: fixed, position: {x: 0, y: -1}, beta: 0.3, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:5:5: wheel \"c\": the fixed wheels allow no motion (rank C1f = 3, m = 0); make some fixed wheels orientable or castor"
    );
    // Skid steer: four fixed wheels on two parallel axles.
    let t = "name: t\nwheels:\n  - {name: fl, kind: fixed, position: {x: 0.3, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: fr, kind: fixed, position: {x: 0.3, y: -0.3}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: rl, kind: fixed, position: {x: -0.3, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:5:5: wheel \"rl\": this fixed wheel's axle is not the axle of fixed wheel \"fl\" (rank C1f = 2: none of the five types); put every fixed wheel on one common axle, or make this one orientable or castor; for a skid-steer base (fixed wheels on parallel axles) add `skid_steer: {icr_factor: 1}`"
    );
    // Axles that cross: no skid-steer hint.
    let t = "name: t\nwheels:\n  - {name: a, kind: fixed, position: {x: 0, y: 1}, beta: 0, radius: 0.1}\n  - {name: b, kind: fixed, position: {x: 1, y: 0}, beta: 1.5707963267948966, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:4:5: wheel \"b\": this fixed wheel's axle is not the axle of fixed wheel \"a\" (rank C1f = 2: none of the five types); put every fixed wheel on one common axle, or make this one orientable or castor"
    );
    // Parallel axles a half turn apart (beta = 90 and 270 degrees) are parallel too.
    let t = "name: t\nangles: degrees\nwheels:\n  - {name: l, kind: fixed, position: {x: 0.3, y: 0.3}, beta: 90, radius: 0.1}\n  - {name: r, kind: fixed, position: {x: -0.3, y: -0.3}, beta: 270, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:5:5: wheel \"r\": this fixed wheel's axle is not the axle of fixed wheel \"l\" (rank C1f = 2: none of the five types); put every fixed wheel on one common axle, or make this one orientable or castor; for a skid-steer base (fixed wheels on parallel axles) add `skid_steer: {icr_factor: 1}`"
    );
}

#[test]
fn under_actuated() {
    // A differential drive with one motor: m = 2, one actuated rotation.
    let t = "name: t\nwheels:\n  - {name: a, kind: fixed, position: {x: 1, y: 0}, beta: 0, radius: 0.1, driven: false}\n  - {name: b, kind: fixed, position: {x: -1, y: 0}, beta: 0, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:2:1: under-actuated: a type 2 robot needs 2 independent actuated wheel motions, but its driven wheels and steered castors give only 1; set `driven: true` on more wheels (or `steered: true` on a castor)"
    );
    // Three passive castors: type 1 with nothing actuated.
    let t = "name: t\nwheels:\n  - {name: a, kind: castor, position: {l: 1, alpha: 0}, offset: 0.1, radius: 0.1}\n  - {name: b, kind: castor, position: {l: 1, alpha: 2}, offset: 0.1, radius: 0.1}\n";
    assert!(error(t).starts_with(
        "x.yaml:2:1: under-actuated: a type 1 robot needs 3 independent actuated wheel motions"
    ));
}

#[test]
fn missing_file() {
    let e = Model::load("robots/does_not_exist.yaml").unwrap_err();
    assert_eq!(e.0.len(), 1);
    assert!(
        e.to_string().starts_with("robots/does_not_exist.yaml: cannot read the description: "),
        "{e}"
    );
}

#[test]
fn limits() {
    let t = format!(
        "name: t\nwheels:\n{FIXED_A}{FIXED_B}limits:\n  wheel_speed: 10\n  top_speed: 2\n  timeout: -1\n"
    );
    assert_eq!(
        errors(&t),
        vec![
            "x.yaml:7:3: unknown key `top_speed`: expected one of `wheel_speed`, `wheel_acceleration`, `steering_rate`, `linear_speed`, `angular_speed`, `linear_acceleration`, `angular_acceleration`, `linear_jerk`, `angular_jerk`, `timeout`".to_string(),
            format!("{}: limit `timeout` must be positive, found -1; omit it for no limit", at(&t, 8, "-1")),
        ]
    );
    let t =
        format!("name: t\nwheels:\n{FIXED_A}{FIXED_B}limits:\n  wheel_speed: 10\n  timeout: 0.5\n");
    let m = Model::parse("x.yaml", &t).unwrap();
    assert_eq!(
        (m.description.limits.wheel_speed, m.description.limits.timeout),
        (Some(10.0), Some(0.5))
    );
    assert_eq!(m.description.limits.linear_speed, None);
}

// ---- Version 1.1: wheel names, default initial angles, actuators, skid steer ----

/// The diagnostics of a text the description reader rejects (for rules checked before
/// classification, e.g. skid steer, whose classification is not settled here).
fn description_errors(text: &str) -> Vec<String> {
    match wmr::model::description::parse("x.yaml", text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.0.iter().map(ToString::to_string).collect(),
    }
}

fn description_error(text: &str) -> String {
    let all = description_errors(text);
    assert_eq!(all.len(), 1, "{all:#?}");
    all.into_iter().next().unwrap_or_default()
}

#[test]
fn wheel_name_length() {
    let long = "a_wheel_name_of_thirty_three_chr";
    assert_eq!(long.len(), 32);
    let t = with_wheel(&format!(
        "  - {{name: {long}, kind: castor, position: {{x: -0.3, y: 0}}, offset: 0.1, radius: 0.05}}\n"
    ));
    let m = Model::parse("x.yaml", &t).unwrap();
    assert_eq!(m.description.wheels[2].name, long);
    let longer = format!("{long}s");
    let t = with_wheel(&format!(
        "  - {{name: {longer}, kind: castor, position: {{x: -0.3, y: 0}}, offset: 0.1, radius: 0.05}}\n"
    ));
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"{longer}\": wheel name `{longer}` is 33 characters long: use at most 32 (error types carry the wheel's name inline, without allocating)",
            at(&t, 5, &longer)
        )
    );
}

#[test]
fn default_initial_angle() {
    // A car described X forward: its steered wheels reach [50, 130] degrees, not 0.
    let t = "name: car\nangles: degrees\nwheels:\n  - {name: rl, kind: fixed, position: {x: 0, y: 0.75}, beta: 90, radius: 0.3}\n  - {name: rr, kind: fixed, position: {x: 0, y: -0.75}, beta: 90, radius: 0.3}\n  - {name: fl, kind: orientable, position: {x: 2.6, y: 0.75}, radius: 0.3, steering_range: [50, 130], driven: false}\n  - {name: fr, kind: orientable, position: {x: 2.6, y: -0.75}, radius: 0.3, steering_range: [50, 130], driven: false}\n";
    let m = Model::parse("x.yaml", t).unwrap();
    let angles = m.initial_angles();
    assert!((angles[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15, "{angles:?}");
    assert_eq!(angles[2], angles[3]);
    assert_eq!(angles[2], 0.5 * 50f64.to_radians() + 0.5 * 130f64.to_radians());
    // A range that contains 0 still starts at 0; a castor with no beta starts at 0.
    let t = with_wheel(
        "  - {name: c, kind: orientable, position: {x: 1, y: 0}, radius: 0.1, steering_range: [-0.5, 2]}\n  - {name: d, kind: castor, position: {x: -1, y: 0}, offset: 0.1, radius: 0.1}\n",
    );
    let m = Model::parse("x.yaml", &t).unwrap();
    assert_eq!((m.description.wheels[2].beta, m.description.wheels[3].beta), (0.0, 0.0));
    // Below zero too: the middle of [-3, -1] rad.
    let t = with_wheel(
        "  - {name: c, kind: orientable, position: {x: 1, y: 0}, radius: 0.1, steering_range: [-3, -1]}\n",
    );
    assert_eq!(wmr::model::description::parse("x.yaml", &t).unwrap().wheels[2].beta, -2.0);
}

/// A four-module swerve drive in degrees whose modules have every kind of actuator.
const SWERVE: &str = "name: swerve
angles: degrees
wheels:
  - name: fl
    kind: orientable
    position: {x: 0.3, y: 0.3}
    beta: 90
    radius: 0.05
    actuator:
      drive: {inverted: true, ratio: 24.0, unit: counts/s, counts_per_rev: 2048}
      steer: {inverted: false, zero: 90, ratio: 1.0, unit: rad}
      coupling: 0.25
  - name: fr
    kind: orientable
    position: {x: 0.3, y: -0.3}
    beta: 90
    radius: 0.05
    actuator:
      drive: {unit: rpm, ratio: 6.75}
      steer: {unit: deg, ratio: 12.8, inverted: true, zero: -90}
  - name: rl
    kind: orientable
    position: {x: -0.3, y: 0.3}
    beta: 90
    radius: 0.05
    actuator: {drive: {}, steer: {unit: counts, counts_per_rev: 4096}}
  - name: rr
    kind: orientable
    position: {x: -0.3, y: -0.3}
    beta: 90
    radius: 0.05
";

#[test]
fn actuators_accepted() {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};
    use wmr::model::description::{Actuator, DriveActuator, DriveUnit, SteerActuator, SteerUnit};
    let m = Model::parse("x.yaml", SWERVE).unwrap();
    let a: Vec<Actuator> = m.description.wheels.iter().map(|w| w.actuator).collect();
    assert_eq!(
        a[0],
        Actuator {
            drive: Some(DriveActuator {
                inverted: true,
                ratio: 24.0,
                unit: DriveUnit::CountsPerSecond { counts_per_rev: 2048.0 }
            }),
            steer: Some(SteerActuator {
                inverted: false,
                zero: 90f64.to_radians(),
                ratio: 1.0,
                unit: SteerUnit::Radian
            }),
            coupling: 0.25,
        }
    );
    assert_eq!(
        a[1],
        Actuator {
            drive: Some(DriveActuator { inverted: false, ratio: 6.75, unit: DriveUnit::Rpm }),
            steer: Some(SteerActuator {
                inverted: true,
                zero: (-90f64).to_radians(),
                ratio: 12.8,
                unit: SteerUnit::Degree
            }),
            coupling: 0.0,
        }
    );
    assert_eq!(
        a[2],
        Actuator {
            drive: Some(DriveActuator::default()),
            steer: Some(SteerActuator {
                inverted: false,
                zero: 0.0,
                ratio: 1.0,
                unit: SteerUnit::Counts { counts_per_rev: 4096.0 }
            }),
            coupling: 0.0,
        }
    );
    assert_eq!(a[3], Actuator { drive: None, steer: None, coupling: 0.0 });
    assert_eq!(a[3], Actuator::default());
    assert_eq!(
        DriveActuator::default(),
        DriveActuator { inverted: false, ratio: 1.0, unit: DriveUnit::RadPerSecond }
    );
    // The conversions as numbers: drive motor rate = k (phi_dot - c beta_dot),
    // steering position = k (beta - zero).
    assert_eq!(a[0].drive_conversion(), (-24.0 * (2048.0 / TAU), 0.25));
    assert_eq!(a[0].steer_conversion(), (1.0, FRAC_PI_2));
    assert_eq!(a[1].drive_conversion(), (6.75 * (60.0 / TAU), 0.0));
    assert_eq!(a[1].steer_conversion(), (-12.8 * (180.0 / PI), -FRAC_PI_2));
    assert_eq!(a[2].drive_conversion(), (1.0, 0.0));
    assert_eq!(a[2].steer_conversion(), (4096.0 / TAU, 0.0));
    assert_eq!((a[3].drive_conversion(), a[3].steer_conversion()), ((1.0, 0.0), (1.0, 0.0)));
    assert_eq!(DriveUnit::Rpm.per_rad_per_s(), 60.0 / TAU);
    assert_eq!(SteerUnit::Degree.per_rad(), 180.0 / PI);
    assert_eq!(
        [
            DriveUnit::RadPerSecond.name(),
            DriveUnit::Rpm.name(),
            DriveUnit::CountsPerSecond { counts_per_rev: 1.0 }.name()
        ],
        ["rad/s", "rpm", "counts/s"]
    );
    assert_eq!(
        [
            SteerUnit::Radian.name(),
            SteerUnit::Degree.name(),
            SteerUnit::Counts { counts_per_rev: 1.0 }.name()
        ],
        ["rad", "deg", "counts"]
    );
    // Angles in radians: `zero` is read as it is.
    let t = SWERVE.replace("angles: degrees\n", "").replace("zero: 90", "zero: 1.5");
    let d = wmr::model::description::parse("x.yaml", &t).unwrap();
    assert_eq!(d.wheels[0].actuator.steer.map(|s| s.zero), Some(1.5));

    // Castors: `steer` on a passive castor (its encoder), `coupling` on a driven one.
    let t = "name: t\nwheels:\n  - {name: a, kind: castor, position: {x: 0.2, y: 0.25}, offset: 0.05, radius: 0.06, driven: true, steered: true, actuator: {coupling: -0.5, drive: {ratio: 3}}}\n  - {name: b, kind: castor, position: {x: 0.2, y: -0.25}, offset: 0.05, radius: 0.06, driven: true, steered: true}\n  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: 0.04, radius: 0.04, actuator: {steer: {zero: 0.1, unit: deg}}}\n";
    let m = Model::parse("x.yaml", t).unwrap();
    let a: Vec<Actuator> = m.description.wheels.iter().map(|w| w.actuator).collect();
    assert_eq!(a[0].drive_conversion(), (3.0, -0.5));
    assert_eq!(a[0].steer, None);
    assert_eq!(a[2].steer_conversion(), (180.0 / PI, 0.1));
    assert_eq!(a[2].drive, None);
    // `drive` on fixed and Swedish wheels, `actuator: {}` on any.
    let t = with_wheel(
        "  - {name: s, kind: swedish, position: {x: -0.5, y: 0}, beta: 0, gamma: 0.7, radius: 0.1, roller_radius: 0.01, actuator: {}}\n",
    )
    .replace("radius: 0.1}\n  - {name: b", "radius: 0.1, actuator: {drive: {inverted: true}}}\n  - {name: b");
    let d = wmr::model::description::parse("x.yaml", &t).unwrap();
    assert_eq!(d.wheels[0].actuator.drive_conversion(), (-1.0, 0.0));
    assert_eq!(d.wheels[2].actuator, Actuator::default());
}

/// A castor with `actuator` set to the given flow mapping (and `driven`, `steered` as
/// given), as the third wheel of a differential drive.
fn castor_with(extra: &str) -> String {
    with_wheel(&format!(
        "  - {{name: c, kind: castor, position: {{x: -0.3, y: 0}}, offset: 0.1, radius: 0.05, {extra}}}\n"
    ))
}

#[test]
fn actuator_keys() {
    let t = castor_with("driven: true, actuator: {drvie: {}}");
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": unknown key `drvie`: did you mean `drive`?", at(&t, 5, "drvie"))
    );
    let t = castor_with("driven: true, actuator: {drive: {ratoi: 2}}");
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": unknown key `ratoi`: did you mean `ratio`?", at(&t, 5, "ratoi"))
    );
    let t = castor_with("actuator: {steer: {zeros: 1}}");
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": unknown key `zeros`: did you mean `zero`?", at(&t, 5, "zeros"))
    );
    let t = castor_with("actuator: {steer: {offset: 1}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": unknown key `offset`: expected one of `inverted`, `zero`, `ratio`, `unit`, `counts_per_rev`",
            at(&t, 5, "offset: 1")
        )
    );
    let t = castor_with("actuator: 3");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `actuator` must be a mapping of `drive`, `steer`, `coupling` (`{{}}` for the defaults), found the number 3",
            at(&t, 5, "3}")
        )
    );
    let t = castor_with("driven: true, actuator: {drive: ~}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `drive` must be a mapping of `inverted`, `ratio`, `unit`, `counts_per_rev` (`{{}}` for the defaults), found nothing (null)",
            at(&t, 5, "~")
        )
    );
    let t = castor_with("actuator: {steer: [rad]}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `steer` must be a mapping of `inverted`, `zero`, `ratio`, `unit`, `counts_per_rev` (`{{}}` for the defaults), found a list",
            at(&t, 5, "[rad]")
        )
    );
}

#[test]
fn actuator_belongs() {
    // `drive` on a wheel that is not driven.
    let t = castor_with("actuator: {drive: {ratio: 2}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `drive` does not belong to a wheel that is not driven (castors default to `driven: false`): only a driven wheel's rotation has a motor; set `driven: true` or remove `drive`",
            at(&t, 5, "drive:")
        )
    );
    let t = with_wheel(
        "  - {name: o, kind: orientable, position: {x: 1, y: 0}, radius: 0.1, driven: false, actuator: {drive: {}}}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"o\": `drive` does not belong to a wheel that is not driven (`driven: false`): only a driven wheel's rotation has a motor; set `driven: true` or remove `drive`",
            at(&t, 5, "drive:")
        )
    );
    // `steer` on wheels that do not steer.
    let t = with_wheel(
        "  - {name: f, kind: fixed, position: {x: 0, y: 0.5}, beta: 1.5707963267948966, radius: 0.1, actuator: {steer: {zero: 0}}}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"f\": `steer` does not belong to a fixed wheel: its axle angle is constant, so no motor steers it and no encoder senses it; remove it or change `kind`",
            at(&t, 5, "steer")
        )
    );
    let t = "name: t\nwheels:\n  - {name: s, kind: swedish, position: {x: 0, y: 0}, beta: 0, radius: 0.1, gamma: 0.7, roller_radius: 0.01, actuator: {steer: {}}}\n";
    assert_eq!(
        description_error(t),
        format!(
            "{}: wheel \"s\": `steer` does not belong to a swedish wheel: its axle angle is constant, so no motor steers it and no encoder senses it; remove it or change `kind`",
            at(t, 3, "steer")
        )
    );
    // `coupling` where there is no steering, or no drive.
    let t = with_wheel(
        "  - {name: f, kind: fixed, position: {x: 0, y: 0.5}, beta: 1.5707963267948966, radius: 0.1, actuator: {coupling: 0.1}}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"f\": `coupling` does not belong to a fixed wheel: it is the wheel rotation a steering turn causes, and a fixed wheel does not steer; remove it or change `kind`",
            at(&t, 5, "coupling")
        )
    );
    let t = castor_with("steered: true, actuator: {coupling: 0.1}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `coupling` does not belong to a wheel that is not driven (castors default to `driven: false`): it is the wheel rotation a steering turn causes with the drive motor held, and this wheel has no drive motor; set `driven: true` or remove `coupling`",
            at(&t, 5, "coupling")
        )
    );
    let t = with_wheel(
        "  - {name: o, kind: orientable, position: {x: 1, y: 0}, radius: 0.1, driven: false, actuator: {coupling: 0.1}}\n",
    );
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"o\": `coupling` does not belong to a wheel that is not driven (`driven: false`): it is the wheel rotation a steering turn causes with the drive motor held, and this wheel has no drive motor; set `driven: true` or remove `coupling`",
            at(&t, 5, "coupling")
        )
    );
}

#[test]
fn actuator_units() {
    let t = castor_with("driven: true, actuator: {drive: {ratio: 24, unit: counts/s}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": missing key `counts_per_rev`: `unit: counts/s` needs the encoder counts per motor revolution, e.g. `counts_per_rev: 2048`",
            at(&t, 5, "counts/s")
        )
    );
    let t = castor_with("actuator: {steer: {unit: counts}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": missing key `counts_per_rev`: `unit: counts` needs the encoder counts per motor revolution, e.g. `counts_per_rev: 2048`",
            at(&t, 5, "counts}")
        )
    );
    let t = castor_with("driven: true, actuator: {drive: {unit: rpm, counts_per_rev: 2048}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `counts_per_rev` does not belong with `unit: rpm`: only `unit: counts/s` is read in encoder counts; remove it or set `unit: counts/s`",
            at(&t, 5, "counts_per_rev")
        )
    );
    let t = castor_with("actuator: {steer: {counts_per_rev: 4096}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `counts_per_rev` does not belong with `unit: rad` (the default): only `unit: counts` is read in encoder counts; remove it or set `unit: counts`",
            at(&t, 5, "counts_per_rev")
        )
    );
    let t = castor_with("driven: true, actuator: {drive: {unit: rps}}");
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": unknown drive unit `rps`: did you mean `rpm`?", at(&t, 5, "rps"))
    );
    let t = castor_with("actuator: {steer: {unit: degrees}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": unknown steer unit `degrees`: expected `rad`, `deg` or `counts`",
            at(&t, 5, "degrees")
        )
    );
    let t = castor_with("actuator: {steer: {unit: rad/s}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": unknown steer unit `rad/s`: did you mean `rad`?",
            at(&t, 5, "rad/s")
        )
    );
    let t = castor_with("driven: true, actuator: {drive: {unit: 60}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `unit` must be `rad/s`, `rpm` or `counts/s`, found the number 60",
            at(&t, 5, "60")
        )
    );
}

#[test]
fn actuator_numbers() {
    let t = castor_with("driven: true, actuator: {drive: {ratio: -24}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `ratio` must be positive, found -24: it is the motor revolutions per wheel revolution (default 1); a motor turning the other way is `inverted: true`",
            at(&t, 5, "-24")
        )
    );
    let t = castor_with("actuator: {steer: {ratio: 0}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `ratio` must be positive, found 0: it is the steering-motor revolutions per wheel steering revolution (default 1); a motor turning the other way is `inverted: true`",
            at(&t, 5, "0}}")
        )
    );
    let t = castor_with("driven: true, actuator: {drive: {ratio: 1e-9}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `ratio` = 1e-9 is out of range: between 1e-6 and 1e12, so that the conversion and its inverse stay finite",
            at(&t, 5, "1e-9")
        )
    );
    let t = castor_with("actuator: {steer: {unit: counts, counts_per_rev: 0}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `counts_per_rev` must be positive, found 0: it is the encoder counts per motor revolution, e.g. `counts_per_rev: 2048`",
            at(&t, 5, "0}}")
        )
    );
    let t = castor_with("driven: true, actuator: {drive: {unit: counts/s, counts_per_rev: 1e13}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `counts_per_rev` = 1e13 is out of range: between 1e-6 and 1e12, so that the conversion and its inverse stay finite",
            at(&t, 5, "1e13")
        )
    );
    let t = castor_with("driven: true, actuator: {drive: {inverted: yes}}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `inverted` must be `true` or `false`, found the text `yes`",
            at(&t, 5, "yes")
        )
    );
    let t = castor_with("actuator: {steer: {zero: .nan}}");
    assert_eq!(
        error(&t),
        format!("{}: wheel \"c\": `zero` must be a finite number, found .nan", at(&t, 5, ".nan"))
    );
    let t = castor_with("driven: true, actuator: {coupling: abc}");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `coupling` must be a number, found the text `abc`",
            at(&t, 5, "abc")
        )
    );
}

#[test]
fn all_actuator_errors_at_once() {
    let t = "name: t\nwheels:\n  - name: a\n    kind: fixed\n    position: {x: 0, y: 0.3}\n    beta: 1.5707963267948966\n    radius: 0.1\n    actuator:\n      drive: {ratio: 0, unit: counts/s}\n      steer: {}\n      coupling: 1\n      spare: true\n";
    assert_eq!(
        errors(t),
        vec![
            "x.yaml:9:22: wheel \"a\": `ratio` must be positive, found 0: it is the motor revolutions per wheel revolution (default 1); a motor turning the other way is `inverted: true`",
            "x.yaml:9:31: wheel \"a\": missing key `counts_per_rev`: `unit: counts/s` needs the encoder counts per motor revolution, e.g. `counts_per_rev: 2048`",
            "x.yaml:10:7: wheel \"a\": `steer` does not belong to a fixed wheel: its axle angle is constant, so no motor steers it and no encoder senses it; remove it or change `kind`",
            "x.yaml:11:7: wheel \"a\": `coupling` does not belong to a fixed wheel: it is the wheel rotation a steering turn causes, and a fixed wheel does not steer; remove it or change `kind`",
            "x.yaml:12:7: wheel \"a\": unknown key `spare`: expected one of `drive`, `steer`, `coupling`",
        ]
    );
}

/// Four fixed wheels on two parallel axles, with `skid_steer` as given.
fn skid(skid_steer: &str, rear_left_beta: &str) -> String {
    format!(
        "name: t\nangles: degrees\n{skid_steer}wheels:\n  - {{name: fl, kind: fixed, position: {{x: 0.3, y: 0.3}}, beta: 90, radius: 0.1}}\n  - {{name: fr, kind: fixed, position: {{x: 0.3, y: -0.3}}, beta: -90, radius: 0.1}}\n  - {{name: rl, kind: fixed, position: {{x: -0.3, y: 0.3}}, beta: {rear_left_beta}, radius: 0.1}}\n  - {{name: rr, kind: fixed, position: {{x: -0.3, y: -0.3}}, beta: 270, radius: 0.1}}\n"
    )
}

#[test]
fn skid_steer_accepted() {
    use wmr::model::description::{SkidSteer, parse};
    let d = parse("x.yaml", &skid("skid_steer: {icr_factor: 1.5}\n", "90")).unwrap();
    assert_eq!(d.skid_steer, Some(SkidSteer { icr_factor: 1.5 }));
    let d = parse("x.yaml", &skid("skid_steer: {}\n", "450")).unwrap();
    assert_eq!(d.skid_steer, Some(SkidSteer { icr_factor: 1.0 }));
    assert_eq!(SkidSteer::default(), SkidSteer { icr_factor: 1.0 });
    let d = parse("x.yaml", &skid("", "90")).unwrap();
    assert_eq!(d.skid_steer, None);
    // Parallel to 1e-9 rad, modulo a half turn.
    assert!(wmr::model::description::parallel_axles(0.3, 0.3 + std::f64::consts::PI + 5e-10));
    assert!(!wmr::model::description::parallel_axles(0.3, 0.3 + 2e-9));
}

#[test]
fn skid_steer_rejections() {
    let t = skid("skid_steer: {icr_factor: 0.5}\n", "90");
    assert_eq!(
        description_error(&t),
        "x.yaml:3:26: `icr_factor` must be at least 1, found 0.5: CHI = 1 is the ideal no-skid model, larger values the measured expansion of the treads' instantaneous centres of rotation (Mandow et al., IROS 2007); omit it for 1"
    );
    let t = skid("skid_steer: {icr_factor: .inf}\n", "90");
    assert_eq!(
        description_error(&t),
        "x.yaml:3:26: `icr_factor` must be a finite number, found .inf"
    );
    let t = skid("skid_steer: {icr_facter: 2}\n", "90");
    assert_eq!(
        description_error(&t),
        "x.yaml:3:14: unknown key `icr_facter`: did you mean `icr_factor`?"
    );
    let t = skid("skid_steer: {chi: 2}\n", "90");
    assert_eq!(
        description_error(&t),
        "x.yaml:3:14: unknown key `chi`: expected one of `icr_factor`"
    );
    let t = skid("skid_steer:\n", "90");
    assert_eq!(
        description_error(&t),
        "x.yaml:3:12: `skid_steer` must be a mapping of `icr_factor` (`{}` for the defaults), found nothing (null)"
    );
    let t = skid("skid_steer: {}\n", "45");
    assert_eq!(
        description_error(&t),
        format!(
            "{}: wheel \"rl\": this fixed wheel's axle (beta = 45 degrees) is not parallel to the axle of wheel \"fl\" (beta = 90 degrees): with `skid_steer` every axle must be parallel (equal `beta` modulo 180 degrees); give this wheel the same `beta` as wheel \"fl\", or remove `skid_steer`",
            at(&t, 7, "45")
        )
    );
    let t = "name: t\nskid_steer: {}\nwheels:\n  - {name: l, kind: fixed, position: {x: 0, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: r, kind: fixed, position: {x: 0, y: -0.3}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: c, kind: castor, position: {x: -0.3, y: 0}, offset: 0.1, radius: 0.05}\n  - {name: s, kind: swedish, position: {x: 0.3, y: 0}, beta: 0.2, gamma: 1, radius: 0.1, roller_radius: 0.01}\n";
    assert_eq!(
        description_errors(t),
        vec![
            format!(
                "{}: wheel \"c\": `kind: castor` may not be combined with `skid_steer`: the skid-steer model (an equivalent differential drive, Mandow et al., IROS 2007) has fixed wheels on parallel axles only; make this wheel `kind: fixed` or remove `skid_steer`",
                at(t, 6, "castor")
            ),
            format!(
                "{}: wheel \"s\": `kind: swedish` may not be combined with `skid_steer`: the skid-steer model (an equivalent differential drive, Mandow et al., IROS 2007) has fixed wheels on parallel axles only; make this wheel `kind: fixed` or remove `skid_steer`",
                at(t, 7, "swedish")
            ),
        ]
    );
}

/// Classification rejections say what is wrong and what to do in a sentence or two; why
/// the rule exists is a note, shown after the quoted line (as the derive and the command
/// line show them).
#[test]
fn classification_notes_say_why() {
    let note = |text: &str| match Model::parse("x.yaml", text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.0[0].note.clone().unwrap_or_default(),
    };
    let pinned = "name: p\nwheels:\n  - {name: a, kind: fixed, position: {x: 0, y: 0.2}, beta: 0, radius: 0.1}\n  - {name: b, kind: fixed, position: {x: 0.5, y: 0}, beta: 1.5707963267948966, radius: 0.1}\n";
    assert_eq!(
        note(pinned),
        "fixed wheels on two different axles pin the instantaneous centre of rotation (m = 1, s = 0): the robot could only spin about the point where the axles cross, or only translate if they are parallel"
    );
    let shown = Model::parse("x.yaml", pinned).unwrap_err().0[0].with_source();
    assert!(shown.ends_with("  = note: fixed wheels on two different axles pin the instantaneous centre of rotation (m = 1, s = 0): the robot could only spin about the point where the axles cross, or only translate if they are parallel"), "{shown}");
    let lazy = "name: d\nwheels:\n  - {name: l, kind: fixed, position: {x: 0, y: 0.2}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: r, kind: fixed, position: {x: 0, y: -0.2}, beta: 1.5707963267948966, radius: 0.1, driven: false}\n";
    assert_eq!(
        note(lazy),
        "its mobility is m = 2: 2 independent actuated motions determine its velocity (the adequate actuation criterion, paper section III.B)"
    );
}

#[test]
fn odometry_deviations() {
    let wheel = |name: &str, y: &str, extra: &str| {
        format!(
            "  - {{name: {name}, kind: fixed, position: {{x: 0, y: {y}}}, beta: 1.5707963267948966, radius: 0.1{extra}}}\n"
        )
    };
    let file = |a: &str, b: &str, c: &str| format!("name: t\nwheels:\n{a}{b}{c}");
    // Not positive, and not a number.
    for (value, says) in [
        (
            "0",
            "must be positive, found 0; give the standard deviation of the wheel's readings in m/s (encoder noise times the radius, plus slip), e.g. `odometry_deviation: 0.02`",
        ),
        (
            "-0.1",
            "must be positive, found -0.1; give the standard deviation of the wheel's readings in m/s (encoder noise times the radius, plus slip), e.g. `odometry_deviation: 0.02`",
        ),
        (".nan", "must be a finite number, found .nan"),
        ("fast", "must be a number, found the text `fast`"),
    ] {
        let extra = format!(", odometry_deviation: {value}");
        let t = file(&wheel("a", "0.3", &extra), &wheel("b", "-0.3", &extra), "");
        let first = errors(&t).remove(0);
        // The value's column: just after the key and its colon.
        let col = t.lines().nth(2).unwrap().find("odometry_deviation: ").unwrap() + 21;
        assert_eq!(first, format!("x.yaml:3:{col}: wheel \"a\": `odometry_deviation` {says}"));
    }
    // On one drive wheel only: the other is named, with the line of the one that has it.
    let t = file(&wheel("a", "0.3", ", odometry_deviation: 0.01"), &wheel("b", "-0.3", ""), "");
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"b\": this wheel has no `odometry_deviation`, but wheel \"a\" has one (line 3): the odometry weighs every wheel it reads by the inverse of its deviation, so give each of them one, or none",
            at(&t, 4, "{name: b")
        )
    );
    // On a wheel the odometry reads nothing of (a passive castor): the key is named.
    let castor = "  - {name: c, kind: castor, position: {x: -0.4, y: 0}, offset: 0.04, radius: 0.03, odometry_deviation: 0.01}\n";
    let d = ", odometry_deviation: 0.01";
    let t = file(&wheel("a", "0.3", d), &wheel("b", "-0.3", d), castor);
    assert_eq!(
        error(&t),
        format!(
            "{}: wheel \"c\": `odometry_deviation` weighs a wheel's readings in the odometry, but this wheel is neither driven nor steered, so the odometry reads nothing of it; remove the key",
            at(&t, 5, "odometry_deviation")
        )
    );
    // Every read wheel with one, the passive castor without: accepted, values kept.
    let castor =
        "  - {name: c, kind: castor, position: {x: -0.4, y: 0}, offset: 0.04, radius: 0.03}\n";
    let t = file(&wheel("a", "0.3", d), &wheel("b", "-0.3", ", odometry_deviation: 0.05"), castor);
    let m = Model::parse("x.yaml", &t).unwrap();
    let sigmas: Vec<Option<f64>> =
        m.description.wheels.iter().map(|w| w.odometry_deviation).collect();
    assert_eq!(sigmas, [Some(0.01), Some(0.05), None]);
}
