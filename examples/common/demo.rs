//! What the examples share: a closed-loop demonstration on a catalogue robot, with its
//! plots written under `target/plots/` of the repository.
#![allow(dead_code)]

use wmr::Reference;
use wmr::model::Model;
use wmr_sim::{Actuators, Plant, Trace};

/// A closed-loop demonstration: what the examples run.
pub struct Demo<'a> {
    /// The description, relative to the repository root.
    pub robot: &'a str,
    /// The reference.
    pub reference: &'a dyn Reference<f64>,
    /// The poles (1/s).
    pub poles: &'a [f64],
    /// Initial posture.
    pub start: wmr::Posture,
    /// Low-level loops.
    pub actuators: Actuators,
    /// Simulated time (s).
    pub duration: f64,
    /// Name of the SVG (without extension), written under `target/plots/`.
    pub name: &'a str,
}

/// Where demonstrations write their plots: `target/plots/` of the repository.
pub fn plot_path(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("plots");
    let _ = std::fs::create_dir_all(&dir);
    dir.join(format!("{name}.svg"))
}

/// Runs a demonstration at 1 kHz, writes its SVG and returns the model and trace.
pub fn demo(d: &Demo) -> Result<(Model, Trace), String> {
    demo_on(d, None)
}

/// The paper's forklift actuated as its section V.A asks and V.C simulates: the
/// steering angle and the steering wheel's rotation only (the catalogue description
/// drives the fixed wheels too, each through its own loop).
pub fn paper_forklift() -> Result<Model, String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/forklift.yaml");
    let text = std::fs::read_to_string(&path).map_err(|e| e.to_string())?;
    let freed = text.replace(
        "    beta: 0\n    radius: 0.229\n",
        "    beta: 0\n    radius: 0.229\n    driven: false\n",
    );
    Model::parse("forklift_paper.yaml", &freed).map_err(|e| e.to_string())
}

/// [`demo`] with another plant of the same wheels (`None`: the robot's own).
pub fn demo_on(d: &Demo, plant: Option<&Model>) -> Result<(Model, Trace), String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(d.robot);
    let model = Model::load(&path).map_err(|e| e.to_string())?;
    let mut ctrl = wmr::Controller::new(&model, d.poles, 1e-3).map_err(|e| e.to_string())?;
    let mut plant = Plant::new(plant.unwrap_or(&model), d.actuators, d.start);
    let trace = wmr_sim::run(&mut ctrl, &mut plant, d.reference, d.duration, 10, |_| {})
        .map_err(|e| e.to_string())?;
    let svg_path = plot_path(d.name);
    wmr_sim::report::svg(
        &model,
        &trace,
        &format!("{}: {}", model.description.name, d.name),
        &svg_path.to_string_lossy(),
    )?;
    println!("plots: {}", svg_path.display());
    Ok((model, trace))
}
