//! One pose-estimator update (forward kinematics, the wheel noise carried through it,
//! the fused gyro, the EKF step on SE(2)) for four-wheel robots, derived (f64, f32) and
//! loaded at run time, beside dead reckoning alone; and a late fix that replays 13
//! steps (WPILib's 0.26 s at 50 Hz). Run: `cargo bench --bench estimator`.

use divan::{Bencher, black_box};
use wmr::{
    Commands, DeadReckoning, Estimator, Fix, GyroReading, Heading, Posture, Robot, Velocity,
    WheelCommand, WmrController,
};

#[global_allocator]
static ALLOC: divan::AllocProfiler = divan::AllocProfiler::system();

fn main() {
    divan::main();
}

#[derive(WmrController)]
#[wmr(path = "robots/swerve.yaml")]
struct Swerve;

#[derive(WmrController)]
#[wmr(path = "robots/swerve.yaml", float = "f32")]
struct Swerve32;

#[derive(WmrController)]
#[wmr(path = "robots/mecanum.yaml")]
struct Mecanum;

const N: usize = 1024;

/// Readings of a robot turning through varying velocities (steering varies too).
fn readings<R: Robot>(sensed: &R::Sensed) -> Vec<Vec<WheelCommand<R::Float>>> {
    use wmr::Float;
    (0..N)
        .map(|k| {
            let t = k as f64 * 0.01;
            let v = Velocity::new(
                R::Float::from_f64(t.cos()),
                R::Float::from_f64(0.5 * t.sin()),
                R::Float::from_f64(0.3),
            );
            let o = R::Float::from_f64(0.0);
            let sol = R::inverse(&Posture::new(o, o, o), &v, sensed).expect("admissible");
            sol.command.wheels().map(|(_, c)| c).collect()
        })
        .collect()
}

fn estimator<F: wmr::Float>() -> Estimator<F, 64> {
    let o = F::from_f64(0.0);
    Estimator::new(Posture::new(o, o, o), o)
        .with_wheel_noise(F::from_f64(1.0))
        .and_then(|e| e.with_heading(Heading::Fused { sigma: F::from_f64(0.05) }, Some(o)))
        .expect("valid settings")
}

#[divan::bench]
fn update_swerve_f64(b: Bencher) {
    let reads = readings::<Swerve>(&SwerveSensed::default());
    let mut est = estimator::<f64>();
    b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
        for (k, r) in reads.iter().enumerate() {
            let g = GyroReading::Angle(k as f64 * 0.003);
            let _ = black_box(est.update(&Swerve, black_box(r), Some(g), 0.02));
        }
    });
}

#[divan::bench]
fn update_swerve_f32(b: Bencher) {
    let reads = readings::<Swerve32>(&Swerve32Sensed::default());
    let mut est = estimator::<f32>();
    b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
        for (k, r) in reads.iter().enumerate() {
            let g = GyroReading::Angle(k as f32 * 0.003);
            let _ = black_box(est.update(&Swerve32, black_box(r), Some(g), 0.02));
        }
    });
}

#[divan::bench]
fn update_mecanum_f64(b: Bencher) {
    let reads = readings::<Mecanum>(&MecanumSensed::default());
    let mut est = estimator::<f64>();
    b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
        for (k, r) in reads.iter().enumerate() {
            let g = GyroReading::Angle(k as f64 * 0.003);
            let _ = black_box(est.update(&Mecanum, black_box(r), Some(g), 0.02));
        }
    });
}

#[divan::bench]
fn update_swerve_model(b: Bencher) {
    let model = wmr::model::Model::load("robots/swerve.yaml").expect("the catalogue loads");
    let reads = readings::<Swerve>(&SwerveSensed::default());
    let mut est = estimator::<f64>();
    b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
        for (k, r) in reads.iter().enumerate() {
            let g = GyroReading::Angle(k as f64 * 0.003);
            let _ = black_box(est.update(&model, black_box(r), Some(g), 0.02));
        }
    });
}

/// The floor: dead reckoning alone (one forward kinematics and one arc).
#[divan::bench]
fn dead_reckoning_swerve_f64(b: Bencher) {
    let reads = readings::<Swerve>(&SwerveSensed::default());
    let mut odo = DeadReckoning::new(Posture::new(0.0, 0.0, 0.0));
    b.counter(divan::counter::ItemsCount::new(N)).bench_local(|| {
        for r in &reads {
            let _ = black_box(odo.update(&Swerve, black_box(r), 0.02));
        }
    });
}

/// A fix 13 steps late: the step split at its time and 13 steps replayed.
#[divan::bench]
fn late_fix_swerve_f64(b: Bencher) {
    let reads = readings::<Swerve>(&SwerveSensed::default());
    let mut est = estimator::<f64>();
    for r in &reads[..64] {
        est.update(&Swerve, r, None, 0.02).expect("valid readings");
    }
    b.bench_local(|| {
        let mut e = est.clone();
        let t = e.time() - 0.26;
        black_box(e.add_fix(Fix::position(0.1, 0.1, 0.1), black_box(t)))
    });
}
