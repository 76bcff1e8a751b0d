//! Instruction counts of the forward kinematics (odometry) derived at compile time
//! against the same robots loaded at run time (`wmr::Kinematics::forward_from`), on the
//! derived inverse's commands for the inputs of `benches/kinematics.rs` as readings:
//! 10 000 calls in one out-of-line loop per form, for the robot named as the argument
//! (`bash benches/icount_loaded.sh` runs each under callgrind). A binary of its own, so
//! that the inverse's counts in `icount_loaded` are not moved by this code's inlining.
//! Run alone it checks that both forms agree on every robot.

use common::{Car, Forklift, Mecanum, Swerve, inputs, model};
use std::hint::black_box;
use wmr::model::Model;
use wmr::{Commands, Kinematics, Robot, WheelCommand};

const N: usize = 10_000;

mod common;

#[inline(never)]
fn derived_forward<R: Robot<Float = f64>>(xs: &[(f64, R::Command)]) -> f64 {
    let mut acc = 0.0;
    for (theta, c) in xs {
        if let Ok(o) = R::forward(black_box(*theta), c) {
            acc += o.velocity.omega + o.residual;
        }
    }
    acc
}

#[inline(never)]
fn loaded_forward(m: &Model, xs: &[(f64, Vec<WheelCommand>)]) -> f64 {
    let mut acc = 0.0;
    for (theta, c) in xs {
        if let Ok(o) = m.forward_from(black_box(*theta), c) {
            acc += o.velocity.omega + o.residual;
        }
    }
    acc
}

/// Both forms on one robot's readings; both sums.
fn run<R: Robot<Float = f64>>() -> (f64, f64) {
    let sensed = R::Sensed::default();
    let derived: Vec<(f64, R::Command)> = inputs::<R>(N)
        .iter()
        .filter_map(|(p, v)| R::inverse(p, v, &sensed).ok().map(|s| (p.theta, s.command)))
        .collect();
    let n = R::INFO.wheels.len();
    let loaded: Vec<(f64, Vec<WheelCommand>)> =
        derived.iter().map(|(t, c)| (*t, (0..n).filter_map(|i| c.wheel(i)).collect())).collect();
    (derived_forward::<R>(&derived), loaded_forward(&model(R::INFO.name), &loaded))
}

fn main() {
    let which = std::env::args().nth(1);
    for (name, f) in [
        ("forklift", run::<Forklift> as fn() -> (f64, f64)),
        ("car", run::<Car>),
        ("mecanum", run::<Mecanum>),
        ("swerve", run::<Swerve>),
    ] {
        if which.as_deref().is_none_or(|w| w == name) {
            let (a, b) = f();
            assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{name}: derived {a}, loaded {b}");
        }
    }
}
