//! Single-precision controllers (`float = "f32"`, what a Cortex-M4F runs) against their
//! double-precision twins on every catalogue and test robot: inputs built in each type
//! as its planner would, the same acceptance (eq. 11's and eq. 12's tests follow the
//! type's epsilon), the same values within 1e-5, and inadmissible inputs refused by both.

use wmr::{Commands, Float, Posture, Robot, Velocity, WheelCommand};
use wmr_sim::sim::Rng;

/// Something to do with each robot, derived twice.
trait Visit {
    fn visit<R: Robot<Float = f64>, S: Robot<Float = f32>>(&mut self, path: &str);
}

macro_rules! catalogue {
    ($(($module:ident, $path:tt)),* $(,)?) => {
        $(
            mod $module {
                /// In double precision.
                #[derive(wmr::WmrController)]
                #[wmr(path = $path)]
                pub struct Bot;
                /// In single precision.
                #[derive(wmr::WmrController)]
                #[wmr(path = $path, float = "f32")]
                pub struct Bot32;
            }
        )*
        fn each(v: &mut impl Visit) {
            $( v.visit::<$module::Bot, $module::Bot32>($path); )*
        }
    };
}

include!(concat!(env!("OUT_DIR"), "/catalogue.rs"));

/// A velocity of the robot's kind, built in `F` from the same draws: along the rolling
/// direction on the axle, linear where omega is completed, full otherwise; `lateral`
/// adds that much velocity across the allowed direction.
fn velocity<F: Float, R: Robot>(theta: F, a: F, b: F, w: F, lateral: F) -> Velocity<F> {
    let info = R::INFO;
    match (info.rolling_direction, info.robot_type.full_maneuverability()) {
        (Some(d), _) => {
            let h = theta + F::from_f64(d);
            let (s, c) = h.sin_cos();
            Velocity::new(a * c - lateral * s, a * s + lateral * c, w)
        }
        (None, true) => Velocity::new(a, b, w),
        (None, false) => Velocity::linear(a, b),
    }
}

/// Every number of a command, in f64.
fn numbers<F: Float>(c: &WheelCommand<F>) -> [f64; 4] {
    let o = |x: Option<F>| x.map_or(0.0, F::to_f64);
    [c.phi_dot().to_f64(), o(c.beta()), o(c.beta_dot()), o(c.roller_phi_dot())]
}

#[derive(Default)]
struct Agreement {
    robots: usize,
    compared: usize,
    refused_both: usize,
    worst_angle: f64,
}

impl Visit for Agreement {
    fn visit<R: Robot<Float = f64>, S: Robot<Float = f32>>(&mut self, path: &str) {
        self.robots += 1;
        let mut rng = Rng::new(0xf32 ^ path.len() as u64);
        let (s64, s32) = (R::Sensed::default(), S::Sensed::default());
        for _ in 0..20_000 {
            let d: [f64; 4] = std::array::from_fn(|_| 2.0 * rng.uniform() - 1.0);
            let theta = 7.0 * d[0];
            let (a, b, w) = (2.0 * d[1], 2.0 * d[2], d[3]);
            let f = |x: f64| x as f32;
            let v64 = velocity::<f64, R>(theta, a, b, w, 0.0);
            let v32 = velocity::<f32, S>(f(theta), f(a), f(b), f(w), 0.0);
            let p64 = Posture::new(1.0, -2.0, theta);
            let p32 = Posture::new(1.0, -2.0, f(theta));
            let r64 = R::inverse(&p64, &v64, &s64);
            let r32 = S::inverse(&p32, &v32, &s32);
            assert_eq!(r64.is_ok(), r32.is_ok(), "{path}: {r64:?} {r32:?}");
            let (Ok(x), Ok(y)) = (r64, r32) else { continue };
            let size = 1.0 + a.abs() + b.abs() + w.abs() * R::INFO.scale;
            for i in 0..R::INFO.wheels.len() {
                let (cx, cy) = (x.command.wheel(i).unwrap(), y.command.wheel(i).unwrap());
                let (nx, ny) = (numbers(&cx), numbers(&cy));
                // Away from branch thresholds: a wheel whose contact point barely moves
                // (its angle is ill-conditioned) or that sits at its range's end.
                let slow = cx.phi_dot().abs() * R::INFO.wheels[i].position.0.hypot(1.0) < 1e-2;
                let edge = R::INFO.wheels[i].steering_range.is_some_and(|(lo, hi)| {
                    let b = nx[1];
                    (b - lo).abs() < 1e-3 || (b - hi).abs() < 1e-3
                });
                if slow || edge || cx.reorient() != cy.reorient() {
                    continue;
                }
                // Rates within 1e-5 of the wheel's largest rate or of the input's size.
                // The f32 input is itself rounded (theta up to 7 rad to 4e-7 rad, a and b
                // to 6e-8 relative), and a wheel's geometry amplifies that: the worst
                // measured is 4.5e-6 of the size (a roller rate of tests/robots/
                // many_wheels.yaml, 2.3e-5 of its own 1.04 rad/s), so a rate relative to
                // itself alone cannot hold 1e-5 near zero or on such wheels.
                let peak = [0, 2, 3].iter().fold(0.0f64, |m, &k| m.max(nx[k].abs()));
                let rate = |k: usize| (nx[k] - ny[k]).abs() <= 1e-5 * (peak + size);
                assert!(rate(0) && rate(2) && rate(3), "{path} wheel {i}: {nx:?} vs {ny:?}");
                // Angles within 1e-5 rad, as the issue asks.
                let angle = (nx[1] - ny[1]).abs();
                assert!(angle <= 1e-5, "{path} wheel {i}: {nx:?} vs {ny:?}");
                self.worst_angle = self.worst_angle.max(angle);
            }
            self.compared += 1;
            // Inadmissible: a lateral velocity of 1e-3 of the speed on the axle, far
            // above either type's rounding, is refused by both.
            if R::INFO.rolling_direction.is_some() && a.abs() > 0.1 {
                let bad64 = velocity::<f64, R>(theta, a, b, w, 1e-3 * a.abs());
                let bad32 = velocity::<f32, S>(f(theta), f(a), f(b), f(w), f(1e-3 * a.abs()));
                assert!(R::inverse(&p64, &bad64, &s64).is_err(), "{path}");
                assert!(S::inverse(&p32, &bad32, &s32).is_err(), "{path}");
                self.refused_both += 1;
            }
        }
    }
}

#[test]
fn single_and_double_precision_agree_on_every_robot() {
    let mut a = Agreement::default();
    each(&mut a);
    assert!(a.robots >= 16, "{}", a.robots);
    assert!(a.compared > a.robots * 16_000, "{} compared", a.compared);
    assert!(a.refused_both > 1000, "{} refused", a.refused_both);
    eprintln!(
        "{} robots, {} inputs compared, worst angle {:.2e} rad",
        a.robots, a.compared, a.worst_angle
    );
}

/// The case: an f32 differential drive at (0, 0, th) driving along its heading
/// with the velocity computed in f32 was refused 3 525 times in 10 000 with "0.000000
/// m/s along it"; now every one is accepted, and a refusal prints a number that reads.
#[test]
fn an_f32_planner_is_not_refused_by_its_own_rounding() {
    #[derive(wmr::WmrController)]
    #[wmr(path = "robots/differential_drive.yaml", float = "f32")]
    struct Diff32;
    let sensed = Diff32Sensed::default();
    for i in 0..10_000 {
        let th = i as f32 * 7e-4 - 3.5;
        let s = 0.8f32;
        let v = Velocity::new(s * th.cos(), s * th.sin(), 0.3);
        assert!(Diff32::inverse(&Posture::new(0.0, 0.0, th), &v, &sensed).is_ok(), "{th}");
    }
    let err =
        Diff32::inverse(&Posture::new(0.0, 0.0, 0.0), &Velocity::new(1.0, 1e-3, 0.3), &sensed)
            .unwrap_err()
            .to_string();
    // The tolerance: 64 epsilons of f32 (7.63e-6) times |u| + |v| = 1.001 m/s.
    assert!(
        err.contains("has 0.001000 m/s along it, more than the 7.64e-6 m/s rounding allows"),
        "{err}"
    );
}
