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
//!
//! The circle experience (Fig. 8) is tested against the closed forms of section V.A on
//! the circle and against the linearization of the paper's loop; the SVG report, which
//! draws these figures, against what it promises to draw.

mod common;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use wmr::model::Model;
use wmr::{Circle, Controller, Line, Polyline, Posture, Reference};
use wmr_sim::analysis::plan;
use wmr_sim::report::forward_turning;
use wmr_sim::sim::{Actuators, Plant, Record, Trace, run, second_order};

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

/// The forklift's geometry as section V names it (Fig. 6, eq. 38), read from
/// robots/forklift.yaml: wheel 1 at (l12, -e), wheel 2 at (-l12, -e), both of radius r,
/// the steering wheel at (0, -l3) of radius r3.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Geometry {
    e: f64,
    l12: f64,
    l3: f64,
    r: f64,
    r3: f64,
}

fn geometry(m: &Model) -> Geometry {
    let w = &m.description.wheels;
    let (one, two, steer) = (&w[0], &w[1], &w[2]);
    assert!(one.x == -two.x && one.y == two.y && one.radius == two.radius, "{w:?}");
    assert!(steer.x.abs() < 1e-12, "the steering wheel on the truck's axis: {steer:?}");
    Geometry { e: -one.y, l12: one.x, l3: -steer.y, r: one.radius, r3: steer.radius }
}

/// The paper's inverse kinematics of the forklift for the velocity (u, w) of the origin
/// of R in R (u across the truck, w along it): [omega (39), phi_dot1, phi_dot2 (40),
/// beta3 (41), phi_dot3 (42) in the two-quadrant form (43)].
fn paper_ik(g: Geometry, u: f64, w: f64) -> [f64; 5] {
    let k = (g.l3 - g.e) / g.e;
    [
        -u / g.e,
        -(w - g.l12 * u / g.e) / g.r,
        -(w + g.l12 * u / g.e) / g.r,
        (k * u / w).atan(),
        -w.signum() * (k * k * u * u + w * w).sqrt() / g.r3,
    ]
}

/// Fig. 8's circle, as examples/forklift_circle.rs runs it: radius 5 m about the origin,
/// counter-clockwise at 0.5 m/s from (0, -5).
const RADIUS: f64 = 5.0;
const SPEED: f64 = 0.5;

/// Fig. 8's run: the truck at rest 0.2 m ahead of p_ref(0) and 0.2 m outside the
/// circle, facing along it; the catalogue controller at a = 1 for 90 s (1.4 laps).
fn circle_run(controller: &Model, plant: &Model, actuators: Actuators) -> Trace {
    let circle = Circle { cx: 0.0, cy: 0.0, radius: RADIUS, speed: SPEED, phase: -FRAC_PI_2 };
    let mut ctrl = Controller::new(controller, &[1.0], 1e-3).unwrap();
    let mut plant = Plant::new(plant, actuators, Posture::new(0.2, -5.2, -FRAC_PI_2));
    run(&mut ctrl, &mut plant, &circle, 90.0, 10, |_| {}).unwrap()
}

/// The circle's closed loop as the paper's equations give it, in continuous time and in
/// the frame turning with the reference, where the circle is an equilibrium: q, the
/// origin of R about the circle's centre turned by -phi(t) (phi = -pi/2 + V t / R, so
/// that p_ref is (R, 0) and its velocity (0, V)); psi = theta - phi; beta3; phi_dot3 and
/// its derivative. The control (44) at pole `a` through (41) and (43); beta3 follows in
/// first order (tau = 1.5 / 4 s), phi_dot3 in second order (3.5 s, 15 %); the truck moves
/// as its steering wheel rolls, the fixed wheels free (the paper's actuation): that
/// wheel's centre, (0, -l3) in R, moves at phi_dot3 r3 (sin beta3, -cos beta3)
/// (docs/conventions.md), which the rigid body with (39) makes (omega (l3 - e), w).
fn circle_loop(g: Geometry, a: f64, z: [f64; 6]) -> [f64; 6] {
    let turn = SPEED / RADIUS;
    let tau = 1.5 / 4.0;
    let (zeta, wn) = second_order(3.5, 0.15);
    let [q1, q2, psi, beta, phi, dphi] = z;
    let (s, c) = psi.sin_cos();
    let (c1, c2) = (a * (RADIUS - q1), SPEED - a * q2);
    let [_, _, _, beta_ref, phi_ref] = paper_ik(g, c * c1 + s * c2, -s * c1 + c * c2);
    let w = -phi * g.r3 * beta.cos();
    let omega = phi * g.r3 * beta.sin() / (g.l3 - g.e);
    let u = -g.e * omega;
    [
        c * u - s * w + turn * q2,
        s * u + c * w - turn * q1,
        omega - turn,
        (beta_ref - beta) / tau,
        dphi,
        wn * wn * (phi_ref - phi) - 2.0 * zeta * wn * dphi,
    ]
}

/// The eigenvalue of `circle_loop`'s linearization at `z` (central differences) with
/// the largest real part: the mode the errors' tail decays by.
fn slowest_mode(g: Geometry, a: f64, z: [f64; 6]) -> (f64, f64) {
    let h = 1e-6;
    let jacobian = nalgebra::DMatrix::from_fn(6, 6, |i, k| {
        let (mut up, mut down) = (z, z);
        up[k] += h;
        down[k] -= h;
        (circle_loop(g, a, up)[i] - circle_loop(g, a, down)[i]) / (2.0 * h)
    });
    let modes = jacobian.complex_eigenvalues();
    let slowest = modes.iter().max_by(|x, y| x.re.total_cmp(&y.re)).unwrap();
    (slowest.re, slowest.im)
}

/// Minus the least-squares slope of ln y over (t, y) points: a decay rate (1/s).
fn log_decay(points: impl Iterator<Item = (f64, f64)>) -> f64 {
    let pts: Vec<(f64, f64)> = points.map(|(t, y)| (t, y.ln())).collect();
    let n = pts.len() as f64;
    assert!(pts.len() >= 3 && pts.iter().all(|p| p.1.is_finite()));
    let (mt, my) =
        (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mt) * (p.0 - mt)).sum();
    -sxy / sxx
}

/// |p_ref - p| over [from, to].
fn distance(t: &Trace, from: f64, to: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
    t.records
        .iter()
        .filter(move |r| r.t >= from && r.t <= to)
        .map(|r| (r.t, r.errors[0].hypot(r.errors[1])))
}

/// Fig. 8 (section V.C): the forklift on a circle at 0.5 m/s, a = 1, with the measured
/// low-level loops. The figure is the real truck's; the paper's text gives the speed,
/// the pole and the loops, and says that the tracking is "more or less acceptable" while
/// beta3 "is constantly being corrected". The radius and the start are the figure's,
/// which the text does not give: the example's 5 m and 0.2 m are taken.
///
/// Asserted, each against a value derived here from robots/forklift.yaml's geometry
/// (e = 1.45, l12 = 0.46, l3 = 2.70 m, r = 0.229, r3 = 0.19 m) and the paper, for both
/// actuations (beta3 and phi3 only as the paper's, every wheel as the catalogue's) but
/// the tail's rate (the paper's only):
/// - at every record the commands are (39)-(43) of the commanded velocity (to 1e-12;
///   measured 1.3e-15);
/// - on the circle (from 60 s) the truck turns about the circle's centre, through which
///   the fixed wheels' axle passes: omega = V / R = 0.1 rad/s, the origin of R moving at
///   V / R (-e, sqrt(R^2 - e^2)) in R, so beta3 = -atan((l3 - e) / sqrt(R^2 - e^2)) =
///   -0.25552 rad, phi_dot = -2.29045, -1.88870 (fixed) and -2.60300 rad/s (steering),
///   commanded and actual, and theta_ref - theta = pi/2 + asin(e / R) = 1.86502 rad (R
///   faces +Y; the blades' tip is e ahead of the axle), all to 1e-8 (measured 4.1e-9);
/// - with ideal loops the distance |p_ref - p| decays at a (eq. 6: 0.99974 measured over
///   0-5 s; later the sampled loop's floor, 1e-7 m at 20 s, decays with the heading), and
///   the heading, which the two references leave free, converges at its internal rate
///   (V / e) sqrt(1 - (e / R)^2) = 0.33001 1/s (measured 0.32998);
/// - with the paper's loops the tail does not decay at a but at the slowest mode of the
///   paper's loop linearized about the circle, a real 0.31205 1/s (measured 0.31205 over
///   30-60 s, the heading 0.31203; the catalogue truck's 0.31173 is not asserted): the
///   loops couple the heading's slow mode into the position; the other modes
///   (0.47 +/- 1.84i, 1.17 +/- 1.21i, 1.36 1/s) are faster;
/// - the distance never exceeds the start's 0.283 m and is below 1e-9 m after one lap
///   (2.5e-10 m at 60 s); the steering command runs ahead of the wheel by 0.52 rad at the
///   start (the wheel at 0).
///
/// Not reproduced: the constant correction of beta3. The simulated wheel lags its
/// command by at most 2.2e-3 rad between 10 and 30 s and less than 4e-6 rad after, and
/// settles on the constant -0.25552 rad; the real truck's corrections come from what the
/// model leaves out (the paper's list: modelling errors, non-linearities, noise, the
/// actuators' coupling).
#[test]
fn fig_8_the_circle_settles_on_the_closed_forms_at_the_loops_slowest_rate() {
    let (catalogue, paper) = forklifts();
    let g = geometry(&catalogue);
    let yaml = Geometry { e: 1.45, l12: 0.46, l3: 2.70, r: 0.229, r3: 0.19 };
    assert!((g.e - yaml.e).abs() + (g.l12 - yaml.l12).abs() + (g.l3 - yaml.l3).abs() < 1e-12);
    assert!(g.r == yaml.r && g.r3 == yaml.r3, "{g:?}");
    // The steady state: the truck turns at V / R about the circle's centre, on the axle.
    let turn = SPEED / RADIUS;
    let across = (RADIUS * RADIUS - g.e * g.e).sqrt();
    let steady = paper_ik(g, -g.e * turn, across * turn);
    assert!((steady[0] - turn).abs() < 1e-15, "(39) turns at V / R");
    assert!((steady[3] + ((g.l3 - g.e) / across).atan()).abs() < 1e-15);
    let pinned = [0.1, -2.29045, -1.88870, -0.25552, -2.60300];
    assert!(steady.iter().zip(pinned).all(|(s, p)| (s - p).abs() < 1e-5), "{steady:?}");
    let heading = FRAC_PI_2 + (g.e / RADIUS).asin();
    let z_star = [RADIUS, 0.0, -(g.e / RADIUS).asin(), steady[3], steady[4], 0.0];
    let rest = circle_loop(g, 1.0, z_star);
    assert!(rest.iter().all(|d| d.abs() < 1e-12), "the circle is the loop's equilibrium: {rest:?}");

    for plant in [&paper, &catalogue] {
        let t = circle_run(&catalogue, plant, Actuators::PAPER_FORKLIFT);
        assert_eq!(t.failed_steps, 0);
        let (mut ik, mut settled): (f64, f64) = (0.0, 0.0);
        for r in &t.records {
            let (s, c) = r.posture.theta.sin_cos();
            let (vx, vy) = (r.commanded.vx, r.commanded.vy);
            let paper_form = paper_ik(g, vx * c + vy * s, -vx * s + vy * c);
            let wheels = |w: &[wmr::WheelCommand]| {
                [w[0].phi_dot(), w[1].phi_dot(), w[2].beta().unwrap(), w[2].phi_dot()]
            };
            let cmd = wheels(&r.commands);
            let got = [r.commanded.omega, cmd[0], cmd[1], cmd[2], cmd[3]];
            ik = got.iter().zip(paper_form).map(|(a, b)| (a - b).abs()).fold(ik, f64::max);
            if r.t >= 60.0 {
                let act = wheels(&r.actual);
                let got = [r.velocity.omega, cmd[0], cmd[1], cmd[2], cmd[3]];
                let acts = [r.errors[2] - heading, act[0], act[1], act[2], act[3]];
                let want = [turn, steady[1], steady[2], steady[3], steady[4]];
                for (k, w) in want.iter().enumerate() {
                    settled = settled.max((got[k] - w).abs());
                    let w = if k == 0 { 0.0 } else { *w };
                    settled = settled.max((acts[k] - w).abs());
                }
            }
        }
        assert!(ik < 1e-12, "the commands against (39)-(43): {ik:e}");
        // At 60 s the heading is 3e-9 rad off its own, the commands 4e-9 off theirs.
        assert!(settled < 1e-8, "on the circle, against the closed forms: {settled:e}");
        // Acceptable: never farther than the start, and on the circle after one lap.
        let start = 0.2f64.hypot(0.2);
        assert!(distance(&t, 0.0, 90.0).all(|(_, d)| d <= start + 1e-12));
        let lap = 2.0 * PI * RADIUS / SPEED;
        assert!(distance(&t, lap, 90.0).all(|(_, d)| d < 1e-9));
        let lag = |from: f64, to: f64| {
            t.records
                .iter()
                .filter(|r| r.t >= from && r.t < to)
                .map(|r| (r.commands[2].beta().unwrap() - r.actual[2].beta().unwrap()).abs())
                .fold(0.0, f64::max)
        };
        let (early, middle, late) = (lag(0.0, 10.0), lag(10.0, 30.0), lag(30.0, 91.0));
        println!("steering lag: {early:.4}, {middle:.2e}, {late:.2e} rad");
        assert!((early - 0.5216).abs() < 1e-3 && middle < 3e-3 && late < 4e-6);
    }

    // The tail, the paper's actuation: the loop's slowest mode, not the pole.
    let (re, im) = slowest_mode(g, 1.0, z_star);
    let predicted = -re;
    assert!(im.abs() < 1e-9 && (predicted - 0.31205).abs() < 1e-5, "{re} {im}");
    let t = circle_run(&catalogue, &paper, Actuators::PAPER_FORKLIFT);
    let tail = log_decay(distance(&t, 30.0, 60.0));
    let turned = t.records.iter().filter(|r| r.t >= 30.0 && r.t <= 60.0);
    let heading_tail = log_decay(turned.map(|r| (r.t, (r.errors[2] - heading).abs())));
    println!("tail: {tail:.5} 1/s, heading {heading_tail:.5} 1/s, predicted {predicted:.5} 1/s");
    // From 30 s the next mode (0.47 1/s) is below exp(-0.16 * 30) = 1 % of its start
    // against the slowest: a slope off by at most 0.16 * 1 % = 1.6e-3 1/s.
    assert!((tail - predicted).abs() < 2e-3 && (heading_tail - predicted).abs() < 2e-3);

    // Ideal loops: eq. (6), and the heading's own rate.
    let t = circle_run(&catalogue, &paper, Actuators::IDEAL);
    let rate = log_decay(distance(&t, 0.0, 5.0));
    let internal = SPEED / g.e * (1.0 - (g.e / RADIUS).powi(2)).sqrt();
    let turned = t.records.iter().filter(|r| r.t >= 20.0 && r.t <= 50.0);
    let heading_rate = log_decay(turned.map(|r| (r.t, (r.errors[2] - heading).abs())));
    println!("ideal: {rate:.5} 1/s (a = 1), heading {heading_rate:.5} 1/s ({internal:.5})");
    // The sample time's effect on the rate is of order a dt = 1e-3 relative.
    assert!((rate - 1.0).abs() < 1e-3, "{rate}");
    assert!((heading_rate - internal).abs() < 1e-3, "{heading_rate} against {internal}");
}

/// What the SVG backend of plotters writes that the report's checks read: a polyline
/// (stroke, stroke width, opacity, points in pixels) or a text (fill, content).
#[derive(Clone, Debug, PartialEq)]
enum Mark {
    Line { stroke: String, width: String, opacity: String, points: Vec<(f64, f64)> },
    Text { fill: String, text: String },
}

/// The value of attribute `name` in a tag's text ("" if absent).
fn attribute<'a>(tag: &'a str, name: &str) -> &'a str {
    let key = format!(" {name}=\"");
    tag.find(&key).map_or("", |i| {
        let rest = &tag[i + key.len()..];
        &rest[..rest.find('"').unwrap_or(0)]
    })
}

/// The polylines and texts of an SVG, in the order drawn.
fn marks(svg: &str) -> Vec<Mark> {
    let mut out = Vec::new();
    for piece in svg.split('<').skip(1) {
        let (tag, content) = piece.split_once('>').unwrap_or((piece, ""));
        if tag.starts_with("polyline ") {
            let points = attribute(tag, "points")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            out.push(Mark::Line {
                stroke: attribute(tag, "stroke").to_string(),
                width: attribute(tag, "stroke-width").to_string(),
                opacity: attribute(tag, "opacity").to_string(),
                points,
            });
        } else if tag.starts_with("text ") {
            let fill = attribute(tag, "fill").to_string();
            out.push(Mark::Text { fill, text: content.trim().to_string() });
        }
    }
    out
}

/// The largest distance (px) of `points` from the least-squares line of their y on
/// `values` (the chart's affine map of one axis), and that line's (offset, slope).
fn affine_miss(points: &[(f64, f64)], values: &[f64]) -> (f64, (f64, f64)) {
    let n = values.len() as f64;
    let (mv, my) = (values.iter().sum::<f64>() / n, points.iter().map(|p| p.1).sum::<f64>() / n);
    let svy: f64 = values.iter().zip(points).map(|(v, p)| (v - mv) * (p.1 - my)).sum();
    let svv: f64 = values.iter().map(|v| (v - mv) * (v - mv)).sum();
    let slope = svy / svv;
    let map = (my - slope * mv, slope);
    (miss(points, values, map), map)
}

fn miss(points: &[(f64, f64)], values: &[f64], (offset, slope): (f64, f64)) -> f64 {
    values.iter().zip(points).map(|(v, p)| (p.1 - offset - slope * v).abs()).fold(0.0, f64::max)
}

/// The report's SVG (wmr_sim::report::svg, which `wmr simulate --svg` and the examples
/// write) for a short run with a planned stop: the forklift on a corner (Fig. 7's kind
/// of path: 3.5 m along +X, then 4 m turned 45 degrees left, at 0.5 m/s), where Table 4
/// stops it for 2 s to reorient the steering wheel, with the paper's low-level loops,
/// 17 s in all. The path plot draws the robot every `every` s, a step of an eighth of
/// the run rounded to 1, 2 or 5 times a power of ten (17 s / 8 = 2.1 s: 2 s, so at 0, 2,
/// ..., 16 s: nine times), and where the stop begins and ends (7 and 9 s, off that
/// grid): eleven drawings, each its n = 3 spokes, its 3 wheels and its time, in that
/// order, then the legend's sample. Each wheel is drawn along its rolling direction at
/// its commanded angle (measured within 0.73 of the pixels' rounding; at the stop's
/// start the command is 17 roundings from the wheel's actual angle). The velocity panel
/// holds v_cmd and omega_cmd solid, one point per record, on one axis (within 0.54 px
/// of it), v and omega dashed; the errors' panel (Fig. 9(c)) v_cmd - v and
/// omega_cmd - omega, one point per record but the last (within 0.54 px).
#[test]
fn the_report_draws_the_robot_every_interval_and_at_stops_and_the_velocity_panels() {
    let (catalogue, _) = forklifts();
    let turn = [3.5 + 4.0 * FRAC_PI_4.cos(), 4.0 * FRAC_PI_4.sin()];
    let path = Polyline { points: vec![[0.0, 0.0], [3.5, 0.0], turn], speed: 0.5 };
    let start = Posture::new(0.0, 0.0, -FRAC_PI_2);
    let hold = 2.0;
    let (planned, _) = plan(&catalogue, path, 15.0, start, [1.0; 3], hold);
    assert!(planned.stops.len() == 1 && (planned.stops[0] - 7.0).abs() < 1e-9, "{planned:?}");
    let duration = planned.duration();
    assert!((duration - 17.0).abs() < 1e-9, "{duration}");
    let mut ctrl = Controller::new(&catalogue, &[1.0], 1e-3).unwrap();
    let mut plant = Plant::new(&catalogue, Actuators::PAPER_FORKLIFT, start);
    let trace = run(&mut ctrl, &mut plant, &planned, duration, 10, |_| {}).unwrap();
    assert_eq!(trace.failed_steps, 0);
    let recs = &trace.records;
    let end = recs.last().unwrap().t;
    let file = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures_report.svg");
    wmr_sim::report::svg(&catalogue, &trace, "forklift: a corner", file.to_str().unwrap()).unwrap();
    let marks = marks(&std::fs::read_to_string(&file).unwrap());

    // The drawings promised: every 2 s (17 s / 8 = 2.1 s, rounded to 1, 2 or 5 times a
    // power of ten), nine from 0 to 16 s, and at the stop's two edges, off that grid.
    let every = 2.0;
    let mut times: Vec<f64> =
        (0..=(end / every + 1e-9).floor() as usize).map(|k| k as f64 * every).collect();
    times.extend([planned.stops[0], planned.stops[0] + hold]);
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    assert_eq!(times.len(), 11);
    let texts: Vec<&str> = marks
        .iter()
        .filter_map(|m| match m {
            Mark::Text { text, .. } => Some(text.as_str()),
            Mark::Line { .. } => None,
        })
        .collect();
    let legend = "robot every 2 s and at stops (wheels at their commanded angles)";
    assert!(texts.contains(&legend), "{texts:?}");

    // The robot drawn (its grey): spokes thin and half opaque, wheels 3 px, times.
    let grey = "#5A5A5A";
    let body: Vec<&Mark> = marks
        .iter()
        .filter(|m| match m {
            Mark::Line { stroke, .. } => stroke == grey,
            Mark::Text { fill, .. } => fill == grey,
        })
        .collect();
    let code: String = body
        .iter()
        .map(|m| match m {
            Mark::Line { width, opacity, .. } if width == "1" && opacity == "0.5" => 'S',
            Mark::Line { width, opacity, .. } if width == "3" && opacity == "1" => 'W',
            Mark::Line { .. } => '?',
            Mark::Text { .. } => 'T',
        })
        .collect();
    let n = catalogue.description.wheels.len();
    let drawing = format!("{}{}T", "S".repeat(n), "W".repeat(n));
    assert_eq!(code, format!("{}W", drawing.repeat(times.len())));
    let labels: Vec<String> = times.iter().map(|t| format!("{t:.1} s")).collect();
    let drawn: Vec<&str> = body
        .iter()
        .filter_map(|m| match m {
            Mark::Text { text, .. } => Some(text.as_str()),
            Mark::Line { .. } => None,
        })
        .collect();
    assert_eq!(drawn, labels);

    // Each wheel along its rolling direction, (-sin beta, cos beta) in R: at
    // theta + beta + pi/2 in G (y down in pixels), beta the command for the steering
    // wheel, the axle's for the fixed ones.
    let mut worst: f64 = 0.0;
    let mut apart: f64 = 0.0;
    let mut stopping = None;
    for (k, t) in times.iter().enumerate() {
        // The grid's record, or the one where the stop begins or ends.
        let edge = |w: &[Record]| w[0].reference.hold != w[1].reference.hold;
        let r = match recs.iter().find(|r| (r.t - t).abs() < 1e-6) {
            Some(r) if (t / every).fract() == 0.0 => r,
            _ => &recs.windows(2).find(|w| edge(w) && (w[1].t - t).abs() < 0.015).unwrap()[1],
        };
        if *t == planned.stops[0] {
            stopping = Some(r);
        }
        for i in 0..n {
            let Mark::Line { points, .. } = body[k * (2 * n + 1) + n + i] else { unreachable!() };
            let ((x0, y0), (x1, y1)) = (points[0], points[1]);
            let length = (x1 - x0).hypot(y1 - y0);
            let drawn = (y0 - y1).atan2(x1 - x0);
            let beta = r.commands[i].beta().unwrap_or(catalogue.description.wheels[i].beta);
            let off = (drawn - (r.posture.theta + beta + FRAC_PI_2)).rem_euclid(PI);
            // Both ends rounded to the pixel: at most sqrt(2) px across the segment.
            let tolerance = (2f64.sqrt() / length).asin();
            worst = worst.max(off.min(PI - off) / tolerance);
            if let Some(actual) = r.actual[i].beta() {
                let gap = (actual - beta).rem_euclid(PI);
                apart = apart.max(gap.min(PI - gap) / tolerance);
            }
        }
    }
    assert!(worst <= 1.0, "a wheel off its commanded angle by {worst} times the pixels' rounding");
    // Where the stop begins the steering wheel is commanded for the next leg, 45 degrees
    // left of the truck's axis: (41) with u = -V sin(pi/4), w = V cos(pi/4), so
    // atan(-(l3 - e) / e) = -0.7115 rad, while the wheel is still at 0: the drawing, 17
    // roundings from the wheel, is the command's.
    let g = geometry(&catalogue);
    let r = stopping.unwrap();
    let (commanded, actual) = (r.commands[2].beta().unwrap(), r.actual[2].beta().unwrap());
    assert!((commanded + ((g.l3 - g.e) / g.e).atan()).abs() < 1e-9, "{commanded}");
    assert!(actual.abs() < 1e-12, "{actual}");
    assert!(apart > 10.0, "the steering wheel never far from its command: {apart}");

    // The velocity panels: their captions, their legends, and in each colour one solid
    // series of one point per record (per record but the last for the differences), the
    // legend's sample (20 px across) and, where the actual velocity is drawn, its dashes.
    let caption = |c: &str| {
        marks
            .iter()
            .position(|m| matches!(m, Mark::Text { text, .. } if text == c))
            .unwrap_or_else(|| panic!("no panel {c}: {texts:?}"))
    };
    let motion = caption("forward v and turning omega velocities (command, actual dashed)");
    let errors = caption("velocity errors, command - actual (Fig. 9(c))");
    assert!(motion < errors);
    let said = |panel: &[Mark], label: &str| {
        panel.iter().any(|m| matches!(m, Mark::Text { text, .. } if text == label))
    };
    // (the solid series, dashes)
    let series = |panel: &[Mark], color: &str, len: usize| {
        let (mut solid, mut samples, mut dashes) = (Vec::new(), 0, 0);
        for m in panel {
            let Mark::Line { stroke, width, points, .. } = m else { continue };
            if stroke != color || width != "1" {
                continue;
            }
            let (first, last) = (points[0], points[points.len() - 1]);
            if points.len() == len {
                solid.push(points.clone());
            } else if points.len() == 2 && first.1 == last.1 && last.0 - first.0 == 20.0 {
                samples += 1;
            } else {
                dashes += 1;
            }
        }
        assert!(
            solid.len() == 1 && samples == 1,
            "{color}: {} series, {samples} samples",
            solid.len()
        );
        (solid.remove(0), dashes)
    };
    let (red, blue) = ("#FF0000", "#0000FF");
    let commanded: Vec<(f64, f64)> = recs.iter().map(|r| forward_turning(&r.commanded)).collect();
    let moved: Vec<(f64, f64)> = recs.iter().map(|r| forward_turning(&r.velocity)).collect();
    let panel = &marks[motion..errors];
    assert!(said(panel, "v") && said(panel, "omega"));
    let (v, v_dashes) = series(panel, red, recs.len());
    let (omega, omega_dashes) = series(panel, blue, recs.len());
    assert!(v_dashes > 0 && omega_dashes > 0, "the actual v and omega dashed");
    // Both on one axis: v_cmd's pixels fix its affine map, omega_cmd's follow it; each
    // point rounded to the pixel.
    let v_cmd: Vec<f64> = commanded.iter().map(|c| c.0).collect();
    let omega_cmd: Vec<f64> = commanded.iter().map(|c| c.1).collect();
    let (off, map) = affine_miss(&v, &v_cmd);
    let off_omega = miss(&omega, &omega_cmd, map);
    assert!(off <= 1.0 && off_omega <= 1.0, "v_cmd {off} px, omega_cmd {off_omega} px off");
    // Fig. 9(c): the differences, the last record having no step after it.
    let panel = &marks[errors..];
    assert!(said(panel, "v_cmd - v") && said(panel, "omega_cmd - omega"));
    let last = recs.len() - 1;
    let (dv, none) = series(panel, red, last);
    let (domega, none_too) = series(panel, blue, last);
    assert_eq!((none, none_too), (0, 0));
    let ev: Vec<f64> = (0..last).map(|i| commanded[i].0 - moved[i].0).collect();
    let eomega: Vec<f64> = (0..last).map(|i| commanded[i].1 - moved[i].1).collect();
    let (off, map) = affine_miss(&dv, &ev);
    let off_omega = miss(&domega, &eomega, map);
    assert!(off <= 1.0 && off_omega <= 1.0, "v_cmd - v {off} px, omega_cmd - omega {off_omega} px");
}
