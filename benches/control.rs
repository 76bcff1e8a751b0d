//! One control step (position control (5) plus inverse kinematics) for the forklift in
//! f64 and f32, simulation throughput with the paper's low-level dynamics, and the
//! forklift stability sweep (50 poles x 60 s at 1 kHz). Run: `cargo bench --bench control`.

use divan::{Bencher, black_box};
use wmr::{Circle, Controller, Line, Posture, Reference, WmrController};
use wmr_sim::sim::{Actuators, Plant, run, sweep};

#[global_allocator]
static ALLOC: divan::AllocProfiler = divan::AllocProfiler::system();

fn main() {
    divan::main();
}

#[derive(WmrController)]
#[wmr(path = "robots/forklift.yaml")]
struct Forklift;

#[derive(WmrController)]
#[wmr(path = "robots/forklift.yaml", float = "f32")]
struct Forklift32;

const N: usize = 1000;

#[divan::bench]
fn step_forklift_f64(b: Bencher) {
    let r = Circle { cx: 0.0, cy: 0.0, radius: 5.0, speed: 0.5, phase: 0.0 };
    // Postures near the reference, headings varying as a robot's would.
    let samples: Vec<_> = (0..N)
        .map(|k| {
            let s = r.sample(k as f64 * 0.05);
            (s, Posture::new(s.x + 0.05, s.y - 0.02, s.chi - std::f64::consts::FRAC_PI_2 + 0.01))
        })
        .collect();
    let mut ctrl = Controller::new(Forklift, &[1.0], 1e-3).expect("valid poles");
    b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
        for (s, p) in &samples {
            let _ = black_box(ctrl.step(black_box(s), black_box(p), &[]).map(|o| o.velocity));
        }
    });
}

#[divan::bench]
fn step_forklift_f32(b: Bencher) {
    let r = Circle { cx: 0.0f32, cy: 0.0, radius: 5.0, speed: 0.5, phase: 0.0 };
    let samples: Vec<_> = (0..N)
        .map(|k| {
            let s = r.sample(k as f32 * 0.05);
            (s, Posture::new(s.x + 0.05, s.y - 0.02, s.chi - std::f32::consts::FRAC_PI_2 + 0.01))
        })
        .collect();
    let mut ctrl = Controller::new(Forklift32, &[1.0], 1e-3).expect("valid poles");
    b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
        for (s, p) in &samples {
            let _ = black_box(ctrl.step(black_box(s), black_box(p), &[]).map(|o| o.velocity));
        }
    });
}

/// Simulated control steps (controller + plant with first-order steering and
/// second-order traction), 10 s at 1 kHz per iteration.
#[divan::bench(sample_count = 10)]
fn simulate_forklift_with_dynamics(b: Bencher) {
    let line =
        Line { x0: 0.0, y0: 0.0, heading: std::f64::consts::FRAC_PI_2, speed: 0.5, duration: 10.0 };
    b.counter(divan::counter::ItemsCount::new(10_001usize)).bench_local(|| {
        let mut ctrl = Controller::new(Forklift, &[1.0], 1e-3).expect("valid poles");
        let mut plant =
            Plant::new(Forklift, Actuators::PAPER_FORKLIFT, Posture::new(0.3, 0.0, 0.0));
        black_box(run(&mut ctrl, &mut plant, &line, 10.0, 1000, |_| {}).map(|t| t.records.len()))
    });
}

/// The stability study of the paper: 50 poles, 60 s each at 1 kHz.
#[divan::bench(sample_count = 3)]
fn stability_sweep_50_poles(b: Bencher) {
    let line =
        Line { x0: 0.0, y0: 0.0, heading: std::f64::consts::FRAC_PI_2, speed: 0.5, duration: 60.0 };
    let poles: Vec<f64> = (0..50).map(|k| 0.1 + 0.06 * k as f64).collect();
    b.bench_local(|| {
        let (_, threshold) = sweep(&poles, 10.0, false, |a| {
            let mut ctrl = Controller::new(Forklift, &[a], 1e-3).ok()?;
            let mut plant =
                Plant::new(Forklift, Actuators::PAPER_FORKLIFT, Posture::new(0.3, 0.0, 0.0));
            run(&mut ctrl, &mut plant, &line, 60.0, 100, |_| {}).ok()
        });
        black_box(threshold)
    });
}
