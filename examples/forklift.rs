//! The paper's forklift (section V): its classification, and the kinematic loop of
//! Fig. 3 on the Fig. 7 reference (a polyline with a corner), with the position control
//! (5), a = 2 1/s, an ideal low level and a null initial posture, solved by the generic
//! model. Prints the tracking errors, which decay as exp(-a t) until the corner, and
//! the steering angle's step at the corner that Table 4 predicts.

use wmr::model::Model;
use wmr::{Posture, Velocity};

/// The reference: along +X at 0.5 m/s from (0, 1) for 6 s, then along +Y.
fn reference(t: f64) -> ([f64; 2], [f64; 2]) {
    let speed = 0.5;
    let corner = 6.0;
    if t < corner {
        ([speed * t, 1.0], [speed, 0.0])
    } else {
        ([speed * corner, 1.0 + speed * (t - corner)], [0.0, speed])
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/forklift.yaml");
    let model = Model::load(path)?;
    let c = &model.class;
    println!(
        "{}: type {} (m = {}, s = {}), references {:?}, condition: {}",
        model.description.name,
        c.robot_type.number(),
        c.robot_type.mobility(),
        c.robot_type.steerability(),
        c.references,
        c.reference_condition
    );

    let (a, dt) = (2.0, 0.001);
    let mut p = Posture::new(0.0, 0.0, 0.0);
    let mut angles = model.initial_angles();
    let mut last_beta = angles[2];
    println!("\n   t [s]   e_x [m]   e_y [m]   beta3 [rad]   phi3 [rad/s]");
    for k in 0..=12_000 {
        let t = k as f64 * dt;
        let (pr, vr) = reference(t);
        let (ex, ey) = (pr[0] - p.x, pr[1] - p.y);
        // Position control, eq. (5): pdot_control = pdot_ref + A_c (p_ref - p).
        let v = Velocity::linear(vr[0] + a * ex, vr[1] + a * ey);
        let sol = model.inverse(&p, &v, &angles).map_err(|e| e.to_string())?;
        let steer = &sol.wheels[2];
        let beta = steer.command.beta().unwrap_or(last_beta);
        if (beta - last_beta).abs() > 0.5 {
            println!("  {t:6.3}  steering angle steps by {:+.3} rad", beta - last_beta);
        }
        if k % 1000 == 0 {
            println!(
                "  {t:6.3}  {ex:8.5}  {ey:8.5}  {beta:12.5}  {:13.5}",
                steer.command.phi_dot()
            );
        }
        last_beta = beta;
        angles[2] = beta;
        // Ideal low level: the robot moves exactly at the commanded velocity.
        let w = sol.velocity;
        p = Posture::new(p.x + w.vx * dt, p.y + w.vy * dt, p.theta + w.omega * dt);
    }
    Ok(())
}
