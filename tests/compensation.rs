//! Compensating the low level (issue 14, part 2): the forklift's stability threshold
//! with and without it on the same plant (section V.C), a model 20 % off, posture
//! and encoder noise, Fig. 7's corner and Fig. 8's circle; ideal loops change no command; the
//! feed-forward through the simulator's exact loops against bounds derived for a held
//! command; the model's and the robot's refusals.

mod common;

use std::f64::consts::FRAC_PI_2;
use wmr::control::{LowLevel, SecondOrder, feedforward};
use wmr::model::Model;
use wmr::{
    Circle, ControlError, Controller, Kinematics, Line, Polyline, Posture, Reference,
    WheelAcceleration, WheelCommand, WithHeading,
};
use wmr_sim::sim::{
    Actuators, DriveDynamics, Noise, Plant, SteerDynamics, Threshold, Trace, run, second_order,
    sweep,
};

const DT: f64 = 1e-3;

fn forklift() -> Model {
    common::catalogue().into_iter().find(|(_, m)| m.description.name == "forklift").unwrap().1
}

/// Section V.C's run: the line at 0.5 m/s from 0.3 m beside it, 60 s, with the
/// controller's model of the loops `model` (none: plain).
fn line_run(m: &Model, a: f64, act: Actuators, model: Option<LowLevel<f64>>) -> Trace {
    let r = Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: 60.0 };
    let mut ctrl = Controller::new(m, &[a], DT).unwrap();
    if let Some(low) = model {
        ctrl = ctrl.with_compensation(low).unwrap();
    }
    let mut plant = Plant::new(m, act, Posture::new(0.3, 0.0, 0.0));
    run(&mut ctrl, &mut plant, &r, 60.0, 10, |_| {}).unwrap()
}

/// The plain loop stops converging where its envelope's rate reaches zero, at the
/// closed form 8 / (T_s + 4 T) = 2.283 1/s (tests/closed_loop.rs derives it). On the
/// same plant the compensated loop converges at every pole the sample time's rule
/// allows, up to 1 / (10 T) = 100 1/s, 43.8 times that threshold: its error obeys
/// (s + a) D(s) e = 0, D the traction's polynomial, and decays at min(a, zeta wn) =
/// 1.143 1/s (measured 1.06 at twice the threshold: the heading's own slow mode, v / d
/// = 0.5 / 1.45 = 0.34 1/s, mixes in at a small amplitude; 12 % allowed). With a model
/// 20 % slower or faster than the plant it still converges at ten times the threshold
/// (its first failures were measured at 45 and 68 1/s).
#[test]
fn compensation_lifts_the_threshold_to_the_sample_time_rule() {
    let m = forklift();
    let act = Actuators::PAPER_FORKLIFT;
    let poles: Vec<f64> = (0..6).map(|k| 2.1 + 0.05 * k as f64).collect();
    let plain = sweep(&poles, 10.0, false, |a| Some(line_run(&m, a, act, None))).1;
    let Threshold::At { crossing: Some(c), .. } = plain else { panic!("{plain:?}") };
    assert!((c - 8.0 / (3.5 + 4.0 * DT)).abs() < 0.01, "plain threshold {c}");

    let model = act.low_level();
    let (zeta, wn) = second_order(3.5, 0.15);
    let high = [2.0 * c, 5.0 * c, 10.0 * c, 20.0 * c, 0.1 / DT];
    let (points, compensated) =
        sweep(&high, 10.0, false, |a| Some(line_run(&m, a, act, Some(model))));
    assert_eq!(compensated, Threshold::AboveRange { last: 0.1 / DT }, "{points:?}");
    // Down to rounding (1e-12 of the start measured).
    assert!(points.iter().all(|p| p.verdict.level < 1e-9), "{points:?}");
    let rate = line_run(&m, 2.0 * c, act, Some(model)).envelope_decay(1.5, 1e-3, false);
    let predicted = (2.0 * c).min(zeta * wn);
    assert!(rate.is_some_and(|f| (f.rate / predicted - 1.0).abs() < 0.12), "{rate:?}");
    // The plain loop at twice its threshold grows.
    assert!(!line_run(&m, 2.0 * c, act, None).converges(10.0, false));

    for k in [1.2, 0.8] {
        let off = model.scaled(k);
        let (points, t) = sweep(&high[..3], 10.0, false, |a| Some(line_run(&m, a, act, Some(off))));
        assert_eq!(t, Threshold::AboveRange { last: 10.0 * c }, "model x {k}: {points:?}");
    }
}

/// With 1 cm and 0.01 rad of noise on the measured posture, the compensated loop at
/// twice the plain threshold settles on a floor below 1 mm (0.66 mm measured), where
/// the plain one, at the same pole, grows.
#[test]
fn posture_noise_leaves_a_millimetre_floor() {
    let m = forklift();
    let noise = Noise { seed: 7, position: 0.01, angle: 0.01, encoder: 0.0 };
    let act = Actuators { noise: Some(noise), ..Actuators::PAPER_FORKLIFT };
    let a = 2.0 * 2.283;
    let comp = line_run(&m, a, act, Some(act.low_level()));
    assert!(comp.converges(10.0, false) && comp.envelope(50.0, 61.0, false) < 1e-3);
    assert!(!line_run(&m, a, act, None).converges(10.0, false));
}

/// Fig. 7's corner (aligned start) and Fig. 8's circle (0.2 m off), with the paper's
/// loops: compensated, the corner's peak error falls by a quarter at a = 1 1/s (0.477
/// against 0.623 m measured; 15 % required) and a third at a = 2 (0.351 against 0.517;
/// 25 %); the circle's error is within 1 mm in half the time at a = 1 (5.8 against 12.0
/// s; 0.6 required) and at a = 2, where the plain loop still rings after 30 s (1.8 cm),
/// below 1e-6 m.
#[test]
fn the_corner_and_the_circle_are_tracked_closer() {
    let m = forklift();
    let act = Actuators::PAPER_FORKLIFT;
    let corner = Polyline { points: vec![[0.0, -1.0], [4.0, -1.0], [4.0, 3.0]], speed: 0.5 };
    let circle = Circle { cx: 0.0, cy: 0.0, radius: 5.0, speed: 0.5, phase: -FRAC_PI_2 };
    let go = |r: &dyn Reference<f64>, a: f64, start: Posture, d: f64, comp: bool| {
        let mut ctrl = Controller::new(&m, &[a], DT).unwrap();
        if comp {
            ctrl = ctrl.with_compensation(act.low_level()).unwrap();
        }
        let mut plant = Plant::new(&m, act, start);
        run(&mut ctrl, &mut plant, r, d, 10, |_| {}).unwrap()
    };
    let within = |t: &Trace, band: f64| {
        t.records.iter().rev().find(|r| r.errors[0].hypot(r.errors[1]) > band).map_or(0.0, |r| r.t)
    };
    let aligned = Posture::new(0.0, -1.0, -FRAC_PI_2);
    let off = Posture::new(0.2, -5.2, -FRAC_PI_2);
    for (a, drop) in [(1.0, 0.85), (2.0, 0.75)] {
        let plain = go(&corner, a, aligned, 16.0, false).envelope(7.0, 17.0, false);
        let comp = go(&corner, a, aligned, 16.0, true).envelope(7.0, 17.0, false);
        assert!(comp < drop * plain, "a = {a}: corner {comp} m against {plain} m");
    }
    let (plain, comp) = (go(&circle, 1.0, off, 90.0, false), go(&circle, 1.0, off, 90.0, true));
    assert!(within(&comp, 1e-3) < 0.6 * within(&plain, 1e-3));
    let (plain, comp) = (go(&circle, 2.0, off, 90.0, false), go(&circle, 2.0, off, 90.0, true));
    assert!(plain.envelope(30.0, 91.0, false) > 1e-2 && comp.envelope(30.0, 91.0, false) < 1e-6);
}

/// With ideal loops the feed-forward vanishes: on every catalogue and test robot the
/// compensated controller sends exactly the plain one's commands, step by step, and the
/// runs are the same to the bit.
#[test]
fn ideal_loops_change_no_command() {
    for (path, m) in common::catalogue() {
        let circle = Circle { cx: 0.0, cy: 0.0, radius: 3.0, speed: 0.3, phase: -FRAC_PI_2 };
        let full = m.class.robot_type.full_maneuverability();
        let r: &dyn Reference<f64> =
            if full { &WithHeading { path: circle, theta: 0.0 } } else { &circle };
        let start = Posture::new(0.1, -3.05, common::start_heading(&m, &r.sample(0.0)));
        let mut traces = Vec::new();
        for comp in [false, true] {
            let mut ctrl = Controller::new(&m, &[1.0], DT).unwrap();
            if comp {
                ctrl = ctrl.with_compensation(LowLevel::IDEAL).unwrap();
            }
            let mut plant = Plant::new(&m, Actuators::IDEAL, start);
            traces.push(run(&mut ctrl, &mut plant, r, 10.0, 1, |_| {}).unwrap());
        }
        assert!(traces[0] == traces[1], "{}", path.display());
    }
    // And the function itself, every wheel kind: any derivatives, ideal loops, the
    // command as it is; a steady command (no derivatives) through real loops too.
    let m = forklift();
    let acc =
        WheelAcceleration { phi_ddot: 3.0, beta_dot: -2.0, beta_ddot: 5.0, roller_phi_ddot: 1.0 };
    let paper = Actuators::PAPER_FORKLIFT.low_level();
    for i in 0..m.wheel_count() {
        let spec = m.wheel(i);
        let c = WheelCommand::rest(spec.kind, 0.4).with_phi_dot(-2.5);
        assert_eq!(feedforward(&LowLevel::IDEAL, &spec, c, &acc, 7.0), c);
        assert_eq!(feedforward(&paper, &spec, c, &WheelAcceleration::ZERO, 0.0), c);
    }
}

/// The steering loop's feed-forward through the simulator's exact first-order loop
/// (tau = 1.5 s / 4), held over each 1 ms step: the commanded angle a step response
/// beta_k = B (1 - e^(-t / tau_r)) from the wheel's own angle. The error eps = beta -
/// beta_k obeys tau eps' = -eps + (u_n - u*(t)), u* = beta_k + tau beta_k' the ideal
/// continuous command, which the held one misses by at most T max |u*'|: so |eps| <= T
/// max |u*'| = T (B / tau_r) |1 - tau / tau_r| (the kernel's integral is 1). Without the
/// feed-forward the angle lags by tau B (e^(-t/tau_r) - e^(-t/tau)) / (tau_r - tau), 0.32
/// rad at its peak: over 600 times the bound (measured: 1.1e-4 rad with it, the bound
/// 5e-4).
#[test]
fn steering_feedforward_follows_the_commanded_step() {
    let m = forklift();
    let steer = 2;
    let spec = m.wheel(steer);
    let act = Actuators { steer: SteerDynamics::FirstOrder { settling: 1.5 }, ..Actuators::IDEAL };
    let model = act.low_level();
    let (tau, tau_r, b) = (model.steering, 0.5, 1.0);
    assert_eq!(tau, 0.375);
    let bound = DT * (b / tau_r) * (1.0 - tau / tau_r).abs();
    // The lag's peak, where e^(-t/tau_r) / tau_r = e^(-t/tau) / tau.
    let t_peak = (tau_r.ln() - tau.ln()) / (1.0 / tau - 1.0 / tau_r);
    let lag_peak = tau * b * ((-t_peak / tau_r).exp() - (-t_peak / tau).exp()) / (tau_r - tau);
    for compensate in [true, false] {
        let mut plant = Plant::new(&m, act, Posture::new(0.0, 0.0, 0.0));
        let mut worst = 0.0f64;
        for k in 0..3000 {
            let t = k as f64 * DT;
            let beta = b * (1.0 - (-t / tau_r).exp());
            let acc = WheelAcceleration {
                beta_dot: b / tau_r * (-t / tau_r).exp(),
                ..WheelAcceleration::ZERO
            };
            let kinematic = WheelCommand::rest(spec.kind, beta);
            let mut commands: Vec<WheelCommand> =
                plant.wheels().iter().map(|w| w.at_rest()).collect();
            commands[steer] = if compensate {
                feedforward(&model, &spec, kinematic, &acc, 0.0)
            } else {
                kinematic
            };
            worst = worst.max((plant.wheels()[steer].beta().unwrap() - beta).abs());
            plant.step(&commands, DT).unwrap();
        }
        if compensate {
            assert!(worst <= bound, "{worst} rad against the bound {bound}");
        } else {
            // The held command adds at most the same bound to the continuous lag.
            assert!((worst - lag_peak).abs() <= bound, "{worst} against {lag_peak}");
            assert!(lag_peak > 600.0 * bound, "{lag_peak} {bound}");
        }
    }
}

/// The traction loop's feed-forward through the simulator's exact second order (3.5 s,
/// 15 %), held over each step: the commanded rate phi_k = P (1 - (1 + t / tau_r)
/// e^(-t / tau_r)), which starts at rest with the wheel (phi_k(0) = phi_k'(0) = 0). The
/// error obeys D(d/dt) eps = wn^2 (u_n - u*(t)), u* = phi_k + 2 zeta / wn phi_k' +
/// phi_k'' / wn^2, so |eps| <= ||g||_1 T max |u*'|, g the loop's impulse response
/// (unit gain): ||g||_1 = (1 + q) / (1 - q), q = e^(-zeta pi / sqrt(1 - zeta^2)), the
/// overshoot 0.15 (measured: 6.5e-4 rad/s against the bound 1.7e-3). Without the
/// feed-forward the rate lags by 1.03 rad/s.
#[test]
fn traction_feedforward_follows_the_commanded_rate() {
    let m = forklift();
    let wheel = 0;
    let spec = m.wheel(wheel);
    let act = Actuators {
        drive: DriveDynamics::SecondOrder { settling: 3.5, overshoot: 0.15 },
        ..Actuators::IDEAL
    };
    let model = act.low_level();
    let SecondOrder { natural_frequency: wn, damping: zeta } = model.traction.unwrap();
    let (p, tau_r) = (4.0, 0.8);
    let e = |t: f64| (-t / tau_r).exp();
    // The rate and its first three derivatives.
    let rate = |t: f64| p * (1.0 - (1.0 + t / tau_r) * e(t));
    let d1 = |t: f64| p * t / tau_r.powi(2) * e(t);
    let d2 = |t: f64| p / tau_r.powi(2) * (1.0 - t / tau_r) * e(t);
    let d3 = |t: f64| p / tau_r.powi(3) * (t / tau_r - 2.0) * e(t);
    let (c1, c2) = (2.0 * zeta / wn, 1.0 / (wn * wn));
    let max_u_rate =
        (0..100_000).map(|k| k as f64 * 1e-4).map(|t| (d1(t) + c1 * d2(t) + c2 * d3(t)).abs());
    let max_u_rate = max_u_rate.fold(0.0, f64::max);
    let q = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((q - 0.15).abs() < 1e-12);
    let bound = (1.0 + q) / (1.0 - q) * DT * max_u_rate;
    for compensate in [true, false] {
        let mut plant = Plant::new(&m, act, Posture::new(0.0, 0.0, 0.0));
        let mut worst = 0.0f64;
        for k in 0..8000 {
            let t = k as f64 * DT;
            let kinematic = WheelCommand::rest(spec.kind, 0.0).with_phi_dot(rate(t));
            let acc = WheelAcceleration { phi_ddot: d1(t), ..WheelAcceleration::ZERO };
            let mut commands: Vec<WheelCommand> =
                plant.wheels().iter().map(|w| w.at_rest()).collect();
            commands[wheel] = if compensate {
                feedforward(&model, &spec, kinematic, &acc, d2(t))
            } else {
                kinematic
            };
            worst = worst.max((plant.wheels()[wheel].phi_dot() - rate(t)).abs());
            plant.step(&commands, DT).unwrap();
        }
        if compensate {
            assert!(worst <= bound && bound < 0.01, "{worst} rad/s against the bound {bound}");
        } else {
            assert!(worst > 100.0 * bound, "{worst} rad/s");
        }
    }
}

/// The model's parameters and the robots compensation cannot serve are refused with
/// what is wrong.
#[test]
fn bad_models_and_passive_hub_castors_are_refused() {
    let m = forklift();
    let ctrl = || Controller::new(&m, &[1.0], DT).unwrap();
    let order = |wn: f64, zeta: f64| Some(SecondOrder { natural_frequency: wn, damping: zeta });
    for (low, what) in [
        (LowLevel { steering: -0.1, traction: None }, "steering time constant"),
        (LowLevel { steering: f64::NAN, traction: None }, "steering time constant"),
        (LowLevel { steering: 0.3, traction: order(0.0, 0.5) }, "traction natural frequency"),
        (LowLevel { steering: 0.3, traction: order(2.0, f64::INFINITY) }, "traction damping"),
    ] {
        let e = ctrl().with_compensation(low).unwrap_err();
        assert!(matches!(e, ControlError::LowLevel { .. }), "{e:?}");
        let text = e.to_string();
        assert!(text.contains(what) && text.contains("positive finite"), "{text}");
    }
    // Overdamped and critically damped traction are models too.
    for zeta in [1.0, 2.5] {
        assert!(
            ctrl()
                .with_compensation(LowLevel { steering: 0.0, traction: order(3.0, zeta) })
                .is_ok()
        );
    }
    let hub = common::catalogue()
        .into_iter()
        .find(|(_, m)| m.description.name == "steered_castors")
        .unwrap()
        .1;
    let c = Controller::new(&hub, &[1.0], DT).unwrap();
    let e = c.clone().with_compensation(Actuators::PAPER_FORKLIFT.low_level()).unwrap_err();
    assert!(matches!(e, ControlError::Unsupported(_)) && e.to_string().contains("castor"));
    // Its steering alone can be compensated.
    let steering = LowLevel { steering: 0.375, traction: None };
    assert!(c.with_compensation(steering).is_ok());
}

/// Behind the safety layer (wheel speed 8 rad/s, wheel acceleration 20 rad/s^2,
/// steering rate 1 rad/s), at twice the plain threshold: every command the compensated
/// controller's wheels receive keeps the limits, the layer scales only the start (430
/// steps measured) and the error goes to rounding (1e-12 m); the plain loop is held at
/// the limits the whole run (59861 of 60000 steps) and misses the line by 1.3 m.
#[test]
fn compensated_commands_behind_the_safety_layer_keep_the_limits() {
    use wmr::safety::Inputs;
    use wmr::{Limits, Safe, Status};
    let m = forklift();
    let act = Actuators::PAPER_FORKLIFT;
    let limits = Limits {
        wheel_speed: Some(8.0),
        wheel_acceleration: Some(20.0),
        steering_rate: Some(1.0),
        ..Limits::default()
    };
    let r = Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: 60.0 };
    for compensate in [true, false] {
        let mut ctrl = Controller::new(&m, &[2.0 * 2.283], DT).unwrap();
        if compensate {
            ctrl = ctrl.with_compensation(act.low_level()).unwrap();
        }
        let mut safe = Safe::new(ctrl, Some(limits)).unwrap();
        let mut plant = Plant::new(&m, act, Posture::new(0.3, 0.0, 0.0));
        let mut prev: Vec<WheelCommand> = plant.wheels().to_vec();
        let (mut held, mut late) = (0, 0.0f64);
        for k in 0..60_000 {
            let t = k as f64 * DT;
            let s = r.sample(t);
            if t > 50.0 {
                late = late.max((s.x - plant.posture.x).hypot(s.y - plant.posture.y));
            }
            let p = plant.posture;
            let out = safe.step(Inputs::new(Some(&s), &p)).unwrap();
            held += usize::from(out.status != Status::Tracking);
            for (w, q) in out.wheels.iter().zip(&prev) {
                assert!(w.phi_dot().abs() <= 8.0 + 1e-9, "step {k}: {w:?}");
                assert!((w.phi_dot() - q.phi_dot()).abs() <= 20.0 * DT + 1e-9, "step {k}");
                if let (Some(b), Some(c)) = (w.beta(), q.beta()) {
                    assert!((b - c).abs() <= DT + 1e-12, "step {k}: {b} after {c}");
                }
            }
            prev = out.wheels.to_vec();
            plant.step(&prev, DT).unwrap();
        }
        if compensate {
            assert!(held < 1000 && late < 1e-6, "{held} steps held, {late} m");
        } else {
            assert!(held > 59_000 && late > 0.5, "{held} steps held, {late} m");
        }
    }
}

/// On the fixed axle (a differential drive, R on its axle) the heading loop is
/// differentiated too: with the paper's traction loops on a circle of 3 m at 0.3 m/s,
/// from 0.1 m off, the plain loop at a = 1 1/s still misses by 1.09 m after 50 s while
/// the compensated one is at rounding (6e-14 m measured).
#[test]
fn the_heading_loop_is_compensated_on_the_axle() {
    let m = common::catalogue()
        .into_iter()
        .find(|(_, m)| m.description.name == "differential_drive")
        .unwrap()
        .1;
    let act = Actuators::PAPER_FORKLIFT;
    let circle = Circle { cx: 0.0, cy: 0.0, radius: 3.0, speed: 0.3, phase: -FRAC_PI_2 };
    let start = Posture::new(0.1, -3.05, 0.0);
    let late = |comp: bool| {
        let mut ctrl = Controller::new(&m, &[1.0], DT).unwrap();
        if comp {
            ctrl = ctrl.with_compensation(act.low_level()).unwrap();
        }
        let mut plant = Plant::new(&m, act, start);
        run(&mut ctrl, &mut plant, &circle, 60.0, 10, |_| {}).unwrap().envelope(50.0, 61.0, false)
    };
    let (plain, comp) = (late(false), late(true));
    assert!(plain > 0.5 && comp < 1e-9, "plain {plain} m, compensated {comp} m");
}

/// A derived controller in single precision (what a Cortex-M4F runs) compensates as its
/// double-precision twin does, stepped on the twin's closed loop (the postures it sees,
/// cast) for 20 s: the kinematic rates agree within 1e-5 of the commands' size and the
/// angles within 1e-5 rad (f32's tolerance, 64 epsilons, is 7.6e-6; 3.8e-6 and 7.7e-6
/// measured); the sent rates within 2 / (wn^2 T) times that, 4e-3, since the backward
/// difference of phi_ddot divides two roundings by T (1.5e-4 measured).
#[test]
fn single_precision_compensates_as_double_does() {
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/forklift.yaml")]
    struct Fork;
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/forklift.yaml", float = "f32")]
    struct Fork32;
    let act = Actuators::PAPER_FORKLIFT;
    let low = act.low_level();
    let low32 = LowLevel {
        steering: low.steering as f32,
        traction: low.traction.map(|t| SecondOrder {
            natural_frequency: t.natural_frequency as f32,
            damping: t.damping as f32,
        }),
    };
    let mut c64 = Controller::new(Fork, &[2.0], DT).unwrap().with_compensation(low).unwrap();
    let mut c32 =
        Controller::new(Fork32, &[2.0f32], DT as f32).unwrap().with_compensation(low32).unwrap();
    let r = Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: 20.0 };
    let r32 = Line { x0: 0.0f32, y0: 0.0, heading: FRAC_PI_2 as f32, speed: 0.5, duration: 20.0 };
    let mut plant = Plant::new(Fork, act, Posture::new(0.3, 0.0, 0.0));
    // The worst difference of the compensated rates (relative to the commands' size),
    // of the kinematic ones, and of the angles.
    let (mut sent, mut kinematic, mut angles) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..20_000 {
        let t = k as f64 * DT;
        let p = plant.posture;
        let p32 = Posture::new(p.x as f32, p.y as f32, p.theta as f32);
        let wheels: Vec<WheelCommand> = c64.step(&r.sample(t), &p, &[]).unwrap().wheels.to_vec();
        let w32 = c32.step(&r32.sample(t as f32), &p32, &[]).unwrap().wheels.to_vec();
        let size = wheels.iter().map(|w| w.phi_dot().abs()).fold(1.0, f64::max);
        let pairs = [(&wheels[..], &w32[..]), (c64.kinematic_commands(), c32.kinematic_commands())];
        for (j, (w, v)) in pairs.into_iter().enumerate() {
            for (a, b) in w.iter().zip(v) {
                let d = (a.phi_dot() - f64::from(b.phi_dot())).abs() / size;
                if j == 0 {
                    sent = sent.max(d)
                } else {
                    kinematic = kinematic.max(d)
                }
                if let (Some(x), Some(y)) = (a.beta(), b.beta()) {
                    angles = angles.max((x - f64::from(y)).abs());
                }
            }
        }
        plant.step(&wheels, DT).unwrap();
    }
    let wn = low.traction.unwrap().natural_frequency;
    assert!(kinematic < 1e-5 && angles < 1e-5, "{kinematic} {angles}");
    assert!(sent < 2.0 / (wn * wn * DT) * 1e-5, "{sent}");
}

/// Encoder noise reaches the loop only through dead reckoning (the compensation reads no
/// encoder): localized by odometry (`wmr simulate --odometry --encoder-noise`) at twice
/// the plain threshold, the compensated loop's error as the controller sees it (the
/// reference against the estimate) still converges to a sub-millimetre floor, while the
/// estimate itself drifts as a random walk of the encoders' noise, so in proportion to
/// it: the same seed's noise at 0.01 and at 0.05 rad/s drifts five times as far (4.5 to
/// 5.5: the feedback moves the path a little). The plain loop diverges there, noise or
/// not.
#[test]
fn encoder_noise_enters_only_through_dead_reckoning() {
    let m = forklift();
    let a = 2.0 * 2.283;
    let r = Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: 60.0 };
    let closed = |sigma: f64, compensated: bool| {
        let noise = Noise { seed: 1, position: 0.0, angle: 0.0, encoder: sigma };
        let act = Actuators { noise: Some(noise), ..Actuators::PAPER_FORKLIFT };
        let mut ctrl = Controller::new(&m, &[a], DT).unwrap();
        if compensated {
            ctrl = ctrl.with_compensation(act.low_level()).unwrap();
        }
        let mut plant = Plant::new(&m, act, Posture::new(0.3, 0.0, 0.0)).with_odometry();
        let mut t = run(&mut ctrl, &mut plant, &r, 60.0, 10, |_| {}).unwrap();
        let drift = t.drift.expect("localized by odometry");
        // The errors the controller acts on: the reference against its estimate.
        for rec in &mut t.records {
            let e = rec.estimate.expect("localized by odometry");
            rec.errors =
                [rec.reference.x - e.x, rec.reference.y - e.y, rec.reference.theta - e.theta];
        }
        (t.verdict(10.0, false), drift)
    };
    let (seen, drift) = closed(0.05, true);
    assert!(seen.converges && seen.late_peak < 1e-3, "{seen:?}");
    assert!(drift > 1e-3, "drift {drift} m");
    let (_, small) = closed(0.01, true);
    assert!((4.5..5.5).contains(&(drift / small)), "drift {drift} m against {small} m");
    let (plain, _) = closed(0.05, false);
    assert!(!plain.converges, "{plain:?}");
    eprintln!(
        "encoder noise 0.05 rad/s, a = {a}: seen late peak {:.2e} m, drift {drift:.3e} m ({:.2}x that of 0.01 rad/s)",
        seen.late_peak,
        drift / small
    );
}
