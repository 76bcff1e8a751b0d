//! URDF in, wmr description out; nav2 and ros2_control parameters out of a wmr model
//! (issue 15).
//!
//! - [`import`] reads a plain URDF (xacro expanded) and writes a wmr robot description
//!   (YAML, format 1.1, `docs/description.md`).
//! - [`nav2`] writes the nav2 parameters of the robot's motion model and bounds.
//! - [`ros2_control`] writes the parameters of the ros2_controllers controller that has
//!   the robot's geometry, or says that none has.
#![deny(missing_docs)]

mod emit;
mod error;
mod import;
mod math;
mod urdf;

pub use error::{ExportError, ImportError};
pub use import::{
    AXIS_TOLERANCE, CENTRED_TOLERANCE, DEFAULT_ROLLER_FRACTION, Import, ImportOptions, import,
};
pub use nav2::{MotionModel, Nav2Bounds, nav2, nav2_bounds};
pub use ros2_control::ros2_control;

mod joints;
mod nav2;
mod ros2_control;
mod rows;
