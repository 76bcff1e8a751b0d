//! The `wmr` robot description model: read and validate a description, classify the
//! robot (Campion's five types), select the paper's equations for each wheel, and solve
//! the kinematics generically at run time.
//!
//! One model serves the derive (at compile time), the `wmr` command line and the tests.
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
pub mod solver;

pub use classify::Classification;
pub use description::{Description, KindParams, Wheel};
pub use error::{Diagnostic, Errors};
pub use solver::{Solution, WheelReading, WheelSolution};
pub use wmr_runtime::{FkError, IkError, Odometry, Rates};

/// A validated, classified robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// What the file says.
    pub description: Description,
    /// What follows from it.
    pub class: Classification,
}

impl Model {
    /// Parses, validates and classifies a description. `file` names it in diagnostics.
    pub fn parse(file: &str, text: &str) -> Result<Model, Errors> {
        let description = description::parse(file, text)?;
        let class = classify::classify(&description)?;
        Ok(Model { description, class })
    }

    /// With the origin on the fixed axle: the angle in R of the only direction the origin
    /// can move along, the fixed wheels' rolling direction (eq. 11).
    pub fn rolling_direction(&self) -> Option<f64> {
        match (self.class.axle, self.class.constraint_wheel) {
            (wmr_runtime::AxleCase::OnAxle, Some(i)) => {
                Some(self.description.wheels[i].beta + std::f64::consts::FRAC_PI_2)
            }
            _ => None,
        }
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
            }])),
        }
    }
}
