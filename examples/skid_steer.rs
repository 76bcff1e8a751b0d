//! A Husky-class skid-steer base (robots/skid_steer.yaml, the ICR model with
//! icr_factor 1.875) tracking a lemniscate, and the cost of a wrong icr_factor: the same
//! controller on a plant whose treads skid more (true CHI 2.3) or less (1.4).

use wmr::model::Model;
use wmr::{Controller, Lemniscate, Posture, Reference};
use wmr_sim::{Actuators, Plant, run};

#[path = "common/demo.rs"]
mod demo;

fn main() -> Result<(), String> {
    let figure8 = Lemniscate { cx: 0.0, cy: 0.0, size: 2.5, speed: 0.5 };
    let s = figure8.sample(0.0);
    let start = Posture::new(s.x, s.y - 0.1, s.chi);
    let d = demo::Demo {
        robot: "robots/skid_steer.yaml",
        reference: &figure8,
        poles: &[1.0],
        start,
        actuators: Actuators::IDEAL,
        duration: 60.0,
        name: "skid_steer",
    };
    let (model, trace) = demo::demo(&d)?;
    let end = trace.records.last().map_or(0.0, |r| r.t);
    println!(
        "{} (type {}, skid steer, icr_factor {}): lemniscate at 0.5 m/s, peak error {:.3} m, over the last 10 s {:.2e} m",
        model.description.name,
        model.class.robot_type.number(),
        model.class.skid.map_or(1.0, |a| a.icr_factor),
        trace.envelope(0.0, end + 1.0, false),
        trace.envelope(end - 10.0, end + 1.0, false)
    );
    // The controller believes CHI = 1.875; the plant's treads skid otherwise.
    let text = std::fs::read_to_string("robots/skid_steer.yaml").map_err(|e| e.to_string())?;
    for chi in [1.4, 2.3] {
        let plant_model = Model::parse(
            "plant.yaml",
            &text.replace("icr_factor: 1.875", &format!("icr_factor: {chi}")),
        )
        .map_err(|e| e.to_string())?;
        let mut ctrl = Controller::new(&model, &[1.0], 1e-3).map_err(|e| e.to_string())?;
        let mut plant = Plant::new(&plant_model, Actuators::IDEAL, start);
        let t =
            run(&mut ctrl, &mut plant, &figure8, 60.0, 10, |_| {}).map_err(|e| e.to_string())?;
        println!(
            "  plant CHI {chi}: peak error {:.3} m, over the last 10 s {:.3} m (the position loop absorbs the turn-rate error)",
            t.envelope(0.0, end + 1.0, false),
            t.envelope(end - 10.0, end + 1.0, false)
        );
    }
    Ok(())
}
