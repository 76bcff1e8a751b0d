//! Table 4 of Gracia and Tornero (section IV), executable: for every row, a reference
//! that breaks exactly the row's condition is flagged where it breaks it, by the jump's
//! size and with the row's manoeuvre, and one that breaks only other rows' conditions
//! is tracked with no break; the planner's manoeuvres (stops, turns on the spot, the
//! connection of a position jump and of the start) remove the errors the breaks cost;
//! and the start off the reference (the paper's Fig. 7 from the null posture) is
//! analysed on the path the loop drives from it.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};
use wmr::model::Model;
use wmr::{Circle, Controller, Polyline, Posture, Reference, Sample, WheelCommand, WithHeading};
use wmr_sim::analysis::{Break, Connected, Event, Manoeuvre, Planned, analyse, analyse_from, plan};
use wmr_sim::sim::{Actuators, Plant, Trace, run};

fn robot(name: &str) -> Model {
    Model::load(common::repo_root().join(format!("robots/{name}.yaml"))).unwrap()
}

/// A point moving at (vx, vy) turning at w_t, theta_ref along the tangent.
fn path(x: f64, y: f64, vx: f64, vy: f64, w_t: f64) -> Sample {
    let (v_t, chi) = (vx.hypot(vy), vy.atan2(vx));
    let kappa = if v_t > 0.0 { w_t / v_t } else { 0.0 };
    Sample { x, y, theta: chi, vx, vy, omega: w_t, chi, v_t, w_t, kappa, hold: false }
}

/// Along +X at 0.5 m/s; at t = 4 s, `Jump` moves it `d` along +Y at once.
struct Jump(f64);
impl Reference<f64> for Jump {
    fn sample(&self, t: f64) -> Sample {
        path(0.5 * t, if t >= 4.0 { self.0 } else { 0.0 }, 0.5, 0.0, 0.0)
    }
    fn duration(&self) -> f64 {
        8.0
    }
}

/// Along +X at 0.5 m/s, then from t = 4 s on a circle of radius `r` to the left: chi
/// and the velocity continuous, kappa jumps from 0 to 1 / r.
struct LineArc(f64);
impl Reference<f64> for LineArc {
    fn sample(&self, t: f64) -> Sample {
        if t < 4.0 {
            return path(0.5 * t, 0.0, 0.5, 0.0, 0.0);
        }
        let (r, w) = (self.0, 0.5 / self.0);
        let a = w * (t - 4.0);
        path(2.0 + r * a.sin(), r - r * a.cos(), 0.5 * a.cos(), 0.5 * a.sin(), w)
    }
    fn duration(&self) -> f64 {
        8.0
    }
}

/// Along +X, at 0.5 m/s and from t = 4 s at 0.8 m/s: the derivative jumps by 0.3 m/s,
/// chi and kappa do not.
struct SpeedStep;
impl Reference<f64> for SpeedStep {
    fn sample(&self, t: f64) -> Sample {
        if t < 4.0 {
            path(0.5 * t, 0.0, 0.5, 0.0, 0.0)
        } else {
            path(2.0 + 0.8 * (t - 4.0), 0.0, 0.8, 0.0, 0.0)
        }
    }
    fn duration(&self) -> f64 {
        8.0
    }
}

/// Along +X at 0.5 m/s with theta_ref 0, and 0.5 rad from t = 4 s: only theta_ref jumps.
struct HeadingStep;
impl Reference<f64> for HeadingStep {
    fn sample(&self, t: f64) -> Sample {
        let mut s = path(0.5 * t, 0.0, 0.5, 0.0, 0.0);
        s.theta = if t >= 4.0 { 0.5 } else { 0.0 };
        s
    }
    fn duration(&self) -> f64 {
        8.0
    }
}

/// Along +X, turning to +Y at (2, 0): chi jumps by pi / 2 at t = 4 s.
fn corner() -> Polyline<Vec<[f64; 2]>> {
    Polyline { points: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]], speed: 0.5 }
}

/// The breaks over [0, 7.9] s for a robot starting on the reference at `theta0`, less
/// the start's wheel orientation (tested on its own below): (time, what, jump, manoeuvre).
fn breaks(m: &Model, r: &dyn Reference<f64>, theta0: f64) -> Vec<(f64, Break, f64, Manoeuvre)> {
    analyse(&m, r, 7.9, theta0)
        .into_iter()
        .filter(|e| !matches!(e.what, Break::StartAngle { .. }))
        .map(|e| (e.t, e.what, e.jump, e.manoeuvre))
        .collect()
}

/// One break at t = 4 s of this kind, size (within `tol`) and manoeuvre.
fn assert_one(
    got: &[(f64, Break, f64, Manoeuvre)],
    what: Break,
    jump: f64,
    tol: f64,
    m: Manoeuvre,
) {
    assert_eq!(got.len(), 1, "{got:?}");
    let (t, w, j, man) = got[0];
    assert!((t - 4.0).abs() < 2e-3 && (j - jump).abs() < tol, "{got:?}");
    assert_eq!((w, man), (what, m), "{got:?}");
}

#[test]
fn every_row_of_table_4_flags_its_own_condition_and_only_it() {
    use Manoeuvre::*;
    let pi2 = FRAC_PI_2;
    // Type 1 (mecanum): p_ref C0. theta_ref's jump and a position jump break it; a
    // jump of the derivative or of the curvature does not.
    let m = robot("mecanum");
    assert_one(&breaks(&m, &HeadingStep, 0.0), Break::Heading, 0.5, 1e-12, ReorientRobot);
    assert_one(&breaks(&m, &Jump(0.3), 0.0), Break::Posture, 0.3, 1e-6, Connect);
    assert_eq!(breaks(&m, &SpeedStep, 0.0), []);
    assert_eq!(breaks(&m, &LineArc(3.0), 0.0), []);
    // Type 2 off axle (origin 0.3 m ahead): x_ref, y_ref C0. Only the position jump;
    // the corner's chi jump is tracked with no error.
    let m = robot("differential_drive_ahead");
    assert_one(&breaks(&m, &Jump(0.3), 0.0), Break::Posture, 0.3, 1e-6, Connect);
    assert_eq!(breaks(&m, &corner(), 0.0), []);
    // Type 2 on axle: chi C0, the robot reorients at the corner; kappa's jump is fine.
    let m = robot("differential_drive");
    assert_one(&breaks(&m, &corner(), 0.0), Break::TangentAngle, pi2, 1e-12, ReorientRobot);
    assert_eq!(breaks(&m, &LineArc(3.0), 0.0), []);
    assert_eq!(breaks(&m, &SpeedStep, 0.0), []);
    // Type 4 off axle (the forklift, facing +X at theta = -pi/2): chi C0, its wheel
    // reorients at the corner; kappa's jump is fine.
    let m = robot("forklift");
    assert_one(&breaks(&m, &corner(), -pi2), Break::TangentAngle, pi2, 1e-12, ReorientWheels);
    assert_eq!(breaks(&m, &LineArc(5.0), -pi2), []);
    assert_eq!(breaks(&m, &SpeedStep, -pi2), []);
    // Type 4 on axle (the car): kappa C0, its wheels reorient where kappa jumps by
    // 1 / 8; a circle of the same radius and a change of speed are fine.
    let m = robot("car");
    assert_one(&breaks(&m, &LineArc(8.0), 0.0), Break::Curvature, 1.0 / 8.0, 1e-12, ReorientWheels);
    let circle = Circle { cx: 0.0, cy: 8.0, radius: 8.0, speed: 0.5, phase: -FRAC_PI_2 };
    assert_eq!(breaks(&m, &circle, 0.0), []);
    assert_eq!(breaks(&m, &SpeedStep, 0.0), []);
    // Types 3 and 5 with an orientable wheel off the origin: p_ref C1, the wheels
    // reorient where the derivative jumps by 0.3 m/s; kappa's jump is fine (C2) as
    // long as theta_ref does not turn with the path.
    for name in ["swerve", "steered_castors"] {
        let m = robot(name);
        assert_one(&breaks(&m, &SpeedStep, 0.0), Break::Derivative, 0.3, 1e-12, ReorientWheels);
        // theta_ref = chi would turn at w_t, whose jump breaks C1: hold theta_ref.
        let held = WithHeading { path: LineArc(3.0), theta: 0.0 };
        assert_eq!(breaks(&m, &held, 0.0), [], "{name}");
        let turning = breaks(&m, &LineArc(3.0), 0.0);
        assert_one(&turning, Break::Derivative, 0.5 / 3.0, 1e-12, ReorientWheels);
    }
    // Type 3 with its orientable wheel at the origin: theta_ref C0 and chi C0. A chi
    // jump with theta_ref held reorients the wheel, theta_ref's jump turns the robot;
    // the derivative's jump, which breaks the previous row, is fine here.
    let m = robot("centre_steered");
    let held = WithHeading { path: corner(), theta: 0.0 };
    assert_one(&breaks(&m, &held, 0.0), Break::TangentAngle, pi2, 1e-12, ReorientWheels);
    assert_one(&breaks(&m, &HeadingStep, 0.0), Break::Heading, 0.5, 1e-12, ReorientRobot);
    assert_eq!(breaks(&m, &SpeedStep, 0.0), []);
}

fn closed_loop(m: &Model, r: &dyn Reference<f64>, a: f64, start: Posture, act: Actuators) -> Trace {
    let mut ctrl = Controller::new(m, &[a], 1e-3).unwrap();
    let mut plant = Plant::new(m, act, start);
    run(&mut ctrl, &mut plant, r, r.duration(), 10, |_| {}).unwrap()
}

/// The corner of a polyline makes a type 1 robot's theta_ref = chi jump by pi / 2: the
/// heading error is that quarter turn; stopping and turning on the spot removes it.
/// A swerve drive with its steering rate limited also stops to orient its wheels for
/// the turn and again for the motion after. A position jump is connected instead: the
/// connection starts where the reference jumped from, so the error never appears.
#[test]
fn planned_manoeuvres_remove_the_errors() {
    let polyline = Polyline { points: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]], speed: 0.5 };
    let at_rest = Posture::new(0.0, 0.0, 0.0);
    let m = robot("mecanum");
    let plain = closed_loop(&m, &polyline, 1.0, at_rest, Actuators::IDEAL);
    assert!((plain.peak(2, 0.0) - FRAC_PI_2).abs() < 1e-6, "{}", plain.peak(2, 0.0));
    let (planned, events) = plan(&&m, polyline.clone(), 14.0, at_rest, [1.0; 3], 0.5);
    assert_eq!(events.iter().map(|e| e.what).collect::<Vec<_>>(), [Break::Heading]);
    assert_eq!(
        (planned.stops.as_slice(), planned.turns.as_slice()),
        ([8.0].as_slice(), [FRAC_PI_2].as_slice())
    );
    let t = closed_loop(&m, &planned, 1.0, at_rest, Actuators::IDEAL);
    assert!(
        t.peak(2, 0.0) < 1e-9 && t.peak(0, 0.0) < 1e-9,
        "{} {}",
        t.peak(2, 0.0),
        t.peak(0, 0.0)
    );
    // The planned reference turns theta_ref at a constant rate in the middle third of
    // its stop and holds the position throughout.
    let mid = planned.sample(8.0 + 0.75);
    assert!((mid.theta - FRAC_PI_2 / 2.0).abs() < 1e-9 && (mid.x, mid.y) == (4.0, 0.0), "{mid:?}");
    assert!(!mid.hold && (mid.omega - FRAC_PI_2 / 0.5).abs() < 1e-9);

    let m = robot("swerve");
    let act = Actuators { steer_rate_limit: Some(2.0), ..Actuators::IDEAL };
    let plain = closed_loop(&m, &polyline, 1.0, at_rest, act);
    let (planned, _) = plan(&&m, polyline.clone(), 14.0, at_rest, [1.0; 3], PI / 2.0);
    let t = closed_loop(&m, &planned, 1.0, at_rest, act);
    let (p, q) = (plain.envelope(0.0, 99.0, true), t.envelope(0.0, 99.0, true));
    assert!(p > 1.5 && q < 1e-3, "swerve at 2 rad/s: plain {p}, planned {q}");

    // A position jump: connected (its blend starts at the jump), no error at all.
    let m = robot("mecanum");
    let jump = Jump(0.3);
    let plain = closed_loop(&m, &jump, 1.0, at_rest, Actuators::IDEAL);
    assert!((plain.peak(1, 0.0) - 0.3).abs() < 1e-3);
    let (planned, events) = plan(&&m, jump, 7.9, at_rest, [1.0; 3], 0.5);
    assert!(events.is_empty() && planned.stops.is_empty(), "{events:?}");
    assert_eq!(planned.reference.blends.len(), 2, "the start (on the reference) and the jump");
    // Tracked up to the sampled loop's own error on the connection's exponential.
    let t = closed_loop(&m, &planned, 1.0, at_rest, Actuators::IDEAL);
    assert!(t.envelope(0.0, 99.0, true) < 1e-3 * 0.3, "{}", t.envelope(0.0, 99.0, true));
    // Connected, the reference meets the jumped one as (6) says: 0.3 exp(-a (t - 4)).
    let s = planned.sample(5.0);
    assert!((s.y - (0.3 - 0.3 * (-1.0f64).exp())).abs() < 1e-12, "{s:?}");
}

/// The paper's Fig. 7: the forklift from the null posture, a = 2 1/s, on the polyline
/// starting 1 m below it. Analysed from the start, the path (6) drives from there first
/// turns the steering wheel by atan(((l3 - e) / e) u / v) = atan(0.862 * 0.5 / 2) =
/// 0.2123 rad (the first control velocity is (0.5, -2) m/s, the truck facing +Y), then
/// reverses (the start is a backward manoeuvre) and needs a half-turn of the steering
/// at 1.066 s: the simulation's pi step of beta3 at 1.07 s. The plan stops for both
/// and for the corner: its steering turns only at rest (the kinematic framework's
/// condition for no error), where the plain run takes the pi step moving.
#[test]
fn the_start_is_analysed_on_the_path_the_loop_drives_from_it() {
    let m = robot("forklift");
    let fig7 = Polyline { points: vec![[0.0, -1.0], [4.0, -1.0], [4.0, 3.0]], speed: 0.5 };
    let null = Posture::new(0.0, 0.0, 0.0);
    let raw = analyse_from(&&m, &fig7, 16.0, null);
    assert_eq!(raw[0].what, Break::Start { heading: 0.0 });
    assert!((raw[0].jump - 1.0).abs() < 1e-12 && raw[0].manoeuvre == Manoeuvre::Connect);
    let connected = Connected::new(fig7.clone(), null, &raw, [2.0; 3], false);
    let s0 = connected.sample(0.0);
    assert!((s0.x, s0.y, s0.vx, s0.vy) == (0.0, 0.0, 0.5, -2.0), "{s0:?}");
    let events = analyse_from(&&m, &connected, 16.0, null);
    let got: Vec<(f64, Break, f64)> = events.iter().map(|e| (e.t, e.what, e.jump)).collect();
    assert_eq!(got.len(), 3, "{got:?}");
    let k: f64 = (2.70 - 1.45) / 1.45;
    assert_eq!((got[0].0, got[0].1), (0.0, Break::StartAngle { wheel: 2 }));
    assert!((got[0].2 - (k * 0.5 / 2.0).atan()).abs() < 1e-9, "{got:?}");
    assert_eq!(got[1].1, Break::SteeringRange { wheel: 2 });
    assert!((got[1].0 - 1.066).abs() < 2e-3 && (got[1].2 - PI).abs() < 0.02, "{got:?}");
    assert_eq!((got[2].0, got[2].1), (8.0, Break::TangentAngle));
    // The closed loop from the null posture steps beta3 by pi there, moving backward.
    let plain = closed_loop(&m, &fig7, 2.0, null, Actuators::IDEAL);
    let steer = |r: &wmr_sim::sim::Record| match r.commands[2] {
        WheelCommand::Orientable(c) => (c.beta, c.phi_dot),
        _ => unreachable!("the forklift's third wheel is orientable"),
    };
    let step = plain.records.windows(2).find(|w| (steer(&w[1]).0 - steer(&w[0]).0).abs() > 2.0);
    let step = step.map(|w| w[1].t).unwrap();
    assert!((step - got[1].0).abs() < 0.011, "the loop's pi step at {step} s");
    // Backward before it (a driving wheel moving +Y of R turns with phi_dot < 0).
    assert!(
        plain.records.iter().filter(|r| r.t > 0.1 && r.t < step - 0.05).all(|r| steer(r).1 > 0.0)
    );
    // Planned: the steering turns only while the reference stands still (at the three
    // stops, and where the polyline ends), and the truck tracks it as before.
    let (planned, events) = plan(&&m, fig7, 16.0, null, [2.0; 3], 0.5);
    assert_eq!(planned.stops, [0.0, got[1].0, 8.0], "{events:?}");
    let t = closed_loop(&m, &planned, 2.0, null, Actuators::IDEAL);
    let jumps: Vec<(f64, f64)> = t
        .records
        .windows(2)
        .filter(|w| (steer(&w[1]).0 - steer(&w[0]).0).abs() > 0.1)
        .map(|w| (w[1].t, w[1].reference.v_t))
        .collect();
    assert!(jumps.len() >= 3 && jumps.iter().all(|j| j.1 < 1e-9), "{jumps:?}");
    assert!(t.envelope(0.0, 99.0, false) < 1e-3, "{}", t.envelope(0.0, 99.0, false));
    // The plain run's pi step is taken moving.
    let moving = plain.records.iter().find(|r| r.t >= step).unwrap().reference.v_t;
    assert_eq!(moving, 0.5);
}

/// `Planned::new` leaves a position jump alone (it must be connected, not stopped at).
#[test]
fn a_stop_does_not_remove_a_position_jump() {
    let events = [Event { t: 4.0, what: Break::Posture, jump: 0.3, manoeuvre: Manoeuvre::Connect }];
    let planned = Planned::new(Jump(0.3), &events, 1.0);
    assert!(planned.stops.is_empty());
    assert_eq!(planned.duration(), 8.0);
}
