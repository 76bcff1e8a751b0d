//! Seeded fault injection through `Safe` on every catalogue robot in closed loop with
//! the simulated plant: non-finite and absurd inputs, stale and missing references,
//! posture dropouts, bad times and a jittering sample time. No command is ever
//! non-finite, outside a steering range, faster than a wheel's limit or steering faster
//! than the rate limit; every fault halts or brakes the robot; tracking recovers within
//! a stated time once the faults stop.

mod common;

use wmr::reference::wrap;
use wmr::safety::{Inputs, TimeError};
use wmr::{
    AxleCase, Circle, Controller, Kinematics, Limits, Posture, Reference, RobotType, Safe, Status,
    WheelCommand,
};
use wmr_sim::sim::{Actuators, Plant, Rng};

const DT: f64 = 1e-3;
/// Faults begin from 1 s to 5 s; each lasts up to `LONGEST` s. The run ends at 20 s.
const FAULTS: (f64, f64) = (1.0, 5.0);
const LONGEST: f64 = 2.0;
const END: f64 = 20.0;
/// The reference's speed (m/s), and the position error (m) that counts as recovered.
const SPEED: f64 = 0.15;
const RECOVERED: f64 = 0.02;

fn limits() -> Limits {
    Limits {
        wheel_speed: Some(12.0),
        wheel_acceleration: Some(40.0),
        steering_rate: Some(3.0),
        linear_speed: Some(0.6),
        angular_speed: Some(1.0),
        linear_acceleration: Some(1.0),
        angular_acceleration: Some(2.0),
        linear_jerk: Some(20.0),
        angular_jerk: Some(40.0),
        timeout: Some(0.05),
    }
}

/// What one step injects.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Fault {
    None,
    /// A non-finite or absurd value: the step must report a fault with a halt.
    Value,
    /// A stale or missing reference, or a dropped-out posture: the robot brakes.
    Stale,
    /// A time that is no time: refused, the loop halts.
    Time,
    /// A planner's glitch, no fault the inputs show: the reference jumps 3 m aside, which
    /// pushes the steering to its ranges and rates; every limit still holds.
    Jump,
}

#[test]
fn injected_faults_never_reach_a_wheel_on_any_robot() {
    let l = limits();
    let (lin_speed, ang_speed) = (l.linear_speed.unwrap(), l.angular_speed.unwrap());
    let (wheel_speed, rate) = (l.wheel_speed.unwrap(), l.steering_rate.unwrap());
    let (lin_acc, ang_acc) = (l.linear_acceleration.unwrap(), l.angular_acceleration.unwrap());
    let timeout = l.timeout.unwrap();
    let mut total = 0usize;
    let mut seen = [0usize; 5];
    // Steps at the steering rate, at a range's end, at the wheel speed, reorienting.
    let mut exercised = [0usize; 4];
    for (index, (path, m)) in common::catalogue().into_iter().enumerate() {
        let name = path.display().to_string();
        let car_like = m.class.robot_type == RobotType::Type4 && m.class.axle == AxleCase::OnAxle;
        // A car turns no tighter than its steering range allows, and gently.
        let (radius, pole) = if car_like { (8.0, 0.5) } else { (4.0, 1.0) };
        let r = Circle { cx: 0.0, cy: 0.0, radius, speed: SPEED, phase: 0.0 };
        let s0 = r.sample(0.0);
        let start = Posture::new(s0.x, s0.y, common::start_heading(&m, &s0));
        // Recovery. The faults leave the robot at most the reference's travel behind
        // (it cannot lose more than standing still throughout); it closes that gap at
        // its top speed under the limits less the reference's, reached at the linear
        // acceleration limit, and then the error decays at the pole from where the
        // speed stops saturating, (top - SPEED) / pole.
        let top = top_speed(&m, &r, pole, &l);
        let gap = SPEED * (FAULTS.1 + LONGEST - FAULTS.0);
        let saturated = (top - SPEED) / pole;
        let bound = gap / (top - SPEED) + top / lin_acc + (saturated / RECOVERED).ln() / pole;
        let mut recovered = 0;
        let mut safe = Safe::new(Controller::new(&m, &[pole], DT).unwrap(), Some(l)).unwrap();
        let act = Actuators { steer_rate_limit: Some(rate), ..Actuators::IDEAL };
        let mut plant = Plant::new(&m, act, start);
        let n = m.wheel_count();
        let specs: Vec<_> = (0..n).map(|i| m.wheel(i)).collect();
        let mut rng = Rng::new(0x5afe_0000 + index as u64);
        let mut prev: Vec<WheelCommand> = plant.wheels().to_vec();
        let mut prev_eta = [0.0f64; 3];
        let mut sensed = vec![0.0; n];
        let (mut t, mut k) = (0.0, 0usize);
        // The current fault episode: its kind, when it began and ends, the posture it
        // froze; and where a braking began (time, speed, turning rate).
        let (mut episode, mut since, mut until, mut frozen) = (Fault::None, 0.0, 0.0, start);
        let (mut stale, mut episodes) = (0, 0);
        let mut braking: Option<(f64, f64, f64)> = None;
        while t < END {
            let dt = DT * (0.5 + rng.uniform());
            let mut s = r.sample(t);
            let mut p = plant.posture;
            plant.measured_angles(&mut sensed);
            if t >= FAULTS.0 && t < FAULTS.1 && t >= until && rng.uniform() < 0.004 {
                // A new episode, each kind in turn, for 50 to 350 ms; a jump for 0.5 to
                // 2 s, long enough to stop and steer to a range's end.
                let kinds = [Fault::Value, Fault::Stale, Fault::Time, Fault::Jump];
                episode = kinds[episodes % 4];
                episodes += 1;
                let (least, most) =
                    if episode == Fault::Jump { (0.5, LONGEST) } else { (0.05, 0.35) };
                (since, until, frozen) = (t, t + least + (most - least) * rng.uniform(), p);
                // A stale reference, none, or a posture dropout.
                stale = ((rng.uniform() * 3.0) as usize).min(2);
            }
            let fault = if t < until { episode } else { Fault::None };
            let mut draw = |count: usize| ((rng.uniform() * count as f64) as usize).min(count - 1);
            let (mut reference_age, mut posture_age, mut measured) = (0.0, 0.0, Some(dt));
            let mut has_reference = true;
            let mut refused = None;
            let huge = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e308, -2e8];
            let mut bad_sensed = sensed.clone();
            match fault {
                Fault::None => {}
                Fault::Value => match draw(7) {
                    0 => p.x = huge[draw(5)],
                    1 => p.y = huge[draw(5)],
                    2 => p.theta = [f64::NAN, 2e9][draw(2)],
                    3 => s.x = huge[draw(5)],
                    4 => s.vy = [f64::NAN, f64::INFINITY][draw(2)],
                    5 => s.w_t = f64::NAN,
                    _ => bad_sensed[draw(n)] = f64::NAN,
                },
                Fault::Stale => {
                    let age = timeout + 1e-3 + (t - since);
                    match stale {
                        0 => reference_age = age,
                        1 => has_reference = false,
                        _ => {
                            p = frozen;
                            posture_age = age;
                        }
                    }
                }
                Fault::Jump => {
                    let (sn, cs) = s.chi.sin_cos();
                    (s.x, s.y) = (s.x - 3.0 * sn, s.y + 3.0 * cs);
                }
                Fault::Time => match draw(3) {
                    0 => {
                        reference_age = [-1e308, -1e-3, f64::NAN][draw(3)];
                        refused = Some(TimeError::ReferenceAge(reference_age));
                    }
                    1 => {
                        posture_age = [-1.0, f64::NAN][draw(2)];
                        refused = Some(TimeError::PostureAge(posture_age));
                    }
                    _ => {
                        let bad = [0.0, -DT, f64::NAN, f64::INFINITY][draw(4)];
                        measured = Some(bad);
                        refused = Some(TimeError::SampleTime(bad));
                    }
                },
            }
            let inputs = Inputs {
                reference: has_reference.then_some(&s),
                reference_age,
                posture: &p,
                posture_age,
                sensed: &bad_sensed,
                dt: measured,
            };
            let what = format!("{name} t {t:.4} {fault:?} {inputs:?}");
            let before = refused.map(|_| format!("{safe:?}"));
            let (wheels, velocity, status) = match safe.step(inputs) {
                Ok(out) => (out.wheels.to_vec(), out.velocity, Some(out.status)),
                Err(e) => {
                    // The very error injected (NaN compares by its text), nothing changed;
                    // the loop halts the robot.
                    assert_eq!(Some(e.to_string()), refused.map(|r| r.to_string()), "{what}");
                    assert_eq!(before, Some(format!("{safe:?}")), "{what}: state changed");
                    let out = safe.halt();
                    (out.wheels.to_vec(), out.velocity, None)
                }
            };
            let what = format!("{what} -> {status:?}");
            seen[fault as usize] += 1;
            exercised[3] += usize::from(status == Some(Status::Reorienting));
            // No command is non-finite, outside a range, too fast or steering too fast.
            assert!(
                velocity.vx.is_finite() && velocity.vy.is_finite() && velocity.omega.is_finite(),
                "{what}: {velocity:?}"
            );
            let steered = if status.is_some() { dt } else { 0.0 };
            for (i, (w, q)) in wheels.iter().zip(&prev).enumerate() {
                assert!(w.is_finite(), "{what}: wheel {i} {w:?}");
                if specs[i].driven {
                    assert!(w.phi_dot().abs() <= wheel_speed + 1e-9, "{what}: wheel {i} {w:?}");
                    exercised[2] += usize::from(w.phi_dot().abs() >= wheel_speed - 1e-9);
                }
                if let (WheelCommand::Orientable(c), Some(b)) = (w, q.beta()) {
                    assert!(!c.reorient, "{what}: wheel {i} {c:?}");
                    if let Some((lo, hi)) = specs[i].steering_range {
                        assert!(lo <= c.beta && c.beta <= hi, "{what}: wheel {i} {c:?}");
                    }
                    let turned = wrap(c.beta - b).abs();
                    exercised[0] += usize::from(turned >= rate * steered - 1e-12 && turned > 0.0);
                    exercised[1] += usize::from(
                        specs[i]
                            .steering_range
                            .is_some_and(|(lo, hi)| c.beta == lo || c.beta == hi),
                    );
                    assert!(turned <= rate * steered + 1e-12, "{what}: wheel {i} turns {turned}");
                    assert!((c.beta - b).abs() <= rate * steered + 1e-12, "{what}: wheel {i}");
                }
            }
            // The velocity is G's at the posture the step was given (a faulty one is
            // not finite: the command is at rest then).
            let theta = if p.theta.is_finite() { p.theta } else { 0.0 };
            let (sn, cs) = theta.sin_cos();
            let eta = [
                velocity.vx * cs + velocity.vy * sn,
                velocity.vy * cs - velocity.vx * sn,
                velocity.omega,
            ];
            let (v, w) = (eta[0].hypot(eta[1]), eta[2].abs());
            assert!(v <= lin_speed + 1e-9 && w <= ang_speed + 1e-9, "{what}: {eta:?}");
            // Every fault halts or brakes the robot.
            let at_rest = wheels.iter().zip(&specs).all(|(c, s)| {
                (!s.driven || c.phi_dot() == 0.0) && c.beta_dot().unwrap_or(0.0) == 0.0
            });
            match fault {
                Fault::Value => {
                    assert!(matches!(status, Some(Status::Fault(_))), "{what}");
                    assert!(at_rest && v == 0.0 && w == 0.0, "{what}: a fault halts every wheel");
                }
                Fault::Time => {
                    assert!(status.is_none() && at_rest && v == 0.0 && w == 0.0, "{what}");
                }
                Fault::Stale => {
                    assert_eq!(status, Some(Status::Decelerating), "{what}");
                    // Braking never speeds up, and stops within the deceleration limits
                    // from where it began (a swinging castor only brakes it harder).
                    let (pv, pw) = (prev_eta[0].hypot(prev_eta[1]), prev_eta[2].abs());
                    assert!(v <= pv + 1e-12 && w <= pw + 1e-12, "{what}: speeds up {eta:?}");
                    let (t0, v0, w0) = *braking.get_or_insert((t, pv, pw));
                    if t - t0 >= (v0 / lin_acc).max(w0 / ang_acc) + 2.0 * 1.5 * DT {
                        assert!(v == 0.0 && w == 0.0 && at_rest, "{what}: still moving");
                    }
                }
                Fault::None | Fault::Jump => {}
            }
            if fault != Fault::Stale {
                braking = None;
            }
            if t >= FAULTS.1 + LONGEST + bound {
                let e = (s.x - plant.posture.x).hypot(s.y - plant.posture.y);
                assert!(e < RECOVERED, "{what}: error {e} m, {bound} s after the faults");
                recovered += 1;
            }
            plant.step(&wheels, dt).unwrap();
            prev = wheels;
            prev_eta = eta;
            t += dt;
            k += 1;
        }
        total += k;
        assert!(recovered > 500, "{name}: {recovered} steps after the recovery bound");
    }
    assert!(total >= 100_000, "{total} steps");
    eprintln!("{total} steps; per kind of fault {seen:?}; limits reached {exercised:?}");
    assert!(exercised.iter().all(|&c| c > 100), "the limits were reached: {exercised:?}");
    assert!(seen[1..].iter().all(|&c| c > 1000), "steps per kind of fault: {seen:?}");
}

/// The robot's top speed along the reference under the limits: the reference's speed
/// scaled up until a speed limit binds, with the wheel speeds the controller commands
/// on the reference with no error.
fn top_speed(m: &wmr::model::Model, r: &Circle, pole: f64, l: &Limits) -> f64 {
    let s = r.sample(0.0);
    let on = Posture::new(s.x, s.y, common::start_heading(m, &s));
    let mut c = Controller::new(m, &[pole], DT).unwrap();
    let out = c.step(&s, &on, &[]).unwrap();
    let phi = (0..m.wheel_count())
        .filter(|&i| m.wheel(i).driven)
        .map(|i| out.wheels[i].phi_dot().abs())
        .fold(0.0, f64::max);
    let scale = (l.wheel_speed.unwrap() / phi)
        .min(l.linear_speed.unwrap() / SPEED)
        .min(l.angular_speed.unwrap() / out.velocity.omega.abs());
    let top = SPEED * scale;
    assert!(top > SPEED + 0.1, "the limits let the robot catch up: {top} m/s");
    top
}
