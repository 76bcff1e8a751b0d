//! Safe commands for every catalogue robot: limits that keep the path (and the no-slip
//! equations), acceleration and steering-rate limits step to step, steering that stays
//! in its range and never jumps a turn, timeouts (of the reference and of the posture)
//! that stop within the deceleration limit, halts, validated limits and times, and
//! injected faults that never reach a wheel (issue 17's findings, one test each).

mod common;

use std::f64::consts::FRAC_PI_2;
use wmr::safety::Inputs;
use wmr::{Circle, Controller, Limits, Posture, Reference, Safe, Status, WheelCommand};
use wmr_sim::sim::{Actuators, Plant, Rng};

const DT: f64 = 1e-3;

fn limits() -> Limits {
    Limits {
        wheel_speed: Some(4.0),
        wheel_acceleration: Some(20.0),
        steering_rate: Some(2.0),
        linear_speed: Some(0.4),
        angular_speed: Some(0.6),
        linear_acceleration: Some(1.0),
        angular_acceleration: Some(2.0),
        linear_jerk: None,
        angular_jerk: None,
        timeout: Some(0.1),
    }
}

fn body(v: &wmr::Rates, theta: f64) -> [f64; 3] {
    let (s, c) = theta.sin_cos();
    [v.vx * c + v.vy * s, -v.vx * s + v.vy * c, v.omega]
}

/// On every robot, a fast reference is tracked in closed loop behind the limits: every
/// command keeps the no-slip equations, the speed limits, the steering ranges, and the
/// acceleration and steering-rate limits from one step to the next.
#[test]
fn limits_hold_and_keep_the_no_slip_equations() {
    let l = limits();
    // A polyline whose corner asks every steered wheel to turn at once.
    let corner = wmr::Polyline { points: vec![[3.0, 0.0], [3.0, 1.5], [0.0, 1.5]], speed: 1.0 };
    for (path, m) in common::catalogue() {
        // A car's steering range bounds its curvature (the car turns no tighter than
        // 4.5 m): its circle is wider and its poles gentler.
        let car_like =
            m.class.robot_type == wmr::RobotType::Type4 && m.class.axle == wmr::AxleCase::OnAxle;
        let (radius, a) = if car_like { (6.0, 0.5) } else { (3.0, 1.0) };
        let circle = Circle { cx: 0.0, cy: 0.0, radius, speed: 1.5, phase: 0.0 };
        for (which, r) in [("circle", &circle as &dyn Reference<f64>), ("corner", &corner)] {
            let s0 = r.sample(0.0);
            let start = Posture::new(s0.x + 0.2, s0.y, common::start_heading(&m, &s0));
            let mut safe = Safe::new(Controller::new(&m, &[a], DT).unwrap(), Some(l)).unwrap();
            let mut plant = Plant::new(&m, Actuators::IDEAL, start);
            let n = m.description.wheels.len();
            let mut prev: Vec<WheelCommand> = plant.wheels().to_vec();
            let mut prev_body = [0.0f64; 3];
            let mut scaled = 0;
            let mut angles = [0.0; 16];
            for k in 0..4000 {
                plant.measured_angles(&mut angles[..n]);
                let p = plant.posture;
                let s = r.sample(k as f64 * DT);
                let out = safe
                    .step(Inputs { sensed: &angles[..n], ..Inputs::new(Some(&s), &p) })
                    .unwrap();
                let eta = body(&out.velocity, p.theta);
                if matches!(out.status, Status::Scaled(_)) {
                    scaled += 1;
                }
                let what = format!("{} {which} step {k} {:?}", path.display(), out.status);
                assert!(out.wheels.iter().all(|w| w.is_finite()), "{what}");
                let rate_limited = out.wheels.iter().zip(&prev).any(|(w, q)| match (w, q) {
                    (WheelCommand::Orientable(a), WheelCommand::Orientable(b)) => {
                        (a.beta - b.beta).abs() >= 2.0 * DT - 1e-12
                    }
                    _ => false,
                });
                if !rate_limited {
                    // Steering at its angle: the command is exact kinematics.
                    assert!(
                        common::no_slip(&m, out.wheels, eta) < 1e-9,
                        "{what}: no-slip {}",
                        common::no_slip(&m, out.wheels, eta)
                    );
                }
                assert!(
                    eta[0].hypot(eta[1]) <= 0.4 + 1e-9 && eta[2].abs() <= 0.6 + 1e-9,
                    "{what}: {eta:?}"
                );
                // A castor's rotation follows its swing, which no scale undoes: where a
                // driven castor reaches its speed limit while braking, the speed limit
                // wins and the robot brakes harder (documented); every other step keeps
                // the acceleration limits.
                let castor_at_limit = out.status == Status::Decelerating
                    && out.wheels.iter().zip(&m.description.wheels).any(|(w, d)| {
                        d.driven
                            && matches!(w, WheelCommand::Castor(_))
                            && w.phi_dot().abs() >= 4.0 - 1e-9
                    });
                let slowing = eta[0].hypot(eta[1]) <= prev_body[0].hypot(prev_body[1])
                    && eta[2].abs() <= prev_body[2].abs();
                assert!(
                    castor_at_limit && slowing
                        || (eta[0] - prev_body[0]).hypot(eta[1] - prev_body[1]) <= 1.0 * DT + 1e-9
                            && (eta[2] - prev_body[2]).abs() <= 2.0 * DT + 1e-9,
                    "{what}: acceleration"
                );
                for (i, (w, q)) in out.wheels.iter().zip(&prev).enumerate() {
                    if m.description.wheels[i].driven {
                        assert!(w.phi_dot().abs() <= 4.0 + 1e-9, "{what}: wheel speed");
                        // A castor's acceleration limit is soft (its swing), the others
                        // hard.
                        let castor = matches!(w, WheelCommand::Castor(_));
                        assert!(
                            castor || (w.phi_dot() - q.phi_dot()).abs() <= 20.0 * DT + 1e-9,
                            "{what}: wheel acceleration"
                        );
                    }
                    if let (WheelCommand::Orientable(a), WheelCommand::Orientable(b)) = (w, q) {
                        assert!(
                            (a.beta - b.beta).abs() <= 2.0 * DT + 1e-9,
                            "{what}: steering rate"
                        );
                        let range = wmr::Kinematics::wheel(&m, i).steering_range;
                        assert!(
                            !a.reorient
                                && range.is_none_or(|(lo, hi)| lo <= a.beta && a.beta <= hi),
                            "{what}: wheel {i} at {} outside {range:?}",
                            a.beta
                        );
                    }
                }
                prev = out.wheels.to_vec();
                prev_body = eta;
                plant.step(&prev, DT).unwrap();
            }
            if which == "circle" {
                assert!(
                    scaled > 100,
                    "{}: the limits were exercised ({scaled} scaled steps)",
                    path.display()
                );
            }
        }
    }
}

/// Asked to turn faster than they may, the forklift and a mecanum robot slow down on
/// the commanded path: the executed curvature omega / v is the commanded one.
#[test]
fn scaling_keeps_the_curvature() {
    for name in ["forklift", "mecanum"] {
        let (_, m) =
            common::catalogue().into_iter().find(|(_, m)| m.description.name == name).unwrap();
        let tight = Limits { angular_speed: Some(0.2), wheel_speed: Some(3.0), ..Limits::NONE };
        let r = Circle { cx: 0.0, cy: 0.0, radius: 1.0, speed: 1.0, phase: 0.0 };
        let s0 = r.sample(0.0);
        let p = Posture::new(s0.x, s0.y, common::start_heading(&m, &s0));
        let mut free = Controller::new(&m, &[1.0], DT).unwrap();
        let want = free.step(&s0, &p, &[]).unwrap().velocity;
        let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(tight)).unwrap();
        let out = safe.step(Inputs::new(Some(&s0), &p)).unwrap();
        let Status::Scaled(s) = out.status else { panic!("{name}: {:?}", out.status) };
        assert!(s < 1.0, "{name}: {s}");
        let (a, b) = (body(&want, p.theta), body(&out.velocity, p.theta));
        let kappa = |e: [f64; 3]| e[2] / e[0].hypot(e[1]);
        assert!((kappa(a) - kappa(b)).abs() < 1e-12 * kappa(a).abs().max(1.0), "{name}: curvature");
        assert!((a[0].atan2(a[1]) - b[0].atan2(b[1])).abs() < 1e-12, "{name}: direction");
        assert!(b[2].abs() <= 0.2 + 1e-12);
    }
}

/// A stale reference stops the robot within its deceleration limit: the speed falls by
/// at most a dt per step and reaches zero in v / a.
#[test]
fn timeout_stops_within_the_deceleration_limit() {
    let (_, m) = common::catalogue()
        .into_iter()
        .find(|(_, m)| m.description.name == "differential_drive_ahead")
        .unwrap();
    let l = Limits { linear_acceleration: Some(0.5), timeout: Some(0.1), ..Limits::NONE };
    let r = wmr::Line { x0: 0.0, y0: 0.0, heading: 0.0, speed: 0.4, duration: 100.0 };
    let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l)).unwrap();
    let mut plant = Plant::new(&m, Actuators::IDEAL, Posture::new(0.0, 0.0, 0.0));
    for k in 0..3000 {
        let (s, p) = (r.sample(k as f64 * DT), plant.posture);
        let w = safe.step(Inputs::new(Some(&s), &p)).unwrap().wheels.to_vec();
        plant.step(&w, DT).unwrap();
    }
    let (s, p) = (r.sample(3.0), plant.posture);
    let last = safe.step(Inputs::new(Some(&s), &p)).unwrap().velocity;
    let mut speed = last.vx.hypot(last.vy);
    let v0 = speed;
    let start = plant.posture;
    let mut steps = 0;
    for k in 0..2000 {
        let p = plant.posture;
        let out =
            safe.step(Inputs { reference_age: 0.2 + k as f64 * DT, ..Inputs::new(Some(&s), &p) });
        let out = out.unwrap();
        assert_eq!(out.status, Status::Decelerating);
        let v = out.velocity.vx.hypot(out.velocity.vy);
        assert!(speed - v <= 0.5 * DT + 1e-9 && v <= speed + 1e-12, "step {k}: {speed} -> {v}");
        speed = v;
        let w = out.wheels.to_vec();
        plant.step(&w, DT).unwrap();
        if v == 0.0 {
            steps = k;
            break;
        }
    }
    assert!(
        (steps as f64 * DT - v0 / 0.5).abs() < 3.0 * DT,
        "stopped after {steps} steps from {v0} m/s"
    );
    let d = (plant.posture.x - start.x).hypot(plant.posture.y - start.y);
    assert!((d - v0 * v0 / (2.0 * 0.5)).abs() < 2e-3, "braking distance {d}");
    assert!(safe.is_halted());
}

/// A halt commands every driven wheel to zero and holds the steering.
#[test]
fn halt_zeroes_every_driven_wheel() {
    for (path, m) in common::catalogue() {
        let r = Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.5, phase: 0.0 };
        let s0 = r.sample(0.0);
        let p = Posture::new(s0.x, s0.y, common::start_heading(&m, &s0));
        let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), None).unwrap();
        let out = safe.step(Inputs::new(Some(&s0), &p)).unwrap();
        let before: Vec<Option<f64>> = out.wheels.iter().map(|w| w.beta()).collect();
        let out = safe.halt();
        assert_eq!(out.status, Status::Halted);
        for (w, b) in out.wheels.iter().zip(&before) {
            assert_eq!(w.phi_dot(), 0.0, "{}", path.display());
            assert_eq!(w.beta_dot().unwrap_or(0.0), 0.0);
            if matches!(w, WheelCommand::Orientable(_)) {
                assert_eq!(w.beta(), *b, "{}: steering held", path.display());
            }
        }
    }
}

/// 10 000 closed-loop steps of the forklift with NaN, infinite and stale inputs at
/// random steps: no command is ever non-finite, each fault halts the wheels, and
/// tracking resumes after.
#[test]
fn injected_faults_never_reach_a_wheel() {
    let (_, m) =
        common::catalogue().into_iter().find(|(_, m)| m.description.name == "forklift").unwrap();
    let r = Circle { cx: 0.0, cy: 0.0, radius: 4.0, speed: 0.5, phase: -FRAC_PI_2 };
    let start = Posture::new(0.0, -4.0, -FRAC_PI_2);
    let l = Limits { timeout: Some(0.05), linear_acceleration: Some(2.0), ..Limits::NONE };
    let mut safe = Safe::new(Controller::new(&m, &[2.0], DT).unwrap(), Some(l)).unwrap();
    let mut plant = Plant::new(&m, Actuators::IDEAL, start);
    let mut rng = Rng::new(2024);
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let (mut faults, mut stale) = (0, 0);
    for k in 0..10_000 {
        let t = k as f64 * DT;
        let mut s = r.sample(t);
        let mut p = plant.posture;
        let mut age = 0.0;
        let roll = rng.uniform();
        let faulty = k < 5000 && roll < 0.02;
        if faulty {
            let x = bad[(rng.uniform() * 3.0) as usize % 3];
            match (rng.uniform() * 4.0) as usize {
                0 => s.x = x,
                1 => s.vy = x,
                2 => p.theta = x,
                _ => age = if x.is_nan() { x } else { 1.0 },
            }
        }
        let out = safe.step(Inputs { reference_age: age, ..Inputs::new(Some(&s), &p) });
        if age.is_nan() {
            // Not an age: refused, nothing commanded; the loop halts.
            assert!(out.is_err(), "step {k}");
            let w = safe.halt().wheels.to_vec();
            faults += 1;
            plant.step(&w, DT).unwrap();
            continue;
        }
        let out = out.unwrap();
        assert!(out.wheels.iter().all(|w| w.is_finite()), "step {k}");
        match out.status {
            Status::Fault(_) => {
                faults += 1;
                assert!(out.wheels.iter().all(|w| w.phi_dot() == 0.0), "a fault halts every wheel");
            }
            Status::Decelerating => stale += 1,
            _ => assert!(
                !faulty || age == 0.0 && s.x.is_finite() && s.vy.is_finite() && p.theta.is_finite(),
                "step {k}"
            ),
        }
        let w = out.wheels.to_vec();
        plant.step(&w, DT).unwrap();
    }
    assert!(faults > 50 && stale > 10, "{faults} faults, {stale} stale");
    let s = r.sample(10_000.0 * DT);
    let e = (s.x - plant.posture.x).hypot(s.y - plant.posture.y);
    assert!(e < 0.01, "tracking resumed: error {e} m after the faults stopped");
}

/// Jerk limits bound the change of acceleration from step to step while tracking; they
/// are soft (they yield to the hard speed and acceleration limits), so the robot keeps
/// tracking instead of braking.
#[test]
fn jerk_limits_hold() {
    for name in ["mecanum", "forklift", "swerve"] {
        let (_, m) =
            common::catalogue().into_iter().find(|(_, m)| m.description.name == name).unwrap();
        let l = Limits {
            linear_jerk: Some(5.0),
            angular_jerk: Some(10.0),
            linear_acceleration: Some(2.0),
            ..Limits::NONE
        };
        let r = Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.8, phase: 0.0 };
        let s0 = r.sample(0.0);
        let start = Posture::new(s0.x + 0.3, s0.y, common::start_heading(&m, &s0));
        let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l)).unwrap();
        let mut plant = Plant::new(&m, Actuators::IDEAL, start);
        let mut history: Vec<[f64; 3]> = Vec::new();
        for k in 0..5000 {
            let p = plant.posture;
            let s = r.sample(k as f64 * DT);
            let out = safe.step(Inputs::new(Some(&s), &p)).unwrap();
            assert!(
                matches!(out.status, Status::Tracking | Status::Scaled(_)),
                "{name} step {k}: {:?}",
                out.status
            );
            history.push(body(&out.velocity, p.theta));
            let w = out.wheels.to_vec();
            plant.step(&w, DT).unwrap();
        }
        let speed = |e: [f64; 3]| e[0].hypot(e[1]);
        let (mut within, mut total) = (0, 0);
        for w in history.windows(3) {
            let jerk =
                ((speed(w[2]) - speed(w[1])) - (speed(w[1]) - speed(w[0]))).abs() / (DT * DT);
            let angular = ((w[2][2] - w[1][2]) - (w[1][2] - w[0][2])).abs() / (DT * DT);
            total += 1;
            if jerk <= 5.0 * 1.001 + 1e-6 && angular <= 10.0 * 1.001 + 1e-6 {
                within += 1;
            }
        }
        assert!(
            within as f64 >= 0.99 * total as f64,
            "{name}: {within} of {total} steps within the jerk limits"
        );
        let s = r.sample(5.0);
        let e = (s.x - plant.posture.x).hypot(s.y - plant.posture.y);
        assert!(e < 0.05, "{name}: still tracking ({e} m)");
    }
}

fn robot(name: &str) -> wmr::model::Model {
    common::catalogue().into_iter().find(|(_, m)| m.description.name == name).unwrap().1
}

/// Issue 17, item 1: the car (front steering [55, 125] degrees) started 3 m beside a
/// line needs more steering than its range allows. No command leaves the range or
/// carries `reorient`; while it cannot steer the motion, the car stops (the rear wheels
/// brake within their acceleration limit) and turns its front wheels toward the angle
/// needed at the rate limit; it goes on when the motion is reachable, and converges.
#[test]
fn a_wheel_out_of_range_stops_the_robot_to_reorient() {
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/car.yaml")]
    struct Car;
    let m = robot("car");
    let lim = m.description.limits;
    let (rate, accel) = (lim.steering_rate.unwrap(), lim.wheel_acceleration.unwrap());
    let ranges: Vec<_> = (0..4).map(|i| wmr::Kinematics::wheel(&Car, i).steering_range).collect();
    assert_eq!(ranges[2], Some((55f64.to_radians(), 125f64.to_radians())));
    let mut safe = Safe::new(Controller::new(Car, &[0.5], DT).unwrap(), None).unwrap();
    let mut plant = Plant::new(Car, Actuators::IDEAL, Posture::new(0.0, 0.0, 0.0));
    let r = wmr::Line { x0: 0.0, y0: 3.0, heading: 0.0, speed: 0.8, duration: 100.0 };
    let mut prev: Vec<WheelCommand> = plant.wheels().to_vec();
    let (mut reorienting, mut at_edge) = (0, 0);
    for k in 0..30_000 {
        let (s, p) = (r.sample(k as f64 * DT), plant.posture);
        let out = safe.step(Inputs::new(Some(&s), &p)).unwrap();
        let what = format!("step {k} {:?}", out.status);
        for (i, (w, q)) in out.wheels.iter().zip(&prev).enumerate() {
            if let WheelCommand::Orientable(c) = w {
                let (lo, hi) = ranges[i].unwrap();
                assert!(!c.reorient && lo <= c.beta && c.beta <= hi, "{what}: wheel {i} {c:?}");
                let was = q.beta().unwrap();
                assert!((c.beta - was).abs() <= rate * DT + 1e-12, "{what}: steering rate");
                at_edge += usize::from(c.beta == lo || c.beta == hi);
            } else {
                assert!((w.phi_dot() - q.phi_dot()).abs() <= accel * DT + 1e-9, "{what}");
            }
        }
        let eta = body(&out.velocity, p.theta);
        match out.status {
            Status::Reorienting => {
                reorienting += 1;
                // Braking: the rear wheels never speed up; at rest, the steering turns.
                for (w, q) in out.wheels[..2].iter().zip(&prev) {
                    assert!(w.phi_dot().abs() <= q.phi_dot().abs(), "{what}: braking");
                }
            }
            Status::Tracking => {
                // The command is the car's exact kinematics: its wheels do not slip.
                assert!(common::no_slip(&m, out.wheels, eta) < 1e-9, "{what}: no-slip");
            }
            _ => {}
        }
        prev = out.wheels.to_vec();
        plant.step(&prev, DT).unwrap();
    }
    // The stop took place, and the wheels were held at the end of their range.
    assert!(reorienting > 1000 && at_edge > 1000, "{reorienting} reorienting, {at_edge} at edge");
    let e = (plant.posture.y - 3.0).abs();
    assert!(e < 1e-3, "the car went on and reached the line: {e} m off");
}

/// Counts the steps at which a swerve's steering moves more than `rate` dt, raw or
/// wrapped, under a steering-rate limit, on the project's plant whose steering actuator
/// turns at that rate; checks the actuator follows every command exactly.
fn swerve_steering_jumps(r: &dyn Reference<f64>, steps: usize) -> (usize, f64) {
    let m = robot("swerve");
    let rate = 2.0;
    let l = Limits { steering_rate: Some(rate), ..Limits::NONE };
    let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l)).unwrap();
    let act = Actuators { steer_rate_limit: Some(rate), ..Actuators::IDEAL };
    let s0 = r.sample(0.0);
    let mut plant = Plant::new(&m, act, Posture::new(s0.x, s0.y, s0.theta));
    let mut prev: Vec<WheelCommand> = plant.wheels().to_vec();
    let mut jumps = 0;
    for k in 0..steps {
        let (s, p) = (r.sample(k as f64 * DT), plant.posture);
        let out = safe.step(Inputs::new(Some(&s), &p)).unwrap();
        for (w, q) in out.wheels.iter().zip(&prev) {
            let d = w.beta().unwrap() - q.beta().unwrap();
            if d.abs() > rate * DT + 1e-12 || wmr::reference::wrap(d).abs() > rate * DT + 1e-12 {
                jumps += 1;
            }
        }
        prev = out.wheels.to_vec();
        plant.step(&prev, DT).unwrap();
        for (a, c) in plant.wheels().iter().zip(&prev) {
            assert_eq!(a.beta(), c.beta(), "step {k}: the actuator follows the command");
        }
    }
    let s = r.sample(steps as f64 * DT);
    (jumps, (s.x - plant.posture.x).hypot(s.y - plant.posture.y))
}

/// Issue 17, item 2: under a steering-rate limit a swerve's module angles stay
/// continuous (no 2 pi jump) from the limiter to the command. The 24 headings
/// from rest, and a direction that turns in the robot's frame faster than the steering
/// may (which once let the limiter's target drift by more than pi and jump a turn).
#[test]
fn limited_steering_never_jumps_a_turn() {
    for h in 0..24 {
        let heading = (h as f64 * 15.0).to_radians();
        let line = wmr::Line { x0: 0.0, y0: 0.0, heading, speed: 0.3, duration: 1e3 };
        let r = wmr::WithHeading { path: line, theta: 0.0 };
        let (jumps, e) = swerve_steering_jumps(&r, 6000);
        assert_eq!(jumps, 0, "heading {heading} rad");
        // The modules turn at most a quarter turn (the nearest branch) at 2 rad/s, while
        // the reference runs ahead at 0.3 m/s; then the error decays at the pole, 1/s.
        let turn = FRAC_PI_2 / 2.0;
        let bound = 0.3 * turn * (-(6.0 - turn)).exp();
        assert!(e < bound, "heading {heading}: {e} m, bound {bound} m");
    }
    // 3 rad/s of the path's direction against 2 rad/s of steering.
    let circle = Circle { cx: 0.0, cy: 0.0, radius: 0.15, speed: 0.45, phase: 0.0 };
    let (jumps, _) = swerve_steering_jumps(&wmr::WithHeading { path: circle, theta: 0.0 }, 10_000);
    assert_eq!(jumps, 0);
}

/// Issue 17, item 3: limits given at run time are checked as the description's parser
/// checks them, with its message; the descriptions' own limits pass.
#[test]
fn run_time_limits_are_validated_like_the_description() {
    let m = robot("car");
    let text = std::fs::read_to_string(common::repo_root().join("robots/car.yaml")).unwrap();
    for key in wmr::LimitKey::ALL {
        for bad in [0.0, -1.5, f64::NAN, f64::INFINITY] {
            let mut l = Limits::NONE;
            l.set(key, Some(bad));
            let c = Controller::new(&m, &[0.5], DT).unwrap();
            let err = Safe::new(c, Some(l)).unwrap_err();
            assert_eq!(err.key, key);
            let want = format!("limit `{key}` must be positive, found {bad}; omit it for no limit");
            assert_eq!(err.to_string(), want);
            if bad.is_finite() {
                // The same value in the file: the parser says the same.
                let head = &text[..text.find("limits:").unwrap()];
                let yaml = format!("{head}limits:\n  {key}: {bad}\n");
                let parsed = wmr::model::Model::parse("car.yaml", &yaml).unwrap_err().to_string();
                assert!(parsed.contains(&want), "{key} = {bad}: {parsed}");
            }
        }
    }
    for (path, m) in common::catalogue() {
        let c = Controller::new(&m, &[0.5], DT).unwrap();
        assert!(Safe::new(c, None).is_ok(), "{}", path.display());
    }
}

/// Issue 17, item 4: a negative or NaN age and a measured dt that is not positive and
/// finite are refused with an error, and nothing changes: the next good step is the
/// one an untouched copy takes.
#[test]
fn bad_times_are_refused_and_change_nothing() {
    use wmr::safety::TimeError;
    let m = robot("forklift");
    let r = Circle { cx: 0.0, cy: 0.0, radius: 4.0, speed: 0.5, phase: -FRAC_PI_2 };
    let l = Limits { timeout: Some(0.1), linear_acceleration: Some(1.0), ..Limits::NONE };
    let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l)).unwrap();
    let p = Posture::new(0.1, -4.0, -FRAC_PI_2);
    for k in 0..50 {
        safe.step(Inputs::new(Some(&r.sample(k as f64 * DT)), &p)).unwrap();
    }
    let s = r.sample(0.05);
    let good = Inputs::new(Some(&s), &p);
    for age in [-1e308, -1.0, -1e-300, f64::NAN] {
        for bad in [Inputs { reference_age: age, ..good }, Inputs { posture_age: age, ..good }] {
            let before = format!("{safe:?}");
            let err = safe.step(bad).unwrap_err();
            let which = match err {
                TimeError::ReferenceAge(_) if bad.reference_age != 0.0 => "reference",
                TimeError::PostureAge(_) if bad.posture_age != 0.0 => "posture",
                other => panic!("{other:?} for {bad:?}"),
            };
            assert_eq!(
                err.to_string(),
                format!(
                    "{which} age {age} s is no age: give the seconds since it was measured, 0 or more (infinity if never)"
                )
            );
            assert_eq!(format!("{safe:?}"), before, "the state is unchanged");
        }
    }
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let before = format!("{safe:?}");
        let err = safe.step(Inputs { dt: Some(dt), ..good }).unwrap_err();
        assert!(matches!(err, TimeError::SampleTime(_)), "{err:?}");
        assert_eq!(
            err.to_string(),
            format!(
                "measured sample time {dt} s must be positive and finite (the seconds since the previous step)"
            )
        );
        assert_eq!(format!("{safe:?}"), before, "the state is unchanged");
    }
    let mut copy = safe.clone();
    let (a, b) = (safe.step(good).unwrap(), copy.step(good).unwrap());
    assert_eq!(a, b);
    assert!(matches!(a.status, Status::Tracking | Status::Scaled(_)), "{:?}", a.status);
    // An infinite age is a reference never received: the robot brakes.
    let out = safe.step(Inputs { reference_age: f64::INFINITY, ..good }).unwrap();
    assert_eq!(out.status, Status::Decelerating);
}

/// Issue 17, item 4: every per-step limit uses the measured sample time. A loop that
/// alternates 0.5 ms and 1.5 ms steps (1 ms nominal) accelerates a mecanum robot and
/// turns a swerve's modules from rest at exactly the limits per measured step:
/// speed a t and angle rate t, t the measured time.
#[test]
fn per_step_limits_use_the_measured_sample_time() {
    let (a, rate) = (1.0, 2.0);
    let l = Limits { linear_acceleration: Some(a), steering_rate: Some(rate), ..Limits::NONE };
    for name in ["mecanum", "swerve"] {
        let m = robot(name);
        // Along G's Y axis: the swerve's modules (at 90 degrees, rolling along X) turn.
        let r = wmr::Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: 100.0 };
        let r = wmr::WithHeading { path: r, theta: 0.0 };
        let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l)).unwrap();
        let mut plant = Plant::new(&m, Actuators::IDEAL, Posture::new(0.0, 0.0, 0.0));
        let start: Vec<Option<f64>> = plant.wheels().iter().map(|w| w.beta()).collect();
        let mut t = 0.0;
        for k in 0..200 {
            let dt = if k % 2 == 0 { 0.5e-3 } else { 1.5e-3 };
            let (s, p) = (r.sample(t), plant.posture);
            let out = safe.step(Inputs { dt: Some(dt), ..Inputs::new(Some(&s), &p) }).unwrap();
            t += dt;
            let v = out.velocity.vx.hypot(out.velocity.vy);
            for (w, b) in out.wheels.iter().zip(&start) {
                if let (Some(beta), Some(b)) = (w.beta(), b) {
                    // The modules must turn a quarter turn: at the rate limit meanwhile.
                    let turned = (beta - b).abs();
                    assert!((turned - rate * t).abs() < 1e-9, "{name} step {k}: {turned}");
                }
            }
            if name == "mecanum" {
                assert!((v - a * t).abs() < 1e-9, "{name} step {k}: {v} m/s at {t} s");
            }
            let w = out.wheels.to_vec();
            plant.step(&w, dt).unwrap();
        }
    }
}

/// The measured dt reaches the controller too: its integral action integrates the
/// error over the time that passed, not over the nominal period. A mecanum held 0.1 m
/// from a still reference, its loop running at 2 ms where 1 ms was planned: after k
/// steps the integral is 0.1 k 2 ms (the control velocity a e + k_i e t, t = 2 ms k),
/// through `Safe` and through `Controller::step_measured` alike, where the nominal one
/// would have integrated half of it. A bad measured dt is refused, nothing changed.
#[test]
fn the_integral_action_integrates_over_the_measured_time() {
    use wmr::control::Integral;
    let m = robot("mecanum");
    let (a, ki, e, dt) = (1.0, 0.5, 0.1, 2e-3);
    let still = wmr::Sample {
        x: e,
        y: 0.0,
        theta: 0.0,
        vx: 0.0,
        vy: 0.0,
        omega: 0.0,
        chi: 0.0,
        v_t: 0.0,
        w_t: 0.0,
        kappa: 0.0,
        hold: false,
    };
    let p = Posture::new(0.0, 0.0, 0.0);
    let integral = Integral { gains: [ki; 3], limit: 10.0 };
    let ctrl = Controller::new(&m, &[a], DT).unwrap().with_integral(integral).unwrap();
    let mut safe = Safe::new(ctrl.clone(), Some(Limits::NONE)).unwrap();
    let mut direct = ctrl.clone();
    let mut nominal = ctrl;
    for k in 1..=100 {
        let expected = a * e + ki * e * dt * k as f64;
        let out = safe.step(Inputs { dt: Some(dt), ..Inputs::new(Some(&still), &p) }).unwrap();
        assert!((out.velocity.vx - expected).abs() < 1e-12, "step {k}: {:?}", out.velocity);
        let out = direct.step_measured(&still, &p, &[], dt).unwrap();
        assert!((out.velocity.vx - expected).abs() < 1e-12, "step {k}: {:?}", out.velocity);
        let out = nominal.step(&still, &p, &[]).unwrap();
        let half = a * e + ki * e * DT * k as f64;
        assert!((out.velocity.vx - half).abs() < 1e-12, "step {k}: {:?}", out.velocity);
    }
    let before = format!("{direct:?}");
    for bad in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let err = direct.step_measured(&still, &p, &[], bad).unwrap_err();
        assert_eq!(err.to_string(), format!("sample time {bad} s must be positive and finite"));
    }
    assert_eq!(format!("{direct:?}"), before);
}

/// Issue 17, item 5: a posture estimate older than the timeout brakes the robot as a
/// stale reference does, within the deceleration limit, and tracking resumes when it is
/// fresh again; a posture or reference beyond any physical size is a fault.
#[test]
fn a_posture_dropout_times_out_and_a_huge_posture_is_a_fault() {
    let m = robot("mecanum");
    let (a, timeout) = (0.5, 0.1);
    let l = Limits { linear_acceleration: Some(a), timeout: Some(timeout), ..Limits::NONE };
    let r = wmr::Line { x0: 0.0, y0: 0.0, heading: 0.0, speed: 0.4, duration: 100.0 };
    let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l)).unwrap();
    let mut plant = Plant::new(&m, Actuators::IDEAL, Posture::new(0.0, 0.0, 0.0));
    let mut frozen = plant.posture;
    let (mut t_stop, mut v0) = (None, 0.0);
    for k in 0..10_000 {
        let t = k as f64 * DT;
        let s = r.sample(t);
        // The localization drops out from 2 s to 3.5 s: its estimate stays the last.
        let dropout = (2000..3500).contains(&k);
        if !dropout {
            frozen = plant.posture;
        }
        let age = if dropout { (k - 1999) as f64 * DT } else { 0.0 };
        let out = safe.step(Inputs { posture_age: age, ..Inputs::new(Some(&s), &frozen) }).unwrap();
        let v = out.velocity.vx.hypot(out.velocity.vy);
        if dropout && age > timeout {
            assert_eq!(out.status, Status::Decelerating, "step {k}");
            if v == 0.0 && t_stop.is_none() {
                t_stop = Some(t);
            }
        } else {
            assert!(matches!(out.status, Status::Tracking | Status::Scaled(_)), "step {k}");
            if t_stop.is_none() {
                v0 = v;
            }
        }
        let w = out.wheels.to_vec();
        plant.step(&w, DT).unwrap();
    }
    // Stopped v0 / a after the timeout, v0 the speed of the last step before it.
    let t_stop = t_stop.expect("stopped");
    let want = 2.0 + timeout + v0 / a;
    assert!((t_stop - want).abs() < 3.0 * DT, "stopped at {t_stop} s, not {want} s");
    // Tracking resumed: the gap (at most the 1.5 s the reference ran, 0.6 m) closes at
    // the pole, 1/s, once the speed it asks (at most 0.4 + 0.6 m/s) is reached at a,
    // in 2 s: after 6.5 s it is below 0.6 m e^-(6.5 - 2).
    let s = r.sample(10.0);
    let e = (s.x - plant.posture.x).hypot(s.y - plant.posture.y);
    assert!(e < 0.6 * (-(6.5f64 - 2.0)).exp(), "tracking resumed: {e} m");

    let msg = |what: &str| {
        format!("the {what} is beyond any physical size (|x|, |y| <= 1e8 m, |theta| <= 1e9 rad)")
    };
    let s = r.sample(0.0);
    for (x, y, theta) in [(1e308, 0.0, 0.0), (0.0, -1.0001e8, 0.0), (0.0, 0.0, 1.0001e9)] {
        let p = Posture::new(x, y, theta);
        let out = safe.step(Inputs::new(Some(&s), &p)).unwrap();
        assert_eq!(out.status, Status::Fault(Box::leak(msg("estimated posture").into_boxed_str())));
        assert!(out.wheels.iter().all(|w| w.phi_dot() == 0.0));
        let mut far = s;
        far.x = x;
        far.y = y;
        far.theta = theta;
        let out = safe.step(Inputs::new(Some(&far), &Posture::new(0.0, 0.0, 0.0))).unwrap();
        assert_eq!(out.status, Status::Fault(Box::leak(msg("reference").into_boxed_str())));
    }
    // At the bound: a posture, not a fault.
    let p = Posture::new(1e8, -1e8, 1e9);
    let mut near = r.sample(0.0);
    (near.x, near.y, near.theta) = (1e8, -1e8, 1e9);
    let out = safe.step(Inputs::new(Some(&near), &p)).unwrap();
    assert!(!matches!(out.status, Status::Fault(_)), "{:?}", out.status);
}

/// allwpilib #5313 behind the safety layer: modules standing 88 degrees anticlockwise
/// of their command (three) and 92 degrees (the fourth), commanded to roll along +x.
/// Each alone would take its nearest branch (three clockwise, one anticlockwise, so
/// the robot twists while they turn); the robot decides for all four, and `Safe` keeps
/// that decision about the angles it sent: every module turns clockwise to 90 degrees
/// and rolls forward.
#[test]
fn safe_keeps_the_robot_wide_flip_decision() {
    let text = std::fs::read_to_string("robots/swerve.yaml").unwrap();
    let mut betas = ["beta: 178", "beta: 178", "beta: 178", "beta: 182"].into_iter();
    let text: String = text
        .lines()
        .map(|l| {
            if l.trim() == "beta: 90" {
                l.replace("beta: 90", betas.next().unwrap())
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(betas.next().is_none(), "four modules");
    let m = wmr::model::Model::parse("swerve_5313.yaml", &text).unwrap();
    assert_eq!(m.plan.flip, wmr::plan::Flip::Robot);
    let l = Limits { steering_rate: None, ..limits() };
    let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l)).unwrap();
    let line = wmr::Line { x0: 0.0, y0: 0.0, heading: 0.0, speed: 0.3, duration: 10.0 };
    let sample = line.sample(0.0);
    let posture = Posture::new(0.0, 0.0, 0.0);
    let out = safe.step(Inputs::new(Some(&sample), &posture)).unwrap();
    let start = [178f64, 178.0, 178.0, 182.0].map(f64::to_radians);
    let changes: Vec<f64> =
        out.wheels.iter().zip(start).map(|(w, s)| (w.beta().unwrap() - s).to_degrees()).collect();
    assert!(changes[..3].iter().all(|d| (d + 88.0).abs() < 1e-9), "{changes:?}");
    assert!((changes[3] + 92.0).abs() < 1e-9, "{changes:?}");
    assert!(out.wheels.iter().all(|w| w.phi_dot() > 0.0), "{:?}", out.wheels);
}
