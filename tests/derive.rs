//! Every catalogue robot, derived at compile time, against the generic model: inverse
//! and forward kinematics agree within 1e-12 on 1000 random cases, the generated
//! inverse satisfies the no-slip equations, and generic wheel access works. The list
//! of robots comes from `robots/` (build.rs), so a new file is tested without edits.

mod common;

use wmr::model::{Model, Solution, WheelSolution};
use wmr::{Commands, Posture, Robot, Velocity, WheelCommand};

include!("common/catalogue.rs");

use wmr_sim::sim::Rng;

trait Range {
    fn range(&mut self, lo: f64, hi: f64) -> f64;
}

impl Range for Rng {
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

/// The derived solution as a model solution, to check it with the model's tools.
fn as_model_solution<R: Robot<Float = f64>>(sol: &wmr::Solution<R::Command, f64>) -> Solution {
    Solution {
        velocity: sol.velocity,
        wheels: sol
            .command
            .wheels()
            .map(|(name, command)| WheelSolution { name: name.to_string(), command })
            .collect(),
    }
}

fn close(a: f64, b: f64, size: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + size)
}

struct Agreement {
    robots: usize,
    /// Robots whose slipped readings left a residual (more independent readings than
    /// motions).
    slipping: Vec<String>,
    /// Robots whose odometry overflowed on huge readings.
    overflowed: usize,
}

impl Visit for Agreement {
    fn visit<R: Robot<Float = f64>>(&mut self, path: &str) {
        self.robots += 1;
        let model = Model::load(path).unwrap();
        assert_eq!(R::INFO.name, model.description.name);
        assert_eq!(R::INFO.robot_type, model.class.robot_type);
        assert_eq!(R::INFO.axle, model.class.axle);
        assert_eq!(R::INFO.wheels.len(), model.description.wheels.len());
        assert_eq!(R::INFO.tracking, model.plan.tracking);
        for (info, (w, plan)) in
            R::INFO.wheels.iter().zip(model.description.wheels.iter().zip(model.plan.wheels()))
        {
            assert_eq!(
                (info.name, info.kind, info.equations),
                (w.name.as_str(), w.kind(), plan.equations)
            );
        }
        let mut rng = Rng::new(0x5eed ^ path.len() as u64);
        let mut compared = 0;
        let mut slipped_residual: f64 = 0.0;
        for case in 0..1000 {
            let theta = rng.range(-7.0, 7.0);
            let p = Posture::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0), theta);
            let v = common::admissible(
                &model,
                theta,
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(-1.5, 1.5),
            );
            let mut angles = model.initial_angles();
            let mut sensed = R::Sensed::default();
            for (i, w) in model.description.wheels.iter().enumerate() {
                let a = match w.params {
                    wmr::model::KindParams::Castor { .. } => rng.range(-4.0, 4.0),
                    wmr::model::KindParams::Orientable { steering_range: Some((lo, hi)) } => {
                        rng.range(lo, hi)
                    }
                    wmr::model::KindParams::Orientable { steering_range: None } => {
                        rng.range(-4.0, 4.0)
                    }
                    _ => continue,
                };
                angles[i] = a;
                assert!(R::set_angle(&mut sensed, i, a));
            }
            let generic = model
                .inverse(&p, &v, &angles)
                .unwrap_or_else(|e| panic!("{path} case {case}: {e}"));
            let derived =
                R::inverse(&p, &v, &sensed).unwrap_or_else(|e| panic!("{path} case {case}: {e}"));
            let size = v.vx.abs() + v.vy.abs() + generic.velocity.omega.abs() * model.class.scale;
            assert!(
                close(derived.velocity.omega, generic.velocity.omega, generic.velocity.omega.abs()),
                "{path}: omega"
            );
            for (i, g) in generic.wheels.iter().enumerate() {
                let d = derived.command.wheel(i).unwrap();
                assert_eq!(d.kind(), g.command.kind());
                assert_eq!(
                    d.reorient(),
                    g.command.reorient(),
                    "{path} case {case} wheel {}",
                    g.name
                );
                let pairs = [
                    (Some(d.phi_dot()), Some(g.command.phi_dot())),
                    (d.beta(), g.command.beta()),
                    (d.beta_dot(), g.command.beta_dot()),
                    (d.roller_phi_dot(), g.command.roller_phi_dot()),
                ];
                for (a, b) in pairs {
                    match (a, b) {
                        (Some(a), Some(b)) => {
                            assert!(
                                close(a, b, b.abs() + size),
                                "{path} case {case} wheel {}: {a} vs {b}",
                                g.name
                            );
                            compared += 1;
                        }
                        (None, None) => {}
                        _ => panic!("{path}: field presence differs"),
                    }
                }
                assert_eq!(derived.command.wheel_named(&g.name), Some(d));
            }
            let as_model = as_model_solution::<R>(&derived);
            assert!(
                common::worst_residual(&model, &as_model, theta) < 1e-9,
                "{path} case {case}: no-slip"
            );

            let fk_d = R::forward(theta, &derived.command)
                .unwrap_or_else(|e| panic!("{path} case {case}: {e}"));
            let fk_g = model.forward(theta, &model.readings(&as_model)).unwrap();
            let (a, b) = (fk_d.velocity, fk_g.velocity);
            let fk_size = b.vx.abs() + b.vy.abs() + b.omega.abs() * model.class.scale;
            assert!(
                close(a.vx, b.vx, fk_size)
                    && close(a.vy, b.vy, fk_size)
                    && close(a.omega, b.omega, fk_size),
                "{path} case {case}: forward {a:?} vs {b:?}"
            );
            assert!(close(fk_d.residual, fk_g.residual, fk_size));
            // FK(IK(v)) = v for the generated pair alone, to the conditioning of the
            // readings (near-singular steering amplifies rounding; as in kinematics.rs).
            let w = derived.velocity;
            let err = (a.vx - w.vx).abs()
                + (a.vy - w.vy).abs()
                + (a.omega - w.omega).abs() * model.class.scale;
            assert!(err <= 1e-9 * (1e-12 + fk_size), "{path} case {case}: FK(IK) off by {err:e}");

            // Slipping readings: every reading off by up to 0.3, so the least squares
            // leaves a residual; derived and generic still agree on it and on the motion.
            let mut slipped = derived.command;
            for i in 0..R::INFO.wheels.len() {
                let mut n = || rng.range(-0.3, 0.3);
                let noisy = match slipped.wheel(i).unwrap() {
                    WheelCommand::Fixed(mut c) => {
                        c.phi_dot += n();
                        WheelCommand::Fixed(c)
                    }
                    WheelCommand::Orientable(mut c) => {
                        c.phi_dot += n();
                        c.beta += n();
                        WheelCommand::Orientable(c)
                    }
                    WheelCommand::Castor(mut c) => {
                        c.phi_dot += n();
                        c.beta += n();
                        c.beta_dot += n();
                        WheelCommand::Castor(c)
                    }
                    WheelCommand::Swedish(mut c) => {
                        c.phi_dot += n();
                        WheelCommand::Swedish(c)
                    }
                };
                assert!(slipped.set_wheel(i, noisy));
            }
            let fk_d = R::forward(theta, &slipped).unwrap();
            let fk_g = model.forward(
                theta,
                &model.readings(&as_model_solution::<R>(&wmr::Solution {
                    velocity: derived.velocity,
                    command: slipped,
                })),
            );
            let fk_g = fk_g.unwrap();
            let (a, b) = (fk_d.velocity, fk_g.velocity);
            let size = b.vx.abs() + b.vy.abs() + b.omega.abs() * model.class.scale;
            assert!(
                close(a.vx, b.vx, size) && close(a.vy, b.vy, size) && close(a.omega, b.omega, size),
                "{path} case {case}: slipped forward {a:?} vs {b:?}"
            );
            assert!(
                close(fk_d.residual, fk_g.residual, size),
                "{path} case {case}: residual {} vs {}",
                fk_d.residual,
                fk_g.residual
            );
            slipped_residual = slipped_residual.max(fk_g.residual);
        }
        assert!(compared >= 1000 * model.description.wheels.len(), "{path}");
        // Each input field alone NaN or infinite: the derived error is the generic one,
        // a finiteness error.
        let theta = 0.3;
        let v = common::admissible(&model, theta, 0.4, 0.2, 0.1);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for field in 0..6 {
                let mut p = Posture::new(0.1, 0.2, theta);
                let mut v = v;
                match field {
                    0 => p.x = bad,
                    1 => p.y = bad,
                    2 => p.theta = bad,
                    3 => v.vx = bad,
                    4 => v.vy = bad,
                    _ => v.omega = Some(bad),
                }
                let derived = R::inverse(&p, &v, &R::Sensed::default()).unwrap_err().to_string();
                let generic =
                    model.inverse(&p, &v, &model.initial_angles()).unwrap_err().to_string();
                assert_eq!(derived, generic, "{path}: field {field} = {bad}");
                assert!(derived.ends_with("is not a finite number"), "{path}: {derived}");
            }
        }
        // Finite but huge: wheel motions overflow, and the derived and generic errors agree.
        let huge = Velocity { vx: 1e308, vy: -1e308, omega: v.omega.map(|_| 1e308) };
        let p = Posture::new(0.1, 0.2, theta);
        let derived =
            R::inverse(&p, &huge, &R::Sensed::default()).map(|_| ()).map_err(|e| e.to_string());
        let generic = model
            .inverse(&p, &huge, &model.initial_angles())
            .map(|_| ())
            .map_err(|e| e.to_string());
        assert_eq!(derived, generic, "{path}: huge velocity");
        assert!(derived.is_err(), "{path}");
        // Huge readings: the odometry overflows in both, or in neither.
        let mut readings = R::Command::default();
        for i in 0..R::INFO.wheels.len() {
            let big = match readings.wheel(i).unwrap() {
                WheelCommand::Fixed(mut c) => {
                    c.phi_dot = 1e308;
                    WheelCommand::Fixed(c)
                }
                WheelCommand::Orientable(mut c) => {
                    c.phi_dot = -1e308;
                    WheelCommand::Orientable(c)
                }
                WheelCommand::Castor(mut c) => {
                    c.phi_dot = 1e308;
                    c.beta_dot = 1e308;
                    WheelCommand::Castor(c)
                }
                WheelCommand::Swedish(mut c) => {
                    c.phi_dot = -1e308;
                    WheelCommand::Swedish(c)
                }
            };
            assert!(readings.set_wheel(i, big));
        }
        let as_model = as_model_solution::<R>(&wmr::Solution {
            velocity: wmr::Rates::default(),
            command: readings,
        });
        let derived = R::forward(theta, &readings).map(|_| ()).map_err(|e| e.to_string());
        let generic =
            model.forward(theta, &model.readings(&as_model)).map(|_| ()).map_err(|e| e.to_string());
        assert_eq!(derived, generic, "{path}: huge readings");
        if derived.is_err() {
            self.overflowed += 1;
        }
        if slipped_residual > 1e-3 {
            self.slipping.push(model.description.name.clone());
        }
    }
}

#[test]
fn derived_controllers_agree_with_the_generic_model() {
    let mut a = Agreement { robots: 0, slipping: Vec::new(), overflowed: 0 };
    each(&mut a);
    // Each way the forward kinematics is generated met a real residual: folded constant
    // rows (mecanum), folded with steered driven wheels (forklift, swerve), the runtime's
    // least squares (car: its steered wheels are not driven).
    for name in ["mecanum", "forklift", "swerve", "car"] {
        assert!(a.slipping.iter().any(|n| n == name), "{name}: {:?}", a.slipping);
    }
    // Both outcomes of huge readings were compared: an overflow and a finite odometry.
    assert!(a.overflowed >= 1 && a.overflowed < a.robots, "{} overflowed", a.overflowed);
    let count =
        |d: &str| std::fs::read_dir(format!("{}/{d}", env!("CARGO_MANIFEST_DIR"))).unwrap().count();
    assert_eq!(a.robots, count("robots") + count("tests/robots"), "every description is derived");
}

mod forklift32 {
    /// The forklift in single precision.
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/forklift.yaml", float = "f32")]
    pub struct Forklift32;
}

mod forklift64 {
    /// The forklift in double precision.
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/forklift.yaml")]
    pub struct Forklift;
}

#[test]
fn f32_forklift_agrees_with_f64() {
    use forklift32::{Forklift32, Forklift32Sensed};
    use forklift64::{Forklift, ForkliftSensed};
    let mut rng = Rng::new(32);
    for _ in 0..1000 {
        let (theta, vx, vy) = (rng.range(-3.0, 3.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        let a = Forklift::inverse(
            &Posture::new(0.0, 0.0, theta),
            &Velocity::linear(vx, vy),
            &ForkliftSensed::default(),
        )
        .unwrap();
        let b = Forklift32::inverse(
            &Posture::new(0.0, 0.0, theta as f32),
            &Velocity::linear(vx as f32, vy as f32),
            &Forklift32Sensed::default(),
        )
        .unwrap();
        // beta = atan of a ratio: ill-conditioned where the wheel speed is near zero.
        let speed = a.command.steer.phi_dot.abs() * 0.19;
        if speed < 1e-2 {
            continue;
        }
        let pairs = [
            (a.velocity.omega, b.velocity.omega as f64),
            (a.command.left.phi_dot, b.command.left.phi_dot as f64),
            (a.command.right.phi_dot, b.command.right.phi_dot as f64),
            (a.command.steer.phi_dot, b.command.steer.phi_dot as f64),
            (a.command.steer.beta, b.command.steer.beta as f64),
        ];
        for (x, y) in pairs {
            assert!((x - y).abs() <= 1e-5 * (1.0 + x.abs()), "{x} vs {y}");
        }
        // The folded odometry in single precision reads the f32 command back.
        let fa = Forklift::forward(theta, &a.command).unwrap();
        let fb = Forklift32::forward(theta as f32, &b.command).unwrap();
        let back = [(fa.velocity.vx, vx), (fa.velocity.vy, vy)];
        for ((x, v), y) in back.into_iter().zip([fb.velocity.vx, fb.velocity.vy]) {
            assert!((x - v).abs() < 1e-9 && (x - y as f64).abs() <= 1e-5, "{x} {v} {y}");
        }
        assert!((fa.velocity.omega - fb.velocity.omega as f64).abs() <= 1e-5);
        assert!(fb.residual < 1e-5, "{}", fb.residual);
    }
}

#[test]
fn the_issue_example_compiles_and_runs() -> Result<(), Box<dyn std::error::Error>> {
    use forklift64::{Forklift, ForkliftSensed};
    let sensed = ForkliftSensed::default();
    let sol =
        Forklift::inverse(&Posture::new(0.0, 0.0, 0.3), &Velocity::linear(0.2, 0.5), &sensed)?;
    let steer_angle = sol.command.steer.beta;
    // Eq. (41): beta3 = atan((l3 - e)(vx c + vy s) / (e (-vx s + vy c))).
    let (s, c) = 0.3f64.sin_cos();
    let expected = ((2.70 - 1.45) * (0.2 * c + 0.5 * s) / (1.45 * (-0.2 * s + 0.5 * c))).atan();
    assert!((steer_angle - expected).abs() < 1e-12);
    assert_eq!(sol.command.wheel_named("steer").and_then(|w| w.beta()), Some(steer_angle));
    use wmr::Equation::{E15, E16, E43};
    assert_eq!(Forklift::INFO.wheels[2].equations, &[E15, E16, E43]);
    Ok(())
}

#[test]
fn forklift_at_b_zero_takes_the_nearer_quarter_turn() {
    // Straight along X in R (b = 0 in eq. 43): both +/-pi/2 are reachable, with opposite
    // wheel speeds; the one nearer the previous angle is kept, as the generic model does.
    use forklift64::{Forklift, ForkliftSensed};
    use std::f64::consts::FRAC_PI_2;
    let model = Model::load("robots/forklift.yaml").unwrap();
    let (p, v) = (Posture::new(0.0, 0.0, 0.0), Velocity::linear(1.0, 0.0));
    for (previous, expected) in [(0.5, FRAC_PI_2), (-0.5, -FRAC_PI_2)] {
        let derived = Forklift::inverse(&p, &v, &ForkliftSensed { steer: previous }).unwrap();
        let steer = derived.command.steer;
        assert!((steer.beta - expected).abs() < 1e-15 && !steer.reorient, "{steer:?}");
        let mut angles = model.initial_angles();
        angles[2] = previous;
        // The file places the steer wheel in polar form (x = 2.7 cos(-pi/2) ~ 1.7e-16 m
        // in the model; exactly 0 after folding), so the angles agree to rounding.
        let generic = model.inverse(&p, &v, &angles).unwrap();
        assert!((generic.wheels[2].command.beta().unwrap() - steer.beta).abs() < 1e-12);
        assert!((generic.wheels[2].command.phi_dot() - steer.phi_dot).abs() < 1e-12);
        // The contact point moves at (-a, b) = (-0.862, 0) m/s (eq. 7): |phi_dot| = 0.862 / r3.
        assert!((steer.phi_dot.abs() - (2.70 - 1.45) / 1.45 / 0.19).abs() < 1e-12);
    }
}

#[test]
fn solution_serializes_like_wmr_ik() {
    use forklift64::{Forklift, ForkliftSensed};
    let p = Posture::new(1.0, 2.0, 0.3);
    let v = Velocity::linear(0.2, 0.5);
    let derived = Forklift::inverse(&p, &v, &ForkliftSensed::default()).unwrap();
    let model = Model::load("robots/forklift.yaml").unwrap();
    let generic = model.inverse(&p, &v, &model.initial_angles()).unwrap();
    let a = serde_json::to_value(derived).unwrap();
    let b = serde_json::to_value(&generic).unwrap();
    assert_eq!(a["wheels"][0]["name"], "left");
    assert_eq!(
        a.as_object().map(|o| o.keys().cloned().collect::<Vec<_>>()),
        b.as_object().map(|o| o.keys().cloned().collect())
    );
    for i in 0..3 {
        let (x, y) = (&a["wheels"][i], &b["wheels"][i]);
        assert_eq!(
            x.as_object().unwrap().keys().collect::<Vec<_>>(),
            y.as_object().unwrap().keys().collect::<Vec<_>>()
        );
        assert!((x["phi_dot"].as_f64().unwrap() - y["phi_dot"].as_f64().unwrap()).abs() < 1e-12);
    }
}

#[test]
fn non_finite_inputs_are_errors() {
    use forklift64::{Forklift, ForkliftSensed};
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for x in bad {
        assert!(
            Forklift::inverse(
                &Posture::new(x, 0.0, 0.0),
                &Velocity::linear(1.0, 0.0),
                &ForkliftSensed::default()
            )
            .is_err()
        );
        assert!(
            Forklift::inverse(
                &Posture::new(0.0, 0.0, 0.0),
                &Velocity::linear(1.0, x),
                &ForkliftSensed::default()
            )
            .is_err()
        );
        assert!(
            Forklift::inverse(
                &Posture::new(0.0, 0.0, 0.0),
                &Velocity::linear(1.0, 0.0),
                &ForkliftSensed { steer: x }
            )
            .is_err()
        );
        // A given omega the fixed wheels would complete anyway (eq. 12) is still checked.
        let model = Model::load("robots/forklift.yaml").unwrap();
        let (p, v) = (Posture::new(0.0, 0.0, 0.0), Velocity::new(1.0, 0.0, x));
        let derived = Forklift::inverse(&p, &v, &ForkliftSensed::default()).unwrap_err();
        assert_eq!(derived.to_string(), "velocity omega is not a finite number");
        let generic = model.inverse(&p, &v, &model.initial_angles()).unwrap_err();
        assert_eq!(generic.to_string(), derived.to_string());
        let mut c = Forklift::inverse(
            &Posture::new(0.0, 0.0, 0.0),
            &Velocity::linear(1.0, 0.5),
            &ForkliftSensed::default(),
        )
        .unwrap()
        .command;
        c.left.phi_dot = x;
        assert_eq!(
            Forklift::forward(0.0, &c).unwrap_err(),
            wmr::FkError::NonFinite("a wheel reading")
        );
        assert_eq!(Forklift::forward(x, &c).unwrap_err(), wmr::FkError::NonFinite("heading theta"));
    }
    let huge = Forklift::inverse(
        &Posture::new(0.0, 0.0, 0.0),
        &Velocity::linear(1e308, 1e308),
        &ForkliftSensed::default(),
    );
    assert!(huge.is_err());
}

#[test]
fn limits_reach_the_derived_controller() {
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/car.yaml")]
    struct Car;
    let model = Model::load("robots/car.yaml").unwrap();
    assert_eq!(Car::INFO.limits, model.description.limits);
    assert_eq!(Car::INFO.limits.wheel_speed, Some(30.0));
    assert_eq!(wmr::Kinematics::limits(&Car).timeout, Some(0.2));
}

// A user who renamed the dependency points the derive at it (as serde's `crate`).
extern crate wmr as renamed_wmr;

mod renamed {
    /// The forklift, derived through the renamed crate.
    #[derive(renamed_wmr::WmrController)]
    #[wmr(path = "robots/forklift.yaml", crate = "renamed_wmr")]
    pub struct Fork;
}

#[test]
fn the_crate_attribute_names_a_renamed_dependency() {
    use renamed::{Fork, ForkSensed};
    let sol = Fork::inverse(
        &Posture::new(0.0, 0.0, 0.3),
        &Velocity::linear(0.2, 0.5),
        &ForkSensed::default(),
    )
    .unwrap();
    // Eq. (39): omega = -(vx c + vy s) / e with e = 1.45 m.
    let (s, c) = 0.3f64.sin_cos();
    assert!((sol.velocity.omega + (0.2 * c + 0.5 * s) / 1.45).abs() < 1e-15);
    // The expansion names the runtime only through the given path.
    let input: proc_macro2::TokenStream =
        "#[wmr(path = \"robots/forklift.yaml\", crate = \"renamed_wmr\")] pub struct Fork;"
            .parse()
            .unwrap();
    let out =
        wmr_codegen::derive(input, std::path::Path::new(env!("CARGO_MANIFEST_DIR"))).to_string();
    assert!(out.contains("renamed_wmr :: __private ::"), "{out}");
    assert!(!out.contains(":: wmr ::"), "{out}");
}
