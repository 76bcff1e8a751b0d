//! What the benchmarks share: the catalogue robots they derive, their inputs and the
//! forklift's hand-written floor, so that every harness times the same calls.
#![allow(dead_code)]

use wmr::model::Model;
use wmr::{Posture, Robot, Velocity, WmrController};

#[derive(WmrController)]
#[wmr(path = "robots/forklift.yaml")]
pub struct Forklift;

#[derive(WmrController)]
#[wmr(path = "robots/car.yaml")]
pub struct Car;

#[derive(WmrController)]
#[wmr(path = "robots/mecanum.yaml")]
pub struct Mecanum;

#[derive(WmrController)]
#[wmr(path = "robots/swerve.yaml")]
pub struct Swerve;

/// A catalogue robot loaded at run time.
pub fn model(name: &str) -> Model {
    Model::load(format!("{}/robots/{name}.yaml", env!("CARGO_MANIFEST_DIR")))
        .expect("catalogue robot")
}

/// Admissible inputs for robot `R` that vary from call to call, so that nothing is
/// folded away: full velocities for full maneuverability, (vx, vy) where omega is
/// completed, and a velocity along the rolling direction where the origin is on the axle.
pub fn inputs<R: Robot<Float = f64>>(n: usize) -> Vec<(Posture, Velocity)> {
    let info = R::INFO;
    (0..n)
        .map(|i| {
            let t = i as f64 * 0.37;
            let p = Posture::new(t.sin(), t.cos(), 0.3 * t);
            let (vx, vy, w) = (0.5 * t.cos(), 0.5 + 0.2 * t.sin(), 0.1 * t.sin());
            let v = match (info.rolling_direction, info.robot_type.full_maneuverability()) {
                (_, true) => Velocity::new(vx, vy, w),
                (Some(d), false) => {
                    let h = p.theta + d;
                    Velocity::new(vy * h.cos(), vy * h.sin(), w)
                }
                (None, false) => Velocity::linear(vx, vy),
            };
            (p, v)
        })
        .collect()
}

/// The paper's forklift closed forms (39)-(43), written by hand with e = 1.45 m,
/// l12 = 0.46 m, l3 = 2.70 m, r = 0.229 m, r3 = 0.19 m: the floor.
pub fn forklift_by_hand(p: &Posture, v: &Velocity) -> Option<[f64; 5]> {
    use wmr::Float;
    let (s, c) = Float::sin_cos(p.theta);
    let fwd = v.vx * c + v.vy * s;
    let lat = -v.vx * s + v.vy * c;
    let omega = -fwd / 1.45; // (39)
    let phi1 = -(lat - 0.46 / 1.45 * fwd) / 0.229; // (40)
    let phi2 = -(lat + 0.46 / 1.45 * fwd) / 0.229;
    let a = (2.70 - 1.45) / 1.45 * fwd;
    let beta3 = Float::atan(a / lat); // (41)
    let phi3 = -Float::sqrt(a * a + lat * lat) / 0.19; // (42)
    let phi3b = if lat < 0.0 { -phi3 } else { phi3 }; // (43)
    let out = [omega, phi1, phi2, beta3, phi3b];
    out.iter().all(|x| x.is_finite()).then_some(out)
}
