//! The `wmr` robot description model: read and validate a description, classify the
//! robot (Campion's five types), and make its kinematic plan: every wheel's equation,
//! decided once (`wmr_runtime::plan`). The loaded [`Model`] evaluates that plan at run
//! time (no allocation per call), implements `wmr_runtime::Kinematics`, and is what the
//! derive prints, so that both accept and reject the same files with the same messages.
//!
//! ```
//! let text = "name: diff\nwheels:\n  - {name: left, kind: fixed, position: {x: 0, y: 0.2}, beta: 1.5707963267948966, radius: 0.1}\n  - {name: right, kind: fixed, position: {x: 0, y: -0.2}, beta: 1.5707963267948966, radius: 0.1}\n";
//! let model = wmr_model::Model::parse("diff.yaml", text).unwrap();
//! assert_eq!(model.class.robot_type.number(), 2);
//! ```
#![deny(missing_docs)]

pub mod classify;
pub mod constraints;
pub mod description;
pub mod error;
pub mod locate;
pub mod plan;
mod solution;

pub use classify::Classification;
pub use description::{Description, KindParams, Wheel};
pub use error::{Diagnostic, Errors};
pub use solution::{Solution, WheelSolution};
pub use wmr_runtime::{FkError, IkError, Odometry, Plan, Rates, WheelReading};

/// A validated, classified robot and its plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// What the file says.
    pub description: Description,
    /// What follows from it.
    pub class: Classification,
    /// How each wheel's motion follows from the robot's: what every consumer evaluates
    /// or prints.
    pub plan: Box<Plan>,
}

impl Model {
    /// Parses, validates, classifies and plans a description. `file` names it in
    /// diagnostics.
    pub fn parse(file: &str, text: &str) -> Result<Model, Errors> {
        Model::from_description(description::parse(file, text)?)
    }

    /// Classifies and plans a description (one parsed and then edited: a calibrated
    /// scale, other deviations); the parser's rules are the caller's to keep.
    pub fn from_description(description: Description) -> Result<Model, Errors> {
        let class = classify::classify(&description)?;
        let plan = Box::new(plan::plan(&description, &class));
        Ok(Model { description, class, plan })
    }

    /// Reads a file and parses it; the path as given names it in diagnostics.
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Model, Errors> {
        let path = path.as_ref();
        let file = path.display().to_string();
        match std::fs::read_to_string(path) {
            Ok(text) => Model::parse(&file, &text),
            Err(e) => Err(Errors(vec![Diagnostic {
                file,
                line: 0,
                column: 0,
                subject: None,
                message: format!("cannot read the description: {e}"),
                source_line: String::new(),
                note: None,
            }])),
        }
    }

    /// With the origin on the fixed axle: the angle in R of the only direction the origin
    /// can move along, the fixed wheels' rolling direction (eq. 11).
    pub fn rolling_direction(&self) -> Option<f64> {
        self.plan.rolling_direction
    }
}
