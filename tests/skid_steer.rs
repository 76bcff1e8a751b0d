//! Skid-steer bases by the ICR model (Mandow et al., IROS 2007): the differential-drive
//! wheel speeds, the icr_factor's widening of the speed difference, six wheels, the
//! odometry and its residual, and the ICR rows as ground truth.

use wmr::model::Model;
use wmr::model::constraints::{SkidAxle, skid_residuals};
use wmr::{Posture, RobotType, Velocity, WheelReading};

/// A skid-steer base, X forward, R at its centre: axles at `xs`, track `b`, wheels of
/// radius 0.15 m.
fn base(chi: f64, xs: &[f64], b: f64) -> Model {
    let mut text =
        format!("name: skid\nangles: degrees\nskid_steer: {{icr_factor: {chi}}}\nwheels:\n");
    for (k, x) in xs.iter().enumerate() {
        for (side, y) in [("left", b / 2.0), ("right", -b / 2.0)] {
            text.push_str(&format!(
                "  - {{name: {side}_{k}, kind: fixed, position: {{x: {x}, y: {y}}}, beta: 90, radius: 0.15}}\n"
            ));
        }
    }
    Model::parse("skid.yaml", &text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn phis(m: &Model, v: f64, w: f64) -> Vec<f64> {
    let sol = m
        .inverse(&Posture::new(0.0, 0.0, 0.0), &Velocity::new(v, 0.0, w), &m.initial_angles())
        .unwrap();
    sol.wheels.iter().map(|w| w.command.phi_dot()).collect()
}

#[test]
fn with_chi_one_each_side_turns_as_a_differential_drive() {
    let (b, r) = (0.6, 0.15);
    let m = base(1.0, &[0.25, -0.25], b);
    assert_eq!(m.class.robot_type, RobotType::Type2);
    assert!(m.plan.skid_steer);
    for (v, w) in [(1.0, 0.0), (0.5, 0.8), (-0.3, -1.2), (0.0, 2.0)] {
        let p = phis(&m, v, w);
        // Left wheels (y = +b/2): (v - omega b/2) / r; right: (v + omega b/2) / r.
        for pair in p.chunks(2) {
            assert!((pair[0] - (v - w * b / 2.0) / r).abs() < 1e-12, "{p:?}");
            assert!((pair[1] - (v + w * b / 2.0) / r).abs() < 1e-12, "{p:?}");
        }
    }
}

#[test]
fn the_icr_factor_widens_the_speed_difference() {
    let b = 0.6;
    let one = phis(&base(1.0, &[0.25, -0.25], b), 0.5, 0.8);
    let wide = phis(&base(1.5, &[0.25, -0.25], b), 0.5, 0.8);
    // The same forward speed (the mean of the sides), 1.5 times the difference.
    let mean = |p: &[f64]| (p[0] + p[1]) / 2.0;
    let diff = |p: &[f64]| p[1] - p[0];
    assert!((mean(&wide) - mean(&one)).abs() < 1e-12);
    assert!((diff(&wide) - 1.5 * diff(&one)).abs() < 1e-12, "{one:?} {wide:?}");
    assert!((diff(&one) - 0.8 * b / 0.15).abs() < 1e-12);
}

#[test]
fn six_wheels_turn_as_four() {
    let b = 0.5;
    let six = phis(&base(1.3, &[0.4, 0.0, -0.4], b), 0.7, -0.6);
    let four = phis(&base(1.3, &[0.4, -0.4], b), 0.7, -0.6);
    for pair in six.chunks(2) {
        assert!((pair[0] - four[0]).abs() < 1e-12 && (pair[1] - four[1]).abs() < 1e-12);
    }
}

#[test]
fn commands_satisfy_the_icr_rows() {
    let m = Model::load("robots/skid_steer.yaml").unwrap();
    let axle = SkidAxle::of(&m.description).unwrap();
    assert_eq!(axle.icr_factor, 1.875);
    for (theta, v, w) in [(0.3, 0.8, 0.4), (-2.0, -0.5, 1.1), (1.0, 0.0, -0.7)] {
        let (s, c) = f64::sin_cos(theta);
        let vel = Velocity::new(v * c, v * s, w);
        let sol = m.inverse(&Posture::new(1.0, 2.0, theta), &vel, &m.initial_angles()).unwrap();
        for (wheel, ws) in m.description.wheels.iter().zip(&sol.wheels) {
            let [a, b] = skid_residuals(&axle, wheel, [v, 0.0, w], ws.command.phi_dot());
            assert!(a.abs() < 1e-12 && b.abs() < 1e-12, "{}: {a} {b}", wheel.name);
        }
    }
}

#[test]
fn odometry_returns_the_velocity_and_shows_a_slipping_wheel() {
    let m = Model::load("robots/skid_steer.yaml").unwrap();
    let (theta, v, w) = (0.7, 0.6, -0.9);
    let (s, c) = f64::sin_cos(theta);
    let vel = Velocity::new(v * c, v * s, w);
    let sol = m.inverse(&Posture::new(0.0, 0.0, theta), &vel, &m.initial_angles()).unwrap();
    let mut readings: Vec<WheelReading> = m.readings(&sol);
    let odo = m.forward(theta, &readings).unwrap();
    let got = odo.velocity;
    assert!((got.vx - v * c).abs() < 1e-12 && (got.vy - v * s).abs() < 1e-12);
    assert!((got.omega - w).abs() < 1e-12 && odo.residual < 1e-12, "{odo:?}");
    // Same-side wheels that disagree (one slips by 0.5 rad/s) show in the residual: the
    // two rows of a side differ by 0.5 r = 0.083 m/s, of which the fit leaves half on
    // each, 0.083 / sqrt(2) in norm.
    readings[0].phi_dot = readings[0].phi_dot.map(|p| p + 0.5);
    let slipped = m.forward(theta, &readings).unwrap();
    let expected = 0.5 * 0.1651 / 2f64.sqrt();
    assert!((slipped.residual - expected).abs() < 1e-9, "{slipped:?} vs {expected}");
}
