//! Every rejection rule of robot-description.md, with its exact message and location.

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
        "x.yaml:5:5: wheel \"c\": the fixed wheels allow no motion (rank C1f = 3, m = 0): with this wheel, no single point lies on every fixed wheel's axle, so there is no instantaneous centre of rotation; make some fixed wheels orientable or castor"
    );
    // Skid steer: four fixed wheels on two parallel axles.
    let t = "name: t\nwheels:\n  - {name: fl, kind: fixed, position: {x: 0.3, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: fr, kind: fixed, position: {x: 0.3, y: -0.3}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: rl, kind: fixed, position: {x: -0.3, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:5:5: wheel \"rl\": this fixed wheel's axle is not the axle of fixed wheel \"fl\": fixed wheels on two different axles pin the instantaneous centre of rotation (rank C1f = 2: m = 1, s = 0, none of the five types), so the robot could only spin about the point where the axles cross, or only translate if they are parallel; put every fixed wheel on one common axle, or make this one orientable or castor; for a skid-steer base (fixed wheels on parallel axles) add `skid_steer: {icr_factor: 1}`"
    );
    // Axles that cross: no skid-steer hint.
    let t = "name: t\nwheels:\n  - {name: a, kind: fixed, position: {x: 0, y: 1}, beta: 0, radius: 0.1}\n  - {name: b, kind: fixed, position: {x: 1, y: 0}, beta: 1.5707963267948966, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:4:5: wheel \"b\": this fixed wheel's axle is not the axle of fixed wheel \"a\": fixed wheels on two different axles pin the instantaneous centre of rotation (rank C1f = 2: m = 1, s = 0, none of the five types), so the robot could only spin about the point where the axles cross, or only translate if they are parallel; put every fixed wheel on one common axle, or make this one orientable or castor"
    );
    // Parallel axles a half turn apart (beta = 90 and 270 degrees) are parallel too.
    let t = "name: t\nangles: degrees\nwheels:\n  - {name: l, kind: fixed, position: {x: 0.3, y: 0.3}, beta: 90, radius: 0.1}\n  - {name: r, kind: fixed, position: {x: -0.3, y: -0.3}, beta: 270, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:5:5: wheel \"r\": this fixed wheel's axle is not the axle of fixed wheel \"l\": fixed wheels on two different axles pin the instantaneous centre of rotation (rank C1f = 2: m = 1, s = 0, none of the five types), so the robot could only spin about the point where the axles cross, or only translate if they are parallel; put every fixed wheel on one common axle, or make this one orientable or castor; for a skid-steer base (fixed wheels on parallel axles) add `skid_steer: {icr_factor: 1}`"
    );
}

#[test]
fn under_actuated() {
    // A differential drive with one motor: m = 2, one actuated rotation.
    let t = "name: t\nwheels:\n  - {name: a, kind: fixed, position: {x: 1, y: 0}, beta: 0, radius: 0.1, driven: false}\n  - {name: b, kind: fixed, position: {x: -1, y: 0}, beta: 0, radius: 0.1}\n";
    assert_eq!(
        error(t),
        "x.yaml:2:1: under-actuated: a type 2 robot has mobility m = 2 and needs at least 2 independent actuated wheel motions to determine its velocity, but its driven wheels and steered castors give only 1 (adequate actuation criterion, paper section III.B); set `driven: true` on more wheels (or `steered: true` on a castor)"
    );
    // Three passive castors: type 1 with nothing actuated.
    let t = "name: t\nwheels:\n  - {name: a, kind: castor, position: {l: 1, alpha: 0}, offset: 0.1, radius: 0.1}\n  - {name: b, kind: castor, position: {l: 1, alpha: 2}, offset: 0.1, radius: 0.1}\n";
    assert!(error(t).starts_with("x.yaml:2:1: under-actuated: a type 1 robot has mobility m = 3 and needs at least 3 independent actuated wheel motions"));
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
