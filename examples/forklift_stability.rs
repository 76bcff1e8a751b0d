//! The paper's stability study (section V.C): the forklift on a straight line at
//! 0.5 m/s with first-order steering (settling 1.5 s) and second-order traction
//! (settling 3.5 s, 15 % overshoot); for each pole, whether the errors converge. The
//! paper found they stop converging for a >= 2.2 1/s, and proposed the practical
//! criterion a <= 5 / (2 * 3.5) = 0.71 1/s.

use wmr::model::Model;
use wmr::{Controller, Line, Posture};
use wmr_sim::sim::{Actuators, Plant, practical_pole_limit, run, sweep};

fn main() -> Result<(), String> {
    let model = Model::load(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/forklift.yaml"))
        .map_err(|e| e.to_string())?;
    let line =
        Line { x0: 0.0, y0: 0.0, heading: std::f64::consts::FRAC_PI_2, speed: 0.5, duration: 60.0 };
    let act = Actuators::PAPER_FORKLIFT;
    let poles: Vec<f64> = (0..50).map(|k| 0.1 + 0.06 * k as f64).collect();
    let started = std::time::Instant::now();
    let (points, threshold) = sweep(&poles, 10.0, false, |a| {
        let mut ctrl = Controller::new(&model, &[a], 1e-3).ok()?;
        let mut plant = Plant::new(&model, act, Posture::new(0.3, 0.0, 0.0));
        run(&mut ctrl, &mut plant, &line, 60.0, 50, |_| {}).ok()
    });
    println!(
        "forklift, line at 0.5 m/s, 60 s at 1 kHz for {} poles ({:.2} s):",
        poles.len(),
        started.elapsed().as_secs_f64()
    );
    for p in points
        .iter()
        .filter(|p| (p.pole * 100.0).round() as i64 % 30 == 10 || !p.converges && p.pole < 2.6)
    {
        println!(
            "  a = {:.2}: {} (late peak error {:.2e} m)",
            p.pole,
            if p.converges { "converges" } else { "does not converge" },
            p.late_peak
        );
    }
    match threshold {
        Some(t) => println!(
            "the errors stop converging at a = {t:.2} 1/s (paper: 2.2 1/s; the real forklift: about 1.2 1/s)"
        ),
        None => println!("every pole converged"),
    }
    println!(
        "practical criterion: a <= 5 / (2 x 3.5 s) = {:.2} 1/s",
        practical_pole_limit(&[1.5, 3.5])
    );
    Ok(())
}
