//! Acceleration-level inverse kinematics (issue 14, part 1) and the robot-wide flip
//! decision (part 3): every wheel's phi_ddot, steering rate and castor beta_ddot against
//! central finite differences of the velocity level along random smooth motions, on
//! every catalogue and test robot, loaded and derived; against WPILib's published swerve
//! module acceleration vectors; the standstill and singular cases; the errors; no
//! allocation. Then allwpilib #5313's case: modules choosing their branch one by one
//! turn opposite ways, the robot's one decision does not, and every no-slip row holds.

mod common;
#[path = "common/counting.rs"]
mod counting;

use common::{catalogue, no_slip};
use counting::{Counting, allocations};
use std::f64::consts::{FRAC_PI_2, PI};
use wmr::model::{KindParams, Model};
use wmr::plan::Flip;
use wmr::{
    Acceleration, AxleCase, Commands, IkError, Kinematics, Posture, Robot, Velocity,
    WheelAcceleration, WheelAccelerations, WheelCommand, WheelKind,
};
use wmr_sim::sim::Rng;

#[global_allocator]
static GLOBAL: Counting = Counting;

include!("common/catalogue.rs");

fn range(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.uniform()
}

/// The loaded model's velocity level at a state: commands, completed omega.
fn velocity_level(
    m: &Model,
    p: &Posture,
    v: &Velocity,
    angles: &[f64],
) -> Result<(Vec<WheelCommand>, f64), IkError> {
    let mut out = vec![WheelCommand::rest(WheelKind::Fixed, 0.0); angles.len()];
    let rates = m.inverse_into(p, v, angles, &mut out)?;
    Ok((out, rates.omega))
}

/// The loaded model's acceleration level.
fn acceleration_level(
    m: &Model,
    p: &Posture,
    v: &Velocity,
    a: &Acceleration,
    angles: &[f64],
) -> Result<(Vec<WheelCommand>, Vec<WheelAcceleration>, f64), IkError> {
    let n = angles.len();
    let mut out = vec![WheelCommand::rest(WheelKind::Fixed, 0.0); n];
    let mut acc = vec![WheelAcceleration::default(); n];
    let (_, completed) = m.inverse_acceleration_into(p, v, a, angles, &mut out, &mut acc)?;
    Ok((out, acc, completed.alpha))
}

/// A smooth motion through t = 0, of the kind the robot admits: for full
/// maneuverability a constant acceleration in G and a constant alpha; off the fixed
/// axle a constant linear acceleration in G, omega (eq. 12) and the heading following;
/// on the axle a speed along the rolling direction and omega, each linear in time.
/// Castor angles swing as their eq. (17) says, integrated with the heading (RK4).
struct Motion {
    axle: AxleCase,
    rolling: f64,
    start: Posture,
    v0: (f64, f64, f64),
    a0: (f64, f64, f64),
    castors: Vec<usize>,
}

impl Motion {
    fn random(m: &Model, rng: &mut Rng) -> Motion {
        let full = m.class.robot_type.full_maneuverability();
        let mut r = |lo, hi| range(rng, lo, hi);
        let start = Posture::new(r(-5.0, 5.0), r(-5.0, 5.0), r(-4.0, 4.0));
        let v0 = (
            r(-2.0, 2.0),
            r(-2.0, 2.0),
            if full || m.class.axle == AxleCase::OnAxle { r(-1.5, 1.5) } else { 0.0 },
        );
        let a0 = (r(-3.0, 3.0), r(-3.0, 3.0), r(-2.0, 2.0));
        let castors = (m.description.wheels.iter().enumerate())
            .filter(|(_, w)| matches!(w.params, KindParams::Castor { .. }))
            .map(|(i, _)| i)
            .collect();
        Motion {
            axle: m.class.axle,
            rolling: m.rolling_direction().unwrap_or(0.0),
            start,
            v0,
            a0,
            castors,
        }
    }

    /// The velocity and acceleration in G at time t and heading theta.
    fn at(&self, t: f64, theta: f64) -> (Velocity, Acceleration) {
        let (vx, vy, w) = self.v0;
        let (ax, ay, al) = self.a0;
        match self.axle {
            AxleCase::OffAxle => {
                (Velocity::linear(vx + ax * t, vy + ay * t), Acceleration::linear(ax, ay))
            }
            AxleCase::OnAxle => {
                // Speed s = vx + ax t along the rolling direction d, omega = w + al t:
                // in G the velocity R(theta) s d, its rate R(theta) (s' d + omega s J d).
                let (s, omega) = (vx + ax * t, w + al * t);
                let (sd, cd) = self.rolling.sin_cos();
                let (st, ct) = theta.sin_cos();
                let g = |x: f64, y: f64| (x * ct - y * st, x * st + y * ct);
                let (gx, gy) = g(s * cd, s * sd);
                let (bx, by) = (ax * cd - omega * s * sd, ax * sd + omega * s * cd);
                let (hx, hy) = g(bx, by);
                (Velocity::new(gx, gy, omega), Acceleration::new(hx, hy, al))
            }
            AxleCase::NoFixedWheel => {
                (Velocity::new(vx + ax * t, vy + ay * t, w + al * t), Acceleration::new(ax, ay, al))
            }
        }
    }

    /// The heading and castor angles at time `t` from theirs at 0, by RK4 in `steps`
    /// steps of the velocity level's omega and castor rates.
    fn integrate(&self, m: &Model, angles: &[f64], t: f64, steps: usize) -> (f64, Vec<f64>) {
        let rate = |time: f64, theta: f64, angles: &[f64]| -> Vec<f64> {
            let (v, _) = self.at(time, theta);
            let p = Posture::new(self.start.x, self.start.y, theta);
            let (cmds, omega) = velocity_level(m, &p, &v, angles).expect("admissible motion");
            let mut d = vec![omega];
            d.extend(self.castors.iter().map(|&i| cmds[i].beta_dot().unwrap_or(0.0)));
            d
        };
        let mut y = vec![self.start.theta];
        y.extend(self.castors.iter().map(|&i| angles[i]));
        let with = |y: &[f64]| {
            let mut a = angles.to_vec();
            for (k, &i) in self.castors.iter().enumerate() {
                a[i] = y[k + 1];
            }
            a
        };
        let dt = t / steps as f64;
        let axpy = |y: &[f64], k: &[f64], s: f64| -> Vec<f64> {
            y.iter().zip(k).map(|(a, b)| a + s * b).collect()
        };
        for i in 0..steps {
            let t0 = i as f64 * dt;
            let k1 = rate(t0, y[0], &with(&y));
            let y2 = axpy(&y, &k1, dt / 2.0);
            let k2 = rate(t0 + dt / 2.0, y2[0], &with(&y2));
            let y3 = axpy(&y, &k2, dt / 2.0);
            let k3 = rate(t0 + dt / 2.0, y3[0], &with(&y3));
            let y4 = axpy(&y, &k3, dt);
            let k4 = rate(t0 + dt, y4[0], &with(&y4));
            for j in 0..y.len() {
                y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        (y[0], with(&y))
    }
}

/// The quantities compared with finite differences, by class: rotation accelerations
/// (phi_ddot, roller_phi_ddot), steering rates (orientable beta_dot), steering
/// accelerations (castor beta_ddot), alpha.
#[derive(Default)]
struct Compared {
    /// (analytic, finite difference) per class.
    classes: [Vec<(f64, f64)>; 4],
}

impl Compared {
    /// The largest error, each relative to the larger of its value and a hundredth of
    /// the largest value of its class at this sample (a component that vanishes there
    /// is compared with its class's size).
    fn worst(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for class in &self.classes {
            let top = class.iter().fold(0.0_f64, |m, (a, f)| m.max(a.abs()).max(f.abs()));
            for (a, f) in class {
                let scale = a.abs().max(f.abs()).max(0.01 * top).max(1e-300);
                worst = worst.max((a - f).abs() / scale);
            }
        }
        worst
    }
}

/// Worst relative error of the loaded model's acceleration level against central
/// differences of its velocity level over `samples` random motions; how many samples
/// were compared and how many were skipped as ill-conditioned (a steered wheel nearly
/// at rest, or its branch changing within the difference's span).
fn finite_differences(m: &Model, samples: usize, seed: u64) -> (f64, usize, usize) {
    const H: f64 = 2e-5;
    let mut rng = Rng::new(seed);
    let (mut worst, mut compared, mut skipped) = (0.0_f64, 0, 0);
    let wheels = &m.description.wheels;
    while compared < samples {
        let motion = Motion::random(m, &mut rng);
        let mut angles = m.initial_angles();
        for (i, w) in wheels.iter().enumerate() {
            angles[i] = match w.params {
                KindParams::Castor { .. } => range(&mut rng, -4.0, 4.0),
                KindParams::Orientable { steering_range: Some((lo, hi)) } => {
                    range(&mut rng, lo, hi)
                }
                KindParams::Orientable { steering_range: None } => range(&mut rng, -4.0, 4.0),
                _ => w.beta,
            };
        }
        let p0 = motion.start;
        let (v0, a0) = motion.at(0.0, p0.theta);
        let (cmds, acc, alpha) = acceleration_level(m, &p0, &v0, &a0, &angles).unwrap();
        // The velocity level after and before, with every orientable wheel's previous
        // angle the one it has now (the branch continues).
        let mut prev = angles.clone();
        for (i, c) in cmds.iter().enumerate() {
            if let WheelCommand::Orientable(o) = c {
                prev[i] = o.beta;
            }
        }
        let side = |t: f64| {
            let (theta, mut a) = motion.integrate(m, &prev, t, 4);
            for (i, c) in cmds.iter().enumerate() {
                if let WheelCommand::Orientable(o) = c {
                    a[i] = o.beta;
                }
            }
            let (v, _) = motion.at(t, theta);
            velocity_level(m, &Posture::new(p0.x, p0.y, theta), &v, &a).unwrap()
        };
        let ((plus, w_plus), (minus, w_minus)) = (side(H), side(-H));
        let ((plus2, w_plus2), (minus2, w_minus2)) = (side(H / 2.0), side(-H / 2.0));
        let speed = v0.vx.abs() + v0.vy.abs() + m.class.scale * v0.omega.unwrap_or(0.0).abs();
        let ill = cmds.iter().zip(wheels).zip(plus.iter().zip(&minus)).any(|((c, w), (p, q))| {
            let slow =
                c.kind() == WheelKind::Orientable && c.phi_dot().abs() * w.radius < 0.05 * speed;
            let jump = match (c.beta(), p.beta(), q.beta()) {
                (Some(b), Some(x), Some(y)) => (x - b).abs() > 1e-2 || (y - b).abs() > 1e-2,
                _ => false,
            };
            slow || jump
        });
        if ill {
            skipped += 1;
            continue;
        }
        // Central differences at h and h / 2, extrapolated (Richardson): O(h^4), so that
        // a fast castor swing (tens of rad/s) leaves the difference's error far below
        // the tolerance.
        let d = |f: &dyn Fn(&WheelCommand) -> f64, i: usize| {
            let d1 = (f(&plus[i]) - f(&minus[i])) / (2.0 * H);
            let d2 = (f(&plus2[i]) - f(&minus2[i])) / H;
            (4.0 * d2 - d1) / 3.0
        };
        let mut cmp = Compared::default();
        for (i, (c, a)) in cmds.iter().zip(&acc).enumerate() {
            cmp.classes[0].push((a.phi_ddot, d(&|c| c.phi_dot(), i)));
            match c {
                WheelCommand::Orientable(_) => {
                    cmp.classes[1].push((a.beta_dot, d(&|c| c.beta().unwrap(), i)));
                }
                WheelCommand::Castor(k) => {
                    assert_eq!(a.beta_dot, k.beta_dot, "a castor's beta_dot is eq. (17)'s");
                    cmp.classes[2].push((a.beta_ddot, d(&|c| c.beta_dot().unwrap(), i)));
                }
                WheelCommand::Swedish(_) => {
                    cmp.classes[0]
                        .push((a.roller_phi_ddot, d(&|c| c.roller_phi_dot().unwrap(), i)));
                }
                WheelCommand::Fixed(_) => {}
            }
        }
        let (d1, d2) = ((w_plus - w_minus) / (2.0 * H), (w_plus2 - w_minus2) / H);
        cmp.classes[3].push((alpha, (4.0 * d2 - d1) / 3.0));
        worst = worst.max(cmp.worst());
        compared += 1;
    }
    (worst, compared, skipped)
}

#[test]
fn finite_differences_of_the_velocity_level_on_every_robot() {
    let models = catalogue();
    assert!(models.len() >= 16, "every catalogue and test robot");
    let mut report = Vec::new();
    for (k, (path, m)) in models.iter().enumerate() {
        let (worst, compared, skipped) = finite_differences(m, 200, 0xacce1 + k as u64);
        report.push(format!(
            "{:<28} worst {worst:.1e} over {compared} motions ({skipped} skipped)",
            m.description.name
        ));
        assert!(worst < 1e-6, "{}: worst relative error {worst:e}", path.display());
        assert!(skipped * 4 < compared, "{}: {skipped} ill-conditioned samples", path.display());
    }
    eprintln!("{}", report.join("\n"));
}

/// The derived controllers (every catalogue robot) against the loaded model: the same
/// commands and accelerations (1e-12) on random admissible states.
struct Agreement {
    robots: usize,
}

impl Visit for Agreement {
    fn visit<R: Robot<Float = f64>>(&mut self, path: &str) {
        self.robots += 1;
        let m = Model::load(path).unwrap();
        let mut rng = Rng::new(0xde5 ^ path.len() as u64);
        for case in 0..300 {
            let motion = Motion::random(&m, &mut rng);
            let mut angles = m.initial_angles();
            let mut sensed = R::Sensed::default();
            for (i, w) in m.description.wheels.iter().enumerate() {
                let a = match w.params {
                    KindParams::Castor { .. } => range(&mut rng, -4.0, 4.0),
                    KindParams::Orientable { steering_range: Some((lo, hi)) } => {
                        range(&mut rng, lo, hi)
                    }
                    KindParams::Orientable { steering_range: None } => range(&mut rng, -4.0, 4.0),
                    _ => continue,
                };
                angles[i] = a;
                assert!(R::set_angle(&mut sensed, i, a));
            }
            let p = motion.start;
            let (v, a) = motion.at(0.0, p.theta);
            let (cmds, acc, alpha) = acceleration_level(&m, &p, &v, &a, &angles).unwrap();
            let d = R::inverse_acceleration(&p, &v, &a, &sensed)
                .unwrap_or_else(|e| panic!("{path} case {case}: {e}"));
            // The same commands as the derived velocity level (its flips included).
            let plain = R::inverse(&p, &v, &sensed).unwrap();
            for i in 0..angles.len() {
                assert_eq!(plain.command.wheel(i), d.command.wheel(i), "{path} case {case}");
            }
            assert_eq!(plain.velocity, d.velocity);
            let close = |x: f64, y: f64, size: f64| (x - y).abs() <= 1e-12 * (1.0 + size);
            assert!(close(d.acceleration.alpha, alpha, alpha.abs()), "{path} case {case}: alpha");
            let top = acc.iter().fold(0.0_f64, |t, a| t.max(a.total().abs()));
            for (i, (c, g)) in cmds.iter().zip(&acc).enumerate() {
                let e = d.command.wheel(i).unwrap();
                assert_eq!((e.kind(), e.reorient()), (c.kind(), c.reorient()));
                let x = d.accelerations.acceleration(i).unwrap();
                let size = c.phi_dot().abs() + c.beta_dot().unwrap_or(0.0).abs();
                for (p, q) in [
                    (Some(e.phi_dot()), Some(c.phi_dot())),
                    (e.beta(), c.beta()),
                    (e.beta_dot(), c.beta_dot()),
                    (e.roller_phi_dot(), c.roller_phi_dot()),
                ] {
                    let (p, q) = (p.unwrap_or(0.0), q.unwrap_or(0.0));
                    assert!(
                        close(p, q, size + q.abs()),
                        "{path} case {case} wheel {i}: {p} vs {q}"
                    );
                }
                for (p, q) in [
                    (x.phi_ddot, g.phi_ddot),
                    (x.beta_dot, g.beta_dot),
                    (x.beta_ddot, g.beta_ddot),
                    (x.roller_phi_ddot, g.roller_phi_ddot),
                ] {
                    assert!(close(p, q, top), "{path} case {case} wheel {i}: {p} vs {q}");
                }
            }
        }
    }
}

#[test]
fn derived_controllers_agree_with_the_loaded_model() {
    let mut v = Agreement { robots: 0 };
    each(&mut v);
    assert!(v.robots >= 16);
}

/// WPILib's swerve: modules at (+/-12, +/-12) m (`SwerveDriveKinematicsTest`'s
/// fixture, wpimath/src/test/native/cpp/kinematics/SwerveDriveKinematicsTest.cpp and
/// its Java twin), in the order FL, FR, BL, BR; R at the robot's centre, or at FL for
/// its centre-of-rotation test (`centre`).
fn wpilib_swerve(centre: (f64, f64)) -> Model {
    let mut text = String::from("name: wpilib\nwheels:\n");
    for (name, x, y) in
        [("fl", 12.0, 12.0), ("fr", 12.0, -12.0), ("bl", -12.0, 12.0), ("br", -12.0, -12.0)]
    {
        text.push_str(&format!(
            "  - {{name: {name}, kind: orientable, position: {{x: {}, y: {}}}, radius: 0.05}}\n",
            x - centre.0,
            y - centre.1
        ));
    }
    Model::parse("wpilib.yaml", &text).unwrap()
}

/// A module's acceleration vector in R (WPILib's `SwerveModuleAccelerations`: the
/// acceleration of the module's point) from ours: along the rolling direction e =
/// (-sin beta, cos beta) the rate of the rolling speed, -r phi_ddot (eq. 10
/// differentiated); across it, along the axle n = (cos beta, sin beta), -(beta_dot +
/// omega) s with s = -r phi_dot the rolling speed (the sliding row differentiated, in the
/// turning frame R). At rest (s = 0) only the rolling part.
fn module_vector(c: &WheelCommand, a: &WheelAcceleration, r: f64, omega: f64) -> (f64, f64) {
    let beta = c.beta().unwrap();
    let (sb, cb) = beta.sin_cos();
    let along = -r * a.phi_ddot;
    let across = -(a.beta_dot + omega) * (-r * c.phi_dot());
    (along * -sb + across * cb, along * cb + across * sb)
}

#[test]
fn wpilib_swerve_module_accelerations() {
    let deg = |x: f64, y: f64| y.atan2(x).to_degrees();
    // TurnInPlaceInverseAccelerations: omega = 2 pi rad/s, alpha = 2 pi rad/s^2. WPILib:
    // magnitude 678.4 for every module (their comment: sqrt(106.63^2 + 668.7^2)), angles
    // -144, 126, -54 and 36 degrees (their comment's values; the test computes them as
    // tangential + centripetal), tolerance kEpsilon = 0.1.
    let m = wpilib_swerve((0.0, 0.0));
    let two_pi = 2.0 * PI;
    for theta in [0.0, 0.7] {
        // WPILib's chassis acceleration is in the robot frame; ours in G (zero here).
        let p = Posture::new(0.0, 0.0, theta);
        let (cmds, acc, _) = acceleration_level(
            &m,
            &p,
            &Velocity::new(0.0, 0.0, two_pi),
            &Acceleration::new(0.0, 0.0, two_pi),
            &m.initial_angles(),
        )
        .unwrap();
        let expected = [-144.0, 126.0, -54.0, 36.0];
        for ((c, a), angle) in cmds.iter().zip(&acc).zip(expected) {
            let (x, y) = module_vector(c, a, 0.05, two_pi);
            assert!((x.hypot(y) - 678.4).abs() < 0.1, "magnitude {}", x.hypot(y));
            assert!((deg(x, y) - angle).abs() < 0.1, "angle {} vs {angle}", deg(x, y));
            // Exactly: tangential alpha r and centripetal omega^2 r, r = 12 sqrt 2.
            let r = 12.0 * 2f64.sqrt();
            assert!((x.hypot(y) - r * two_pi * (1.0 + two_pi * two_pi).sqrt()).abs() < 1e-9);
        }
    }
    // OffCenterRotationInverseAccelerations: about FL, alpha = 1 rad/s^2, omega = 1
    // rad/s: modules at (0, 0), (0, -24), (-24, 0), (-24, -24) from it; WPILib expects
    // hypot(r, r) (0 at FL, which is at rest: its angle undefined, 0) and the angle of
    // tangential + centripetal: FR (24, 24) 45 degrees, BL (24, -24) -45, BR (48, 0) 0.
    let m = wpilib_swerve((12.0, 12.0));
    let (cmds, acc, _) = acceleration_level(
        &m,
        &Posture::new(0.0, 0.0, 0.0),
        &Velocity::new(0.0, 0.0, 1.0),
        &Acceleration::new(0.0, 0.0, 1.0),
        &m.initial_angles(),
    )
    .unwrap();
    let expected = [(0.0, 0.0), (33.94, 45.0), (33.94, -45.0), (48.0, 0.0)];
    for (i, ((c, a), (size, angle))) in cmds.iter().zip(&acc).zip(expected).enumerate() {
        let (x, y) = module_vector(c, a, 0.05, 1.0);
        assert!((x.hypot(y) - size).abs() < 0.1, "module {i}: magnitude {}", x.hypot(y));
        if size > 0.0 {
            assert!((deg(x, y) - angle).abs() < 0.1, "module {i}: angle {}", deg(x, y));
        } else {
            // At rest at the centre of rotation: held, and nothing accelerates it.
            assert_eq!((a.phi_ddot, a.beta_dot), (0.0, 0.0));
        }
    }
}

#[test]
fn standstill_holds_the_angle_and_projects_the_acceleration() {
    // A swerve at rest, accelerating: every module holds its angle (beta_dot = 0) and
    // rolls up at the rate the contact point's acceleration has along its held rolling
    // direction: (ax - alpha y, ay + alpha x) in R (no centripetal part at rest), times
    // -(-sin beta, cos beta) / r.
    let m = Model::load("robots/swerve.yaml").unwrap();
    let mut rng = Rng::new(7);
    for _ in 0..200 {
        let theta = range(&mut rng, -3.0, 3.0);
        let (ax, ay, al) =
            (range(&mut rng, -3.0, 3.0), range(&mut rng, -3.0, 3.0), range(&mut rng, -2.0, 2.0));
        let angles: Vec<f64> = (0..4).map(|_| range(&mut rng, -4.0, 4.0)).collect();
        let (cmds, acc, alpha) = acceleration_level(
            &m,
            &Posture::new(0.0, 0.0, theta),
            &Velocity::new(0.0, 0.0, 0.0),
            &Acceleration::new(ax, ay, al),
            &angles,
        )
        .unwrap();
        assert_eq!(alpha, al);
        let (st, ct) = theta.sin_cos();
        let (au, av) = (ax * ct + ay * st, -ax * st + ay * ct);
        for ((c, a), (w, angle)) in
            cmds.iter().zip(&acc).zip(m.description.wheels.iter().zip(&angles))
        {
            assert_eq!(c.beta(), Some(*angle), "held");
            assert_eq!(a.beta_dot, 0.0);
            let (cx, cy) = (au - al * w.y, av + al * w.x);
            let expected = -(-angle.sin() * cx + angle.cos() * cy) / w.radius;
            assert!((a.phi_ddot - expected).abs() < 1e-12 * (1.0 + expected.abs()));
        }
    }
}

#[test]
fn standstill_of_narrow_ranged_wheels() {
    // The car (narrow ranges [55, 125] degrees: the plan rotates the forms by the
    // range's middle) at rest, accelerating along its rolling direction (x in R) and
    // turning up: each front wheel holds its angle and rolls up at the contact point's
    // acceleration (a - alpha y, alpha x) along the held rolling direction.
    let m = Model::load("robots/car.yaml").unwrap();
    for (au, al, held) in [(0.8, 0.2, 1.3), (-0.5, 0.0, 1.9), (0.0, -0.3, 1.0)] {
        let mut angles = m.initial_angles();
        angles[2] = held;
        angles[3] = held + 0.1;
        let (cmds, acc, _) = acceleration_level(
            &m,
            &Posture::new(0.0, 0.0, 0.0),
            &Velocity::new(0.0, 0.0, 0.0),
            &Acceleration::new(au, 0.0, al),
            &angles,
        )
        .unwrap();
        for i in [2, 3] {
            let w = &m.description.wheels[i];
            assert_eq!((cmds[i].beta(), acc[i].beta_dot), (Some(angles[i]), 0.0));
            let (cx, cy) = (au - al * w.y, al * w.x);
            let expected = -(-angles[i].sin() * cx + angles[i].cos() * cy) / w.radius;
            assert!((acc[i].phi_ddot - expected).abs() < 1e-12, "{:?} vs {expected}", acc[i]);
        }
    }
}

#[test]
fn a_plane_speed_crossing_zero_is_finite_and_continuous() {
    // A swerve whose velocity passes through zero along a line, v(t) = t (ax, ay): each
    // module's contact velocity is t times its acceleration. With the module held along
    // that line (its angle the axle of the motion), the velocity level rolls it through
    // zero without turning: phi_dot is linear in t, and phi_ddot at t = 0 (standstill,
    // the held projection) equals its slope on both sides and the analytic value just
    // beside; beta_dot is zero throughout (no NaN at n = 0, none for n tiny).
    let m = Model::load("robots/swerve.yaml").unwrap();
    let (ax, ay): (f64, f64) = (0.6, -0.8);
    let beta = ay.atan2(ax) - FRAC_PI_2 + PI; // rolling direction (-sin, cos) along -(ax, ay)
    let angles = vec![beta; 4];
    let a = Acceleration::new(ax, ay, 0.0);
    let at = |t: f64| {
        acceleration_level(
            &m,
            &Posture::new(0.0, 0.0, 0.0),
            &Velocity::new(t * ax, t * ay, 0.0),
            &a,
            &angles,
        )
        .unwrap()
    };
    let (c0, a0, _) = at(0.0);
    let slope = -1.0 / 0.05 * (-beta.sin() * ax + beta.cos() * ay);
    for (c, acc) in c0.iter().zip(&a0) {
        assert_eq!((c.phi_dot(), acc.beta_dot), (0.0, 0.0));
        assert!((acc.phi_ddot - slope).abs() < 1e-12 * slope.abs());
    }
    for t in [1e-3, -1e-3, 2e-9, -2e-9] {
        let (c, acc, _) = at(t);
        for (c, acc) in c.iter().zip(&acc) {
            assert!((c.beta().unwrap() - beta).abs() < 1e-12, "the angle holds its line");
            assert!((c.phi_dot() - slope * t).abs() < 1e-9 * slope.abs() * t.abs().max(1e-9));
            assert!((acc.phi_ddot - slope).abs() < 1e-6 * slope.abs(), "{t}: {acc:?}");
            assert!(acc.beta_dot.is_finite() && acc.beta_dot.abs() < 1e-6, "{t}: {acc:?}");
        }
    }
    // Held along another line, the standstill value is still the projection (finite).
    let (_, acc, _) =
        acceleration_level(&m, &Posture::default(), &Velocity::new(0.0, 0.0, 0.0), &a, &[0.3; 4])
            .unwrap();
    let expected = -(-0.3f64.sin() * ax + 0.3f64.cos() * ay) / 0.05;
    assert!(acc.iter().all(|x| (x.phi_ddot - expected).abs() < 1e-12 && x.beta_dot == 0.0));
}

#[test]
fn the_two_quadrant_singular_point_is_finite() {
    // The forklift's steered wheel at b = 0 of eq. (43) (moving along its axle: a pure
    // forward velocity of R, v = 0): beta = +/-pi/2, and (43) differentiated,
    // d/dt atan(a / b) = (a_dot b - a b_dot) / (a^2 + b^2), is -b_dot / a there. For the
    // forklift a = (l3 - e) / e u and b = v (eq. 41), so beta_dot = -v_dot / (0.862 u).
    let m = Model::load("robots/forklift.yaml").unwrap();
    for (u, au, av) in [(1.0, 0.3, 0.5), (-0.7, -1.0, 2.0), (0.4, 0.0, -0.2)] {
        let (cmds, acc, alpha) = acceleration_level(
            &m,
            &Posture::new(0.0, 0.0, 0.0),
            &Velocity::linear(u, 0.0),
            &Acceleration::linear(au, av),
            &m.initial_angles(),
        )
        .unwrap();
        let e = 1.45;
        let w = -u / e; // eq. (39)
        assert!((alpha - -au / e).abs() < 1e-12, "eq. (39) differentiated");
        let (ud, vd) = (au, av - w * u); // eq. (4) differentiated, v = 0
        let k = (2.70 - e) / e;
        assert!((cmds[2].beta().unwrap().abs() - FRAC_PI_2).abs() < 1e-12);
        let expected = -vd / (k * u);
        assert!((acc[2].beta_dot - expected).abs() < 1e-12 * (1.0 + expected.abs()), "{acc:?}");
        // phi_dot = -sign(b) n / r; at b = 0 its rate is the rolling speed's along
        // the axle direction, -(k ud sin(beta) + vd cos(beta)) / r.
        let beta = cmds[2].beta().unwrap();
        let phi = -(k * ud * beta.sin() + vd * beta.cos()) / 0.19;
        assert!((acc[2].phi_ddot - phi).abs() < 1e-12 * (1.0 + phi.abs()));
    }
}

#[test]
fn errors_of_the_acceleration_level() {
    let load = |name: &str| Model::load(format!("robots/{name}.yaml")).unwrap();
    let p = Posture::new(0.0, 0.0, 0.4);
    // On the axle (differential drive): the acceleration must keep the velocity along
    // the rolling direction (eq. 11 differentiated), and alpha must be given.
    let dd = load("differential_drive");
    let dir = dd.rolling_direction().unwrap() + p.theta;
    let (s, w, sd) = (1.2, 0.5, 0.3);
    let v = Velocity::new(s * dir.cos(), s * dir.sin(), w);
    let (t, n) = ((dir.cos(), dir.sin()), (-dir.sin(), dir.cos()));
    // Along the path s_dot, across it omega s (centripetal): admissible.
    let good = Acceleration::new(sd * t.0 + w * s * n.0, sd * t.1 + w * s * n.1, 0.2);
    assert!(acceleration_level(&dd, &p, &v, &good, &dd.initial_angles()).is_ok());
    // Without the centripetal part: refused with the lateral rate.
    let bad = Acceleration::new(sd * t.0, sd * t.1, 0.2);
    match acceleration_level(&dd, &p, &v, &bad, &dd.initial_angles()) {
        Err(IkError::LateralAcceleration { lateral, .. }) => {
            assert!((lateral.abs() - w * s).abs() < 1e-12, "{lateral}");
        }
        other => panic!("{other:?}"),
    }
    let e = acceleration_level(
        &dd,
        &p,
        &v,
        &Acceleration::linear(good.ax, good.ay),
        &dd.initial_angles(),
    );
    assert!(matches!(e, Err(IkError::MissingAlpha(_))), "{e:?}");
    // Rounding is not a lateral acceleration (the velocity level's tolerance).
    let nudged = Acceleration::new(good.ax * (1.0 + 1e-13), good.ay, 0.2);
    assert!(acceleration_level(&dd, &p, &v, &nudged, &dd.initial_angles()).is_ok());
    // Off the axle (forklift): alpha is completed (eq. 39 differentiated); a given one
    // must agree.
    let fk = load("forklift");
    let v = Velocity::linear(0.4, 0.3);
    let (_, _, alpha) =
        acceleration_level(&fk, &p, &v, &Acceleration::linear(1.0, -0.5), &fk.initial_angles())
            .unwrap();
    let again =
        acceleration_level(&fk, &p, &v, &Acceleration::new(1.0, -0.5, alpha), &fk.initial_angles());
    assert!(again.is_ok());
    let e = acceleration_level(
        &fk,
        &p,
        &v,
        &Acceleration::new(1.0, -0.5, alpha + 0.1),
        &fk.initial_angles(),
    );
    match e {
        Err(err @ IkError::AlphaContradicts { .. }) => {
            assert!(err.to_string().contains("eq. 12 differentiated"), "{err}");
        }
        other => panic!("{other:?}"),
    }
    // Full maneuverability: alpha must be given.
    let sw = load("swerve");
    let e = acceleration_level(
        &sw,
        &p,
        &Velocity::new(1.0, 0.0, 0.2),
        &Acceleration::linear(0.0, 1.0),
        &sw.initial_angles(),
    );
    assert_eq!(
        e.map(|_| ()),
        Err(IkError::MissingAlpha(wmr::missing_alpha_message(
            wmr::RobotType::Type5,
            AxleCase::NoFixedWheel
        )))
    );
    // NaN and infinities: the velocity level's classes, naming the input.
    let v = Velocity::new(1.0, 0.0, 0.2);
    for (a, what) in [
        (Acceleration::new(f64::NAN, 0.0, 0.0), "acceleration ax"),
        (Acceleration::new(0.0, f64::INFINITY, 0.0), "acceleration ay"),
        (Acceleration::new(0.0, 0.0, f64::NEG_INFINITY), "acceleration alpha"),
    ] {
        let e = acceleration_level(&sw, &p, &v, &a, &sw.initial_angles());
        assert_eq!(e.map(|_| ()), Err(IkError::NonFinite(what)));
        let e = acceleration_level(&fk, &p, &Velocity::linear(0.4, 0.3), &a, &fk.initial_angles());
        assert!(matches!(e, Err(IkError::NonFinite(_))), "{e:?}");
    }
    let e = acceleration_level(
        &sw,
        &p,
        &Velocity::new(f64::NAN, 0.0, 0.2),
        &Acceleration::new(0.0, 0.0, 0.0),
        &sw.initial_angles(),
    );
    assert_eq!(e.map(|_| ()), Err(IkError::NonFinite("velocity vx")));
    // A finite acceleration too large for the geometry overflows: refused, not returned.
    let e = acceleration_level(
        &sw,
        &p,
        &v,
        &Acceleration::new(1e308, 1e308, 1e308),
        &sw.initial_angles(),
    );
    assert_eq!(e.map(|_| ()), Err(IkError::NonFinite(wmr::ACCELERATION_TOO_LARGE)));
}

/// The same errors from the derived code (the forklift, the differential drive, the
/// swerve), and the single-precision tolerance of eq. (11) differentiated.
mod derived {
    use super::*;
    use wmr::WmrController;

    #[derive(WmrController)]
    #[wmr(path = "robots/differential_drive.yaml")]
    struct Dd;

    #[derive(WmrController)]
    #[wmr(path = "robots/car.yaml", float = "f32")]
    struct Car32;

    #[derive(WmrController)]
    #[wmr(path = "robots/swerve.yaml")]
    struct Swerve;

    #[test]
    fn derived_errors_are_the_loaded_models() {
        let m = Model::load("robots/differential_drive.yaml").unwrap();
        let p = Posture::new(1.0, 2.0, -0.3);
        let dir = m.rolling_direction().unwrap() + p.theta;
        let v = Velocity::new(0.8 * dir.cos(), 0.8 * dir.sin(), 0.4);
        for a in [
            Acceleration::new(0.1, 0.2, 0.3),
            Acceleration::linear(0.1, 0.2),
            Acceleration::new(f64::NAN, 0.2, 0.3),
        ] {
            let loaded = acceleration_level(&m, &p, &v, &a, &m.initial_angles()).map(|_| ());
            let derived = Dd::inverse_acceleration(&p, &v, &a, &DdSensed::default()).map(|_| ());
            assert_eq!(loaded, derived);
            assert!(derived.is_err());
        }
        let s = Swerve::inverse_acceleration(
            &p,
            &Velocity::new(1.0, 0.0, 0.0),
            &Acceleration::new(0.0, f64::INFINITY, 0.0),
            &SwerveSensed::default(),
        );
        assert_eq!(s.map(|_| ()), Err(IkError::NonFinite("acceleration ay")));
    }

    #[test]
    fn single_precision_keeps_the_lateral_condition_to_its_tolerance() {
        // The car on its rear axle, in f32: a velocity along the rolling direction and
        // an acceleration with its centripetal part, built in f32, are admissible (the
        // f32 tolerance of 64 epsilons); without the centripetal part they are not.
        let dir = Car32::INFO.rolling_direction.unwrap() as f32;
        let mut rng = Rng::new(32);
        for _ in 0..1000 {
            let theta = range(&mut rng, -3.0, 3.0) as f32;
            let (s, w, sd) = (
                range(&mut rng, -3.0, 3.0) as f32,
                range(&mut rng, -0.5, 0.5) as f32,
                range(&mut rng, -2.0, 2.0) as f32,
            );
            let h = theta + dir;
            let (t, n) = ((h.cos(), h.sin()), (-h.sin(), h.cos()));
            let v = Velocity::new(s * t.0, s * t.1, w);
            let a = Acceleration::new(sd * t.0 + w * s * n.0, sd * t.1 + w * s * n.1, 0.1);
            let p = Posture::new(0.0, 0.0, theta);
            let sol = Car32::inverse_acceleration(&p, &v, &a, &Car32Sensed::default());
            let sol = sol.unwrap_or_else(|e| panic!("{e}"));
            assert!(sol.accelerations.acceleration(0).unwrap().phi_ddot.is_finite());
            if (w * s).abs() > 0.1 {
                let bad = Acceleration::new(sd * t.0, sd * t.1, 0.1);
                let e = Car32::inverse_acceleration(&p, &v, &bad, &Car32Sensed::default());
                assert!(matches!(e, Err(IkError::LateralAcceleration { .. })));
            }
        }
    }

    #[test]
    fn issue_5313_in_the_derived_swerve() {
        // The derived swerve decides for the robot as the loaded model does.
        let (v, prev) = super::issue_5313_case();
        let mut sensed = SwerveSensed::default();
        for (i, a) in prev.iter().enumerate() {
            assert!(Swerve::set_angle(&mut sensed, i, *a));
        }
        let sol = Swerve::inverse(&Posture::default(), &v, &sensed).unwrap();
        let changes: Vec<f64> =
            sol.command.wheels().zip(&prev).map(|((_, c), p)| c.beta().unwrap() - p).collect();
        assert!(changes.iter().all(|d| *d < 0.0), "one way round: {changes:?}");
    }
}

/// allwpilib #5313: four swerve modules commanded to roll along +x (beta = pi/2 or
/// -pi/2); three stand 88 degrees anticlockwise of the command (88 degrees to turn
/// back clockwise, or 92 anticlockwise), the fourth 92 degrees (88 to go on
/// anticlockwise with its drive reversed, 92 back). Returns the velocity and the angles.
fn issue_5313_case() -> (Velocity, Vec<f64>) {
    let command = FRAC_PI_2;
    let off = |d: f64| command + d.to_radians();
    (Velocity::new(1.0, 0.0, 0.0), vec![off(88.0), off(88.0), off(88.0), off(92.0)])
}

#[test]
fn issue_5313_one_flip_decision_for_the_robot() {
    let m = Model::load("robots/swerve.yaml").unwrap();
    assert_eq!(m.plan.flip, Flip::Robot);
    let (v, prev) = issue_5313_case();
    let p = Posture::default();
    // Each module by itself (the per-wheel rule, WPILib's optimize): the nearest
    // branch, 88 degrees either way, so the modules turn opposite ways.
    let per_wheel: Vec<f64> = m
        .plan
        .wheels()
        .iter()
        .zip(&prev)
        .map(|(w, &prev)| match w.motion {
            wmr::plan::Motion::Orientable { forms, inv_radius, branch } => {
                let (u, vv) = (v.vx, v.vy);
                let (a, b) = (forms.form(0), forms.form(1));
                let c = wmr::steer::steer(
                    &branch,
                    a.eval(u, vv, 0.0),
                    b.eval(u, vv, 0.0),
                    inv_radius,
                    prev,
                );
                c.beta - prev
            }
            _ => unreachable!(),
        })
        .collect();
    let deg: Vec<f64> = per_wheel.iter().map(|d| d.to_degrees()).collect();
    assert!(
        deg[..3].iter().all(|d| (d + 88.0).abs() < 1e-9) && (deg[3] - 88.0).abs() < 1e-9,
        "{deg:?}"
    );
    // The robot's decision: every module clockwise, the largest change 92 degrees (the
    // other sense's largest is 92 too; its total, 364 against 356, decides).
    let (cmds, _) = velocity_level(&m, &p, &v, &prev).unwrap();
    let changes: Vec<f64> =
        cmds.iter().zip(&prev).map(|(c, p)| (c.beta().unwrap() - p).to_degrees()).collect();
    assert!(changes[..3].iter().all(|d| (d + 88.0).abs() < 1e-9), "{changes:?}");
    assert!((changes[3] + 92.0).abs() < 1e-9, "{changes:?}");
    // Every no-slip row holds (the constraint rows, not the plan).
    assert!(no_slip(&m, &cmds, [1.0, 0.0, 0.0]) < 1e-12);
    // They all end at the same angle, rolling the same way (the fourth alone would
    // have ended half a turn round, rolling backwards).
    assert!(cmds.iter().all(|c| (c.beta().unwrap() - FRAC_PI_2).abs() < 1e-12));
    assert!(cmds.iter().all(|c| c.phi_dot() == cmds[0].phi_dot()));
    // WPILib's own remark on the issue: modules a degree either side of their command
    // must not swing half a turn to agree; they keep their own branches.
    let near =
        vec![FRAC_PI_2 + 1f64.to_radians(), FRAC_PI_2 - 1f64.to_radians(), FRAC_PI_2, FRAC_PI_2];
    let (cmds, _) = velocity_level(&m, &p, &v, &near).unwrap();
    for (c, p) in cmds.iter().zip(&near) {
        assert!((c.beta().unwrap() - p).abs() < 1.1f64.to_radians(), "{cmds:?}");
    }
}

#[test]
fn the_robot_wide_decision_keeps_every_no_slip_row() {
    // Random velocities and previous angles on every robot that decides its flips:
    // every no-slip row holds, undecided wheels (within 15 degrees of a quarter turn
    // either way) all turn one way, and no wheel turns more than a quarter turn plus
    // the margin.
    let margin = wmr::steer::FLIP_MARGIN;
    let mut robots = 0;
    for (path, m) in catalogue().iter().filter(|(_, m)| m.plan.flip == Flip::Robot) {
        robots += 1;
        let mut rng = Rng::new(0xf11b);
        let (mut decided, mut both_ways) = (0, 0);
        for _ in 0..20_000 {
            let p = Posture::new(0.0, 0.0, range(&mut rng, -3.0, 3.0));
            let v = Velocity::new(
                range(&mut rng, -2.0, 2.0),
                range(&mut rng, -2.0, 2.0),
                range(&mut rng, -1.0, 1.0),
            );
            let mut angles = m.initial_angles();
            for (i, w) in m.description.wheels.iter().enumerate() {
                if let KindParams::Orientable { steering_range } = w.params {
                    let (lo, hi) = steering_range.unwrap_or((-4.0, 4.0));
                    angles[i] = range(&mut rng, lo, hi);
                }
            }
            let (cmds, omega) = velocity_level(m, &p, &v, &angles).unwrap();
            let (st, ct) = p.theta.sin_cos();
            let eta = [v.vx * ct + v.vy * st, -v.vx * st + v.vy * ct, omega];
            assert!(no_slip(m, &cmds, eta) < 1e-9, "{}", path.display());
            let (mut cw, mut ccw) = (false, false);
            for ((c, w), prev) in cmds.iter().zip(m.plan.wheels()).zip(&angles) {
                let may = matches!(w.motion, wmr::plan::Motion::Orientable { branch, .. } if branch.may_flip());
                if !may || c.phi_dot() == 0.0 || c.reorient() {
                    continue;
                }
                let d = c.beta().unwrap() - prev;
                if w.spec.steering_range.is_none() {
                    assert!(d.abs() <= FRAC_PI_2 + margin + 1e-12, "{}: {d}", path.display());
                }
                if d.abs() >= FRAC_PI_2 - margin && (PI - d.abs()) <= FRAC_PI_2 + margin {
                    // Undecided, if its other branch is in its range.
                    let other = c.beta().unwrap() - d.signum() * PI;
                    let reachable = w
                        .spec
                        .steering_range
                        .is_none_or(|(lo, hi)| other >= lo - 1e-12 && other <= hi + 1e-12);
                    if reachable {
                        if d > 0.0 { ccw = true } else { cw = true }
                    }
                }
            }
            assert!(!(cw && ccw), "{}: undecided wheels turn both ways", path.display());
            decided += usize::from(cw || ccw);
            // How often the wheels' own rules alone would have turned them both ways.
            let mut own = (false, false);
            for ((w, prev), c) in m.plan.wheels().iter().zip(&angles).zip(&cmds) {
                if let wmr::plan::Motion::Orientable { forms, inv_radius, branch } = w.motion
                    && branch.may_flip()
                    && !c.reorient()
                {
                    let (a, b) = (forms.form(0), forms.form(1));
                    let o = wmr::steer::steer(
                        &branch,
                        a.eval(eta[0], eta[1], eta[2]),
                        b.eval(eta[0], eta[1], eta[2]),
                        inv_radius,
                        *prev,
                    );
                    let d = o.beta - prev;
                    if o.phi_dot != 0.0 && d.abs() >= FRAC_PI_2 - margin {
                        if d > 0.0 { own.0 = true } else { own.1 = true }
                    }
                }
            }
            both_ways += usize::from(own.0 && own.1);
        }
        assert!(
            decided > 100 && both_ways > 10,
            "{}: {decided} decided, {both_ways} would have turned both ways",
            path.display()
        );
    }
    assert!(robots >= 2, "the swerve and the odd ranges");
}

#[test]
fn single_flip_robots_decide_per_wheel() {
    // The forklift (one two-quadrant wheel), the car (narrow ranges), every robot with
    // fewer than two wheels that may flip: each wheel by its own rule, no extra code.
    for (path, m) in catalogue() {
        let may_flip = m
            .plan
            .wheels()
            .iter()
            .filter(|w| matches!(w.motion, wmr::plan::Motion::Orientable { branch, .. } if branch.may_flip()))
            .count();
        assert_eq!(m.plan.flip == Flip::Robot, may_flip >= 2, "{}", path.display());
        if m.description.name == "forklift" {
            assert_eq!(m.plan.flip, Flip::PerWheel);
        }
    }
}

#[test]
fn no_allocation_at_the_acceleration_level() {
    // Derived: every catalogue robot, 20 000 calls each.
    struct Count(usize);
    impl Visit for Count {
        fn visit<R: Robot<Float = f64>>(&mut self, path: &str) {
            let sensed = R::Sensed::default();
            let info = R::INFO;
            let mut checksum = 0.0;
            let before = allocations();
            for i in 0..20_000 {
                let t = i as f64 * 1e-4;
                let p = Posture::new(t, -t, t);
                let (v, a) = match info.rolling_direction {
                    Some(d) => {
                        let h = t + d;
                        let (c, s) = (h.cos(), h.sin());
                        (
                            Velocity::new(c, s, 0.3),
                            Acceleration::new(0.2 * c - 0.3 * s, 0.2 * s + 0.3 * c, 0.1),
                        )
                    }
                    None if info.robot_type.full_maneuverability() => {
                        (Velocity::new(t.cos(), t.sin(), 0.3), Acceleration::new(0.5, -0.2, 0.1))
                    }
                    None => (Velocity::linear(t.cos(), t.sin()), Acceleration::linear(0.5, -0.2)),
                };
                let sol = R::inverse_acceleration(&p, &v, &a, &sensed)
                    .unwrap_or_else(|e| panic!("{path}: {e}"));
                checksum +=
                    sol.acceleration.alpha + sol.accelerations.acceleration(0).unwrap().phi_ddot;
            }
            assert_eq!(allocations() - before, 0, "{path}");
            assert!(checksum.is_finite());
            self.0 += 1;
        }
    }
    let mut c = Count(0);
    each(&mut c);
    assert!(c.0 >= 16);
    // Loaded: through `Kinematics`, into the caller's buffers.
    for (path, m) in catalogue() {
        let n = m.description.wheels.len();
        let angles = m.initial_angles();
        let mut out = vec![WheelCommand::rest(WheelKind::Fixed, 0.0); n];
        let mut acc = vec![WheelAcceleration::default(); n];
        let full = m.class.robot_type.full_maneuverability();
        let before = allocations();
        let mut solved = 0;
        for i in 0..20_000 {
            let t = i as f64 * 1e-4;
            let p = Posture::new(t, -t, t);
            let (v, a) = match m.rolling_direction() {
                Some(d) => {
                    let h = t + d;
                    let (c, s) = (h.cos(), h.sin());
                    (
                        Velocity::new(c, s, 0.3),
                        Acceleration::new(0.2 * c - 0.3 * s, 0.2 * s + 0.3 * c, 0.1),
                    )
                }
                None if full => {
                    (Velocity::new(t.cos(), t.sin(), 0.3), Acceleration::new(0.5, -0.2, 0.1))
                }
                None => (Velocity::linear(t.cos(), t.sin()), Acceleration::linear(0.5, -0.2)),
            };
            if m.inverse_acceleration_into(&p, &v, &a, &angles, &mut out, &mut acc).is_ok() {
                solved += 1;
            }
        }
        assert_eq!(allocations() - before, 0, "{}", path.display());
        assert_eq!(solved, 20_000, "{}", path.display());
    }
}

#[test]
fn the_json_of_a_derived_solution() {
    // With serde, a derived acceleration solution serializes as `wmr ik --acceleration
    // --json` prints (each wheel: its command, then phi_ddot, an orientable wheel's
    // beta_dot, a castor's beta_ddot).
    use wmr::WmrController;
    #[derive(WmrController)]
    #[wmr(path = "robots/powered_castor.yaml")]
    struct Pc;
    let sol = Pc::inverse_acceleration(
        &Posture::new(0.0, 0.0, 0.2),
        &Velocity::new(0.3, 0.1, 0.2),
        &Acceleration::new(0.1, -0.2, 0.05),
        &PcSensed::default(),
    )
    .unwrap();
    let json = serde_json::to_value(sol).unwrap();
    assert_eq!(json["acceleration"]["alpha"], 0.05);
    for (i, w) in json["wheels"].as_array().unwrap().iter().enumerate() {
        let a = sol.accelerations.acceleration(i).unwrap();
        assert_eq!(w["phi_ddot"].as_f64(), Some(a.phi_ddot));
        assert_eq!(w["beta_ddot"].as_f64(), Some(a.beta_ddot), "castors");
        assert_eq!(w["beta_dot"].as_f64(), sol.command.wheel(i).unwrap().beta_dot());
    }
}
