//! Safe commands for every catalogue robot: limits that keep the path (and the no-slip
//! equations), acceleration and steering-rate limits step to step, timeouts that stop
//! within the deceleration limit, halts, and injected faults that never reach a wheel.

mod common;

use std::f64::consts::FRAC_PI_2;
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
/// command keeps the no-slip equations, the speed limits, and the acceleration and
/// steering-rate limits from one step to the next.
#[test]
fn limits_hold_and_keep_the_no_slip_equations() {
    let l = limits();
    let circle = Circle { cx: 0.0, cy: 0.0, radius: 3.0, speed: 1.5, phase: 0.0 };
    // A polyline whose corner asks every steered wheel to turn at once.
    let corner = wmr::Polyline { points: vec![[3.0, 0.0], [3.0, 1.5], [0.0, 1.5]], speed: 1.0 };
    for (path, m) in common::catalogue() {
        for (which, r) in [("circle", &circle as &dyn Reference<f64>), ("corner", &corner)] {
            let s0 = r.sample(0.0);
            let start = Posture::new(s0.x + 0.2, s0.y, common::start_heading(&m, &s0));
            let a = if m.class.robot_type == wmr::RobotType::Type4
                && m.class.axle == wmr::AxleCase::OnAxle
            {
                0.5
            } else {
                1.0
            };
            let mut safe = Safe::new(Controller::new(&m, &[a], DT).unwrap(), Some(l));
            let mut plant = Plant::new(&m, Actuators::IDEAL, start);
            let n = m.description.wheels.len();
            let mut prev: Vec<WheelCommand> = plant.wheels().to_vec();
            let mut prev_body = [0.0; 3];
            let mut scaled = 0;
            let mut angles = [0.0; 16];
            for k in 0..4000 {
                plant.measured_angles(&mut angles[..n]);
                let p = plant.posture;
                let out = safe.step(Some(&r.sample(k as f64 * DT)), 0.0, &p, &angles[..n]);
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
                assert!(
                    (eta[0] - prev_body[0]).hypot(eta[1] - prev_body[1]) <= 1.0 * DT + 1e-9,
                    "{what}: linear acceleration"
                );
                assert!(
                    (eta[2] - prev_body[2]).abs() <= 2.0 * DT + 1e-9,
                    "{what}: angular acceleration"
                );
                for (i, (w, q)) in out.wheels.iter().zip(&prev).enumerate() {
                    if m.description.wheels[i].driven {
                        // A castor's rotation follows its swing, which no scale undoes:
                        // its limits are soft (documented), the others hard.
                        let castor = matches!(w, WheelCommand::Castor(_));
                        let braking = out.status == Status::Decelerating;
                        assert!(
                            castor && braking || w.phi_dot().abs() <= 4.0 + 1e-9,
                            "{what}: wheel speed"
                        );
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
        let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(tight));
        let out = safe.step(Some(&s0), 0.0, &p, &[]);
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
    let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l));
    let mut plant = Plant::new(&m, Actuators::IDEAL, Posture::new(0.0, 0.0, 0.0));
    for k in 0..3000 {
        let out = safe.step(Some(&r.sample(k as f64 * DT)), 0.0, &plant.posture.clone(), &[]);
        let w = out.wheels.to_vec();
        plant.step(&w, DT).unwrap();
    }
    let last = safe.step(Some(&r.sample(3.0)), 0.0, &plant.posture.clone(), &[]).velocity;
    let mut speed = last.vx.hypot(last.vy);
    let v0 = speed;
    let start = plant.posture;
    let mut steps = 0;
    for k in 0..2000 {
        let p = plant.posture;
        let out = safe.step(Some(&r.sample(3.0)), 0.2 + k as f64 * DT, &p, &[]);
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
        let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), None);
        let before: Vec<Option<f64>> =
            safe.step(Some(&s0), 0.0, &p, &[]).wheels.iter().map(|w| w.beta()).collect();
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
    let mut safe = Safe::new(Controller::new(&m, &[2.0], DT).unwrap(), Some(l));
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
        let out = safe.step(Some(&s), age, &p, &[]);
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
        let mut safe = Safe::new(Controller::new(&m, &[1.0], DT).unwrap(), Some(l));
        let mut plant = Plant::new(&m, Actuators::IDEAL, start);
        let mut history: Vec<[f64; 3]> = Vec::new();
        for k in 0..5000 {
            let p = plant.posture;
            let out = safe.step(Some(&r.sample(k as f64 * DT)), 0.0, &p, &[]);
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
