//! The model against the ground truth, for every robot in `robots/`: classification,
//! the no-slip equations, FK(IK(v)) = v, invariances, and the forklift's closed forms.

mod common;

use common::*;
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_2;
use wmr::model::{Model, classify::classify};
use wmr::{AxleCase, RobotType};

/// The classification each catalogue robot was designed to have (docs/equations.md,
/// "Classification").
const EXPECTED: &[(&str, u8, AxleCase, &[&str])] = &[
    ("bicycle", 4, AxleCase::OffAxle, &["x", "y"]),
    ("car", 4, AxleCase::OnAxle, &["x", "y"]),
    ("centre_steered", 3, AxleCase::NoFixedWheel, &["x", "y", "theta"]),
    ("differential_drive", 2, AxleCase::OnAxle, &["x", "y"]),
    ("differential_drive_ahead", 2, AxleCase::OffAxle, &["x", "y"]),
    ("forklift", 4, AxleCase::OffAxle, &["x", "y"]),
    ("mecanum", 1, AxleCase::NoFixedWheel, &["x", "y", "theta"]),
    ("omni3", 1, AxleCase::NoFixedWheel, &["x", "y", "theta"]),
    ("powered_castor", 1, AxleCase::NoFixedWheel, &["x", "y", "theta"]),
    ("steered_castors", 3, AxleCase::NoFixedWheel, &["x", "y", "theta"]),
    ("swerve", 5, AxleCase::NoFixedWheel, &["x", "y", "theta"]),
];

#[test]
fn catalogue_classifies_as_designed() {
    let models = catalogue();
    for (name, t, axle, refs) in EXPECTED {
        let (_, m) = models
            .iter()
            .find(|(_, m)| m.description.name == *name)
            .unwrap_or_else(|| panic!("robots/{name}.yaml is missing"));
        assert_eq!(m.class.robot_type.number(), *t, "{name}: type");
        assert_eq!(m.class.axle, *axle, "{name}: axle case");
        assert_eq!(m.plan.tracking.references(), *refs, "{name}: references");
        let rt = m.class.robot_type;
        assert_eq!(rt.maneuverability(), if rt.full_maneuverability() { 3 } else { 2 });
    }
    let types: std::collections::BTreeSet<u8> =
        models.iter().map(|(_, m)| m.class.robot_type.number()).collect();
    assert_eq!(types.into_iter().collect::<Vec<_>>(), vec![1, 2, 3, 4, 5], "all five types");
}

#[test]
fn equations_per_wheel_follow_section_5() {
    let models = catalogue();
    let eqs = |name: &str| {
        let (_, m) = models.iter().find(|(_, m)| m.description.name == name).unwrap();
        m.plan
            .wheels()
            .iter()
            .map(|w| w.equations.iter().map(|e| e.number()).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    assert_eq!(eqs("forklift"), vec![vec!["16"], vec!["16"], vec!["15", "16", "43"]]);
    assert_eq!(eqs("car")[0], vec!["14"]);
    assert_eq!(eqs("car")[2], vec!["13", "14", "34", "35"]);
    assert_eq!(eqs("differential_drive")[0], vec!["14", "29"]);
    assert_eq!(eqs("differential_drive_ahead")[0], vec!["16"]);
    assert_eq!(eqs("differential_drive")[2], vec!["17", "18"]);
    assert_eq!(eqs("mecanum")[0], vec!["19", "20"]);
    assert_eq!(eqs("swerve")[0], vec!["8", "10"]);
    assert_eq!(eqs("centre_steered")[0], vec!["36", "37"]);
}

/// The catalogue mecanum is the usual X assembly: each wheel's speed is the textbook
/// (vx -/+ vy -/+ (lx + ly) omega) / r, the turn lever half wheelbase plus half track
/// (the mirrored O assembly would give lx - ly, a badly conditioned turn).
#[test]
fn mecanum_matches_the_textbook_x_pattern() {
    let model = Model::load("robots/mecanum.yaml").unwrap();
    let (lx, ly, r) = (0.25, 0.2, 0.05);
    for (vx, vy, w) in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.3, -0.7, 0.4)] {
        let sol = model
            .inverse(
                &posture(0.0, 0.0, 0.0),
                &wmr::Velocity::new(vx, vy, w),
                &model.initial_angles(),
            )
            .unwrap();
        let k = lx + ly;
        let expected = [
            ("front_left", (vx - vy - k * w) / r),
            ("front_right", (vx + vy + k * w) / r),
            ("rear_left", (vx + vy - k * w) / r),
            ("rear_right", (vx - vy + k * w) / r),
        ];
        for (wheel, (name, phi)) in sol.wheels.iter().zip(expected) {
            assert_eq!(wheel.name, name);
            let got = wheel.command.phi_dot();
            assert!((got - phi).abs() < 1e-12, "{name} at ({vx}, {vy}, {w}): {got} vs {phi}");
        }
    }
}

/// The catalogue car turns about the instantaneous centre on its rear axle line: each
/// front wheel steers by atan(L / (R -/+ t/2)) (the Ackermann condition cot(outer) -
/// cot(inner) = t / L) and every wheel rolls at its distance to that centre times omega.
#[test]
fn car_follows_the_ackermann_geometry() {
    let model = Model::load("robots/car.yaml").unwrap();
    let (wheelbase, track, r) = (2.6, 1.5, 0.31);
    for radius in [4.0, 7.5, -5.0, 20.0, -60.0] {
        let speed = 1.2;
        let w = speed / radius;
        let sol = model
            .inverse(
                &posture(0.0, 0.0, 0.0),
                &wmr::Velocity::new(speed, 0.0, w),
                &model.initial_angles(),
            )
            .unwrap();
        let c = |name: &str| sol.wheels.iter().find(|x| x.name == name).unwrap().command;
        // The wheels' y offsets measured toward the centre of the turn.
        for (name, y) in [("front_left", 0.75), ("front_right", -0.75)] {
            let steer = c(name).beta().unwrap() - FRAC_PI_2;
            let expected = (wheelbase / (radius - y)).atan();
            assert!(
                (steer - expected).abs() < 1e-12,
                "{name} at R = {radius}: {steer} vs {expected}"
            );
            // Beyond the +/-35 degree range the angle is still the one the motion needs,
            // flagged for reorientation.
            assert_eq!(
                c(name).reorient(),
                expected.abs() > 35f64.to_radians(),
                "{name} at R = {radius}"
            );
            let distance = wheelbase.hypot(radius - y);
            assert!((c(name).phi_dot().abs() - distance * w.abs() / r).abs() < 1e-9, "{name}");
        }
        for (name, y) in [("rear_left", 0.75), ("rear_right", -0.75)] {
            assert!(
                (c(name).phi_dot().abs() - (radius - y).abs() * w.abs() / r).abs() < 1e-9,
                "{name}"
            );
        }
        let cot = |name: &str| 1.0 / (c(name).beta().unwrap() - FRAC_PI_2).tan();
        assert!(((cot("front_right") - cot("front_left")) - track / wheelbase).abs() < 1e-9);
    }
}

/// The differential drive and the swerve against their textbook forms: wheel speeds
/// (v -/+ omega b / 2) / r; each module pointed along its contact velocity (vx - y omega,
/// vy + x omega) and rolling at its magnitude over r.
#[test]
fn differential_drive_and_swerve_match_the_textbook() {
    let dd = Model::load("robots/differential_drive.yaml").unwrap();
    for (v, w) in [(1.0, 0.5), (-0.4, 0.0), (0.0, -2.0)] {
        let sol = dd
            .inverse(&posture(0.0, 0.0, 0.0), &wmr::Velocity::new(v, 0.0, w), &dd.initial_angles())
            .unwrap();
        let (l, r) = (sol.wheels[0].command.phi_dot(), sol.wheels[1].command.phi_dot());
        assert!(
            (l - (v - w * 0.25) / 0.1).abs() < 1e-12 && (r - (v + w * 0.25) / 0.1).abs() < 1e-12
        );
    }
    let swerve = Model::load("robots/swerve.yaml").unwrap();
    for (vx, vy, w) in [(1.0, 0.0, 0.0), (0.3, -0.8, 0.0), (0.0, 0.0, 1.5), (0.5, 0.2, -0.7)] {
        let sol = swerve
            .inverse(
                &posture(0.0, 0.0, 0.0),
                &wmr::Velocity::new(vx, vy, w),
                &swerve.initial_angles(),
            )
            .unwrap();
        for (wheel, (x, y)) in
            sol.wheels.iter().zip([(0.3, 0.3), (0.3, -0.3), (-0.3, 0.3), (-0.3, -0.3)])
        {
            let (mx, my) = (vx - y * w, vy + x * w);
            let c = wheel.command;
            // The rolling direction (-sin beta, cos beta), signed by phi_dot, is the heading.
            let beta = c.beta().unwrap();
            let along = -c.phi_dot() * 0.05;
            let (dx, dy) = (-beta.sin() * along, beta.cos() * along);
            assert!(
                (dx - mx).abs() < 1e-12 && (dy - my).abs() < 1e-12,
                "{}: ({dx}, {dy}) vs ({mx}, {my})",
                wheel.name
            );
            assert!((c.phi_dot().abs() - mx.hypot(my) / 0.05).abs() < 1e-12);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    /// Every wheel motion of the inverse kinematics satisfies both no-slip equations of
    /// its wheel, and the forward kinematics recovers the velocity, for every robot.
    #[test]
    fn inverse_satisfies_no_slip_and_forward_inverts_it(
        x in -50.0..50.0f64, y in -50.0..50.0f64, theta in -10.0..10.0f64,
        a in -3.0..3.0f64, b in -3.0..3.0f64, w in -2.0..2.0f64, castor in -4.0..4.0f64,
    ) {
        for (path, model) in catalogue() {
            let p = posture(x, y, theta);
            let v = admissible(&model, theta, a, b, w);
            let sol = model.inverse(&p, &v, &angles(&model, castor))
                .map_err(|e| TestCaseError::fail(format!("{}: {e}", path.display())))?;
            let res = worst_residual(&model, &sol, theta);
            prop_assert!(res < 1e-9, "{}: residual {res:e}", path.display());
            let odo = model.forward(theta, &model.readings(&sol))
                .map_err(|e| TestCaseError::fail(format!("{}: {e}", path.display())))?;
            let want = sol.velocity;
            let got = odo.velocity;
            let size = want.vx.abs() + want.vy.abs() + want.omega.abs() * model.class.scale + 1e-12;
            let err = (got.vx - want.vx).abs() + (got.vy - want.vy).abs() + (got.omega - want.omega).abs() * model.class.scale;
            prop_assert!(err / size < 1e-9, "{}: FK error {err:e} for {v:?}", path.display());
            prop_assert!(odo.residual / size < 1e-9, "{}: residual {:e}", path.display(), odo.residual);
            if let Some(given) = v.omega {
                prop_assert_eq!(want.omega, given);
            }
        }
    }

    /// The paper's forklift closed forms (39)-(43), with r3 for the steering wheel (the
    /// paper's (42) uses one r for all wheels: a typo).
    #[test]
    fn forklift_equals_closed_forms(theta in -7.0..7.0f64, vx in -2.0..2.0f64, vy in -2.0..2.0f64) {
        let (_, model) = catalogue().into_iter().find(|(_, m)| m.description.name == "forklift").unwrap();
        let (e, l12, l3, r, r3) = (1.45, 0.46, 2.70, 0.229, 0.19);
        let (s, c) = theta.sin_cos();
        let (fwd, lat) = (vx * c + vy * s, -vx * s + vy * c);
        prop_assume!(lat.abs() > 1e-6);
        let omega = -fwd / e; // (39)
        let phi1 = -(lat - l12 / e * fwd) / r; // (40)
        let phi2 = -(lat + l12 / e * fwd) / r;
        let beta3 = ((l3 - e) * fwd / (e * lat)).atan(); // (41)
        let phi3 = -(((l3 - e) / e).powi(2) * fwd * fwd + lat * lat).sqrt() / r3; // (42)
        let phi3b = lat.signum() * phi3; // (43)
        let sol = model.inverse(&posture(0.0, 0.0, theta), &wmr::Velocity::linear(vx, vy), &model.initial_angles()).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        prop_assert!(close(sol.velocity.omega, omega));
        prop_assert!(close(sol.wheels[0].command.phi_dot(), phi1));
        prop_assert!(close(sol.wheels[1].command.phi_dot(), phi2));
        prop_assert!(close(sol.wheels[2].command.beta().unwrap(), beta3));
        prop_assert!(close(sol.wheels[2].command.phi_dot(), phi3b));
        prop_assert!(!sol.wheels[2].command.reorient());
    }

    /// Classification does not change when the whole description is rotated about the
    /// origin of R, nor when its wheels are reordered.
    #[test]
    fn classification_is_invariant(turn in -3.2..3.2f64, shift in 0usize..16) {
        for (path, model) in catalogue() {
            let mut d = model.description.clone();
            let (s, c) = turn.sin_cos();
            for w in &mut d.wheels {
                (w.x, w.y) = (c * w.x - s * w.y, s * w.x + c * w.y);
                w.beta += turn;
                if let wmr::model::KindParams::Orientable { steering_range: Some((lo, hi)) } = &mut w.params {
                    *lo += turn;
                    *hi += turn;
                }
            }
            let n = d.wheels.len();
            d.wheels.rotate_left(shift % n);
            let k = classify(&d).map_err(|e| TestCaseError::fail(format!("{}: {e}", path.display())))?;
            prop_assert_eq!(k.robot_type, model.class.robot_type, "{}", path.display());
            prop_assert_eq!(k.axle, model.class.axle);
            let plan = wmr::model::plan::plan(&d, &k);
            prop_assert_eq!(plan.tracking, model.plan.tracking);
            // (43) depends on where the range sits, which the rotation moves.
            let strip = |p: &wmr::Plan| -> Vec<Vec<wmr::Equation>> {
                p.wheels()
                    .iter()
                    .map(|w| w.equations.iter().copied().filter(|x| *x != wmr::Equation::E43).collect())
                    .collect()
            };
            let mut before = strip(&model.plan);
            let mut after = strip(&plan);
            before.sort();
            after.sort();
            prop_assert_eq!(before, after);
        }
    }
}

fn model(text: &str) -> Model {
    Model::parse("t.yaml", text).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn steering_range_picks_the_reachable_branch_and_flags_reorientation() {
    let m = catalogue().into_iter().find(|(_, m)| m.description.name == "forklift").unwrap().1;
    // Straight backward in R (u = 0, v < 0): four-quadrant beta = pi, out of
    // [-pi/2, pi/2]; the branch beta - pi = 0 is reachable with phi_dot flipped.
    let sol = m
        .inverse(&posture(0.0, 0.0, 0.0), &wmr::Velocity::linear(0.0, -1.0), &m.initial_angles())
        .unwrap();
    let steer = &sol.wheels[2];
    assert!(steer.command.beta().unwrap().abs() < 1e-12);
    assert!((steer.command.phi_dot() - 1.0 / 0.19).abs() < 1e-12);

    // A narrow range that no branch of the needed angle reaches.
    let narrow = model(
        "name: t\nwheels:\n  - {name: rear, kind: fixed, position: {x: 0, y: -1}, beta: 0, radius: 0.2}\n  - {name: front, kind: orientable, position: {x: 0, y: 1}, radius: 0.2, steering_range: [-0.2, 0.2]}\n",
    );
    // Backing with omega = -u (eq. 12): A = -2u, B = v, so beta = atan2(2, 0.01), near
    // pi/2, and neither it nor beta - pi is within +/-0.2 rad.
    let sol = narrow
        .inverse(
            &posture(0.0, 0.0, 0.0),
            &wmr::Velocity::linear(-1.0, 0.01),
            &narrow.initial_angles(),
        )
        .unwrap();
    assert!(sol.wheels[1].command.reorient(), "needs {:?}", sol.wheels[1].command.beta());
    let needed = 2.0f64.atan2(0.01);
    let got = sol.wheels[1].command.beta().unwrap();
    assert!(
        (got - needed).abs() < 1e-12 || (got - (needed - std::f64::consts::PI)).abs() < 1e-12,
        "{got}"
    );
    assert!(got.abs() < FRAC_PI_2 + 1e-12);
    assert!(
        worst_residual(&narrow, &sol, 0.0) < 1e-12,
        "the flagged motion still rolls without slip"
    );
}

#[test]
fn standstill_keeps_the_previous_angle() {
    let m = catalogue().into_iter().find(|(_, m)| m.description.name == "swerve").unwrap().1;
    let prev = vec![0.3, -0.7, 1.1, 2.0];
    let sol =
        m.inverse(&posture(1.0, 2.0, 0.5), &wmr::Velocity::new(0.0, 0.0, 0.0), &prev).unwrap();
    for (w, p) in sol.wheels.iter().zip(&prev) {
        assert_eq!(w.command.beta(), Some(*p));
        assert_eq!(w.command.phi_dot(), 0.0);
    }
}

#[test]
fn restricted_robots_complete_or_check_omega() {
    let models = catalogue();
    let get = |n: &str| models.iter().find(|(_, m)| m.description.name == n).unwrap().1.clone();
    let fork = get("forklift");
    let p = posture(0.0, 0.0, 0.3);
    let done = fork.inverse(&p, &wmr::Velocity::linear(0.2, 0.5), &fork.initial_angles()).unwrap();
    let (s, c) = 0.3f64.sin_cos();
    assert!((done.velocity.omega - -(0.2 * c + 0.5 * s) / 1.45).abs() < 1e-15); // (39)
    let ok = fork.inverse(
        &p,
        &wmr::Velocity::new(0.2, 0.5, done.velocity.omega),
        &fork.initial_angles(),
    );
    assert!(ok.is_ok());
    let err =
        fork.inverse(&p, &wmr::Velocity::new(0.2, 0.5, 0.0), &fork.initial_angles()).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!(
            "omega = 0.000000 rad/s contradicts the sliding constraint of fixed wheel \"left\" (eq. 12), which requires omega = {:.6} rad/s for this linear velocity (rounding allows {:.2e}); omit omega to have it completed",
            done.velocity.omega,
            // The tolerance: 1e-9 (|omega| + (|u| + |v|) / scale), scale = l3 = 2.70 m.
            1e-9 * (done.velocity.omega.abs()
                + ((0.2 * c + 0.5 * s).abs() + (0.5 * c - 0.2 * s).abs()) / 2.70)
        )
    );
    let diff = get("differential_drive");
    let err = diff
        .inverse(&posture(0.0, 0.0, 0.0), &wmr::Velocity::linear(1.0, 0.0), &diff.initial_angles())
        .unwrap_err();
    assert!(err.to_string().starts_with("the origin of R is on the fixed wheels' axle"), "{err}");
    let err = diff
        .inverse(
            &posture(0.0, 0.0, 0.0),
            &wmr::Velocity::new(1.0, 0.5, 0.0),
            &diff.initial_angles(),
        )
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "the origin of R is on the axle of fixed wheel \"left\", so it cannot move along that axle (eq. 11), but the velocity has 0.500000 m/s along it, more than the 1.50e-9 m/s rounding allows; give a velocity along the rolling direction"
    );
    let swerve = get("swerve");
    let err =
        swerve.inverse(&p, &wmr::Velocity::linear(1.0, 0.0), &swerve.initial_angles()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "a type 5 robot has full maneuverability: give omega as well as vx, vy"
    );
    let err = swerve
        .inverse(&p, &wmr::Velocity::new(f64::NAN, 0.0, 0.0), &swerve.initial_angles())
        .unwrap_err();
    assert_eq!(err.to_string(), "velocity vx is not a finite number");
    assert_eq!(swerve.class.robot_type, RobotType::Type5);
}

#[test]
fn forward_reports_slip_and_singular_readings() {
    let models = catalogue();
    let diff = models
        .iter()
        .find(|(_, m)| m.description.name == "differential_drive_ahead")
        .unwrap()
        .1
        .clone();
    let sol = diff
        .inverse(&posture(0.0, 0.0, 0.0), &wmr::Velocity::linear(1.0, 0.2), &diff.initial_angles())
        .unwrap();
    let mut readings = diff.readings(&sol);
    assert!(diff.forward(0.0, &readings).unwrap().residual < 1e-12);
    // Two drive wheels determine (u, w) and the axle's sliding row gives v: exactly
    // determined, so a wrong encoder shifts the velocity but leaves no residual...
    readings[0].phi_dot = readings[0].phi_dot.map(|p| p + 1.0);
    let slipped = diff.forward(0.0, &readings).unwrap();
    assert!(slipped.residual < 1e-12);
    // ...while the over-determined forklift (three driven wheels for m = 1) shows it.
    let fork = models.iter().find(|(_, m)| m.description.name == "forklift").unwrap().1.clone();
    let sol = fork
        .inverse(&posture(0.0, 0.0, 0.0), &wmr::Velocity::linear(0.3, 1.0), &fork.initial_angles())
        .unwrap();
    let mut readings = fork.readings(&sol);
    readings[0].phi_dot = readings[0].phi_dot.map(|p| p + 1.0);
    let odo = fork.forward(0.0, &readings).unwrap();
    assert!(odo.residual > 0.05, "slip of 1 rad/s x 0.229 m shows: {}", odo.residual);
    // A robot with nothing sensed cannot be located.
    let none: Vec<_> =
        readings.iter().map(|r| wmr::model::WheelReading { phi_dot: None, ..*r }).collect();
    assert_eq!(
        fork.forward(0.0, &none).unwrap_err().to_string(),
        "the readings determine only 1 of the 2 velocity components the fixed wheels leave free at this steering configuration"
    );
}
