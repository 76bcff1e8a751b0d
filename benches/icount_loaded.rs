//! Instruction counts (not time) of the inverse kinematics derived at compile time
//! against the same robots loaded at run time (`wmr::model::Model` through
//! `wmr::Kinematics`), on the inputs of `benches/kinematics.rs`: 10 000 calls each in
//! out-of-line loops, one per robot and form, for `valgrind --tool=callgrind
//! --toggle-collect=<loop>` (`bash benches/icount_loaded.sh` runs them all). Timing on
//! a shared machine is noisier than the ratio it would measure; these counts repeat.
//! Run alone it only checks that both forms agree.

use common::{Car, Forklift, Mecanum, Swerve, inputs, model};
use std::hint::black_box;
use wmr::model::Model;
use wmr::{Commands, Kinematics, Posture, Robot, Velocity, WheelCommand, WheelKind};

const N: usize = 10_000;

mod common;

macro_rules! loops {
    ($robot:ident, $derived:ident, $loaded:ident) => {
        #[inline(never)]
        fn $derived(xs: &[(Posture, Velocity)]) -> f64 {
            let sensed = <$robot as Robot>::Sensed::default();
            let mut acc = 0.0;
            for (p, v) in xs {
                if let Ok(s) = $robot::inverse(black_box(p), v, &sensed) {
                    acc += s.velocity.omega;
                    for i in 0..<$robot as Robot>::INFO.wheels.len() {
                        acc += s.command.wheel(i).map_or(0.0, |c| c.phi_dot());
                    }
                }
            }
            acc
        }

        #[inline(never)]
        fn $loaded(m: &Model, xs: &[(Posture, Velocity)]) -> f64 {
            let angles = m.initial_angles();
            let mut out = [WheelCommand::rest(WheelKind::Fixed, 0.0); 16];
            let n = angles.len();
            let mut acc = 0.0;
            for (p, v) in xs {
                if let Ok(r) = m.inverse_into(black_box(p), v, &angles, &mut out[..n]) {
                    acc += r.omega;
                    for c in &out[..n] {
                        acc += c.phi_dot();
                    }
                }
            }
            acc
        }
    };
}

loops!(Forklift, derived_forklift_loop, loaded_forklift_loop);
loops!(Car, derived_car_loop, loaded_car_loop);
loops!(Mecanum, derived_mecanum_loop, loaded_mecanum_loop);
loops!(Swerve, derived_swerve_loop, loaded_swerve_loop);

fn main() {
    let check = |name: &str, a: f64, b: f64| {
        assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{name}: derived {a}, loaded {b}");
    };
    let (m, xs) = (model("forklift"), inputs::<Forklift>(N));
    check("forklift", derived_forklift_loop(&xs), loaded_forklift_loop(&m, &xs));
    let (m, xs) = (model("car"), inputs::<Car>(N));
    check("car", derived_car_loop(&xs), loaded_car_loop(&m, &xs));
    let (m, xs) = (model("mecanum"), inputs::<Mecanum>(N));
    check("mecanum", derived_mecanum_loop(&xs), loaded_mecanum_loop(&m, &xs));
    let (m, xs) = (model("swerve"), inputs::<Swerve>(N));
    check("swerve", derived_swerve_loop(&xs), loaded_swerve_loop(&m, &xs));
}
