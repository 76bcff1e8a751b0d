//! Motors and encoders (the description's `actuator`): set-points and readings in the
//! motors' own units, converted by the plan's constants. Checked by round trips on every
//! robot, derived against generic, and against values computed here from the gear
//! ratios, the units, WPILib's swerve module states and a coaxial module's coupling.

mod common;

use std::f64::consts::{PI, TAU};
use wmr::model::Model;
use wmr::{
    Commands, DeadReckoning, Kinematics, Motor, Posture, Robot, Velocity, WheelCommand, WheelKind,
};

include!("common/catalogue.rs");

use wmr_sim::sim::Rng;

fn range(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.uniform()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

/// Random IK commands of a model and random steering rates for its steered wheels.
fn cases(model: &Model, rng: &mut Rng, n: usize) -> Vec<(Vec<WheelCommand>, Vec<f64>)> {
    let mut out = Vec::new();
    for _ in 0..10 * n {
        if out.len() == n {
            break;
        }
        let theta = range(rng, -4.0, 4.0);
        let v = common::admissible(
            model,
            theta,
            range(rng, -2.0, 2.0),
            range(rng, -2.0, 2.0),
            range(rng, -1.0, 1.0),
        );
        let angles = common::angles(model, range(rng, -3.0, 3.0));
        let Ok(sol) = model.inverse(&Posture::new(0.0, 0.0, theta), &v, &angles) else {
            continue;
        };
        let rates = (0..angles.len()).map(|_| range(rng, -3.0, 3.0)).collect();
        out.push((sol.wheels.iter().map(|w| w.command).collect(), rates));
    }
    assert_eq!(out.len(), n, "{}: admissible velocities refused", model.description.name);
    out
}

/// The readings a wheel's sensors give of a command: what the encoders must give back.
fn same_readings(model: &Model, a: &[WheelCommand], b: &[WheelCommand]) -> bool {
    model.plan.wheels().iter().zip(a.iter().zip(b)).all(|(w, (x, y))| {
        let phi = !w.spec.driven || close(x.phi_dot(), y.phi_dot());
        let beta = match w.spec.kind {
            WheelKind::Orientable | WheelKind::Castor => {
                close(x.beta().unwrap(), y.beta().unwrap())
            }
            _ => true,
        };
        let rate = w.spec.kind != WheelKind::Castor
            || !w.spec.steered
            || close(x.beta_dot().unwrap(), y.beta_dot().unwrap());
        phi && beta && rate
    })
}

#[test]
fn set_points_read_back_as_the_commands_on_every_robot() {
    let mut rng = Rng::new(0xac7);
    let mut with_blocks = Vec::new();
    for (path, model) in common::catalogue() {
        let nontrivial = model.description.wheels.iter().any(|w| {
            w.actuator.drive.is_some() || w.actuator.steer.is_some() || w.actuator.coupling != 0.0
        });
        if nontrivial {
            with_blocks.push(model.description.name.clone());
        }
        for (commands, rates) in cases(&model, &mut rng, 200) {
            let mut motors = vec![Motor::default(); commands.len()];
            model.motors_into(&commands, &rates, &mut motors).unwrap();
            let mut back = commands.clone();
            model.readings_from_motors(&motors, &mut back).unwrap();
            assert!(same_readings(&model, &commands, &back), "{}", path.display());
        }
    }
    // The catalogue's realistic blocks are exercised (MK4i-class swerve, geared car).
    assert!(with_blocks.contains(&"swerve".to_string()), "{with_blocks:?}");
    assert!(with_blocks.contains(&"car".to_string()), "{with_blocks:?}");
}

/// Derived conversions (folded constants) against the generic ones, every robot.
struct Derived;

impl Visit for Derived {
    fn visit<R: Robot<Float = f64>>(&mut self, path: &str) {
        let model = Model::load(path).unwrap();
        let mut rng = Rng::new(0xde7 ^ path.len() as u64);
        for (commands, rates) in cases(&model, &mut rng, 100) {
            let mut cmd = R::Command::default();
            let mut sensed = R::Sensed::default();
            for (i, c) in commands.iter().enumerate() {
                assert!(cmd.set_wheel(i, *c));
                R::set_angle(&mut sensed, i, rates[i]);
            }
            let derived = R::to_motors(&cmd, &sensed);
            let mut generic = vec![Motor::default(); commands.len()];
            let steering_rates: Vec<f64> = model
                .plan
                .wheels()
                .iter()
                .zip(&rates)
                .map(|(w, r)| match w.spec.kind {
                    WheelKind::Orientable | WheelKind::Castor => *r,
                    _ => 0.0,
                })
                .collect();
            model.motors_into(&commands, &steering_rates, &mut generic).unwrap();
            // Every wheel with a motor is a field of the derived type: compare through
            // the readings both give back.
            let back = R::from_encoders(&derived);
            let back: Vec<WheelCommand> =
                (0..commands.len()).map(|i| back.wheel(i).unwrap()).collect();
            let mut from_generic = commands.clone();
            model.readings_from_motors(&generic, &mut from_generic).unwrap();
            assert!(same_readings(&model, &back, &from_generic), "{path}");
            assert!(same_readings(&model, &back, &commands), "{path}");
        }
    }
}

#[test]
fn derived_conversions_match_the_generic_ones() {
    each(&mut Derived);
}

#[test]
fn an_inverted_drive_runs_the_other_way_in_its_unit() {
    // robots/car.yaml: hub motors behind 10:1 gears in rpm; here the right one is
    // mounted mirrored (inverted).
    let text = std::fs::read_to_string("robots/car.yaml").unwrap();
    let mirrored = text.replacen(
        "actuator: {drive: {ratio: 10, unit: rpm}}\n  - name: front_left",
        "actuator: {drive: {ratio: 10, unit: rpm, inverted: true}}\n  - name: front_left",
        1,
    );
    assert_ne!(mirrored, text);
    let car = Model::parse("car.yaml", &mirrored).unwrap();
    let sol = car
        .inverse(&Posture::new(0.0, 0.0, 0.0), &Velocity::new(1.0, 0.0, 0.0), &car.initial_angles())
        .unwrap();
    let commands: Vec<WheelCommand> = sol.wheels.iter().map(|w| w.command).collect();
    let mut motors = vec![Motor::default(); 4];
    car.motors_into(&commands, &[], &mut motors).unwrap();
    // 1 m/s on 0.31 m tyres: 1/0.31 rad/s at the wheel, x 10 at the motor, in rpm.
    let rpm = 1.0 / 0.31 * 10.0 * 60.0 / TAU;
    assert!((motors[0].drive - rpm).abs() < 1e-9, "{motors:?}");
    assert!((motors[1].drive + rpm).abs() < 1e-9, "{motors:?}");
    // Straight ahead: the steering columns read zero degrees (zero = 90 degrees).
    assert!(motors[2].steer.abs() < 1e-9 && motors[3].steer.abs() < 1e-9);
}

/// A swerve with WPILib's test geometry (SwerveDriveKinematicsTest: modules at
/// (+/-12, +/-12)), X forward, R shifted by `shift`, steering read in degrees from
/// forward (`zero: 90`): the steering position is WPILib's module angle.
fn wpilib_swerve(shift: (f64, f64)) -> Model {
    let module = |name: &str, x: f64, y: f64| {
        format!(
            "  - {{name: {name}, kind: orientable, position: {{x: {}, y: {}}}, beta: 90, radius: 1, actuator: {{steer: {{zero: 90, unit: deg}}}}}}\n",
            x - shift.0,
            y - shift.1
        )
    };
    let text = format!(
        "name: wpilib\nangles: degrees\nwheels:\n{}{}{}{}",
        module("fl", 12.0, 12.0),
        module("fr", 12.0, -12.0),
        module("bl", -12.0, 12.0),
        module("br", -12.0, -12.0)
    );
    Model::parse("wpilib.yaml", &text).unwrap()
}

/// (angle in degrees, speed) equal to WPILib's up to its own optimization (angle + 180,
/// speed negated), within its tolerances.
fn same_module_state(
    angle: f64,
    speed: f64,
    (want_angle, want_speed): (f64, f64),
    tol: (f64, f64),
) -> bool {
    let d = (angle - want_angle).rem_euclid(360.0);
    let same = (d < tol.0 || d > 360.0 - tol.0) && (speed - want_speed).abs() < tol.1;
    let flipped = (d - 180.0).abs() < tol.0 && (speed + want_speed).abs() < tol.1;
    same || flipped
}

fn module_states(model: &Model, v: Velocity) -> Vec<(f64, f64)> {
    let sol = model.inverse(&Posture::new(0.0, 0.0, 0.0), &v, &model.initial_angles()).unwrap();
    let commands: Vec<WheelCommand> = sol.wheels.iter().map(|w| w.command).collect();
    let mut motors = vec![Motor::default(); 4];
    model.motors_into(&commands, &[], &mut motors).unwrap();
    // Speed = phi_dot r (r = 1 here): forward rolling is phi_dot > 0 with beta = 90.
    motors.iter().zip(&commands).map(|(m, c)| (m.steer, c.phi_dot())).collect()
}

#[test]
fn steering_positions_are_wpilib_module_angles() {
    // testTurnInPlaceInverseKinematics: omega = 2 pi, speeds 106.63 (+/-0.1), angles
    // 135, 45, -135, -45 degrees (1e-9).
    let m = wpilib_swerve((0.0, 0.0));
    let got = module_states(&m, Velocity::new(0.0, 0.0, TAU));
    let want = [(135.0, 106.63), (45.0, 106.63), (-135.0, 106.63), (-45.0, 106.63)];
    for (g, w) in got.iter().zip(want) {
        assert!(same_module_state(g.0, g.1, w, (1e-9, 0.1)), "{got:?}");
    }
    // testOffCenterCORRotationAndTranslationInverseKinematics: (0, 3, 1.5) about the
    // centre of rotation (24, 0), i.e. R there; (+/-0.1 degree and speed).
    let m = wpilib_swerve((24.0, 0.0));
    let got = module_states(&m, Velocity::new(0.0, 3.0, 1.5));
    let want = [(-140.19, 23.43), (-39.81, 23.43), (-109.44, 54.08), (-70.56, 54.08)];
    for (g, w) in got.iter().zip(want) {
        assert!(same_module_state(g.0, g.1, w, (0.1, 0.1)), "{got:?}");
    }
    // testStraightStrafeInverseKinematics: (0, 5, 0): all at 90 degrees, 5.
    let got = module_states(&wpilib_swerve((0.0, 0.0)), Velocity::new(0.0, 5.0, 0.0));
    assert!(got.iter().all(|g| same_module_state(g.0, g.1, (90.0, 5.0), (1e-9, 1e-9))), "{got:?}");
}

/// Three steering turns of a locked wheel (it does not roll on the ground): the largest
/// distance the odometry moves from where it started. With the coupling compensated it
/// stays exactly there; without, it wanders.
fn steer_in_place(model: &Model) -> f64 {
    // The MK4i-class module of robots/swerve.yaml: drive 6.75:1 and steering 150/7:1 in
    // counts (2048 per motor revolution), coupling (50/14) / 6.75.
    let counts = 2048.0 / TAU;
    let (drive_k, steer_k, coupling) = (6.75 * counts, 150.0 / 7.0 * counts, 50.0 / 14.0 / 6.75);
    let (turns, steps, dt) = (3.0, 3000, 1e-3);
    let rate = turns * TAU / (steps as f64 * dt); // rad/s of steering
    let mut odometry = DeadReckoning::new(Posture::new(0.0, 0.0, 0.0));
    let mut readings = vec![WheelCommand::rest(WheelKind::Orientable, 0.0); 4];
    let mut farthest: f64 = 0.0;
    for k in 0..steps {
        let beta = PI / 2.0 + rate * dt * (k as f64 + 0.5);
        let mut motors = [Motor { drive: 0.0, steer: 0.0, steer_rate: 0.0 }; 4];
        for (i, m) in motors.iter_mut().enumerate() {
            m.steer = steer_k * ((if i == 0 { beta } else { PI / 2.0 }) - PI / 2.0);
        }
        // Module 0 steers; its wheel is locked, so the drive motor turns by
        // -ratio x coupling per steering radian (the bevel gear drags it).
        motors[0].steer_rate = steer_k * rate;
        motors[0].drive = -drive_k * coupling * rate;
        model.readings_from_motors(&motors, &mut readings).unwrap();
        odometry.update(&model, &readings, dt).unwrap();
        farthest = farthest.max(odometry.posture.x.hypot(odometry.posture.y));
    }
    farthest
}

#[test]
fn coupling_compensation_keeps_a_locked_wheel_still() {
    let swerve = Model::load("robots/swerve.yaml").unwrap();
    let compensated = steer_in_place(&swerve);
    assert!(compensated < 1e-12, "{compensated} m");
    // The same encoder values read without the coupling: the drag reads as rolling.
    let text = std::fs::read_to_string("robots/swerve.yaml").unwrap();
    let plain =
        Model::parse("plain.yaml", &text.replace("coupling: 0.5291005291005291", "coupling: 0"))
            .unwrap();
    let drift = steer_in_place(&plain);
    // The wheel reads a rolling of -coupling x beta_dot while its direction turns at
    // beta_dot: one module of four, so the estimate moves at about a quarter of
    // c r beta_dot along a circle of radius c r / 4 = 0.529 x 0.05 / 4 = 6.6 mm.
    assert!(drift > 0.005 && drift < 0.02, "{drift} m");
}

/// Behind the safety layer the conversions change nothing: a halt is zero drive
/// set-points and the steering positions held, in the motors' units.
#[test]
fn a_halt_is_zero_drive_and_held_steering_in_motor_units() {
    use wmr::{Circle, Controller, Reference, Safe, safety::Inputs};
    let swerve = Model::load("robots/swerve.yaml").unwrap();
    let ctrl = Controller::new(&swerve, &[1.0], 1e-3).unwrap();
    let mut safe = Safe::new(ctrl, None).unwrap();
    let circle = Circle { cx: 0.0, cy: 0.0, radius: 2.0, speed: 0.5, phase: 0.0 };
    let p = Posture::new(2.0, 0.0, std::f64::consts::FRAC_PI_2);
    let mut moving = vec![WheelCommand::rest(WheelKind::Orientable, 0.0); 4];
    for k in 0..200 {
        let s = circle.sample(k as f64 * 1e-3);
        let out = safe.step(Inputs::new(Some(&s), &p)).unwrap();
        moving.copy_from_slice(out.wheels);
    }
    let mut before = vec![Motor::default(); 4];
    swerve.motors_into(&moving, &[], &mut before).unwrap();
    assert!(before.iter().all(|m| m.drive.abs() > 1.0), "{before:?}");
    let halted: Vec<WheelCommand> = safe.halt().wheels.to_vec();
    let mut after = vec![Motor::default(); 4];
    swerve.motors_into(&halted, &[], &mut after).unwrap();
    for (b, a) in before.iter().zip(&after) {
        assert_eq!(a.drive, 0.0, "{after:?}");
        assert_eq!(a.steer, b.steer, "the steering position is held");
    }
}

/// The f32 and f64 twins of the swerve and the car (`float = "f32"`, what a Cortex-M4F
/// runs), for the conversions.
mod twins {
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/swerve.yaml")]
    pub struct Swerve64;
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/swerve.yaml", float = "f32")]
    pub struct Swerve32;
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/car.yaml")]
    pub struct Car64;
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/car.yaml", float = "f32")]
    pub struct Car32;
}

/// Reads and writes a derived `Motors` struct as a list in file order.
struct Fields<M64, M32> {
    get64: fn(&M64) -> Vec<Motor<f64>>,
    get32: fn(&M32) -> Vec<Motor<f32>>,
    set32: fn(&[Motor<f32>]) -> M32,
}

macro_rules! fields {
    ($m64:ident, $m32:ident; $($w:ident),*) => {
        Fields::<$m64, $m32> {
            get64: |m| vec![$(m.$w),*],
            get32: |m| vec![$(m.$w),*],
            set32: |v| {
                let mut it = v.iter().copied();
                $m32 { $($w: it.next().unwrap()),* }
            },
        }
    };
}

/// A command in f32 (the kinds of the swerve and the car: fixed and orientable).
fn to_f32(c: &WheelCommand) -> WheelCommand<f32> {
    assert!(matches!(c.kind(), WheelKind::Fixed | WheelKind::Orientable), "{c:?}");
    WheelCommand::rest(c.kind(), c.beta().unwrap_or(0.0) as f32).with_phi_dot(c.phi_dot() as f32)
}

/// The largest f32-against-f64 difference seen, as a fraction of the size it is judged
/// by: (to_motors, from_encoders, round trip).
fn f32_agreement<R: Robot<Float = f64>, S: Robot<Float = f32>>(
    path: &str,
    fields: Fields<R::Motors, S::Motors>,
) -> [f64; 3] {
    let model = Model::load(path).unwrap();
    let plan = model.plan.wheels();
    let mut rng = Rng::new(0xf32a ^ path.len() as u64);
    let mut worst = [0.0f64; 3];
    let mut compared = 0;
    for (commands, rates) in cases(&model, &mut rng, 2000) {
        let (mut c64, mut c32) = (R::Command::default(), S::Command::default());
        let (mut s64, mut s32) = (R::Sensed::default(), S::Sensed::default());
        for (i, c) in commands.iter().enumerate() {
            assert!(c64.set_wheel(i, *c) && c32.set_wheel(i, to_f32(c)), "{path}");
            // Steering rates, for the orientable wheels (fixed wheels take none).
            let steers = R::set_angle(&mut s64, i, rates[i]);
            assert_eq!(S::set_angle(&mut s32, i, rates[i] as f32), steers);
        }
        let (m64, m32) = (R::to_motors(&c64, &s64), S::to_motors(&c32, &s32));
        let (v64, v32) = ((fields.get64)(&m64), (fields.get32)(&m32));
        assert_eq!((v64.len(), v32.len()), (plan.len(), plan.len()), "{path}");
        // Each encoder reading back in f32 (the f64 set-points rounded to f32), and the
        // f32 round trip.
        let b64 = R::from_encoders(&m64);
        let rounded: Vec<Motor<f32>> = v64
            .iter()
            .map(|m| Motor {
                drive: m.drive as f32,
                steer: m.steer as f32,
                steer_rate: m.steer_rate as f32,
            })
            .collect();
        let b32 = S::from_encoders(&(fields.set32)(&rounded));
        let round = S::from_encoders(&m32);
        for (i, w) in plan.iter().enumerate() {
            let a = &w.actuator;
            let c = &commands[i];
            let rate = if w.spec.kind == WheelKind::Orientable { rates[i] } else { 0.0 };
            let (phi, beta) = (c.phi_dot(), c.beta().unwrap_or(a.zero));
            // The sizes: the magnitudes of each conversion's terms.
            let wheel_size = phi.abs() + (a.coupling * rate).abs();
            let angle_size = beta.abs() + a.zero.abs();
            let (x, y) = (v64[i], v32[i]);
            let mut judge = |k: usize, got: f64, want: f64, size: f64| {
                if size > 0.0 {
                    worst[k] = worst[k].max((got - want).abs() / size);
                } else {
                    assert_eq!(got, want, "{path} wheel {i}");
                }
            };
            judge(0, y.drive.into(), x.drive, a.drive.abs() * wheel_size);
            judge(0, y.steer.into(), x.steer, a.steer.abs() * angle_size);
            judge(0, y.steer_rate.into(), x.steer_rate, (a.steer * rate).abs());
            let (p64, p32, r32) =
                (b64.wheel(i).unwrap(), b32.wheel(i).unwrap(), round.wheel(i).unwrap());
            let drives = a.drive != 0.0;
            let steers = a.steer != 0.0;
            if drives {
                judge(1, p32.phi_dot().into(), p64.phi_dot(), wheel_size);
                judge(2, r32.phi_dot().into(), phi, wheel_size);
            }
            if steers {
                judge(1, p32.beta().unwrap().into(), p64.beta().unwrap(), angle_size);
                judge(2, r32.beta().unwrap().into(), beta, angle_size);
            }
            // The f64 twin itself reads its set-points back as the command.
            if drives {
                assert!(close(p64.phi_dot(), phi), "{path} wheel {i}");
            }
            if steers {
                assert!(close(p64.beta().unwrap(), beta), "{path} wheel {i}");
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 2000 * plan.len(), "{path}");
    worst
}

/// The derived f32 controllers' `to_motors` and `from_encoders` against their f64
/// twins' on 2 000 random commands and steering rates each, for the swerve (counts,
/// coupling) and the car (rpm, degrees): within 1e-5 of the size of each conversion's
/// terms (|k_d| (|phi_dot| + |c beta_dot|), |k_s| (|beta| + |zero|), |k_s beta_dot|), and
/// the f32 round trip from_encoders(to_motors(c)) gives c back to 1e-5 of the same sizes.
#[test]
fn f32_conversions_agree_with_the_f64_twins() {
    use twins::*;
    let swerve = f32_agreement::<Swerve64, Swerve32>(
        "robots/swerve.yaml",
        fields!(Swerve64Motors, Swerve32Motors; front_left, front_right, rear_left, rear_right),
    );
    let car = f32_agreement::<Car64, Car32>(
        "robots/car.yaml",
        // `<Name>Actuators` is `<Name>Motors` by its other name (the issue's).
        fields!(Car64Actuators, Car32Actuators; rear_left, rear_right, front_left, front_right),
    );
    println!(
        "worst relative differences (to_motors, from_encoders, round trip): swerve {swerve:?}, car {car:?}"
    );
    for worst in [swerve, car] {
        assert!(worst.iter().all(|w| *w < 1e-5), "{worst:?}");
        // f32 rounding shows (the comparison is not between equal numbers).
        assert!(worst.iter().all(|w| *w > 1e-9), "{worst:?}");
    }
}
