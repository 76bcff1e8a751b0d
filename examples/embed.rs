//! How an application embeds a derived controller: a fixed-rate loop (1 kHz) with
//! dead-reckoning odometry from the wheel encoders, closed here around the simulated
//! plant. Everything inside the loop is allocation-free; a counting allocator proves it.

use wmr::sim::{Actuators, DriveDynamics, Plant, SteerDynamics};
use wmr::{Circle, Controller, DeadReckoning, Posture, Reference, Robot, WmrController};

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
        noise: None,
    };
    let mut plant = Plant::new(Forklift, actuators, start);

    let before = counting::allocations();
    let steps = 60_000;
    let mut worst = 0.0f64;
    for k in 0..steps {
        let t = k as f64 * dt;
        // 1. Control: eq. (5) and the generated inverse kinematics, on the estimate.
        let sample = reference.sample(t);
        if t > 30.0 {
            worst = worst.max((sample.x - plant.posture.x).hypot(sample.y - plant.posture.y));
        }
        let out = controller.step(&sample, &odometry.posture, &[]).map_err(|e| e.to_string())?;
        // 2. Send the commands to the drives (here: the simulated plant moves for dt).
        plant.step(out.wheels, dt)?;
        // 3. Read the encoders over that period and integrate the odometry (exact arc).
        odometry.update(&Forklift, plant.wheels(), dt)?;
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
    println!("  true tracking error after 30 s: at most {worst:.2e} m");
    let drift = (odometry.posture.x - plant.posture.x).hypot(odometry.posture.y - plant.posture.y);
    // No slip or noise in this plant: the odometry integrates exactly what moved it.
    println!(
        "  odometry drift after 60 s: {drift:.2e} m (slip residual {:.1e} m/s)",
        odometry.residual
    );
    Ok(())
}
