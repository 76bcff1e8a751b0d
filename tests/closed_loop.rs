//! The three nested loops running: error decay at the poles (eq. 6), the on-axle
//! heading loop, planned stops, the forklift stability study (paper section V.C) and
//! repeatable noisy runs. Table 4's rows: tests/table4.rs.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};
use wmr::model::Model;
use wmr::{Circle, Controller, Line, Polyline, Posture, Reference};
use wmr_sim::analysis::{Planned, analyse};
use wmr_sim::sim::{Actuators, Noise, Plant, Threshold, Trace, practical_pole_limit, run, sweep};

fn simulate(
    m: &Model,
    r: &dyn Reference<f64>,
    poles: &[f64],
    start: Posture,
    act: Actuators,
    duration: f64,
) -> Trace {
    let mut ctrl = Controller::new(m, poles, 1e-3).unwrap();
    let mut plant = Plant::new(m, act, start);
    run(&mut ctrl, &mut plant, r, duration, 10, |_| {}).unwrap()
}

/// With ideal low level, every referenced error decays at its pole (log-slope within
/// 1 %) for every catalogue robot with the origin off the fixed axle, from a small
/// offset on a circle; robots with the origin on the axle converge.
#[test]
fn errors_decay_at_the_poles() {
    let r = Circle { cx: 0.0, cy: 0.0, radius: 6.0, speed: 0.5, phase: 0.0 };
    let s0 = r.sample(0.0);
    let mut types = std::collections::BTreeSet::new();
    for (path, m) in common::catalogue() {
        let full = m.class.robot_type.full_maneuverability();
        let theta0 = if full { s0.theta + 0.05 } else { common::start_heading(&m, &s0) + 0.05 };
        let start = Posture::new(s0.x + 0.1, s0.y - 0.05, theta0);
        if m.class.axle == wmr::AxleCase::OnAxle {
            // The heading loop (not eq. 5) drives these: it must converge. A car's
            // steering range bounds its curvature, so its poles are gentler.
            let a = if m.class.robot_type == wmr::RobotType::Type4 { 0.5 } else { 2.0 };
            let t = simulate(&m, &r, &[a], start, Actuators::IDEAL, 30.0);
            assert_eq!(t.failed_steps, 0);
            assert!(
                t.envelope(25.0, 31.0, false) < 1e-5,
                "{}: {}",
                path.display(),
                t.envelope(25.0, 31.0, false)
            );
            continue;
        }
        types.insert(m.class.robot_type.number());
        let poles: &[f64] = if full { &[2.0, 1.5, 1.0] } else { &[2.0, 1.5] };
        let t = simulate(&m, &r, poles, start, Actuators::IDEAL, 3.0);
        assert_eq!(t.failed_steps, 0, "{}", path.display());
        for (k, a) in poles.iter().enumerate() {
            let rate = t.decay_rate(k, 0.2, 2.5, 1e-9).unwrap();
            assert!(
                (rate / a - 1.0).abs() < 0.01,
                "{} coordinate {k}: rate {rate} for pole {a}",
                path.display()
            );
        }
    }
    assert_eq!(
        types.into_iter().collect::<Vec<_>>(),
        vec![1, 2, 3, 4, 5],
        "one off-axle robot of every type"
    );
}

/// The heading error of an on-axle robot's trace: the angle from its rolling direction
/// (forward or backward) to the control velocity pdot_ref + a (p_ref - p).
fn heading_errors(m: &Model, t: &Trace, a: f64) -> Vec<(f64, f64)> {
    let dir = m.rolling_direction().unwrap();
    t.records
        .iter()
        .map(|r| {
            let (wx, wy) = (r.reference.vx + a * r.errors[0], r.reference.vy + a * r.errors[1]);
            let d = wmr::reference::wrap(wy.atan2(wx) - r.posture.theta - dir);
            let d = if d > FRAC_PI_2 {
                d - PI
            } else if d < -FRAC_PI_2 {
                d + PI
            } else {
                d
            };
            (r.t, d)
        })
        .collect()
}

/// Minus the log-slope of |d| over [from, until it falls below `fraction` of |d(from)|].
fn decay_of(points: &[(f64, f64)], from: f64, fraction: f64) -> f64 {
    let d0 = points.iter().find(|p| p.0 >= from).unwrap().1.abs();
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.0 >= from)
        .take_while(|p| p.1.abs() > fraction * d0)
        .map(|p| (p.0, p.1.abs().ln()))
        .collect();
    let n = pts.len() as f64;
    let (mt, my) =
        (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    -pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>()
}

/// On the fixed axle the origin moves only along the heading, so (6) cannot hold from
/// any start: the heading loop makes the heading error delta to the control velocity
/// decay at the heading pole a_h (2a by default), and every error obeys e' = -a e +
/// sigma with |sigma| = |w| sin(delta): once aligned, it decays at its pole; started
/// aligned, from the start. A differential drive on a circle, a = 1 1/s; a car (whose
/// steering range bounds the curvature) from a small offset, a = 0.5 1/s.
#[test]
fn on_axle_errors_decay_at_the_poles_once_aligned() {
    let models = common::catalogue();
    let get = |n: &str| models.iter().find(|(_, m)| m.description.name == n).unwrap().1.clone();
    let r = Circle { cx: 0.0, cy: 0.0, radius: 6.0, speed: 0.5, phase: 0.0 };
    let s0 = r.sample(0.0);
    for (name, a, offsets) in [
        ("differential_drive", 1.0, [(0.1, -0.05, 0.05), (0.3, 0.0, 0.0), (0.0, 0.3, 0.5)]),
        ("car", 0.5, [(0.1, -0.05, 0.05); 3]),
    ] {
        let m = get(name);
        let dir = m.rolling_direction().unwrap();
        let a_h = Controller::new(&m, &[a], 1e-3).unwrap().heading_pole();
        assert_eq!(a_h, 2.0 * a);
        for (dx, dy, dth) in offsets {
            let start = Posture::new(s0.x + dx, s0.y + dy, s0.chi - dir + dth);
            let t = simulate(&m, &r, &[a], start, Actuators::IDEAL, 12.0);
            let delta = heading_errors(&m, &t, a);
            let rate = decay_of(&delta, 0.2, 1e-3);
            assert!((rate / a_h - 1.0).abs() < 0.01, "{name} {start:?}: delta decays at {rate}");
            // Aligned within 1 % by 5 / a_h (a = 1: 2.5 s; fit from 3 s), then (6).
            for k in 0..2 {
                let e = t.decay_rate(k, 6.0 / a_h, 6.0 / a_h + 5.0, 1e-9).unwrap();
                assert!((e / a - 1.0).abs() < 0.02, "{name} {start:?} e{k}: {e}");
            }
        }
    }
    // Started aligned (offset along the tangent, delta = 0): e_y at the pole from t = 0.
    let dd = get("differential_drive");
    let start = Posture::new(s0.x, s0.y + 0.3, s0.chi - dd.rolling_direction().unwrap());
    let t = simulate(&dd, &r, &[1.0], start, Actuators::IDEAL, 12.0);
    let e = t.fitted_decay(1, 1e-3).unwrap();
    assert!((e - 1.0).abs() < 0.001, "aligned: e_y decays at {e}");
}

/// The derived forklift runs the same loop through the common interface.
#[test]
fn derived_forklift_closes_the_loop() {
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/forklift.yaml")]
    struct Forklift;
    let r = Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: 10.0 };
    let mut ctrl = Controller::new(Forklift, &[1.0], 1e-3).unwrap();
    let mut plant = Plant::new(Forklift, Actuators::IDEAL, Posture::new(0.2, 0.0, 0.0));
    let t = run(&mut ctrl, &mut plant, &r, 4.0, 10, |_| {}).unwrap();
    let rate = t.decay_rate(0, 0.2, 3.5, 1e-9).unwrap();
    assert!((rate - 1.0).abs() < 0.01, "{rate}");
}

#[test]
fn poles_must_respect_the_sample_time() {
    let (_, m) =
        common::catalogue().into_iter().find(|(_, m)| m.description.name == "forklift").unwrap();
    let e = Controller::new(&m, &[101.0], 1e-3).unwrap_err();
    assert_eq!(
        e.to_string(),
        "pole 101 1/s is too fast for the sample time: 1/a >= 10 T requires a <= 100 1/s (paper section III.C)"
    );
    assert!(Controller::new(&m, &[100.0], 1e-3).is_ok());
    assert!(Controller::new(&m, &[1.0, 2.0, 3.0], 1e-3).is_err(), "a type 4 robot takes 2 poles");
    assert!(Controller::new(&m, &[-1.0], 1e-3).is_err());
}

fn fig7() -> Polyline<Vec<[f64; 2]>> {
    Polyline { points: vec![[0.0, -1.0], [4.0, -1.0], [4.0, 3.0]], speed: 0.5 }
}

/// With slow steering, the plain polyline leaves an error at the corner; with the
/// planned stop (hold, reorient the wheel, continue) the forklift passes it without.
#[test]
fn planned_stops_remove_the_corner_error() {
    let (_, fork) =
        common::catalogue().into_iter().find(|(_, m)| m.description.name == "forklift").unwrap();
    let act = Actuators { steer_rate_limit: Some(1.0), ..Actuators::IDEAL };
    let start = Posture::new(0.0, -1.0, -FRAC_PI_2);
    let plain = simulate(&fork, &fig7(), &[1.0], start, act, 16.0);
    let events = analyse(&&fork, &fig7(), 16.0, start.theta);
    let planned = Planned::new(fig7(), &events, 1.5);
    let stopped = simulate(&fork, &planned, &[1.0], start, act, 16.0 + 1.5);
    let (p, s) = (plain.envelope(7.0, 12.0, false), stopped.envelope(7.0, 13.5, false));
    eprintln!("corner error: plain {p} m, planned {s} m");
    assert!(p > 0.02, "the plain corner costs {p} m");
    assert!(s < 1e-3 && s < 0.005 * p, "with the stop {s} m, without {p} m");
}

fn stability_run(m: &Model, a: f64, duration: f64, dt: f64) -> Trace {
    let r = Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration };
    let mut ctrl = Controller::new(m, &[a], dt).unwrap();
    let mut plant = Plant::new(m, Actuators::PAPER_FORKLIFT, Posture::new(0.3, 0.0, 0.0));
    let every = ((0.01 / dt).round() as usize).max(1);
    run(&mut ctrl, &mut plant, &r, duration, every, |_| {}).unwrap()
}

fn stability_sweep(m: &Model, poles: &[f64], duration: f64, window: f64, dt: f64) -> Threshold {
    sweep(poles, window, false, |a| Some(stability_run(m, a, duration, dt))).1
}

/// Paper section V.C: first-order steering (1.5 s) and second-order traction (3.5 s,
/// 15 %) on a straight line at 0.5 m/s. The paper's simulation found the errors stop
/// converging at a = 2.2 1/s (the real forklift at about 1.2), and proposed the
/// practical criterion a <= 5 / (2 * 3.5) = 0.71 1/s. Along the line the loop is
/// e' = -a G(s) e with G the traction's second order, s^3 + 2 zeta wn s^2 + wn^2 s +
/// a wn^2: stable for a < 2 zeta wn = 8 / T_s = 2.286 1/s (Routh-Hurwitz); the
/// controller's zero-order hold, a delay of T / 2, lowers it to 8 / (T_s + 4 T) to first
/// order in T. The sweep finds its threshold where the envelope's decay rate reaches
/// zero at that closed form (within 0.01 at T = 1, 2, 5 and 10 ms), the same for 60 s
/// runs judged on 10 s windows and for 120 s runs on 20 s windows.
#[test]
fn forklift_stability_threshold() {
    let (_, fork) =
        common::catalogue().into_iter().find(|(_, m)| m.description.name == "forklift").unwrap();
    let limit = practical_pole_limit(&[1.5, 3.5]);
    assert!((limit - 5.0 / 7.0).abs() < 1e-15);
    assert!(stability_run(&fork, 0.71, 60.0, 1e-3).converges(10.0, false));
    let poles: Vec<f64> = (0..6).map(|k| 2.1 + 0.05 * k as f64).collect();
    let closed_form = |dt: f64| 8.0 / (3.5 + 4.0 * dt);
    let mut crossings = Vec::new();
    let runs = [
        (60.0, 10.0, 1e-3),
        (120.0, 20.0, 1e-3),
        (60.0, 10.0, 2e-3),
        (60.0, 10.0, 5e-3),
        (60.0, 10.0, 1e-2),
    ];
    for (duration, window, dt) in runs {
        let Threshold::At { pole, below, crossing: Some(c) } =
            stability_sweep(&fork, &poles, duration, window, dt)
        else {
            panic!("{duration} s, {window} s window, dt {dt}: no threshold in {poles:?}");
        };
        assert!(below < c && c <= pole, "{c} outside [{below}, {pole}]");
        assert!((c - closed_form(dt)).abs() < 0.01, "dt {dt}: {c} vs {}", closed_form(dt));
        crossings.push((pole, c));
    }
    // The verdict does not depend on how long one looks ...
    let ((p60, c60), (p120, c120)) = (crossings[0], crossings[1]);
    assert!((p60 - p120).abs() < 0.05 + 1e-9 && (c60 - c120).abs() < 0.05, "{crossings:?}");
    // ... and a longer sample time lowers the threshold, as the hold's delay does (1, 2,
    // 5 and 10 ms: 2.283, 2.281, 2.273, 2.260 by the closed form).
    let by_dt = [c60, crossings[2].1, crossings[3].1, crossings[4].1];
    assert!(by_dt.windows(2).all(|p| p[1] < p[0]), "{crossings:?}");
    assert!(crossings[4].1 < c60 - 0.015, "{crossings:?}");
    // Every pole of a range converging, or none: the threshold is outside it.
    let fast = stability_sweep(&fork, &[2.4, 2.5], 60.0, 10.0, 1e-2);
    assert_eq!(fast, Threshold::BelowRange { first: 2.4 });
    let slow = stability_sweep(&fork, &[1.0, 1.5], 60.0, 10.0, 1e-2);
    assert_eq!(slow, Threshold::AboveRange { last: 1.5 });
}

/// Just above the threshold the error does not grow without bound: it settles into a
/// sustained oscillation (about 0.24 m at a = 2.3 1/s), which is not convergence,
/// however long the run: its envelope is no exponential, at 60 s as at 120 s.
#[test]
fn a_sustained_oscillation_does_not_converge() {
    let (_, fork) =
        common::catalogue().into_iter().find(|(_, m)| m.description.name == "forklift").unwrap();
    for (duration, window) in [(60.0, 10.0), (120.0, 20.0)] {
        let v = stability_run(&fork, 2.3, duration, 1e-3).verdict(window, false);
        assert!(!v.converges, "{duration} s: {v:?}");
        assert!(v.late_peak > 0.2 && v.level > 0.5 && v.level < 1.0, "{duration} s: {v:?}");
        let fit = v.fit.unwrap();
        assert!(fit.rate.abs() < 1e-3 && fit.r_squared < 0.5, "{duration} s: {v:?}");
    }
}

/// A seeded noisy run is bit-for-bit repeatable; another seed differs.
#[test]
fn seeded_noise_repeats() {
    let (_, m) =
        common::catalogue().into_iter().find(|(_, m)| m.description.name == "swerve").unwrap();
    let r = Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.5, phase: 0.0 };
    let noisy = |seed| Actuators {
        noise: Some(Noise { seed, position: 0.01, angle: 0.01, encoder: 0.0 }),
        ..Actuators::IDEAL
    };
    let a = simulate(&m, &r, &[1.0], Posture::new(2.0, 0.0, FRAC_PI_2), noisy(7), 5.0);
    let b = simulate(&m, &r, &[1.0], Posture::new(2.0, 0.0, FRAC_PI_2), noisy(7), 5.0);
    let c = simulate(&m, &r, &[1.0], Posture::new(2.0, 0.0, FRAC_PI_2), noisy(8), 5.0);
    assert_eq!(a, b);
    assert_ne!(a, c);
}

/// A reference whose feed-forward is missing: eq. (5) alone then lags a moving
/// reference by v / a; integral action removes that steady error, and its anti-windup
/// bound holds the integrated error.
struct NoFeedForward(Line);

impl Reference<f64> for NoFeedForward {
    fn sample(&self, t: f64) -> wmr::Sample {
        let mut s = self.0.sample(t);
        s.vx = 0.0;
        s.vy = 0.0;
        s
    }
    fn duration(&self) -> f64 {
        self.0.duration
    }
}

#[test]
fn integral_action_removes_the_steady_error() {
    let (_, m) =
        common::catalogue().into_iter().find(|(_, m)| m.description.name == "mecanum").unwrap();
    let r = NoFeedForward(Line { x0: 0.0, y0: 0.0, heading: 0.0, speed: 0.2, duration: 30.0 });
    let start = Posture::new(0.0, 0.0, 0.0);
    let plain = simulate(&m, &r, &[1.0], start, Actuators::IDEAL, 30.0);
    let nan = wmr::Integral { gains: [f64::NAN, 0.5, 0.5], limit: 1.0 };
    assert!(Controller::new(&m, &[1.0], 1e-3).unwrap().with_integral(nan).is_err());
    // Proportional only: e_x -> v / a = 0.2 m.
    assert!((plain.last(0) - 0.2).abs() < 1e-3, "{}", plain.last(0));
    let integral = wmr::Integral { gains: [0.5, 0.5, 0.5], limit: 1.0 };
    let mut ctrl = Controller::new(&m, &[1.0], 1e-3).unwrap().with_integral(integral).unwrap();
    let mut plant = Plant::new(&m, Actuators::IDEAL, start);
    let t = run(&mut ctrl, &mut plant, &r, 30.0, 10, |_| {}).unwrap();
    assert!(t.last(0).abs() < 1e-3, "{}", t.last(0));
    // A bound below the needed 0.4 m s leaves part of the error: the clamp holds.
    let clamped = wmr::Integral { gains: [0.5, 0.5, 0.5], limit: 0.2 };
    let mut ctrl = Controller::new(&m, &[1.0], 1e-3).unwrap().with_integral(clamped).unwrap();
    let mut plant = Plant::new(&m, Actuators::IDEAL, start);
    let t = run(&mut ctrl, &mut plant, &r, 30.0, 10, |_| {}).unwrap();
    // v = a e + k I with I <= 0.2: e = (0.2 - 0.5 * 0.2) / 1 = 0.1 m.
    assert!((t.last(0) - 0.1).abs() < 1e-3, "{}", t.last(0));
}

/// Odometry from the plant's wheel motions follows the true posture with no first-step
/// jump: exactly where every angle is commanded (swerve), and within O(dt) where castor
/// angles evolve during the step (the plant moves on the angle at the step's start, the
/// encoders report it at the end).
#[test]
fn dead_reckoning_follows_the_plant() {
    for (name, tolerance) in [("swerve", 1e-9), ("powered_castor", 1e-3)] {
        let (_, m) =
            common::catalogue().into_iter().find(|(_, m)| m.description.name == name).unwrap();
        let r = Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.5, phase: 0.0 };
        let s0 = r.sample(0.0);
        let start = Posture::new(s0.x, s0.y, s0.theta);
        let n = m.description.wheels.len();
        let mut ctrl = Controller::new(&m, &[1.0], 1e-3).unwrap();
        let mut plant = Plant::new(&m, Actuators::IDEAL, start);
        let mut odo = wmr::DeadReckoning::new(start);
        let mut angles = [0.0; 16];
        for k in 0..5000 {
            plant.measured_angles(&mut angles[..n]);
            let out = ctrl.step(&r.sample(k as f64 * 1e-3), &odo.posture, &angles[..n]).unwrap();
            let cmd = out.wheels.to_vec();
            plant.step(&cmd, 1e-3).unwrap();
            odo.update(&&m, plant.wheels(), 1e-3).unwrap();
            if k == 0 {
                let jump = (odo.posture.x - start.x).hypot(odo.posture.y - start.y);
                assert!(
                    jump < 0.5 * 1e-3 * 1.01,
                    "{name}: the first step moves at most v dt: {jump}"
                );
            }
        }
        let p = plant.posture;
        let distance = 0.5 * 5.0;
        let e = (odo.posture.x - p.x).hypot(odo.posture.y - p.y);
        assert!(e < tolerance * distance, "{name}: drift {e} m over {distance} m");
    }
}

/// Encoder noise makes dead reckoning drift as a random walk: for a differential drive
/// driving straight, with white noise sigma on each wheel's phi_dot sampled every dt,
/// the distance estimate r (phi_l + phi_r) / 2 errs by r sigma sqrt(dt T / 2) after T
/// and the heading r (phi_r - phi_l) / (2 b) by r sigma sqrt(dt T / 2) / b (b the half
/// track), over 200 seeded runs within 15 % (the sample spread's own error is ~5 %).
#[test]
fn encoder_noise_drifts_the_odometry_as_a_random_walk() {
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/differential_drive.yaml")]
    struct Dd;
    use wmr::{DeadReckoning, Robot, WheelCommand};
    let (r, b, sigma, dt, t): (f64, f64, f64, f64, f64) = (0.1, 0.25, 0.5, 1e-3, 10.0);
    let start = Posture::new(0.0, 0.0, 0.0);
    let command = Dd::inverse(&start, &wmr::Velocity::new(1.0, 0.0, 0.0), &DdSensed::default())
        .unwrap()
        .command;
    let commands: Vec<WheelCommand> = wmr::Commands::wheels(&command).map(|(_, c)| c).collect();
    let (mut along, mut heading) = (Vec::new(), Vec::new());
    for seed in 0..200 {
        let noise = Noise { seed, position: 0.0, angle: 0.0, encoder: sigma };
        let mut plant = Plant::new(Dd, Actuators { noise: Some(noise), ..Actuators::IDEAL }, start);
        let mut odometry = DeadReckoning::new(start);
        let mut read = commands.clone();
        for _ in 0..(t / dt).round() as usize {
            plant.step(&commands, dt).unwrap();
            plant.encoders(&mut read);
            odometry.update(&Dd, &read, dt).unwrap();
        }
        let (p, q) = (plant.posture, odometry.posture);
        along.push((q.x - p.x) * p.theta.cos() + (q.y - p.y) * p.theta.sin());
        heading.push(q.theta - p.theta);
        // The plant itself went straight: the noise is in the readings only.
        assert!((p.x - t).abs() < 1e-9 && p.y.abs() < 1e-9, "{p:?}");
    }
    let spread = |xs: &[f64]| {
        let m = xs.iter().sum::<f64>() / xs.len() as f64;
        (xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (xs.len() - 1) as f64).sqrt()
    };
    let expected_along = r * sigma * (dt * t / 2.0).sqrt();
    let expected_heading = expected_along / b;
    let (a, h) = (spread(&along), spread(&heading));
    assert!((a / expected_along - 1.0).abs() < 0.15, "along {a:e} vs {expected_along:e}");
    assert!((h / expected_heading - 1.0).abs() < 0.15, "heading {h:e} vs {expected_heading:e}");
}
