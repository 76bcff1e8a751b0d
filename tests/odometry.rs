//! Odometry that only reports motions the robot can make: the fixed wheels' sliding
//! constraint (the paper's C1f) holds exactly whatever the readings, and what is read is
//! fitted in least squares inside the velocities it allows. Checked against an
//! unconstrained least squares written here from the no-slip rows (what the odometry did
//! before), a brute-force search over the admissible velocities, ros2_controllers'
//! steering odometry tests and a closed-loop drift on noisy encoders.

mod common;

use nalgebra::{DMatrix, DVector};
use wmr::model::Model;
use wmr::model::constraints::{Row, rolling, sliding};
use wmr::model::{KindParams, WheelReading};
use wmr::{Kinematics, Posture, Velocity, WheelCommand, WheelKind};
use wmr_sim::sim::Rng;

/// Every no-slip row the readings give, `row . (u, v, w) = rhs`, written from the
/// constraint rows of eqs. (1)-(3) (fixed and orientable wheels: sliding = 0, rolling =
/// -r phi_dot; a castor's rolling row at its angle; a Swedish wheel's first row), and the
/// fixed wheels' sliding rows apart.
fn rows(model: &Model, readings: &[WheelReading]) -> (Vec<(Row, f64)>, Vec<Row>) {
    let (fitted, fixed) = rows_by_wheel(model, readings);
    (fitted.into_iter().map(|(_, r, b)| (r, b)).collect(), fixed)
}

/// [`rows`], each fitted row with the index of its wheel.
fn rows_by_wheel(model: &Model, readings: &[WheelReading]) -> (Vec<(usize, Row, f64)>, Vec<Row>) {
    let mut fitted = Vec::new();
    let mut fixed = Vec::new();
    for (i, (w, r)) in model.description.wheels.iter().zip(readings).enumerate() {
        let (x, y, rad) = (w.x, w.y, w.radius);
        match w.params {
            KindParams::Fixed => {
                fixed.push(sliding(x, y, w.beta));
                if let Some(p) = r.phi_dot {
                    fitted.push((i, rolling(x, y, w.beta), -rad * p));
                }
            }
            KindParams::Orientable { .. } => {
                fitted.push((i, sliding(x, y, r.beta), 0.0));
                if let Some(p) = r.phi_dot {
                    fitted.push((i, rolling(x, y, r.beta), -rad * p));
                }
            }
            KindParams::Castor { delta, .. } => {
                if let Some(p) = r.phi_dot {
                    fitted.push((i, rolling(x, y, r.beta), -rad * delta.cos() * p));
                }
            }
            KindParams::Swedish { gamma, .. } => {
                if let Some(p) = r.phi_dot {
                    fitted.push((i, sliding(x, y, w.beta + gamma), -rad * gamma.sin() * p));
                }
            }
        }
    }
    (fitted, fixed)
}

/// Each wheel's weight in the fit as its description's `odometry_deviation` sets it:
/// sigma_min / sigma, 1 without deviations.
fn weights_of(model: &Model) -> Vec<f64> {
    let wheels = &model.description.wheels;
    let least = wheels.iter().filter_map(|w| w.odometry_deviation).fold(f64::INFINITY, f64::min);
    wheels.iter().map(|w| w.odometry_deviation.map_or(1.0, |s| least / s)).collect()
}

/// The misfit |A eta - b| of a body velocity against the fitted rows.
fn misfit(fitted: &[(Row, f64)], eta: [f64; 3]) -> f64 {
    fitted
        .iter()
        .map(|(r, b)| (r[0] * eta[0] + r[1] * eta[1] + r[2] * eta[2] - b).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The unconstrained least squares over every row, the fixed wheels' sliding rows
/// included with a zero right-hand side (the odometry before this issue).
fn unconstrained(model: &Model, readings: &[WheelReading]) -> [f64; 3] {
    let (fitted, fixed) = rows(model, readings);
    let all: Vec<(Row, f64)> =
        fitted.into_iter().chain(fixed.into_iter().map(|r| (r, 0.0))).collect();
    let a = DMatrix::from_fn(all.len(), 3, |i, j| all[i].0[j]);
    let b = DVector::from_fn(all.len(), |i, _| all[i].1);
    let x = a.svd(true, true).solve(&b, 1e-12).unwrap();
    [x[0], x[1], x[2]]
}

fn body(model: &Model, theta: f64, readings: &[WheelReading]) -> ([f64; 3], f64) {
    let odo = model.forward(theta, readings).unwrap();
    let v = odo.velocity;
    let (s, c) = theta.sin_cos();
    ([v.vx * c + v.vy * s, -v.vx * s + v.vy * c, v.omega], odo.residual)
}

#[test]
fn the_cars_rear_axle_never_slides_sideways() {
    // The command: rear encoders that disagree, front angles that are not
    // Ackermann's. wmr fk robots/car.yaml --phi-dot rear_left=10 --phi-dot rear_right=10.5
    // --beta front_left=1.8 --beta front_right=1.75
    let car = Model::load("robots/car.yaml").unwrap();
    let mut readings: Vec<WheelReading> = car
        .initial_angles()
        .into_iter()
        .map(|beta| WheelReading { phi_dot: None, beta, beta_dot: None })
        .collect();
    readings[0].phi_dot = Some(10.0);
    readings[1].phi_dot = Some(10.5);
    readings[2].beta = 1.8;
    readings[3].beta = 1.75;
    let (eta, residual) = body(&car, 0.0, &readings);
    assert!(eta[1].abs() < 1e-15, "vy_R = {}", eta[1]);
    // Before: 0.024837 m/s sideways, which eq. (11) rules out.
    let before = unconstrained(&car, &readings);
    assert!((before[1] - 0.024837).abs() < 1e-6, "{before:?}");
    // The residual still measures the disagreement: the readings' misfit at the answer.
    let (fitted, _) = rows(&car, &readings);
    assert!((misfit(&fitted, eta) - residual).abs() < 1e-12, "{residual}");
    assert!(residual > 0.05, "{residual}");
}

/// Readings of a random admissible motion, then perturbed: every wheel's rate by up to
/// `rate` rad/s and every steering angle by up to `angle` rad.
fn readings(
    model: &Model,
    rng: &mut Rng,
    rate: f64,
    angle: f64,
) -> Option<(f64, Vec<WheelReading>)> {
    let theta = 3.0 * (rng.uniform() - 0.5);
    let v = common::admissible(
        model,
        theta,
        2.0 * rng.uniform() - 1.0,
        2.0 * rng.uniform() - 1.0,
        rng.uniform() - 0.5,
    );
    let angles = common::angles(model, 3.0 * (rng.uniform() - 0.5));
    let sol = model.inverse(&Posture::new(0.0, 0.0, theta), &v, &angles).ok()?;
    let mut r = model.readings(&sol);
    for (w, x) in model.description.wheels.iter().zip(r.iter_mut()) {
        x.phi_dot = x.phi_dot.map(|p| p + rate * (2.0 * rng.uniform() - 1.0));
        if matches!(w.params, KindParams::Orientable { .. }) {
            x.beta += angle * (2.0 * rng.uniform() - 1.0);
        }
    }
    Some((theta, r))
}

/// Two orthonormal vectors normal to `r`.
fn normal_plane(r: Row) -> [[f64; 3]; 2] {
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    };
    let unit = |a: [f64; 3]| {
        let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        a.map(|x| x / n)
    };
    let r = unit(r);
    let e = if r[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let n1 = unit(cross(r, e));
    [n1, cross(r, n1)]
}

#[test]
fn consistent_readings_give_the_unconstrained_answer_and_others_stay_admissible() {
    let mut rng = Rng::new(0x0d0);
    let mut checked = 0;
    for (path, model) in common::catalogue() {
        if model.class.constraint_wheel.is_none() || model.class.skid.is_some() {
            continue; // no fixed wheel (types 1, 3, 5: unchanged), or skid steer
        }
        let fixed_rows: Vec<Row> = model
            .description
            .wheels
            .iter()
            .filter(|w| w.params == KindParams::Fixed)
            .map(|w| sliding(w.x, w.y, w.beta))
            .collect();
        for _ in 0..100 {
            // Consistent: the same velocity as the unconstrained least squares.
            let Some((theta, exact)) = readings(&model, &mut rng, 0.0, 0.0) else { continue };
            let (eta, _) = body(&model, theta, &exact);
            let old = unconstrained(&model, &exact);
            let size = 1.0 + old.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(
                (0..3).all(|j| (eta[j] - old[j]).abs() < 1e-12 * size),
                "{}: {eta:?} {old:?}",
                path.display()
            );
            // Inconsistent: encoders off by up to 0.5 rad/s, angles by up to 0.1 rad.
            let Some((theta, noisy)) = readings(&model, &mut rng, 0.5, 0.1) else { continue };
            let (eta, _) = body(&model, theta, &noisy);
            let speed = eta[0].abs() + eta[1].abs() + model.class.scale * eta[2].abs();
            for r in &fixed_rows {
                let slide = r[0] * eta[0] + r[1] * eta[1] + r[2] * eta[2];
                assert!(slide.abs() < 1e-12 * (1.0 + speed), "{}: slides {slide}", path.display());
            }
            // Minimal misfit among the admissible velocities: none of 2000 random
            // admissible neighbours, near and far, fits better.
            // (Each wheel's rows weighted as its description's deviations ask.)
            let weights = weights_of(&model);
            let (fitted, _) = rows_by_wheel(&model, &noisy);
            let fitted: Vec<(Row, f64)> = fitted
                .iter()
                .map(|(i, r, b)| (r.map(|x| weights[*i] * x), weights[*i] * b))
                .collect();
            let best = misfit(&fitted, eta);
            // The null space of the fixed rows (all parallel: rank 1): two vectors
            // normal to the first, by cross products.
            let basis = normal_plane(fixed_rows[0]);
            for k in 0..2000 {
                let spread = if k % 2 == 0 { 1e-3 } else { 1.0 };
                let (a, b) =
                    (spread * (2.0 * rng.uniform() - 1.0), spread * (2.0 * rng.uniform() - 1.0));
                let cand: [f64; 3] =
                    std::array::from_fn(|j| eta[j] + a * basis[0][j] + b * basis[1][j]);
                assert!(
                    misfit(&fitted, cand) >= best - 1e-12 * (1.0 + best),
                    "{}: {cand:?} fits better than {eta:?}",
                    path.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked}");
}

#[test]
fn ros2_controllers_steering_odometry_cases() {
    // steering_controllers_library/test/test_steering_odometry.cpp (ros-controls/
    // ros2_controllers): wheel radius 1, wheelbase 1, track 1, rear traction.
    // `ackermann_odometry`: both rear wheels at 1 rad/s, both front wheels at 0.1 rad:
    // equal angles are not Ackermann's, so the readings contradict each other. Theirs:
    // linear 1.002, angular 0.1 (1e-3), from the rear speed and the mean steering angle.
    let car = Model::parse(
        "ackermann.yaml",
        "name: ackermann\nwheels:\n  - {name: rear_left, kind: fixed, position: {x: 0, y: 0.5}, beta: 1.5707963267948966, radius: 1}\n  - {name: rear_right, kind: fixed, position: {x: 0, y: -0.5}, beta: 1.5707963267948966, radius: 1}\n  - {name: front_left, kind: orientable, position: {x: 1, y: 0.5}, radius: 1, driven: false, steering_range: [0.9, 2.2]}\n  - {name: front_right, kind: orientable, position: {x: 1, y: -0.5}, radius: 1, driven: false, steering_range: [0.9, 2.2]}\n",
    )
    .unwrap();
    let r = |phi: Option<f64>, beta: f64| WheelReading { phi_dot: phi, beta, beta_dot: None };
    let q = std::f64::consts::FRAC_PI_2;
    let readings = [r(Some(1.0), q), r(Some(1.0), q), r(None, q + 0.1), r(None, q + 0.1)];
    let (eta, residual) = body(&car, 0.0, &readings);
    // Our lateral speed is 0, as theirs.
    assert!(eta[1].abs() < 1e-15, "{eta:?}");
    // Ours is the least squares of all four readings: the rear encoders say "straight"
    // (omega 0) and the front angles say omega = u tan(0.1) / L; the fit lands between,
    // with the residual showing the contradiction. By hand: rows (1, -0.5), (1, 0.5) = 1
    // for the rear, (-sin 0.1, cos 0.1 +/- 0.5 sin 0.1) = 0 for the front, in (u, w).
    let rowsf = [
        [1.0, -0.5, 1.0],
        [1.0, 0.5, 1.0],
        [-0.1f64.sin(), 0.1f64.cos() + 0.5 * 0.1f64.sin(), 0.0],
        [-0.1f64.sin(), 0.1f64.cos() - 0.5 * 0.1f64.sin(), 0.0],
    ];
    let a = DMatrix::from_fn(4, 2, |i, j| rowsf[i][j]);
    let b = DVector::from_fn(4, |i, _| rowsf[i][2]);
    let x = a.svd(true, true).solve(&b, 1e-14).unwrap();
    assert!((eta[0] - x[0]).abs() < 1e-12 && (eta[2] - x[1]).abs() < 1e-12, "{eta:?} {x}");
    assert!(residual > 1e-3);
    eprintln!(
        "ackermann_odometry: ros2_controllers linear 1.002 angular 0.1; wmr u = {:.4}, omega = {:.4}, residual {:.4}",
        eta[0], eta[2], residual
    );
    // `bicycle_odometry`: traction wheel 1 rad/s, steering 0.1 rad: consistent, so both
    // agree: linear 1.0, angular tan(0.1) / 1 = 0.1003 (theirs 0.1 within 1e-3).
    let bicycle = Model::parse(
        "bicycle.yaml",
        "name: bicycle\nwheels:\n  - {name: rear, kind: fixed, position: {x: 0, y: 0}, beta: 1.5707963267948966, radius: 1}\n  - {name: front, kind: orientable, position: {x: 1, y: 0}, radius: 1, driven: false}\n",
    )
    .unwrap();
    let (eta, residual) = body(&bicycle, 0.0, &[r(Some(1.0), q), r(None, q + 0.1)]);
    assert!((eta[0] - 1.0).abs() < 1e-12 && (eta[2] - 0.1f64.tan()).abs() < 1e-12, "{eta:?}");
    assert!(eta[1].abs() < 1e-15 && residual < 1e-12);
}

/// A tricycle as ros2_controllers' steering controllers see it (`TRICYCLE_CONFIG`): two
/// driven fixed rear wheels `track` apart, R at the middle of their axle, one steered
/// front wheel without encoder `wheelbase` ahead, every radius `radius`.
fn tricycle(wheelbase: f64, track: f64, radius: f64) -> Model {
    let q = std::f64::consts::FRAC_PI_2;
    let h = 0.5 * track;
    Model::parse(
        "tricycle.yaml",
        &format!(
            "name: tricycle\nwheels:\n  - {{name: rear_left, kind: fixed, position: {{x: 0, y: {h}}}, beta: {q}, radius: {radius}}}\n  - {{name: rear_right, kind: fixed, position: {{x: 0, y: -{h}}}, beta: {q}, radius: {radius}}}\n  - {{name: front, kind: orientable, position: {{x: {wheelbase}, y: 0}}, beta: {q}, radius: {radius}, driven: false}}\n"
        ),
    )
    .unwrap()
}

/// ros2_controllers' odometry of a double-traction axle with one steering angle, as
/// `SteeringOdometry::update_from_velocity(right, left, steer, dt)` computes it
/// (steering_odometry.cpp, `get_lin_velocity_double_traction_axle`): each rear wheel's
/// speed scaled to the axle's middle by the turning radius of the steering angle, the two
/// averaged, and the turning rate from the steering angle alone.
fn ros2_tricycle(l: f64, t: f64, r: f64, right: f64, left: f64, steer: f64) -> (f64, f64) {
    let radius = l / steer.tan();
    let v_r = right * r * radius / (radius + 0.5 * t);
    let v_l = left * r * radius / (radius - 0.5 * t);
    let linear = 0.5 * (v_r + v_l);
    (linear, steer.tan() * linear / l)
}

/// ros2_controllers' steering_controllers_library/test/test_steering_odometry.cpp
/// (ros-controls/ros2_controllers; read at commits 8ec335a8 and 077bb7dd, where the case
/// is the same), `tricycle_odometry`: `set_wheel_params(1, 1, 1)` (radius, wheelbase,
/// track), `TRICYCLE_CONFIG`, `update_from_velocity(1, 1, 0.1, 0.1)`: both rear wheels
/// at 1 rad/s, the front wheel steered 0.1 rad to the left, for 0.1 s. Expected:
/// linear 1.002, angular 0.1, x 0.1, heading 0.01, all within 1e-3.
///
/// The readings contradict each other: equal rear speeds say "straight ahead"
/// (omega 0), the steering angle says omega = u tan(0.1). Theirs trusts the angle for
/// omega and scales the rear speeds by it: linear 1.002523, angular 0.100588, x 0.100251,
/// heading 0.010059. Ours is the least squares of the three no-slip rows with v = 0
/// exactly: u = 0.998331, omega = 0.066555 (residual 0.0578 m/s), x 0.099832,
/// heading 0.006655 after the 0.1 s. Our lateral velocity is 0, as theirs; against their
/// expectations ours keeps x (0.0002 off) but not linear (0.0037 off), angular (0.0334)
/// or heading (0.0033): ours weighs the two encoders against the one angle.
#[test]
fn ros2_controllers_tricycle_odometry() {
    let (l, t, rad) = (1.0, 1.0, 1.0);
    let trike = tricycle(l, t, rad);
    let q = std::f64::consts::FRAC_PI_2;
    let r = |phi: Option<f64>, beta: f64| WheelReading { phi_dot: phi, beta, beta_dot: None };
    let readings = [r(Some(1.0), q), r(Some(1.0), q), r(None, q + 0.1)];
    let (eta, residual) = body(&trike, 0.0, &readings);
    assert!(eta[1].abs() < 1e-15, "{eta:?}");
    // By hand, in (u, w): the rear wheels' centres move at u -/+ w t/2 = r phi_dot,
    // rows (1, -0.5) and (1, 0.5) = 1; the front wheel at (L, 0) moves at (u, L w),
    // across its rolling direction (cos 0.1, sin 0.1) not at all: (-sin 0.1, cos 0.1) = 0.
    let (s, c) = 0.1f64.sin_cos();
    let rowsf = [[1.0, -0.5 * t, rad], [1.0, 0.5 * t, rad], [-s, l * c, 0.0]];
    let a = DMatrix::from_fn(3, 2, |i, j| rowsf[i][j]);
    let b = DVector::from_fn(3, |i, _| rowsf[i][2]);
    let x = a.clone().svd(true, true).solve(&b, 1e-14).unwrap();
    assert!((eta[0] - x[0]).abs() < 1e-12 && (eta[2] - x[1]).abs() < 1e-12, "{eta:?} {x}");
    // The normal equations solved by Cramer's rule agree (for L = t = r = 1).
    let det = (2.0 + s * s) * (0.5 + c * c) - (s * c).powi(2);
    assert!((x[0] - 2.0 * (0.5 + c * c) / det).abs() < 1e-14, "{x}");
    assert!((x[1] - 2.0 * s * c / det).abs() < 1e-14, "{x}");
    // The residual is the misfit at the answer.
    assert!(((&a * &x - &b).norm() - residual).abs() < 1e-12, "{residual}");
    assert!((residual - 0.0578).abs() < 1e-4, "{residual}");
    // The pose after their 0.1 s, on the arc: x = (u / w) sin(w dt), heading w dt.
    let dt = 0.1;
    let p = wmr::control::arc_step(&Posture::new(0.0, 0.0, 0.0), eta, dt);
    let (u, w) = (x[0], x[1]);
    assert!((p.x - u / w * (w * dt).sin()).abs() < 1e-13, "{p:?}");
    assert!((p.y - u / w * (1.0 - (w * dt).cos())).abs() < 1e-13, "{p:?}");
    assert!((p.theta - w * dt).abs() < 1e-15, "{p:?}");
    // Theirs, from their formulas, passes their own expectations (so it is read right).
    let (lin, ang) = ros2_tricycle(l, t, rad, 1.0, 1.0, 0.1);
    assert!((lin - 1.002).abs() < 1e-3 && (ang - 0.1).abs() < 1e-3, "{lin} {ang}");
    let (tx, th) = (lin / ang * (ang * dt).sin(), ang * dt);
    assert!((tx - 0.1).abs() < 1e-3 && (th - 0.01).abs() < 1e-3, "{tx} {th}");
    // Ours against their expectations: x within their 1e-3, the rest not.
    assert!((p.x - 0.1).abs() < 1e-3, "{p:?}");
    assert!((eta[0] - 1.002).abs() > 1e-3 && (eta[2] - 0.1).abs() > 1e-3, "{eta:?}");
    assert!((p.theta - 0.01).abs() > 1e-3, "{p:?}");
    eprintln!(
        "tricycle_odometry: ros2_controllers linear {lin:.6} angular {ang:.6} x {tx:.6} heading {th:.6}; \
         wmr u = {:.6}, v = {:.1e}, omega = {:.6}, x {:.6}, heading {:.6}, residual {residual:.4}",
        eta[0], eta[1], eta[2], p.x, p.theta
    );
}

/// The same file's `tricycle_IK_linear`, `tricycle_IK_left` and `tricycle_IK_right`
/// (`set_wheel_params(1, 2, 1)`: radius 1, wheelbase 2, track 1; 1 m/s and 0, 0.1, -0.1
/// rad/s), as consistent readings: their commands with `open_loop` true (the steering
/// angle atan(w L / v), the rear wheels at v (R +/- t/2) / (R r), R = L / tan(angle): by
/// hand 1 -/+ w t/2, i.e. 0.95 and 1.05) are what our inverse kinematics gives, they
/// keep their inequalities (the outer wheel faster, the steering toward the turn), and
/// both odometries give the twist back: 1 m/s and w (ours within 1e-12, theirs within
/// rounding). Their left and right cases run with `open_loop` false after
/// `update_from_position(0, +/-0.2, 1)`, where the rear speeds follow the measured 0.2 rad
/// and the steering command atan(0.2) = 0.1974 rad: not a consistent set, and not ported.
#[test]
fn ros2_controllers_tricycle_commands_read_back() {
    let (l, t, rad) = (2.0, 1.0, 1.0);
    let trike = tricycle(l, t, rad);
    let q = std::f64::consts::FRAC_PI_2;
    for w in [0.0, 0.1, -0.1] {
        let v = 1.0;
        let steer = (w * l / v).atan();
        let (right, left) =
            (v / rad * (1.0 + w * t / (2.0 * v)), v / rad * (1.0 - w * t / (2.0 * v)));
        // Their command formula (steering_odometry.cpp, get_commands, TRICYCLE_CONFIG).
        if w != 0.0 {
            let turning = l / steer.tan();
            let wr = v / rad * (turning + 0.5 * t) / turning;
            let wl = v / rad * (turning - 0.5 * t) / turning;
            assert!((wr - right).abs() < 1e-14 && (wl - left).abs() < 1e-14, "{wr} {wl}");
        }
        // Their expectations: equal speeds and no steering straight ahead; the outer
        // wheel faster and the steering toward the turn otherwise.
        if w == 0.0 {
            assert!(right == left && right > 0.0 && steer == 0.0);
        } else {
            assert!((right - left) * w > 0.0 && left.min(right) > 0.0 && steer * w > 0.0);
        }
        // Our inverse kinematics gives the same wheel motions.
        let sol = trike
            .inverse(
                &Posture::new(0.0, 0.0, 0.0),
                &Velocity::new(v, 0.0, w),
                &trike.initial_angles(),
            )
            .unwrap();
        let ours = trike.readings(&sol);
        assert!((ours[0].phi_dot.unwrap() - left).abs() < 1e-12, "{w}: {ours:?}");
        assert!((ours[1].phi_dot.unwrap() - right).abs() < 1e-12, "{w}: {ours:?}");
        assert!((ours[2].beta - (q + steer)).abs() < 1e-12, "{w}: {ours:?}");
        // Both odometries read the twist back.
        let r = |phi: Option<f64>, beta: f64| WheelReading { phi_dot: phi, beta, beta_dot: None };
        let readings = [r(Some(left), q), r(Some(right), q), r(None, q + steer)];
        let (eta, residual) = body(&trike, 0.0, &readings);
        assert!((eta[0] - v).abs() < 1e-12 && (eta[2] - w).abs() < 1e-12, "{w}: {eta:?}");
        assert!(eta[1].abs() < 1e-15 && residual < 1e-12, "{w}: {eta:?} {residual}");
        if w != 0.0 {
            let (lin, ang) = ros2_tricycle(l, t, rad, right, left, steer);
            assert!((lin - v).abs() < 1e-12 && (ang - w).abs() < 1e-12, "{w}: {lin} {ang}");
        }
    }
}

#[test]
fn a_trusted_wheel_outweighs_a_slipping_one() {
    // The forklift's left drive wheel slips (reads 1 rad/s too much): with it trusted a
    // hundred times less, the estimate is that of the other wheels within its weight.
    let fork = Model::load("robots/forklift.yaml").unwrap();
    let sol = fork
        .inverse(&Posture::new(0.0, 0.0, 0.0), &Velocity::linear(0.3, 1.0), &fork.initial_angles())
        .unwrap();
    let exact = fork.readings(&sol);
    let mut slipped = exact.clone();
    slipped[0].phi_dot = slipped[0].phi_dot.map(|p| p + 1.0);
    let truth = fork.forward(0.0, &exact).unwrap().velocity;
    let plain = fork.forward(0.0, &slipped).unwrap().velocity;
    let trusted = fork.forward_weighted(0.0, &slipped, &[0.01, 1.0, 1.0]).unwrap().velocity;
    let err = |v: wmr::Rates| (v.vx - truth.vx).hypot(v.vy - truth.vy);
    assert!(err(plain) > 0.05, "{}", err(plain));
    assert!(err(trusted) < 1e-3 * err(plain) * 10.0, "{} vs {}", err(trusted), err(plain));
    // Weights must be positive and finite.
    assert!(fork.forward_weighted(0.0, &slipped, &[0.0, 1.0, 1.0]).is_err());
}

/// What the car's encoders and angle sensors read of its wheels' commands: rates within
/// 0.5 rad/s, angles within 0.01 rad (uniform).
fn noisy(car: &Model, wheels: &[WheelCommand], rng: &mut Rng) -> Vec<WheelReading> {
    let mut r: Vec<WheelReading> =
        (0..4).map(|i| wmr::eval::reading(&car.wheel(i), &wheels[i])).collect();
    for x in r.iter_mut() {
        x.phi_dot = x.phi_dot.map(|p| p + 0.5 * (2.0 * rng.uniform() - 1.0));
        x.beta += 0.01 * (2.0 * rng.uniform() - 1.0);
    }
    r
}

/// One step of dead reckoning on `readings`: the estimate moved along the arc of the
/// constrained fit's body twist, or of the unconstrained one of before.
fn dead_reckon(
    car: &Model,
    est: &Posture,
    readings: &[WheelReading],
    constrained: bool,
    dt: f64,
) -> Posture {
    let eta = if constrained { body(car, 0.0, readings).0 } else { unconstrained(car, readings) };
    wmr::control::arc_step(est, eta, dt)
}

/// How far the estimate is from the truth across the true heading.
fn lateral(est: &Posture, truth: &Posture) -> f64 {
    let (s, c) = truth.theta.sin_cos();
    (-(est.x - truth.x) * s + (est.y - truth.y) * c).abs()
}

/// The car's odometry from noisy encoders and angle sensors while it drives a circle:
/// the largest lateral drift of the estimate (across the true heading) with the
/// constrained fit, and with the unconstrained one of before.
fn lateral_drift(constrained: bool) -> f64 {
    let car = Model::load("robots/car.yaml").unwrap();
    let mut rng = Rng::new(19);
    let (dt, steps) = (1e-3, 60_000);
    let (speed, radius) = (2.0, 12.0);
    let v = |theta: f64| Velocity::new(speed * theta.cos(), speed * theta.sin(), speed / radius);
    let mut truth = Posture::new(0.0, 0.0, 0.0);
    let mut est = truth;
    let mut worst: f64 = 0.0;
    let mut out = vec![WheelCommand::rest(wmr::WheelKind::Fixed, 0.0); 4];
    for _ in 0..steps {
        car.inverse_into(&truth, &v(truth.theta), &car.initial_angles(), &mut out).unwrap();
        est = dead_reckon(&car, &est, &noisy(&car, &out, &mut rng), constrained, dt);
        truth = wmr::control::arc_step(&truth, [speed, 0.0, speed / radius], dt);
        worst = worst.max(lateral(&est, &truth));
    }
    worst
}

/// The constrained fit's lateral drift, `drift(true)`, is less than half the
/// unconstrained one's, `drift(false)`; both print with `--nocapture`.
fn drifts_half_as_far(drift: fn(bool) -> f64, run: &str) {
    let (after, before) = (drift(true), drift(false));
    eprintln!(
        "car, {run}60 s on a 12 m circle, noisy encoders and angles: lateral drift {before:.4} m before, {after:.4} m after"
    );
    assert!(after < 0.5 * before, "after {after} m, before {before} m");
}

#[test]
fn the_car_drifts_less_sideways() {
    drifts_half_as_far(lateral_drift, "");
}

/// The fit written here independently: the least squares of `weights[wheel]` times each
/// read no-slip row, over the null space of the fixed wheels' sliding rows (from
/// nalgebra's SVD), with the weighted misfit's norm.
fn weighted_fit(model: &Model, readings: &[WheelReading], weights: &[f64]) -> ([f64; 3], f64) {
    let (fitted, fixed) = rows_by_wheel(model, readings);
    let null: Vec<[f64; 3]> = if fixed.is_empty() {
        vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    } else {
        // C^T C is 3 x 3: its SVD gives all three right singular vectors.
        let c = DMatrix::from_fn(fixed.len(), 3, |i, j| fixed[i][j]);
        let svd = (c.transpose() * c).svd(false, true);
        let vt = svd.v_t.unwrap();
        let top = svd.singular_values.max();
        let rank = svd.singular_values.iter().filter(|s| **s > 1e-12 * top).count();
        (rank..3).map(|k| [vt[(k, 0)], vt[(k, 1)], vt[(k, 2)]]).collect()
    };
    let dot = |a: &Row, b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let a = DMatrix::from_fn(fitted.len(), null.len(), |i, j| {
        weights[fitted[i].0] * dot(&fitted[i].1, &null[j])
    });
    let b = DVector::from_fn(fitted.len(), |i, _| weights[fitted[i].0] * fitted[i].2);
    let z = a.clone().svd(true, true).solve(&b, 1e-12).unwrap();
    let eta: [f64; 3] = std::array::from_fn(|k| (0..null.len()).map(|j| null[j][k] * z[j]).sum());
    (eta, (a * z - b).norm())
}

/// `text` with `odometry_deviation: sigma[i]` after the i-th wheel's `radius:` line
/// (catalogue files in block style), where `sigma[i]` is given.
fn with_deviations(text: &str, sigma: &[Option<f64>]) -> String {
    let mut i = 0;
    let mut out = String::new();
    for line in text.lines() {
        out.push_str(line);
        out.push('\n');
        if line.starts_with("    radius:") {
            if let Some(Some(s)) = sigma.get(i) {
                out.push_str(&format!("    odometry_deviation: {s}\n"));
            }
            i += 1;
        }
    }
    out
}

#[test]
fn deviations_in_the_description_weigh_the_fit() {
    // Every catalogue robot whose rows this file writes (no steered castor, no skid
    // steer), its read wheels given deviations 0.01, 0.02, ...: the odometry is the
    // weighted least squares inside the admissible velocities, each wheel's rows times
    // sigma_min / sigma, and the residual that fit's misfit (m/s of the most trusted
    // wheel); the API's weights on the plain model give the same.
    let mut rng = Rng::new(0x519);
    let mut checked = 0;
    for (path, plain) in common::catalogue() {
        let wheels = &plain.description.wheels;
        let steered_castor =
            wheels.iter().any(|w| matches!(w.params, KindParams::Castor { steered: true, .. }));
        let text = std::fs::read_to_string(&path).unwrap();
        let blocks = text.lines().filter(|l| l.starts_with("    radius:")).count();
        if steered_castor || plain.class.skid.is_some() || blocks != wheels.len() {
            continue;
        }
        let sigma: Vec<Option<f64>> = wheels
            .iter()
            .enumerate()
            .map(|(i, w)| w.odometry_reads().then_some(0.01 * (i + 1) as f64))
            .collect();
        let trusted = Model::parse("t.yaml", &with_deviations(&text, &sigma))
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let weights = weights_of(&trusted);
        for _ in 0..50 {
            let Some((theta, noisy)) = readings(&plain, &mut rng, 0.5, 0.1) else { continue };
            let (eta, residual) = body(&trusted, theta, &noisy);
            let (want, misfit) = weighted_fit(&plain, &noisy, &weights);
            let size = 1.0 + want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let name = path.display();
            assert!(
                (0..3).all(|j| (eta[j] - want[j]).abs() < 1e-11 * size),
                "{name}: {eta:?} {want:?}"
            );
            assert!((residual - misfit).abs() < 1e-11 * size, "{name}: {residual} {misfit}");
            // The same weights through the API, on the plain model.
            let api = plain.forward_weighted(theta, &noisy, &weights).unwrap();
            let odo = trusted.forward(theta, &noisy).unwrap();
            let d = (api.velocity.vx - odo.velocity.vx).abs()
                + (api.velocity.vy - odo.velocity.vy).abs()
                + (api.velocity.omega - odo.velocity.omega).abs();
            assert!(d < 1e-11 * size, "{name}: {api:?} {odo:?}");
            assert!((api.residual - odo.residual).abs() < 1e-11 * size, "{name}");
            // Unweighted, the same independent fit gives the plain odometry.
            let (eta, residual) = body(&plain, theta, &noisy);
            let (want, misfit) = weighted_fit(&plain, &noisy, &vec![1.0; wheels.len()]);
            assert!((0..3).all(|j| (eta[j] - want[j]).abs() < 1e-11 * size), "{name}: {eta:?}");
            assert!((residual - misfit).abs() < 1e-11 * size, "{name}");
            checked += 1;
        }
    }
    assert!(checked > 400, "{checked}");
}

/// [`lateral_drift`] with the loop closed on the estimate, as `wmr simulate --odometry
/// --encoder-noise` closes it: the controller (eq. 5 and the car's heading loop, pole
/// 1 1/s, 1 ms) tracks a 12 m circle at 2 m/s from its odometry alone; the wheels do
/// as commanded (ideal low level), the encoders and angle sensors read them with the
/// same noise; the largest lateral error of the estimate over 60 s.
fn closed_loop_lateral_drift(constrained: bool) -> f64 {
    use wmr::control::{Controller, arc_step};
    use wmr::reference::{Circle, Reference};
    let car = Model::load("robots/car.yaml").unwrap();
    let circle =
        Circle { cx: 0.0, cy: 12.0, radius: 12.0, speed: 2.0, phase: -std::f64::consts::FRAC_PI_2 };
    let dt = 1e-3;
    let mut ctl = Controller::new(&car, &[1.0], dt).unwrap();
    let mut rng = Rng::new(19);
    let mut truth = Posture::new(0.0, 0.0, 0.0);
    let mut est = truth;
    let mut angles = car.initial_angles();
    let mut worst: f64 = 0.0;
    for k in 0..60_000 {
        let out = ctl.step(&circle.sample(k as f64 * dt), &est, &angles).unwrap();
        let wheels: Vec<WheelCommand> = out.wheels.to_vec();
        let moved = car.forward_from(0.0, &wheels).unwrap().velocity;
        truth = arc_step(&truth, [moved.vx, moved.vy, moved.omega], dt);
        for (a, w) in angles.iter_mut().zip(&wheels) {
            *a = w.beta().unwrap_or(*a);
        }
        est = dead_reckon(&car, &est, &noisy(&car, &wheels, &mut rng), constrained, dt);
        worst = worst.max(lateral(&est, &truth));
    }
    worst
}

#[test]
fn the_car_drifts_less_sideways_in_closed_loop() {
    drifts_half_as_far(closed_loop_lateral_drift, "closed loop on its odometry, ");
}

/// A named field of a wheel's command and how to set it.
type Field = (&'static str, fn(&mut WheelCommand, f64));

/// Each field a robot's odometry reads, independently of the plan: a driven wheel's rate,
/// an orientable wheel's or a castor's angle, a steered castor's rate (as the
/// description's keys say); and a handle to set it in a command.
fn read_fields(model: &Model, i: usize) -> Vec<Field> {
    let w = &model.description.wheels[i];
    let mut out: Vec<Field> = Vec::new();
    if w.driven {
        out.push(("phi_dot", |c, x| match c {
            WheelCommand::Fixed(f) => f.phi_dot = x,
            WheelCommand::Orientable(o) => o.phi_dot = x,
            WheelCommand::Castor(k) => k.phi_dot = x,
            WheelCommand::Swedish(s) => s.phi_dot = x,
        }));
    }
    match w.params {
        KindParams::Orientable { .. } | KindParams::Castor { .. } => {
            out.push(("beta", |c, x| match c {
                WheelCommand::Orientable(o) => o.beta = x,
                WheelCommand::Castor(k) => k.beta = x,
                _ => {}
            }))
        }
        _ => {}
    }
    if matches!(w.params, KindParams::Castor { steered: true, .. }) {
        out.push(("beta_dot", |c, x| {
            if let WheelCommand::Castor(k) = c {
                k.beta_dot = x
            }
        }));
    }
    out
}

/// The loaded model's wheel commands at `p` for `v` (castors sensed at `castor`), as the
/// odometry's readings.
fn commands(m: &Model, p: &Posture, v: &Velocity, castor: f64) -> Vec<WheelCommand> {
    let sol = m
        .inverse(p, v, &common::angles(m, castor))
        .unwrap_or_else(|e| panic!("{}: {e}", m.description.name));
    sol.wheels.iter().map(|w| w.command).collect()
}

#[test]
fn every_field_the_odometry_reads_is_tested_finite() {
    // The loaded model's folded odometry skips its own test of the readings where its
    // plan says every read field enters the sums; a field the sums leave out would let a
    // NaN through as a finite answer. Each field of each wheel of every robot, NaN and
    // both infinities, must be refused naming the readings; a field no robot reads (an
    // undriven wheel's rate) changes nothing.
    let (mut folded_without_test, mut cases) = (0, 0);
    for (path, m) in common::catalogue() {
        let name = path.display();
        let theta = 0.4;
        let p = Posture::new(0.1, -0.2, theta);
        let v = common::admissible(&m, theta, 0.6, 0.2, 0.3);
        let good = commands(&m, &p, &v, 0.3);
        let reference = m.forward_from(theta, &good).unwrap_or_else(|e| panic!("{name}: {e}"));
        if m.plan.forward.folded.is_some_and(|f| f.reads_in_terms) {
            folded_without_test += 1;
        }
        for i in 0..good.len() {
            for (field, set) in read_fields(&m, i) {
                for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut bad = good.clone();
                    set(&mut bad[i], x);
                    assert_eq!(
                        m.forward_from(theta, &bad),
                        Err(wmr::FkError::NonFinite("a wheel reading")),
                        "{name}: wheel {i}'s {field} = {x}"
                    );
                    cases += 1;
                }
            }
            if !m.description.wheels[i].driven {
                let mut unread = good.clone();
                let WheelCommand::Fixed(f) = &mut unread[i] else { continue };
                f.phi_dot = f64::NAN;
                assert_eq!(m.forward_from(theta, &unread), Ok(reference), "{name}: wheel {i}");
            }
        }
    }
    // The forklift, mecanum, omni and swerve among them: the path is taken.
    assert!(folded_without_test >= 4, "{folded_without_test} robots skip the test");
    assert!(cases >= 250, "{cases} cases");
}

#[test]
fn a_reading_of_another_kind_is_refused_by_its_wheel() {
    // The odometry reads each wheel's command as that wheel's kind; a command of another
    // kind in any position (a caller's buffers out of order) is refused naming the first
    // such wheel, on the folded path and on the rows path, for every wheel count. Too few
    // readings are refused before their kinds; readings past the robot's wheels are not
    // read.
    let kinds = [WheelKind::Fixed, WheelKind::Orientable, WheelKind::Castor, WheelKind::Swedish];
    let (mut cases, mut wheels, mut folded, mut rows) = (0, 0, 0, 0);
    for (path, m) in common::catalogue() {
        let name = path.display();
        let theta = -0.7;
        let v = common::admissible(&m, theta, 0.5, -0.1, 0.2);
        let good = commands(&m, &Posture::new(0.0, 0.0, theta), &v, 0.2);
        let reference = m.forward_from(theta, &good).unwrap_or_else(|e| panic!("{name}: {e}"));
        let n = good.len();
        let other = |c: &WheelCommand| {
            let k = kinds.into_iter().find(|&k| k != c.kind()).unwrap();
            WheelCommand::rest(k, 0.0)
        };
        wheels += n;
        if m.plan.forward.folded.is_some() {
            folded += 1
        } else {
            rows += 1
        }
        for i in 0..n {
            for &kind in kinds.iter().filter(|&&k| k != good[i].kind()) {
                let mut bad = good.clone();
                bad[i] = WheelCommand::rest(kind, 0.0);
                let got = m.forward_from(theta, &bad);
                assert_eq!(got, Err(wmr::FkError::WrongKind { wheel: i }), "{name}: wheel {i}");
                let text = got.unwrap_err().to_string();
                let expected =
                    format!("the reading of wheel {} is of another kind than the wheel", i + 1);
                assert_eq!(text, expected, "{name}");
                cases += 1;
            }
            // With the last wheel wrong too, the first is named.
            if i + 1 < n {
                let j = n - 1;
                let mut bad = good.clone();
                (bad[i], bad[j]) = (other(&good[i]), other(&good[j]));
                let got = m.forward_from(theta, &bad);
                assert_eq!(got, Err(wmr::FkError::WrongKind { wheel: i }), "{name}: {i}, {j}");
            }
        }
        // One reading short, the first also of another kind: the count is what is wrong.
        let mut short = good[..n - 1].to_vec();
        short[0] = other(&good[0]);
        let got = m.forward_from(theta, &short);
        assert_eq!(got, Err(wmr::FkError::ReadingCount { expected: n, found: n - 1 }), "{name}");
        let text = got.unwrap_err().to_string();
        assert_eq!(text, format!("{} wheel readings given for {n} wheels", n - 1), "{name}");
        // A reading past the robot's wheels, of any kind, is not read.
        let mut long = good.clone();
        long.push(other(&good[0]));
        assert_eq!(m.forward_from(theta, &long), Ok(reference), "{name}");
    }
    // Each wheel of each robot, in each of the three other kinds; both paths taken.
    assert_eq!(cases, 3 * wheels, "{cases} cases for {wheels} wheels");
    assert!(folded > 0 && rows > 0, "{folded} folded, {rows} by rows");
}
