//! How an application embeds a derived controller: a fixed-rate loop (1 kHz) with
//! dead-reckoning odometry from noisy wheel encoders, closed here around the simulated
//! plant. Everything inside the loop is allocation-free; a counting allocator proves it.

use wmr::{
    Circle, Controller, DeadReckoning, Posture, Reference, Robot, WheelCommand, WmrController,
};
use wmr_sim::sim::{Actuators, DriveDynamics, Noise, Plant, SteerDynamics};

/// The paper's forklift, generated at compile time.
#[derive(WmrController)]
#[wmr(path = "robots/forklift.yaml")]
pub struct Forklift;

#[path = "../tests/common/counting.rs"]
mod counting;

#[global_allocator]
static GLOBAL: counting::Counting = counting::Counting;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dt = 1e-3;
    let reference =
        Circle { cx: 0.0, cy: 0.0, radius: 4.0, speed: 0.5, phase: -std::f64::consts::FRAC_PI_2 };
    let start = Posture::new(0.1, -4.1, -std::f64::consts::FRAC_PI_2);
    // The application's pieces: the controller, the odometry, and (here) a plant.
    let mut controller = Controller::new(Forklift, &[0.5], dt)?;
    let mut odometry = DeadReckoning::new(start);
    let actuators = Actuators {
        steer: SteerDynamics::FirstOrder { settling: 0.3 },
        drive: DriveDynamics::SecondOrder { settling: 0.5, overshoot: 0.05 },
        steer_rate_limit: Some(2.0),
        // Encoder noise of 0.05 rad/s on every wheel's rate, 0.2 mrad on the steering
        // angle, each 1 ms sample: the odometry drifts, the plant does not.
        noise: Some(Noise { seed: 7, position: 0.0, angle: 2e-4, encoder: 0.05 }),
    };
    let mut plant = Plant::new(Forklift, actuators, start);
    let mut encoders: Vec<WheelCommand> = plant.wheels().to_vec(); // sized once, before the loop

    let before = counting::allocations();
    let steps = 60_000;
    let (mut worst_estimate, mut worst_true) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let t = k as f64 * dt;
        // 1. Control: eq. (5) and the generated inverse kinematics, on the estimate.
        let sample = reference.sample(t);
        if t > 30.0 {
            let e = &odometry.posture;
            worst_estimate = worst_estimate.max((sample.x - e.x).hypot(sample.y - e.y));
            worst_true =
                worst_true.max((sample.x - plant.posture.x).hypot(sample.y - plant.posture.y));
        }
        let out = controller.step(&sample, &odometry.posture, &[]).map_err(|e| e.to_string())?;
        // 2. Send the commands to the drives (here: the simulated plant moves for dt).
        plant.step(out.wheels, dt)?;
        // 3. Read the encoders over that period and integrate the odometry (exact arc).
        plant.encoders(&mut encoders);
        odometry.update(&Forklift, &encoders, dt)?;
    }
    let allocations = counting::allocations() - before;
    println!(
        "{} ({:?}): {} control steps at {} Hz",
        Forklift::INFO.name,
        Forklift::INFO.robot_type,
        steps,
        1.0 / dt
    );
    println!("  allocations inside the loop: {allocations}");
    // The loop tracks the estimate; the truth is off by what the odometry drifted.
    println!("  tracking error of the estimate after 30 s: at most {worst_estimate:.2e} m");
    println!("  true tracking error after 30 s: at most {worst_true:.2e} m");
    let drift = (odometry.posture.x - plant.posture.x).hypot(odometry.posture.y - plant.posture.y);
    println!(
        "  odometry drift after 60 s: {drift:.2e} m, heading {:.2e} rad (noisy encoders; the last no-slip residual {:.1e} m/s shows they disagree)",
        odometry.posture.theta - plant.posture.theta,
        odometry.residual
    );
    Ok(())
}
