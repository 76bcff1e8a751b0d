//! The paper's forklift (section V.B, Fig. 7): a polyline with a corner, null initial
//! posture, poles a = 2 1/s, ideal low level.
//!
//! Shows: the errors decay at rate 2; the start is a backward manoeuvre (the control
//! does not tell forward from backward); the steering angle has the pi step of the
//! two-quadrant form (43) forced by the +/-90 degree range, and the pi/2 step at the
//! corner that Table 4 flags (chi jumps); analysed from the start, the path the loop
//! drives from the null posture needs the wheel turned before it starts and a half-turn
//! where it reverses, and the plan makes both at rest; with a finite steering rate the
//! corner costs a tracking error, and the planned stop (hold, reorient, continue)
//! removes it.

use std::f64::consts::FRAC_PI_2;
use wmr::{Polyline, Posture, Reference, WheelCommand};
use wmr_sim::analysis::{Planned, analyse, plan};
use wmr_sim::sim::Actuators;

#[path = "common/demo.rs"]
mod demo;
use demo::{Demo, demo};

fn main() -> Result<(), String> {
    let path = Polyline { points: vec![[0.0, -1.0], [4.0, -1.0], [4.0, 3.0]], speed: 0.5 };
    let fig7 = Demo {
        robot: "robots/forklift.yaml",
        reference: &path,
        poles: &[2.0],
        start: Posture::new(0.0, 0.0, 0.0),
        actuators: Actuators::IDEAL,
        duration: 16.0,
        name: "forklift_fig7",
    };
    let (model, trace) = demo(&fig7)?;
    let c = &model.class;
    println!(
        "{}: type {} (m = {}, s = {}), references {:?}; Table 4: {}",
        model.description.name,
        c.robot_type.number(),
        c.robot_type.mobility(),
        c.robot_type.steerability(),
        model.plan.tracking.references(),
        model.plan.tracking
    );
    println!("\nFig. 7, a = 2 1/s, ideal low level, from the null posture:");
    let rate = trace.fitted_decay(1, 1e-3).unwrap_or(f64::NAN);
    println!(
        "  e_y decays at {rate:.4} 1/s (pole 2); final errors {:.1e} m, {:.1e} m",
        trace.last(0),
        trace.last(1)
    );

    // The steering wheel's motion: backward start, then the steps of beta.
    let steer: Vec<(f64, f64, f64)> = trace
        .records
        .iter()
        .filter_map(|r| match r.commands.get(2) {
            Some(WheelCommand::Orientable(s)) => Some((r.t, s.beta, s.phi_dot)),
            _ => None,
        })
        .collect();
    // The forklift moves forward along +Y of R, where a driving wheel turns with
    // phi_dot < 0 (docs/conventions.md): phi_dot > 0 on the first samples is backward.
    let left: Vec<(f64, f64)> = trace
        .records
        .iter()
        .filter_map(|r| r.commands.first().map(|c| (r.t, c.phi_dot())))
        .collect();
    if let Some(end) = left.iter().find(|(_, p)| *p < 0.0).map(|(t, _)| *t)
        && left.first().is_some_and(|(_, p)| *p > 0.0)
    {
        println!("  backward manoeuvre: the drive wheels turn backward until t = {end:.2} s");
    }
    for w in steer.windows(2) {
        let (a, b) = (w[0], w[1]);
        let step = b.1 - a.1;
        if step.abs() > 0.5 && b.0 < path.duration() - 1e-9 {
            let why = if (step.abs() - std::f64::consts::PI).abs() < 0.2 {
                "pi step: the two-quadrant form (43) switches branch at the +/-90 degree limit (a four-quadrant angle would not jump; with this range the wheel must stop and reorient)"
            } else {
                "chi jumps at the corner (Table 4): an infinite steering rate"
            };
            println!("  t = {:.2} s: beta3 steps by {step:+.3} rad: {why}", b.0);
        }
    }

    // The start, analysed on the path (6) drives from the null posture, and planned:
    // every steering jump then happens at rest.
    let null = Posture::new(0.0, 0.0, 0.0);
    let (planned_start, events) = plan(&&model, path.clone(), 16.0, null, [2.0; 3], 0.5);
    println!("\nfrom the null posture, the connected reference (eq. 6 from the start) breaks:");
    for e in &events {
        println!("  t = {:.3} s: {:?}, jump {:.4}: {}", e.t, e.what, e.jump, e.manoeuvre.as_str());
    }
    let start_demo = Demo {
        reference: &planned_start,
        duration: planned_start.duration(),
        name: "forklift_fig7_planned_start",
        ..fig7
    };
    let (_, t) = demo(&start_demo)?;
    let at_rest = t
        .records
        .windows(2)
        .filter(|w| match (w[0].commands.get(2), w[1].commands.get(2)) {
            (Some(a), Some(b)) => (a.beta().unwrap_or(0.0) - b.beta().unwrap_or(0.0)).abs() > 0.1,
            _ => false,
        })
        .all(|w| w[1].reference.v_t < 1e-9);
    println!(
        "  planned ({} stops): peak error {:.1e} m; the steering jumps only at rest: {at_rest}",
        planned_start.stops.len(),
        t.envelope(0.0, 99.0, false)
    );

    // With a steering rate of 1 rad/s the corner costs an error; the planned stop
    // (Table 4's manoeuvre) removes it. Start on the path, aligned with it.
    let slow = Actuators { steer_rate_limit: Some(1.0), ..Actuators::IDEAL };
    let aligned = Posture::new(0.0, -1.0, -FRAC_PI_2);
    let plain =
        Demo { actuators: slow, start: aligned, name: "forklift_fig7_rate_limited", ..fig7 };
    let (_, plain_trace) = demo(&plain)?;
    let events = analyse(&&model, &path, 16.0, aligned.theta);
    for e in &events {
        println!(
            "  Table 4 at t = {:.3} s: {:?}, jump {:.4}: {}",
            e.t,
            e.what,
            e.jump,
            e.manoeuvre.as_str()
        );
    }
    let planned_ref = Planned::new(path.clone(), &events, 1.6);
    let planned =
        Demo { reference: &planned_ref, duration: 17.6, name: "forklift_fig7_planned", ..plain };
    let (_, planned_trace) = demo(&planned)?;
    println!(
        "\nsteering rate 1 rad/s: peak error around the corner {:.4} m plain, {:.5} m with the planned stop",
        plain_trace.envelope(7.0, 14.0, false),
        planned_trace.envelope(7.0, 15.6, false)
    );
    Ok(())
}
