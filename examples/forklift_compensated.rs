//! Compensating the low level (issue 14): the forklift's stability study of section V.C
//! (a line at 0.5 m/s from 0.3 m beside it; first-order steering settling in 1.5 s,
//! second-order traction in 3.5 s with 15 % overshoot) with the plain kinematic loop
//! and with the controller compensating those loops (`Controller::with_compensation`,
//! the plant's parameters, then a model 20 % slower and 20 % faster than the plant), in
//! one run; one SVG of the errors' decay rate against the pole, and a summary:
//! thresholds, Fig. 7's corner and Fig. 8's circle, posture noise and encoder noise.
//!
//! Without compensation the loop along the line is e' = -a G(s) e, G the traction's
//! second order: stable for a < 2 zeta wn = 8 / T_s (8 / (T_s + 4 T) with the hold).
//! With it the error obeys (s + a) D(s) e = 0, D the traction's own polynomial: the
//! decay rate is min(a, zeta wn) (the slowest of eq. (6)'s mode and the loops' own,
//! which the start's jump of the command excites) and no pole up to the sample time's
//! rule 1 / (10 T) loses stability while the model is the plant.

use std::f64::consts::FRAC_PI_2;
use wmr::model::Model;
use wmr::{Circle, Controller, Line, Polyline, Posture, Reference};
use wmr_sim::report::{SweepCurve, sweep_svg};
use wmr_sim::sim::{Actuators, Noise, Plant, Threshold, Trace, run, second_order, sweep};

#[path = "common/demo.rs"]
mod demo;

const DT: f64 = 1e-3;
const DURATION: f64 = 60.0;
const WINDOW: f64 = 10.0;

/// How the controller sees the low level: not at all, or its model (the plant's loops
/// with every time constant times the scale).
#[derive(Clone, Copy)]
enum Control {
    Plain,
    Compensated(f64),
}

impl Control {
    fn name(self) -> String {
        match self {
            Control::Plain => "without compensation".into(),
            Control::Compensated(1.0) => "compensated, model = plant".into(),
            Control::Compensated(k) => format!("compensated, model x {k}"),
        }
    }
}

/// Where a run starts, how long it lasts, and whether the robot localizes by dead
/// reckoning.
#[derive(Clone, Copy)]
struct Span {
    start: Posture,
    duration: f64,
    odometry: bool,
}

/// One closed loop on the forklift.
fn closed(
    model: &Model,
    reference: &dyn Reference<f64>,
    a: f64,
    control: Control,
    act: Actuators,
    Span { start, duration, odometry }: Span,
) -> Option<Trace> {
    let mut ctrl = Controller::new(model, &[a], DT).ok()?;
    if let Control::Compensated(k) = control {
        ctrl = ctrl.with_compensation(act.low_level().scaled(k)).ok()?;
    }
    let mut plant = Plant::new(model, act, start);
    if odometry {
        plant = plant.with_odometry();
    }
    run(&mut ctrl, &mut plant, reference, duration, 10, |_| {}).ok()
}

fn line() -> Line {
    Line { x0: 0.0, y0: 0.0, heading: FRAC_PI_2, speed: 0.5, duration: DURATION }
}

/// The stability run of section V.C.
fn line_run(model: &Model, a: f64, control: Control, act: Actuators) -> Option<Trace> {
    let span = Span { start: Posture::new(0.3, 0.0, 0.0), duration: DURATION, odometry: false };
    closed(model, &line(), a, control, act, span)
}

fn threshold_text(t: Threshold) -> String {
    match t {
        Threshold::At { pole, below, crossing } => format!(
            "stops converging at a = {pole:.2} (a = {below:.2} converges){}",
            crossing.map_or(String::new(), |c| format!("; decay rate zero at {c:.3}"))
        ),
        Threshold::BelowRange { first } => format!("already not converging at a = {first:.2}"),
        Threshold::AboveRange { last } => format!("every pole up to a = {last:.2} converges"),
    }
}

fn range(from: f64, to: f64, step: f64) -> Vec<f64> {
    let n = ((to - from) / step + 1e-9).floor() as usize;
    (0..=n).map(|k| from + step * k as f64).collect()
}

/// The errors as the controller sees them: against its estimate (the odometry's).
fn as_seen(t: &Trace) -> Trace {
    let mut seen = t.clone();
    for r in &mut seen.records {
        if let Some(e) = r.estimate {
            r.errors = [r.reference.x - e.x, r.reference.y - e.y, r.reference.theta - e.theta];
        }
    }
    seen
}

fn main() -> Result<(), String> {
    let model = Model::load(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/forklift.yaml"))
        .map_err(|e| e.to_string())?;
    let act = Actuators::PAPER_FORKLIFT;
    let (zeta, wn) = second_order(3.5, 0.15);
    let limit = 8.0 / (3.5 + 4.0 * DT);
    println!(
        "forklift, line at 0.5 m/s from 0.3 m beside it, steering 1.5 s, traction 3.5 s / 15 % (zeta {zeta:.3}, wn {wn:.3} rad/s), dt {} ms",
        DT * 1e3
    );

    // The decay rate against the pole, every control on the same plant.
    let controls = [
        Control::Plain,
        Control::Compensated(1.0),
        Control::Compensated(1.2),
        Control::Compensated(0.8),
    ];
    let poles = range(0.25, 6.0, 0.25);
    let mut curves = Vec::new();
    for c in controls {
        let points: Vec<(f64, f64)> = poles
            .iter()
            .map(|&a| {
                let rate = line_run(&model, a, c, act)
                    .and_then(|t| t.envelope_decay(1.5, 1e-3, false))
                    .map_or(f64::NAN, |f| f.rate);
                (a, rate)
            })
            .collect();
        curves.push(SweepCurve { label: c.name(), points, predicted: false });
    }
    let fine = range(0.0, 6.0, 0.05);
    curves.push(SweepCurve {
        label: "eq. (6) with ideal loops: a".into(),
        points: fine.iter().filter(|a| **a <= 1.6).map(|&a| (a, a)).collect(),
        predicted: true,
    });
    curves.push(SweepCurve {
        label: format!("compensated, predicted: min(a, zeta wn = {:.3})", zeta * wn),
        points: fine.iter().map(|&a| (a, a.min(zeta * wn))).collect(),
        predicted: true,
    });
    let marks = [(limit, format!("8 / (T_s + 4 T) = {limit:.3}"))];
    let path = demo::plot_path("forklift_compensated");
    sweep_svg(
        "forklift, section V.C's line: the errors' decay rate with and without compensating the low level",
        &curves,
        &marks,
        &path.to_string_lossy(),
    )?;
    println!("plot: {}", path.display());
    println!("\nenvelope decay rate [1/s] (fitted from the start down to 1e-3 of it):");
    println!(
        "  {:>6} {:>10} {:>10} {:>10} {:>10} {:>16}",
        "a", "plain", "comp", "comp x1.2", "comp x0.8", "min(a, zeta wn)"
    );
    for (i, &a) in poles.iter().enumerate().filter(|(i, _)| i % 2 == 1) {
        let r = |k: usize| curves[k].points[i].1;
        println!(
            "  {a:>6.2} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>16.4}",
            r(0),
            r(1),
            r(2),
            r(3),
            a.min(zeta * wn)
        );
    }

    // Where each stops converging (the sweep's verdict), on the same plant.
    println!(
        "\nthresholds (the sweep's verdict on the envelope, {DURATION} s runs, {WINDOW} s window):"
    );
    let judged = |c: Control, act: Actuators, poles: &[f64]| {
        sweep(poles, WINDOW, false, |a| line_run(&model, a, c, act)).1
    };
    let plain = judged(Control::Plain, act, &range(2.0, 2.6, 0.05));
    println!("  without compensation: {} (closed form {limit:.3})", threshold_text(plain));
    let high = range(5.0, 100.0, 5.0);
    let describe = |c: Control, act: Actuators| match judged(c, act, &high) {
        Threshold::At { pole, below, .. } => {
            // Step 1 from the last converging pole on: the first failure, and the last
            // convergence (beyond the first failure the verdict can alternate).
            let poles = range(below, pole + 15.0, 1.0);
            let (points, t) = sweep(&poles, WINDOW, false, |a| line_run(&model, a, c, act));
            let last = points.iter().rev().find(|p| p.converges()).map_or(below, |p| p.pole);
            format!("{}; the last to converge is a = {last:.0}", threshold_text(t))
        }
        t => threshold_text(t),
    };
    for c in &controls[1..] {
        println!("  {}: {}", c.name(), describe(*c, act));
    }
    println!("  (1 / (10 T) = {} 1/s is the largest pole the sample time allows)", 0.1 / DT);

    // Posture noise: 1 cm and 0.01 rad on the measured posture, 0.01 rad on the angles.
    let noisy = Actuators {
        noise: Some(Noise { seed: 1, position: 0.01, angle: 0.01, encoder: 0.0 }),
        ..act
    };
    println!(
        "\nwith posture noise (1 cm, 0.01 rad): the errors settle on a floor that the verdict counts as converged within 2 % of the start (6 mm):"
    );
    let plain = judged(Control::Plain, noisy, &range(1.5, 3.0, 0.1));
    println!("  without compensation: {}", threshold_text(plain));
    for c in &controls[1..] {
        println!("  {}: {}", c.name(), describe(*c, noisy));
    }
    for a in [2.0, 4.6, 10.0, 20.0, 30.0] {
        let floor: Vec<String> = controls[..2]
            .iter()
            .map(|c| {
                line_run(&model, a, *c, noisy)
                    .map_or("-".into(), |t| format!("{:.2e} m", t.envelope(50.0, 61.0, false)))
            })
            .collect();
        println!(
            "  a = {a}: peak error over the last 10 s {} without, {} with compensation",
            floor[0], floor[1]
        );
    }

    // Encoder noise: the compensation reads no encoder, so it enters through the dead
    // reckoning that localizes the robot.
    println!("\nwith encoder noise, localized by dead reckoning (--odometry):");
    for sigma in [0.01, 0.05, 0.2] {
        let enc = Actuators {
            noise: Some(Noise { seed: 1, position: 0.01, angle: 0.01, encoder: sigma }),
            ..act
        };
        for a in [2.0, 4.6] {
            let mut cells = Vec::new();
            for c in &controls[..2] {
                let span =
                    Span { start: Posture::new(0.3, 0.0, 0.0), duration: DURATION, odometry: true };
                let cell = match closed(&model, &line(), a, *c, enc, span) {
                    Some(t) => {
                        let seen = as_seen(&t).verdict(WINDOW, false);
                        format!(
                            "{} (seen by the controller: late peak {:.1e} m), drift {:.1e} m",
                            if seen.converges { "converges" } else { "does not converge" },
                            seen.late_peak,
                            t.drift.unwrap_or(f64::NAN)
                        )
                    }
                    None => "-".into(),
                };
                cells.push(cell);
            }
            println!("  {sigma} rad/s, a = {a}: without: {}; with: {}", cells[0], cells[1]);
        }
    }

    // Fig. 7's corner and Fig. 8's circle with the paper's low level.
    println!(
        "\nFig. 7's corner (polyline at 0.5 m/s, aligned start) and Fig. 8's circle (R = 5 m, 0.2 m off):"
    );
    let corner = Polyline { points: vec![[0.0, -1.0], [4.0, -1.0], [4.0, 3.0]], speed: 0.5 };
    let circle = Circle { cx: 0.0, cy: 0.0, radius: 5.0, speed: 0.5, phase: -FRAC_PI_2 };
    for a in [1.0, 2.0] {
        for c in controls {
            let aligned = Span {
                start: Posture::new(0.0, -1.0, -FRAC_PI_2),
                duration: 16.0,
                odometry: false,
            };
            let off = Span {
                start: Posture::new(0.2, -5.2, -FRAC_PI_2),
                duration: 90.0,
                odometry: false,
            };
            let (Some(p), Some(o)) = (
                closed(&model, &corner, a, c, act, aligned),
                closed(&model, &circle, a, c, act, off),
            ) else {
                continue;
            };
            println!(
                "  a = {a}, {:<28}: corner peak {:.3} m, rms after it {:.3} m | circle rms {:.4} m, within 1 mm after {:.1} s, peak after 30 s {:.1e} m",
                c.name(),
                p.envelope(7.0, 17.0, false),
                rms(&p, 7.0),
                rms(&o, 0.0),
                settled(&o, 1e-3),
                o.envelope(30.0, 91.0, false)
            );
        }
    }
    Ok(())
}

/// RMS of the position error from `from` on.
fn rms(t: &Trace, from: f64) -> f64 {
    let e: Vec<f64> =
        t.records.iter().filter(|r| r.t >= from).map(|r| r.errors[0].hypot(r.errors[1])).collect();
    (e.iter().map(|x| x * x).sum::<f64>() / e.len().max(1) as f64).sqrt()
}

/// When the position error last left the band.
fn settled(t: &Trace, band: f64) -> f64 {
    t.records.iter().rev().find(|r| r.errors[0].hypot(r.errors[1]) > band).map_or(0.0, |r| r.t)
}
