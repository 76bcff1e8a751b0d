//! Instruction counts (not time) of the forklift's inverse kinematics, the derived
//! controller and the hand-written closed forms, and of its derived forward kinematics:
//! 10 000 calls each in out-of-line loops, for `valgrind --tool=callgrind
//! --toggle-collect=<loop>`; see BENCHMARKS.md. Run alone it only checks the loops.

use std::hint::black_box;
use wmr::{Float, Posture, Robot, Velocity, WmrController};

#[derive(WmrController)]
#[wmr(path = "robots/forklift.yaml")]
struct Forklift;

#[derive(WmrController)]
#[wmr(path = "robots/forklift.yaml")]
struct Readings;

const N: usize = 10_000;

fn inputs() -> Vec<(Posture, Velocity)> {
    (0..N)
        .map(|i| {
            let t = i as f64 * 0.37;
            (
                Posture::new(t.sin(), t.cos(), 0.3 * t),
                Velocity::linear(0.5 * t.cos(), 0.5 + 0.2 * t.sin()),
            )
        })
        .collect()
}

#[inline(never)]
fn derived_loop(xs: &[(Posture, Velocity)]) -> f64 {
    let sensed = ForkliftSensed::default();
    let mut acc = 0.0;
    for (p, v) in xs {
        if let Ok(s) = Forklift::inverse(black_box(p), v, &sensed) {
            acc += s.command.steer.beta + s.command.left.phi_dot;
        }
    }
    acc
}

#[inline(never)]
fn hand_loop(xs: &[(Posture, Velocity)]) -> f64 {
    let mut acc = 0.0;
    for (p, v) in xs {
        let (s, c) = Float::sin_cos(black_box(p).theta);
        let fwd = v.vx * c + v.vy * s;
        let lat = -v.vx * s + v.vy * c;
        let a = (2.70 - 1.45) / 1.45 * fwd;
        let phi3 = -Float::sqrt(a * a + lat * lat) / 0.19;
        let out = [
            -fwd / 1.45,
            -(lat - 0.46 / 1.45 * fwd) / 0.229,
            -(lat + 0.46 / 1.45 * fwd) / 0.229,
            Float::atan(a / lat),
            if lat < 0.0 { -phi3 } else { phi3 },
        ];
        if out.iter().all(|x| x.is_finite()) {
            acc += out[3] + out[1];
        }
    }
    acc
}

/// The derived odometry (forward kinematics) over the commands of `derived_loop`.
#[inline(never)]
fn forward_loop(readings: &[(f64, ForkliftCommand)]) -> f64 {
    let mut acc = 0.0;
    for (theta, c) in readings {
        if let Ok(o) = Forklift::forward(black_box(*theta), c) {
            acc += o.velocity.vx + o.residual;
        }
    }
    acc
}

fn main() {
    let xs = inputs();
    let (a, b) = (derived_loop(&xs), hand_loop(&xs));
    assert!((a - b).abs() < 1e-6 * (1.0 + b.abs()), "{a} vs {b}");
    // Readings from a second derive of the same file, so that `derived_loop` stays the
    // only caller of `Forklift::inverse` (and inlines it, as an application would).
    let sensed = ReadingsSensed::default();
    let readings: Vec<(f64, ForkliftCommand)> = xs
        .iter()
        .filter_map(|(p, v)| {
            let c = Readings::inverse(p, v, &sensed).ok()?.command;
            Some((p.theta, ForkliftCommand { left: c.left, right: c.right, steer: c.steer }))
        })
        .collect();
    let vx: f64 = xs.iter().map(|(_, v)| v.vx).sum();
    let back = forward_loop(&readings);
    assert!((back - vx).abs() < 1e-6 * (1.0 + vx.abs()), "{back} vs {vx}");
}
