//! The paper's circle experience (Fig. 8): the forklift on a circle at 0.5 m/s, poles
//! a = 1 1/s, with the measured low-level dynamics: first-order steering (settling
//! 1.5 s) and second-order traction (settling 3.5 s, 15 % overshoot). The tracking is
//! acceptable and the steering angle is constantly being corrected: the command runs
//! ahead of the wheel while the truck converges.

use wmr::{Circle, Posture};
use wmr_sim::sim::Actuators;

#[path = "common/demo.rs"]
mod demo;
use demo::{Demo, demo_on, paper_forklift};

fn main() -> Result<(), String> {
    let circle =
        Circle { cx: 0.0, cy: 0.0, radius: 5.0, speed: 0.5, phase: -std::f64::consts::FRAC_PI_2 };
    // Start 0.2 m off the circle, the truck facing along it (+X in G is +Y of R at -pi/2).
    let start = Posture::new(0.2, -5.2, -std::f64::consts::FRAC_PI_2);
    let paper = paper_forklift()?;
    println!("Fig. 8: circle R = 5 m at 0.5 m/s, a = 1 1/s, steering 1.5 s, traction 3.5 s / 15 %");
    for (plant, label, name) in [
        (Some(&paper), "actuated as the paper simulates (beta3, phi3)", "forklift_circle"),
        (None, "every wheel driven (robots/forklift.yaml)", "forklift_circle_all_driven"),
    ] {
        let d = Demo {
            robot: "robots/forklift.yaml",
            reference: &circle,
            poles: &[1.0],
            start,
            actuators: Actuators::PAPER_FORKLIFT,
            duration: 90.0,
            name,
        };
        let (_, trace) = demo_on(&d, plant)?;
        // How far the steering wheel lags its command: the constant correction.
        let lag = trace
            .records
            .iter()
            .filter_map(|r| Some((r.commands.get(2)?.beta()? - r.actual.get(2)?.beta()?).abs()))
            .fold(0.0, f64::max);
        println!(
            "  {label}: peak error {:.3} m, after one lap {:.2e} m; rms {:.4} m, {:.4} m; steering behind its command by up to {lag:.3} rad",
            trace.envelope(0.0, 100.0, false),
            trace.envelope(63.0, 100.0, false),
            trace.rms(0),
            trace.rms(1)
        );
    }
    Ok(())
}
