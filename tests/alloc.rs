//! Zero heap allocations: a counting global allocator over 100 000 `inverse`,
//! `forward` and motor conversion calls of every catalogue robot, derived and loaded.

#[path = "common/counting.rs"]
mod counting;

use counting::{Counting, allocations};
use wmr::{Posture, Robot, Velocity};

#[global_allocator]
static GLOBAL: Counting = Counting;

include!("common/catalogue.rs");

struct NoAllocation {
    robots: usize,
}

impl Visit for NoAllocation {
    fn visit<R: Robot<Float = f64>>(&mut self, path: &str) {
        self.robots += 1;
        let (allocated, solved) = calls::<R>();
        assert_eq!(allocated, 0, "{path}");
        assert_eq!(solved, 100_000, "{path}: every call solved");
    }
}

/// Runs 100 000 inverse + forward pairs, each with the conversion to motor units and
/// back; returns the allocations they made and how many pairs succeeded.
fn calls<R: Robot<Float = f64>>() -> (usize, usize) {
    let sensed = R::Sensed::default();
    let full = R::INFO.robot_type.full_maneuverability() || R::INFO.axle == wmr::AxleCase::OnAxle;
    let mut checksum = 0.0;
    let mut solved = 0;
    let before = allocations();
    for i in 0..100_000 {
        let t = i as f64 * 1e-4;
        let p = Posture::new(t, -t, t);
        // On-axle robots need a velocity along their rolling direction; an error is as
        // good a test of allocation as a solution.
        let v = if full {
            Velocity::new(t.cos(), t.sin(), 0.3)
        } else {
            Velocity::linear(t.cos(), t.sin())
        };
        if let Ok(sol) = R::inverse(&p, &v, &sensed)
            && let Ok(odo) = R::forward(p.theta, &sol.command)
        {
            // The motors' units both ways (the description's `actuator`).
            let motors = R::to_motors(&sol.command, &sensed);
            let read = R::from_encoders(&motors);
            checksum += odo.velocity.vx + R::forward(p.theta, &read).map_or(0.0, |o| o.residual);
            solved += 1;
        }
    }
    let after = allocations();
    assert!(checksum.is_finite());
    (after - before, solved)
}

#[test]
fn no_allocation_in_inverse_or_forward() {
    let mut v = NoAllocation { robots: 0 };
    each(&mut v);
    assert!(v.robots >= 10);
}

/// A robot loaded at run time (its plan evaluated through `Kinematics`) allocates
/// nothing per call either: inverse, forward, and the motor conversions both ways.
#[test]
fn no_allocation_in_the_loaded_model() {
    use wmr::{Kinematics, Motor, WheelCommand, WheelKind};
    #[path = "common/mod.rs"]
    #[allow(clippy::duplicate_mod)]
    mod common;
    let models = common::catalogue();
    for (path, m) in &models {
        let n = m.description.wheels.len();
        let angles = m.initial_angles();
        let mut out = vec![WheelCommand::rest(WheelKind::Fixed, 0.0); n];
        let mut motors = vec![Motor::default(); n];
        let mut back = out.clone();
        let rates = vec![0.1; n];
        let full = m.class.robot_type.full_maneuverability();
        let (mut solved, mut checksum) = (0, 0.0);
        let before = allocations();
        for i in 0..100_000 {
            let t = i as f64 * 1e-4;
            let p = Posture::new(t, -t, t);
            let a = 0.7 + t.sin();
            let v = match m.rolling_direction() {
                Some(d) => Velocity::new(a * (t + d).cos(), a * (t + d).sin(), 0.3),
                None if full => Velocity::new(t.cos(), t.sin(), 0.3),
                None => Velocity::linear(t.cos(), t.sin()),
            };
            if m.inverse_into(&p, &v, &angles, &mut out).is_ok()
                && let Ok(odo) = m.forward_from(p.theta, &out)
                && m.motors_into(&out, &rates, &mut motors).is_ok()
                && m.readings_from_motors(&motors, &mut back).is_ok()
            {
                checksum += odo.velocity.vx + back[0].phi_dot();
                solved += 1;
            }
        }
        let allocated = allocations() - before;
        assert!(checksum.is_finite());
        assert_eq!(allocated, 0, "{}", path.display());
        assert_eq!(solved, 100_000, "{}: every call solved", path.display());
    }
}
