//! The paper's straight-line experience (Fig. 9): the forklift converging to a line at
//! 0.5 m/s with the measured low-level dynamics, for a = 1 and a = 0.5 1/s: faster and
//! more oscillating at 1, slower and less oscillating at 0.5.

use wmr::{Line, Posture};
use wmr_sim::sim::{Actuators, Trace};

/// Sign changes of the lateral error after it first crosses zero: the oscillation.
fn crossings(t: &Trace) -> usize {
    let e: Vec<f64> = t.records.iter().map(|r| r.errors[0]).filter(|e| e.abs() > 1e-4).collect();
    e.windows(2).filter(|w| w[0].signum() != w[1].signum()).count()
}

/// First time after which the lateral error stays within 2 % of its start.
fn settling(t: &Trace) -> f64 {
    let e0 = t.records.first().map_or(1.0, |r| r.errors[0].abs());
    t.records.iter().rev().find(|r| r.errors[0].abs() > 0.02 * e0).map_or(0.0, |r| r.t)
}

#[path = "common/demo.rs"]
mod demo;
use demo::{Demo, demo};

fn main() -> Result<(), String> {
    let line =
        Line { x0: 0.0, y0: 0.0, heading: std::f64::consts::FRAC_PI_2, speed: 0.5, duration: 40.0 };
    let act = Actuators::PAPER_FORKLIFT;
    println!("Fig. 9: line at 0.5 m/s from 0.5 m beside it, steering 1.5 s, traction 3.5 s / 15 %");
    for (a, name) in [(1.0, "forklift_line_a1"), (0.5, "forklift_line_a05")] {
        let d = Demo {
            robot: "robots/forklift.yaml",
            reference: &line,
            poles: &[a],
            start: Posture::new(0.5, 0.0, 0.0),
            actuators: act,
            duration: 40.0,
            name,
        };
        let (_, t) = demo(&d)?;
        // The error starts at -0.5 m (x_ref - x): overshoot is how far it goes positive.
        let overshoot = t.records.iter().map(|r| r.errors[0]).fold(0.0, f64::max) / 0.5;
        println!(
            "  a = {a}: lateral error settles (2 %) by {:.1} s, overshoot {:.1} %, {} zero crossings",
            settling(&t),
            100.0 * overshoot,
            crossings(&t)
        );
    }
    Ok(())
}
