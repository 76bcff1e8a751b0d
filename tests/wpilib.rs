//! What WPILib users rely on, for every layout (issue 14, part 3): the discretized
//! twist (`ChassisSpeeds.discretize`) against WPILib's own test and the exponential map,
//! and its closed-loop effect; cosine scaling (`SwerveModuleState.cosineScale`) against
//! WPILib's vectors and the no-slip rolling row.

mod common;

use std::f64::consts::PI;
use wmr::control::{arc_step, body_velocity, cosine_scale, discretize};
use wmr::model::Model;
use wmr::model::constraints::{Motion, residual_scale, residuals};
use wmr::{
    ControlError, Controller, Kinematics, Posture, Reference, Sample, WheelCommand, WheelKind,
};
use wmr_sim::sim::{Actuators, Plant, Rng, run};

fn robot(name: &str) -> Model {
    common::catalogue().into_iter().find(|(_, m)| m.description.name == name).unwrap().1
}

/// WPILib's `ChassisSpeedsTest.testDiscretize`: the target (1, 0, 0.5) discretized over
/// 1 s, its twist times dt = 0.01 applied by the exponential map 100 times, ends at
/// x = 1, y = 0, theta = 0.5 within 1e-9.
#[test]
fn wpilib_discretize_vector() {
    let (duration, dt): (f64, f64) = (1.0, 0.01);
    let speeds: [f64; 3] = discretize([1.0, 0.0, 0.5], duration);
    let mut pose = Posture::new(0.0, 0.0, 0.0);
    for _ in 0..100 {
        pose = arc_step(&pose, speeds, dt);
    }
    assert!((pose.x - 1.0).abs() < 1e-9, "{pose:?}");
    assert!(pose.y.abs() < 1e-9, "{pose:?}");
    assert!((pose.theta - 0.5).abs() < 1e-9, "{pose:?}");
    // Without discretizing, the arc of (1, 0, 0.5) ends elsewhere: at (2 sin(0.25)^2 /
    // 0.5, ...) across, 0.247 m off.
    let mut plain = Posture::new(0.0, 0.0, 0.0);
    for _ in 0..100 {
        plain = arc_step(&plain, [1.0, 0.0, 0.5], dt);
    }
    assert!((plain.y - (1.0 - 0.5f64.cos()) / 0.5).abs() < 1e-12, "{plain:?}");
}

/// The defining property, over random twists and steps: the exponential of the
/// discretized twist over dt is the pose (u dt, v dt, w dt) that the velocity (u, v)
/// held in the robot's frame at the start, turning by w dt, reaches; and it is the
/// identity without rotation. Turns of a whole revolution (no twist reaches them) and
/// bad steps are returned as they are.
#[test]
fn the_discretized_arc_reaches_the_commanded_pose() {
    let mut rng = Rng::new(14);
    for _ in 0..10_000 {
        let twist = [3.0 * rng.normal(), 3.0 * rng.normal(), 4.0 * rng.normal()];
        let dt = 0.001 + 0.5 * rng.uniform();
        let p = arc_step(&Posture::new(0.0, 0.0, 0.0), discretize(twist, dt), dt);
        let want = [twist[0] * dt, twist[1] * dt, twist[2] * dt];
        let scale = 1.0 + want[0].abs() + want[1].abs();
        for (got, want) in [p.x, p.y, p.theta].iter().zip(want) {
            assert!((got - want).abs() < 1e-12 * scale, "{twist:?} dt {dt}: {p:?}");
        }
        let straight = [twist[0], twist[1], 0.0];
        assert_eq!(discretize(straight, dt), straight);
    }
    let turn = [1.0, 2.0, 2.0 * PI];
    assert_eq!(discretize(turn, 1.0), turn);
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(discretize([1.0, 0.0, 0.5], dt), [1.0, 0.0, 0.5]);
    }
}

/// A field-relative constant velocity with the robot turning: x = v t, theta = w t.
struct Spin {
    v: f64,
    w: f64,
}

impl Reference<f64> for Spin {
    fn sample(&self, t: f64) -> Sample {
        Sample {
            x: self.v * t,
            y: 0.0,
            theta: self.w * t,
            vx: self.v,
            vy: 0.0,
            omega: self.w,
            chi: 0.0,
            v_t: self.v,
            w_t: 0.0,
            kappa: 0.0,
            hold: false,
        }
    }
    fn duration(&self) -> f64 {
        20.0
    }
}

/// The controller's option on a swerve drive translating at 1 m/s while turning at
/// 2 rad/s, sampled at 20 ms with ideal wheels: each held step the wheels drive an arc,
/// which leaves the robot behind its straight-line command by v w T / 2 across it
/// (0.02 m/s), so the loop settles at e = v w T / (2 a) = 1 cm at a = 2 1/s (measured
/// 1.00002 cm). The discretized command reaches the commanded posture over every step:
/// the error goes to rounding (4e-15 m measured). Its output velocity, held along the arc, reaches p + pdot_control dt.
#[test]
fn discretizing_removes_the_skew_of_translating_while_turning() {
    let m = robot("swerve");
    let (v, w, a, dt) = (1.0, 2.0, 2.0, 0.02);
    let r = Spin { v, w };
    let mut ends = Vec::new();
    for discretized in [false, true] {
        let mut ctrl = Controller::new(&m, &[a], dt).unwrap();
        if discretized {
            ctrl = ctrl.with_discretization().unwrap();
        }
        let mut plant = Plant::new(&m, Actuators::IDEAL, Posture::new(0.0, 0.0, 0.0));
        let trace = run(&mut ctrl, &mut plant, &r, 20.0, 1, |_| {}).unwrap();
        let last = trace.records.last().unwrap();
        ends.push(last.errors[0].hypot(last.errors[1]));
    }
    let skew = v * w * dt / (2.0 * a);
    assert!((ends[0] / skew - 1.0).abs() < 0.01, "plain {} against {skew}", ends[0]);
    assert!(ends[1] < 1e-9, "discretized {}", ends[1]);

    // One step: the velocity the controller outputs, held along the arc, reaches the
    // posture the control velocity (5), constant in G, reaches.
    let mut ctrl = Controller::new(&m, &[a], dt).unwrap().with_discretization().unwrap();
    let p = Posture::new(0.3, -0.2, 0.7);
    let s = r.sample(1.0);
    let out = ctrl.step(&s, &p, &[]).unwrap().velocity;
    let control = [
        s.vx + a * (s.x - p.x),
        s.vy + a * (s.y - p.y),
        s.omega + a * wmr::reference::wrap(s.theta - p.theta),
    ];
    let end = arc_step(&p, body_velocity(&out, p.theta), dt);
    let want = [p.x + control[0] * dt, p.y + control[1] * dt, p.theta + control[2] * dt];
    for (got, want) in [end.x, end.y, end.theta].iter().zip(want) {
        assert!((got - want).abs() < 1e-12, "{end:?} against {want:?}");
    }
    // A restricted robot's twist is tied to its fixed wheels: refused, with the reason.
    let fork = robot("forklift");
    let e = Controller::new(&fork, &[1.0], dt).unwrap().with_discretization().unwrap_err();
    assert!(matches!(e, ControlError::Unsupported(_)) && e.to_string().contains("full"));
}

/// WPILib's `SwerveModuleStateTest.testCosineScale`: a module asked for 2 m/s (and
/// -2 m/s) at 45 degrees, sensed at 0, 45, -45, 135, -135 and 180 degrees, drives at
/// sqrt(2), 2, 0, 0, -2, -sqrt(2) (negated for -2).
#[test]
fn wpilib_cosine_scale_vector() {
    let deg = |d: f64| d.to_radians();
    let r2 = 2f64.sqrt();
    for (sensed, factor) in [
        (0.0, r2 / 2.0),
        (45.0, 1.0),
        (-45.0, 0.0),
        (135.0, 0.0),
        (-135.0, -1.0),
        (180.0, -r2 / 2.0),
    ] {
        for speed in [2.0, -2.0] {
            let scaled = speed * cosine_scale(deg(45.0), deg(sensed));
            assert!((scaled - speed * factor).abs() < 1e-9, "{speed} at {sensed}: {scaled}");
        }
    }
}

/// The controller's option on every robot with orientable wheels: each orientable
/// wheel sensed off its kinematic angle drives at the kinematic rate times the cosine,
/// which is the no-slip rolling row (eq. 2) solved at the sensed angle: the commanded
/// contact velocity projected on the wheel's actual plane. Other wheels, and wheels
/// without a sensed angle, are not scaled; a sensed angle that is not finite is refused.
#[test]
fn cosine_scaling_projects_the_contact_velocity_on_the_sensed_plane() {
    let mut rng = Rng::new(5);
    let mut seen = 0;
    for (path, m) in common::catalogue() {
        let orientable: Vec<usize> = (0..m.description.wheels.len())
            .filter(|&i| m.wheel(i).kind == WheelKind::Orientable)
            .collect();
        if orientable.is_empty() {
            continue;
        }
        seen += 1;
        let r = Spin { v: 0.4, w: 0.3 };
        let s = r.sample(2.0);
        let p = Posture::new(s.x + 0.05, s.y - 0.03, common::start_heading(&m, &s) + 0.02);
        let mut plain = Controller::new(&m, &[1.0], 1e-3).unwrap();
        let mut scaled = plain.clone().with_cosine_scaling();
        let mut sensed = common::angles(&m, 0.3);
        let reference = plain.step(&s, &p, &sensed).unwrap();
        let (kin, velocity): (Vec<WheelCommand>, _) =
            (reference.wheels.to_vec(), reference.velocity);
        for &i in &orientable {
            sensed[i] = kin[i].beta().unwrap() + 0.6 * rng.normal();
        }
        let out = scaled.step(&s, &p, &sensed).unwrap();
        assert_eq!(out.velocity, velocity);
        let eta = body_velocity(&velocity, p.theta);
        for (i, (k, c)) in kin.iter().zip(out.wheels).enumerate() {
            if !orientable.contains(&i) {
                assert_eq!(k, c, "{}: wheel {i}", path.display());
                continue;
            }
            let factor = (k.beta().unwrap() - sensed[i]).cos();
            assert!((c.phi_dot() - factor * k.phi_dot()).abs() <= 1e-12 * k.phi_dot().abs());
            assert_eq!(c.beta(), k.beta(), "the angle is the kinematic one");
            let wheel = &m.description.wheels[i];
            let motion = Motion { phi_dot: c.phi_dot(), beta: sensed[i], ..Motion::default() };
            let rolling = residuals(wheel, eta, &motion)[1];
            assert!(
                rolling.abs() <= 1e-12 * residual_scale(wheel, eta, &motion).max(1e-300),
                "{}: wheel {i}: rolling residual {rolling}",
                path.display()
            );
        }
        // No sensed angles: nothing to scale by.
        let fresh = Controller::new(&m, &[1.0], 1e-3).unwrap();
        let unscaled = fresh.clone().step(&s, &p, &[]).unwrap().wheels.to_vec();
        let mut fresh = fresh.with_cosine_scaling();
        assert_eq!(fresh.step(&s, &p, &[]).unwrap().wheels, &unscaled[..]);
        let mut bad = sensed.clone();
        bad[orientable[0]] = f64::NAN;
        let e = scaled.step(&s, &p, &bad).unwrap_err();
        assert_eq!(e, ControlError::NonFinite("a sensed steering angle"));
    }
    assert!(seen >= 5, "{seen} robots with orientable wheels");
}
