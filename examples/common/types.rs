//! Shared by the per-type examples: a circle or lemniscate from a small offset, ideal
//! low level, and a report of each referenced error's decay against its pole.

use crate::demo::{Demo, demo};
use wmr::{Posture, Reference};
use wmr_sim::sim::Actuators;

/// Runs `robot` on `reference` from `offset` (added to the reference's first posture,
/// with `heading` the robot's initial theta) and prints the decay rates.
pub fn track(
    robot: &str,
    reference: &dyn Reference<f64>,
    poles: &[f64],
    heading: f64,
    name: &str,
) -> Result<(), String> {
    let s = reference.sample(0.0);
    let d = Demo {
        robot,
        reference,
        poles,
        start: Posture::new(s.x + 0.1, s.y - 0.05, heading),
        actuators: Actuators::IDEAL,
        duration: reference.duration().min(60.0),
        name,
    };
    let (model, trace) = demo(&d)?;
    println!(
        "{} (type {}, {}): {}",
        model.description.name,
        model.class.robot_type.number(),
        match model.class.axle {
            wmr::AxleCase::OnAxle => "origin on the fixed axle: heading loop",
            wmr::AxleCase::OffAxle => "origin off the fixed axle: omega from eq. 12",
            wmr::AxleCase::NoFixedWheel => "full maneuverability",
        },
        model.plan.tracking
    );
    if model.class.axle == wmr::AxleCase::OnAxle {
        // The heading loop is not eq. (6): its errors converge, at no single rate.
        let end = trace.records.last().map_or(0.0, |r| r.t);
        println!(
            "  converges: peak error {:.3} m, over the last 5 s {:.1e} m",
            trace.envelope(0.0, end + 1.0, false),
            trace.envelope(end - 5.0, end + 1.0, false)
        );
        return Ok(());
    }
    for (k, c) in model.plan.tracking.references().iter().enumerate() {
        let pole = poles.get(k).or(poles.first()).copied().unwrap_or(f64::NAN);
        match trace.fitted_decay(k, 1e-3) {
            Some(r) => {
                println!("  e_{c}: decays at {r:.4} 1/s (pole {pole}), final {:.1e}", trace.last(k))
            }
            None => println!(
                "  e_{c}: stays below 1 mm (peak {:.1e}), final {:.1e}",
                trace.peak(k, 0.0),
                trace.last(k)
            ),
        }
    }
    Ok(())
}
