//! The paper's stability study (section V.C): the forklift on a straight line at
//! 0.5 m/s with first-order steering (settling 1.5 s) and second-order traction
//! (settling 3.5 s, 15 % overshoot); for each pole, whether the errors converge, judged
//! on their envelope. The paper's simulation found they stop converging for
//! a >= 2.2 1/s, the real forklift at about 1.2 1/s, and proposed the practical
//! criterion a <= 5 / (2 * 3.5) = 0.71 1/s.
//!
//! Along the line the loop is e' = -a G(s) e, G the traction's second order: stable for
//! a < 2 zeta wn = 8 / T_s = 2.286 1/s (Routh-Hurwitz); the controller's zero-order
//! hold (a delay of T / 2) lowers that to 8 / (T_s + 4 T). The sweep finds the envelope's
//! decay rate reaching zero there, for every sample time and however long it looks.

use wmr::model::Model;
use wmr::{Controller, Line, Posture};
use wmr_sim::sim::{Actuators, Plant, Threshold, practical_pole_limit, run, sweep};

fn main() -> Result<(), String> {
    let model = Model::load(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/forklift.yaml"))
        .map_err(|e| e.to_string())?;
    let act = Actuators::PAPER_FORKLIFT;
    let poles: Vec<f64> = (0..9).map(|k| 2.0 + 0.05 * k as f64).collect();
    println!("forklift, line at 0.5 m/s from 0.3 m beside it, poles {:.2} to {:.2}:", 2.0, 2.4);
    println!("  dt [ms]  run [s]  window [s]  first not converging  rate zero at  8/(T_s+4T)");
    for dt in [1e-3, 2e-3, 5e-3, 1e-2] {
        for (duration, window) in [(60.0, 10.0), (120.0, 20.0)] {
            let line = Line {
                x0: 0.0,
                y0: 0.0,
                heading: std::f64::consts::FRAC_PI_2,
                speed: 0.5,
                duration,
            };
            let every = ((0.01 / dt) as usize).max(1);
            let (points, threshold) = sweep(&poles, window, false, |a| {
                let mut ctrl = Controller::new(&model, &[a], dt).ok()?;
                let mut plant = Plant::new(&model, act, Posture::new(0.3, 0.0, 0.0));
                run(&mut ctrl, &mut plant, &line, duration, every, |_| {}).ok()
            });
            let (first, crossing) = match threshold {
                Threshold::At { pole, crossing, .. } => {
                    (format!("{pole:.2}"), crossing.map_or("-".into(), |c| format!("{c:.3}")))
                }
                Threshold::BelowRange { .. } => ("below the range".into(), "-".into()),
                Threshold::AboveRange { .. } => ("above the range".into(), "-".into()),
            };
            println!(
                "  {:>7.0}  {duration:>7.0}  {window:>10.0}  {first:>20}  {crossing:>12}  {:>10.3}",
                dt * 1e3,
                8.0 / (3.5 + 4.0 * dt)
            );
            if dt == 1e-3 && duration == 60.0 {
                for p in &points {
                    let v = p.verdict;
                    println!(
                        "           a = {:.2}: {} (envelope decay {}, level {:.2})",
                        p.pole,
                        if v.converges { "converges" } else { "does not converge" },
                        v.fit.map_or("-".into(), |f| format!(
                            "{:.4} 1/s, R^2 {:.2}",
                            f.rate, f.r_squared
                        )),
                        v.level
                    );
                }
            }
        }
    }
    println!(
        "paper: 2.2 1/s in simulation, about 1.2 1/s on the real forklift; practical criterion a <= 5 / (2 x 3.5 s) = {:.2} 1/s",
        practical_pole_limit(&[1.5, 3.5])
    );
    Ok(())
}
