//! Inverse and forward kinematics: the derived controllers against the generic model
//! solver (what a user without code generation would run) and hand-written floors: the
//! paper's forklift closed forms (39)-(43), a textbook mecanum and a swerve; and the
//! libm calls they all share.
//! Run: `cargo bench --bench kinematics`. divan's allocation profiler counts heap
//! allocations per call.

use common::{Car, Forklift, Mecanum, Swerve, forklift_by_hand, inputs, model};
use divan::{Bencher, black_box};
use wmr::{Posture, Robot, Velocity};

mod common;

#[global_allocator]
static ALLOC: divan::AllocProfiler = divan::AllocProfiler::system();

fn main() {
    divan::main();
}

/// A mecanum platform written by hand from the textbook (X assembly, half wheelbase
/// 0.25 m, half track 0.2 m, r = 0.05 m, rollers r_r = 0.01 m at 45 degrees): wheel
/// speeds (vx -/+ vy -/+ (lx + ly) omega) / r in R, roller rates (v + x omega) / (r_r
/// sin(gamma)) (eq. 20 with beta = 90 degrees; gamma +45 degrees front left and rear
/// right, -45 the others).
fn mecanum_by_hand(p: &Posture, v: &Velocity) -> Option<[f64; 8]> {
    use wmr::Float;
    let (s, c) = Float::sin_cos(p.theta);
    let (fwd, lat) = (v.vx * c + v.vy * s, -v.vx * s + v.vy * c);
    let w = v.omega?;
    let (k, r, rr) = (0.45, 0.05, 0.01 * core::f64::consts::FRAC_1_SQRT_2);
    let out = [
        (fwd - lat - k * w) / r,
        (lat + 0.25 * w) / rr,
        (fwd + lat + k * w) / r,
        -(lat + 0.25 * w) / rr,
        (fwd + lat - k * w) / r,
        -(lat - 0.25 * w) / rr,
        (fwd - lat + k * w) / r,
        (lat - 0.25 * w) / rr,
    ];
    out.iter().all(|x| x.is_finite()).then_some(out)
}

/// A four-module swerve written by hand: each module's velocity (vx - y omega, vy + x
/// omega) in R, its heading atan2 and speed; beta is the heading minus a quarter turn
/// (the wheel plane is normal to the rolling direction) and phi_dot = -speed / r, then
/// optimized as WPILib does: where that turns the module more than a quarter turn from
/// its previous angle (the file's pi/2), the opposite heading and speed; then, as
/// allwpilib #5313 asks, one decision for the robot: where modules within 15 degrees of
/// a quarter turn would turn opposite ways, all of them turn the way whose largest turn
/// (then total) is smaller.
fn swerve_by_hand(p: &Posture, v: &Velocity) -> Option<[f64; 8]> {
    use wmr::Float;
    let (s, c) = Float::sin_cos(p.theta);
    let (fwd, lat) = (v.vx * c + v.vy * s, -v.vx * s + v.vy * c);
    let w = v.omega?;
    let mut out = [0.0; 8];
    for (i, (x, y)) in [(0.3, 0.3), (0.3, -0.3), (-0.3, 0.3), (-0.3, -0.3)].into_iter().enumerate()
    {
        let (mx, my) = (fwd - y * w, lat + x * w);
        let (beta, phi) = (Float::atan2(-mx, my), -Float::sqrt(mx * mx + my * my) / 0.05);
        let d = beta - core::f64::consts::FRAC_PI_2;
        let (beta, phi) = if d > core::f64::consts::FRAC_PI_2 {
            (beta - core::f64::consts::PI, -phi)
        } else if d < -core::f64::consts::FRAC_PI_2 {
            (beta + core::f64::consts::PI, -phi)
        } else {
            (beta, phi)
        };
        out[2 * i] = beta;
        out[2 * i + 1] = phi;
    }
    use core::f64::consts::{FRAC_PI_2, PI};
    let (prev, margin) = (FRAC_PI_2, PI / 12.0);
    let undecided = |beta: f64| {
        let d: f64 = beta - prev;
        d.abs() >= FRAC_PI_2 - margin && PI - d.abs() <= FRAC_PI_2 + margin
    };
    let ways = (0..4).filter(|&i| undecided(out[2 * i])).map(|i| out[2 * i] > prev);
    let (cw, ccw) = ways.fold((false, false), |(c, a), up| (c || !up, a || up));
    if cw && ccw {
        // The largest and total turns when every undecided module turns anticlockwise
        // or clockwise.
        let turn = |beta: f64, anticlockwise: bool| {
            let d: f64 = beta - prev;
            if undecided(beta) && (d > 0.0) != anticlockwise { PI - d.abs() } else { d.abs() }
        };
        let cost = |a: bool| {
            let turns = (0..4).map(|i| turn(out[2 * i], a));
            turns.fold((0.0, 0.0), |(l, t): (f64, f64), x| (l.max(x), t + x))
        };
        let ((la, ta), (lc, tc)) = (cost(true), cost(false));
        let anticlockwise = if (la - lc).abs() <= 1e-12 { ta <= tc } else { la < lc };
        for i in 0..4 {
            let d = out[2 * i] - prev;
            if undecided(out[2 * i]) && (d > 0.0) != anticlockwise {
                out[2 * i] -= d.signum() * PI;
                out[2 * i + 1] = -out[2 * i + 1];
            }
        }
    }
    out.iter().all(|x| x.is_finite()).then_some(out)
}

/// The derived commands of a robot as the hand-written floors order them.
fn flat<R: Robot<Float = f64>>(p: &Posture, v: &Velocity) -> Vec<f64> {
    use wmr::Commands;
    let sol = R::inverse(p, v, &R::Sensed::default()).expect("admissible inputs");
    sol.command
        .wheels()
        .flat_map(|(_, c)| match c {
            wmr::WheelCommand::Swedish(c) => vec![c.phi_dot, c.roller_phi_dot],
            wmr::WheelCommand::Orientable(c) => vec![c.beta, c.phi_dot],
            c => vec![c.phi_dot()],
        })
        .collect()
}

mod inverse {
    use super::*;

    const N: usize = 1024;

    #[divan::bench]
    fn forklift_hand_written(b: Bencher) {
        let xs = inputs::<Forklift>(N);
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v) in &xs {
                black_box(forklift_by_hand(black_box(p), v));
            }
        });
    }

    /// Times a hand-written floor for `R`, after checking it against the derived
    /// commands (in the order `flat` gives them).
    fn floor<R: Robot<Float = f64>, const K: usize>(
        b: Bencher,
        by_hand: impl Fn(&Posture, &Velocity) -> Option<[f64; K]>,
    ) {
        let xs = inputs::<R>(N);
        for (p, v) in &xs {
            let (hand, derived) = (by_hand(p, v).unwrap(), flat::<R>(p, v));
            assert!(
                hand.iter().zip(&derived).all(|(a, b)| (a - b).abs() < 1e-9),
                "{hand:?} {derived:?}"
            );
        }
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v) in &xs {
                black_box(by_hand(black_box(p), v));
            }
        });
    }

    #[divan::bench]
    fn mecanum_hand_written(b: Bencher) {
        floor::<Mecanum, 8>(b, mecanum_by_hand);
    }

    #[divan::bench]
    fn swerve_hand_written(b: Bencher) {
        floor::<Swerve, 8>(b, swerve_by_hand);
    }

    #[divan::bench(types = [Forklift, Car, Mecanum, Swerve])]
    fn derived<R: Robot<Float = f64>>(b: Bencher) {
        let xs = inputs::<R>(N);
        let sensed = R::Sensed::default();
        assert!(xs.iter().all(|(p, v)| R::inverse(p, v, &sensed).is_ok()), "admissible inputs");
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v) in &xs {
                let _ = black_box(R::inverse(black_box(p), v, &sensed));
            }
        });
    }

    /// The derived inverse with each command's angles remembered for the next call, as
    /// the control loop does (`Robot::remember`): the steering moves a little from call
    /// to call, so the robot-wide flip decision of the swerve takes its one-pass path
    /// (the rows above keep the file's angles, which for the swerve puts most calls a
    /// quarter turn from their command: the decision's rare path).
    #[divan::bench(types = [Forklift, Swerve])]
    fn derived_remembered<R: Robot<Float = f64>>(b: Bencher) {
        let xs = inputs::<R>(N);
        let mut sensed = R::Sensed::default();
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v) in &xs {
                if let Ok(s) = R::inverse(black_box(p), v, &sensed) {
                    R::remember(&mut sensed, &black_box(s).command);
                }
            }
        });
    }

    #[divan::bench(types = [Forklift, Car, Mecanum, Swerve])]
    fn generic<R: Robot<Float = f64>>(b: Bencher) {
        let m = model(R::INFO.name);
        let angles = m.initial_angles();
        let xs = inputs::<R>(N);
        assert!(xs.iter().all(|(p, v)| m.inverse(p, v, &angles).is_ok()), "admissible inputs");
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v) in &xs {
                let _ = black_box(m.inverse(black_box(p), v, &angles).is_ok());
            }
        });
    }

    /// The model loaded at run time through `Kinematics` (its plan evaluated into a
    /// caller's buffer): what an application that reads its YAML at start-up runs.
    #[divan::bench(types = [Forklift, Car, Mecanum, Swerve])]
    fn loaded<R: Robot<Float = f64>>(b: Bencher) {
        use wmr::Kinematics;
        let m = model(R::INFO.name);
        let angles = m.initial_angles();
        let mut out = vec![wmr::WheelCommand::rest(wmr::WheelKind::Fixed, 0.0); angles.len()];
        let xs = inputs::<R>(N);
        assert!(xs.iter().all(|(p, v)| m.inverse_into(p, v, &angles, &mut out).is_ok()));
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v) in &xs {
                let _ = black_box(m.inverse_into(black_box(p), v, &angles, &mut out));
            }
        });
    }
}

mod forward {
    use super::*;

    const N: usize = 1024;

    #[divan::bench(types = [Forklift, Car, Mecanum, Swerve])]
    fn derived<R: Robot<Float = f64>>(b: Bencher) {
        let sensed = R::Sensed::default();
        let cmds: Vec<(f64, R::Command)> = inputs::<R>(N)
            .iter()
            .filter_map(|(p, v)| R::inverse(p, v, &sensed).ok().map(|s| (p.theta, s.command)))
            .collect();
        assert_eq!(cmds.len(), N);
        b.counter(divan::counter::ItemsCount::new(cmds.len())).bench_local(|| {
            for (theta, c) in &cmds {
                let _ = black_box(R::forward(black_box(*theta), c));
            }
        });
    }

    /// The loaded model through `Kinematics::forward_from`, on the commands as readings.
    #[divan::bench(types = [Forklift, Car, Mecanum, Swerve])]
    fn loaded<R: Robot<Float = f64>>(b: Bencher) {
        use wmr::Kinematics;
        let m = model(R::INFO.name);
        let angles = m.initial_angles();
        let n = angles.len();
        let reads: Vec<(f64, Vec<wmr::WheelCommand>)> = inputs::<R>(N)
            .iter()
            .filter_map(|(p, v)| {
                let mut out = vec![wmr::WheelCommand::rest(wmr::WheelKind::Fixed, 0.0); n];
                m.inverse_into(p, v, &angles, &mut out).ok().map(|_| (p.theta, out))
            })
            .collect();
        assert_eq!(reads.len(), N);
        b.counter(divan::counter::ItemsCount::new(reads.len())).bench_local(|| {
            for (theta, r) in &reads {
                let _ = black_box(m.forward_from(black_box(*theta), r));
            }
        });
    }

    #[divan::bench(types = [Forklift, Car, Mecanum, Swerve])]
    fn generic<R: Robot<Float = f64>>(b: Bencher) {
        let m = model(R::INFO.name);
        let angles = m.initial_angles();
        let reads: Vec<(f64, Vec<wmr::model::WheelReading>)> = inputs::<R>(N)
            .iter()
            .filter_map(|(p, v)| m.inverse(p, v, &angles).ok().map(|s| (p.theta, m.readings(&s))))
            .collect();
        assert_eq!(reads.len(), N);
        b.counter(divan::counter::ItemsCount::new(reads.len())).bench_local(|| {
            for (theta, r) in &reads {
                let _ = black_box(m.forward(black_box(*theta), r).is_ok());
            }
        });
    }
}

/// Admissible (posture, velocity, acceleration) for robot `R`, varying from call to
/// call: as [`inputs`], with a constant acceleration in G (alpha given for full
/// maneuverability, completed off the axle); on the axle the velocity's rate along the
/// rolling direction plus its centripetal part (eq. 11 differentiated).
fn accel_inputs<R: Robot<Float = f64>>(n: usize) -> Vec<(Posture, Velocity, wmr::Acceleration)> {
    use wmr::Acceleration;
    let info = R::INFO;
    inputs::<R>(n)
        .into_iter()
        .enumerate()
        .map(|(i, (p, v))| {
            let t = i as f64 * 0.37;
            let (ax, ay, al) = (0.3 * t.sin(), -0.2 + 0.1 * t.cos(), 0.05 * t.cos());
            let a = match (info.rolling_direction, info.robot_type.full_maneuverability()) {
                (_, true) => Acceleration::new(ax, ay, al),
                (Some(d), false) => {
                    let (h, w) = (p.theta + d, v.omega.unwrap_or(0.0));
                    let s = v.vx * h.cos() + v.vy * h.sin();
                    let (c, sn) = (h.cos(), h.sin());
                    Acceleration::new(ax * c - w * s * sn, ax * sn + w * s * c, al)
                }
                (None, false) => Acceleration::linear(ax, ay),
            };
            (p, v, a)
        })
        .collect()
}

/// The acceleration level (`Robot::inverse_acceleration`: the velocity level's commands
/// and every wheel's accelerations), derived and loaded, beside the velocity level.
mod acceleration {
    use super::*;

    const N: usize = 1024;

    #[divan::bench(types = [Forklift, Car, Mecanum, Swerve])]
    fn derived<R: Robot<Float = f64>>(b: Bencher) {
        let xs = accel_inputs::<R>(N);
        let sensed = R::Sensed::default();
        assert!(xs.iter().all(|(p, v, a)| R::inverse_acceleration(p, v, a, &sensed).is_ok()));
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v, a) in &xs {
                let _ = black_box(R::inverse_acceleration(black_box(p), v, a, &sensed));
            }
        });
    }

    /// The loaded model through `Kinematics::inverse_acceleration_into`.
    #[divan::bench(types = [Forklift, Car, Mecanum, Swerve])]
    fn loaded<R: Robot<Float = f64>>(b: Bencher) {
        use wmr::Kinematics;
        let m = model(R::INFO.name);
        let angles = m.initial_angles();
        let n = angles.len();
        let mut out = vec![wmr::WheelCommand::rest(wmr::WheelKind::Fixed, 0.0); n];
        let mut acc = vec![wmr::WheelAcceleration::default(); n];
        let xs = accel_inputs::<R>(N);
        assert!(xs.iter().all(|(p, v, a)| {
            m.inverse_acceleration_into(p, v, a, &angles, &mut out, &mut acc).is_ok()
        }));
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (p, v, a) in &xs {
                let _ = black_box(m.inverse_acceleration_into(
                    black_box(p),
                    v,
                    a,
                    &angles,
                    &mut out,
                    &mut acc,
                ));
            }
        });
    }
}

/// The robot-wide flip decision alone (`steer::flip_robot`) over four modules: the
/// common case (no two undecided modules turning opposite ways: one pass) and the
/// rare one (allwpilib #5313: the decision, out of line).
mod flip {
    use super::*;
    use wmr::OrientableCommand;

    const N: usize = 1024;

    fn cases(rare: bool) -> Vec<([OrientableCommand; 4], [f64; 4])> {
        (0..N)
            .map(|i| {
                let t = i as f64 * 0.37;
                let beta = 1.0 + 0.1 * t.sin();
                let c = OrientableCommand { beta, phi_dot: -3.0, reorient: false };
                let off: [f64; 4] = if rare {
                    [88.0, 88.0, 88.0, -88.0].map(|d: f64| -d.to_radians())
                } else {
                    [0.1, -0.05, 0.02, 0.3]
                };
                ([c; 4], off.map(|d| beta - d))
            })
            .collect()
    }

    fn run(b: Bencher, rare: bool) {
        let xs = cases(rare);
        let ranges = [None; 4];
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for (c, prev) in &xs {
                let mut c = *c;
                wmr::steer::flip_robot(black_box(&mut c), prev, &ranges);
                black_box(c);
            }
        });
    }

    #[divan::bench]
    fn common(b: Bencher) {
        run(b, false);
    }

    #[divan::bench]
    fn issue_5313(b: Bencher) {
        run(b, true);
    }
}

/// The transcendental functions every controller is built on (through `wmr::Float`, i.e.
/// libm), on the same varying inputs: what no code generation can remove.
mod libm_calls {
    use super::*;
    use wmr::Float;

    const N: usize = 1024;

    fn angles() -> Vec<f64> {
        (0..N).map(|i| 0.3 * i as f64 * 0.37).collect()
    }

    #[divan::bench]
    fn sin_cos(b: Bencher) {
        let xs = angles();
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for &x in &xs {
                black_box(Float::sin_cos(black_box(x)));
            }
        });
    }

    #[divan::bench]
    fn atan(b: Bencher) {
        let xs: Vec<f64> = angles().iter().map(|x| 3.0 * x.sin()).collect();
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for &x in &xs {
                black_box(Float::atan(black_box(x)));
            }
        });
    }

    #[divan::bench]
    fn atan2(b: Bencher) {
        let xs = angles();
        b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
            for &x in &xs {
                black_box(Float::atan2(black_box(x), 0.7));
            }
        });
    }
}
