//! The paper's line experience (Gracia and Tornero, section V.C, Fig. 9): the forklift
//! converging to a straight line at 0.5 m/s with the measured low-level loops, a = 1
//! and a = 0.5 1/s, and the velocity errors of Fig. 9(c).
//!
//! The figure is the real truck's: about 12 % overshoot and a 2 % settling time of about
//! 5 s at a = 1, none at a = 0.5. With the loops the paper states (steering first order
//! settling in 1.5 s, traction second order in 3.5 s with 15 %), the simulation does not
//! reach 12 %: actuated as section V.A says and V.C simulates (beta3 and phi3 only, the
//! fixed wheels free), the lateral error overshoots 4.2 % and settles in 3.3 s, which
//! the linearized model below reproduces; with every wheel driven through its own loop
//! (the catalogue description, whose fixed wheels' differential also turns the truck),
//! 8.6 % and 4.9 s, the paper's 5 s. 12 % would need a steering loop settling in about
//! 2.1 s (1.85 s for the catalogue truck). These tests pin what the model does.

mod common;

use std::f64::consts::FRAC_PI_2;
use wmr::model::Model;
use wmr::{Controller, Line, Posture};
use wmr_sim::report::forward_turning;
use wmr_sim::sim::{Actuators, Plant, Trace, run, second_order};

/// The catalogue forklift, and the same truck actuated as the paper's simulation:
/// steering angle and steering wheel rotation only.
fn forklifts() -> (Model, Model) {
    let root = common::repo_root().join("robots/forklift.yaml");
    let text = std::fs::read_to_string(&root).unwrap();
    let paper = text.replace(
        "    beta: 0\n    radius: 0.229\n",
        "    beta: 0\n    radius: 0.229\n    driven: false\n",
    );
    assert_eq!(paper.matches("driven: false").count(), 2, "both fixed wheels are freed");
    (Model::load(&root).unwrap(), Model::parse("forklift_paper.yaml", &paper).unwrap())
}

/// Fig. 9's run: the line x = 0 along +Y at 0.5 m/s, the truck at rest `d` beside it,
/// facing along it; the controller is the catalogue one, the plant `plant`.
fn line_run(controller: &Model, plant: &Model, a: f64, d: f64) -> Trace {
    let line = Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: 40.0 };
    let mut ctrl = Controller::new(controller, &[a], 1e-3).unwrap();
    let mut plant = Plant::new(plant, Actuators::PAPER_FORKLIFT, Posture::new(d, 0.0, 0.0));
    run(&mut ctrl, &mut plant, &line, 40.0, 10, |_| {}).unwrap()
}

/// (overshoot, 2 % settling time) of a signal starting at `start` (its sign opposite to
/// the overshoot's).
fn overshoot_settling(signal: &[(f64, f64)], start: f64) -> (f64, f64) {
    let overshoot = signal.iter().map(|s| -s.1 / start).fold(0.0, f64::max);
    let settled = signal.iter().rev().find(|s| s.1.abs() > 0.02 * start.abs()).map_or(0.0, |s| s.0);
    (overshoot, settled)
}

fn lateral(t: &Trace) -> Vec<(f64, f64)> {
    t.records.iter().map(|r| (r.t, r.errors[0])).collect()
}

/// The run linearized about the line (heading theta, steering angle beta and lateral
/// offset x small), from the paper's (39), (41) and (44): omega = -u / e; the steering
/// wheel's no-slip row gives u = v tan(beta) / k with k = (l3 - e) / e, and (41) asks
/// beta_ref = atan(k u_c / v_c) with u_c = a e_x + (V + a e_y) theta, v_c = V + a e_y;
/// beta follows beta_ref in first order, v follows v_c in second order (the traction,
/// on phi3). The along-line error e_y is not small (the truck starts at rest), so
/// e_y theta stays. Integrated by RK4; returns e_x = -x every 10 ms.
fn linearized(a: f64, d: f64) -> Vec<(f64, f64)> {
    let (e, l3, speed) = (1.45, 2.70, 0.5);
    let k = (l3 - e) / e;
    let tau = 1.5 / 4.0;
    let (zeta, wn) = second_order(3.5, 0.15);
    let f = |s: [f64; 6]| {
        let [x, theta, beta, e_y, v, dv] = s;
        let (u_c, v_c) = (-a * x + (speed + a * e_y) * theta, speed + a * e_y);
        let u = v * beta / k;
        let ddv = wn * wn * (v_c - v) - 2.0 * zeta * wn * dv;
        [u - v * theta, -u / e, (k * u_c / v_c - beta) / tau, speed - v, dv, ddv]
    };
    let h = 1e-3;
    let mut s = [d, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut out = Vec::new();
    for n in 0..=40_000 {
        if n % 10 == 0 {
            out.push((n as f64 * h, -s[0]));
        }
        let step = |s: [f64; 6], k: [f64; 6], c: f64| std::array::from_fn(|i| s[i] + c * k[i]);
        let k1 = f(s);
        let k2 = f(step(s, k1, h / 2.0));
        let k3 = f(step(s, k2, h / 2.0));
        let k4 = f(step(s, k3, h));
        s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    out
}

#[test]
fn fig_9_the_line_at_a_1_overshoots_and_at_a_05_does_not() {
    let (catalogue, paper) = forklifts();
    // Actuated as the paper simulates, from 5 cm (the linear regime): the model's
    // overshoot (4.13 %) and settling time (3.30 s).
    let d = 0.05;
    let (os, ts) = overshoot_settling(&lateral(&line_run(&catalogue, &paper, 1.0, d)), -d);
    let (os_lin, ts_lin) = overshoot_settling(&linearized(1.0, d), -d);
    assert!((os_lin - 0.0413).abs() < 5e-4 && (ts_lin - 3.30).abs() < 0.02, "{os_lin} {ts_lin}");
    assert!((os - os_lin).abs() < 0.002, "overshoot {os} against the model's {os_lin}");
    assert!((ts - ts_lin).abs() < 0.05, "settling {ts} s against the model's {ts_lin} s");
    // From 0.5 m, every wheel driven: the paper's 5 s settling; an overshoot below the
    // real truck's 12 %.
    let d = 0.5;
    let (os, ts) = overshoot_settling(&lateral(&line_run(&catalogue, &catalogue, 1.0, d)), -d);
    assert!((ts - 5.0).abs() < 0.25, "settling {ts} s, the paper's about 5 s");
    assert!(os > 0.05 && os < 0.12, "overshoot {os}");
    // a = 0.5: slower, and no overshoot, for either actuation and the model.
    for plant in [&catalogue, &paper] {
        let (os, ts) = overshoot_settling(&lateral(&line_run(&catalogue, plant, 0.5, d)), -d);
        assert!(os < 1e-3 && ts > 7.5, "a = 0.5: overshoot {os}, settling {ts} s");
    }
    assert!(overshoot_settling(&linearized(0.5, 0.05), -0.05).0 < 1e-4);
}

/// Fig. 9(c): the low level does not realize the commanded velocities at once. Those
/// velocity errors are what takes the errors off (6): e' = pdot_ref - pdot, so the
/// commanded velocity pdot_ref + a e less the actual one is e' + a e, to the record.
/// The faster pole asks more of the low level (the paper's explanation of the
/// oscillation at a = 1); both vanish as the truck settles.
#[test]
fn fig_9c_velocity_errors_grow_with_the_pole_and_vanish() {
    let (catalogue, paper) = forklifts();
    // Every step recorded: e(t + dt) - e(t) is the step's motion exactly (the plant moves
    // on the wheel motions averaged over the step, Record::velocity).
    let (a, dt) = (1.0, 1e-3);
    let line = Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: 10.0 };
    let mut ctrl = Controller::new(&catalogue, &[a], dt).unwrap();
    let mut plant = Plant::new(&paper, Actuators::PAPER_FORKLIFT, Posture::new(0.5, 0.0, 0.0));
    let fine = run(&mut ctrl, &mut plant, &line, 10.0, 1, |_| {}).unwrap();
    let mut worst: f64 = 0.0;
    for w in fine.records.windows(2) {
        let (r, next) = (&w[0], &w[1]);
        let (cmd, moved) = (r.commanded, r.velocity);
        let miss = |k: usize, c: f64, m: f64| {
            c - m - ((next.errors[k] - r.errors[k]) / dt + a * r.errors[k])
        };
        let gap = miss(0, cmd.vx, moved.vx).hypot(miss(1, cmd.vy, moved.vy));
        // A step moves along an arc: its chord turns by omega dt / 2 from the velocity.
        let chord = moved.vx.hypot(moved.vy) * moved.omega.abs() * dt / 2.0;
        worst = worst.max(gap / (chord + 1e-9));
    }
    assert!(worst < 1.01, "velocity error against e' + a e: {worst} times the chord's");
    // The forward and turning velocity errors, after the start's first second.
    let peak = |t: &Trace, from: f64| {
        t.records[..t.records.len() - 1]
            .iter()
            .filter(|r| r.t >= from)
            .map(|r| {
                let (c, v) = (forward_turning(&r.commanded), forward_turning(&r.velocity));
                (c.0 - v.0).abs().max((c.1 - v.1).abs())
            })
            .fold(0.0, f64::max)
    };
    for plant in [&catalogue, &paper] {
        let fast = line_run(&catalogue, plant, 1.0, 0.5);
        let slow = line_run(&catalogue, plant, 0.5, 0.5);
        let (f, s) = (peak(&fast, 1.0), peak(&slow, 1.0));
        assert!(f > 1.5 * s && s > 0.1, "a = 1: {f} m/s, a = 0.5: {s} m/s");
        assert!(peak(&fast, 20.0) < 1e-3 && peak(&slow, 20.0) < 1e-3);
    }
}
