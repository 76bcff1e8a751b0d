//! The paper's straight-line experience (Fig. 9): the forklift converging to a line at
//! 0.5 m/s from 0.5 m beside it, with the measured low-level loops (steering first order
//! settling in 1.5 s, traction second order in 3.5 s with 15 %), for a = 1 and
//! a = 0.5 1/s: faster and a bit oscillating at 1, slower and less oscillating at 0.5;
//! and Fig. 9(c), the forward and turning velocity errors (command against actual).
//!
//! The paper's figure is the real truck's: about 12 % overshoot and 5 s settling at
//! a = 1. Our model with the stated loops, actuated as the paper simulates (steering
//! angle and steering wheel rotation), overshoots less and settles sooner; with every
//! wheel driven (the catalogue description) it settles in the paper's 5 s.

use wmr::{Line, Posture};
use wmr_sim::report::forward_turning;
use wmr_sim::sim::{Actuators, Trace};

#[path = "common/demo.rs"]
mod demo;
use demo::{Demo, demo_on, paper_forklift};

/// Overshoot of the lateral error (it starts at -d) and its 2 % settling time.
fn overshoot_settling(t: &Trace, d: f64) -> (f64, f64) {
    let overshoot = t.records.iter().map(|r| r.errors[0] / d).fold(0.0, f64::max);
    let settled =
        t.records.iter().rev().find(|r| r.errors[0].abs() > 0.02 * d).map_or(0.0, |r| r.t);
    (overshoot, settled)
}

/// The largest forward and turning velocity errors after the first second (Fig. 9(c)).
fn velocity_errors(t: &Trace) -> (f64, f64) {
    t.records[..t.records.len().saturating_sub(1)].iter().filter(|r| r.t >= 1.0).fold(
        (0.0, 0.0),
        |(v, w), r| {
            let (c, a) = (forward_turning(&r.commanded), forward_turning(&r.velocity));
            (f64::max(v, (c.0 - a.0).abs()), f64::max(w, (c.1 - a.1).abs()))
        },
    )
}

fn main() -> Result<(), String> {
    let line =
        Line { x0: 0.0, y0: 0.0, heading: std::f64::consts::FRAC_PI_2, speed: 0.5, duration: 40.0 };
    let paper = paper_forklift()?;
    let d = 0.5;
    println!("Fig. 9: line at 0.5 m/s from {d} m beside it, steering 1.5 s, traction 3.5 s / 15 %");
    println!(
        "  paper (the real truck): a = 1 about 12 % overshoot, settling about 5 s; a = 0.5 none"
    );
    for (plant, label, suffix) in [
        (Some(&paper), "actuated as the paper simulates (beta3, phi3)", ""),
        (None, "every wheel driven (robots/forklift.yaml)", "_all_driven"),
    ] {
        println!("  {label}:");
        for (a, name) in [(1.0, "forklift_line_a1"), (0.5, "forklift_line_a05")] {
            let name = format!("{name}{suffix}");
            let demo = Demo {
                robot: "robots/forklift.yaml",
                reference: &line,
                poles: &[a],
                start: Posture::new(d, 0.0, 0.0),
                actuators: Actuators::PAPER_FORKLIFT,
                duration: 40.0,
                name: &name,
            };
            let (_, t) = demo_on(&demo, plant)?;
            let (overshoot, settling) = overshoot_settling(&t, d);
            let (v, w) = velocity_errors(&t);
            println!(
                "    a = {a}: lateral error overshoots {:.1} %, settles (2 %) by {settling:.1} s; velocity errors after 1 s up to {v:.3} m/s, {w:.3} rad/s",
                100.0 * overshoot
            );
        }
    }
    Ok(())
}
