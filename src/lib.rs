//! `wmr`: kinematic controllers for any wheeled mobile robot, from a YAML description.
//!
//! This facade re-exports the `no_std` runtime (the types every controller shares, the
//! kinematic plan and its evaluator, the control loop and its safety layer), the
//! derive, and with the `model` feature (default) the run-time description model:
//! robots loaded from their YAML at start-up, evaluated with no allocation per call.
//! The command line (`wmr-cli`: `wmr inspect`, `wmr ik`, `wmr new`, `wmr schema`, ...)
//! reads the same files with the same model.
//!
//! The pages of [`docs`] are the user's reference: the description format
//! ([`docs::description`]), the frames and signs and their ROS and WPILib equivalents
//! ([`docs::conventions`]), and the paper's equations as implemented
//! ([`docs::equations`]).
//!
//! # A tour: describe, derive, run
//!
//! **Describe** the robot: its wheels, where they are in the robot's frame R, how each
//! is mounted. This is `robots/differential_drive.yaml`, a differential drive facing X
//! (`beta: 90`: the axles along Y, so that a positive `phi_dot` rolls forward):
//!
//! ```yaml
//! name: differential_drive
//! angles: degrees
//! wheels:
//!   - {name: left, kind: fixed, position: {x: 0.0, y: 0.25}, beta: 90, radius: 0.1}
//!   - {name: right, kind: fixed, position: {x: 0.0, y: -0.25}, beta: 90, radius: 0.1}
//!   - {name: caster, kind: castor, position: {x: -0.35, y: 0.0}, offset: 0.04, radius: 0.03}
//! ```
//!
//! (`wmr new --template differential NAME` writes such a file, commented, to edit.)
//!
//! **Derive** its controller: at compile time the derive reads the file, classifies the
//! robot (here type 2, the origin of R on the drive axle) and writes each wheel's
//! equation out, with one typed field per wheel. **Run** it: the inverse kinematics
//! alone, then the closed loop (the position control of eq. 5 and the inverse
//! kinematics every step), here on a straight line from 0.1 m beside it, with dead
//! reckoning of the commanded wheels as the posture estimate.
//!
//! ```
//! use wmr::{Controller, DeadReckoning, Line, Posture, Reference, Robot, Velocity, WmrController};
//!
//! #[derive(WmrController)]
//! #[wmr(path = "robots/differential_drive.yaml")] // relative to CARGO_MANIFEST_DIR
//! pub struct DiffDrive;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // 1 m/s forward: both wheels at +1 / r = +10 rad/s.
//! let sensed = DiffDriveSensed::default(); // the castor's angle, from the file
//! let forward = Velocity::new(1.0, 0.0, 0.0);
//! let sol = DiffDrive::inverse(&Posture::new(0.0, 0.0, 0.0), &forward, &sensed)?;
//! assert_eq!((sol.command.left.phi_dot, sol.command.right.phi_dot), (10.0, 10.0));
//!
//! // The closed loop at 100 Hz, error poles at 2 1/s, for 10 s.
//! let line = Line { x0: 0.0, y0: 0.0, heading: 0.0, speed: 0.5, duration: 10.0 };
//! let dt = 0.01;
//! let mut controller = Controller::new(DiffDrive, &[2.0], dt)?;
//! let mut odometry = DeadReckoning::new(Posture::new(0.0, -0.1, 0.0));
//! for k in 0..1000 {
//!     let out = controller.step(&line.sample(k as f64 * dt), &odometry.posture, &[])?;
//!     odometry.update(&DiffDrive, out.wheels, dt)?;
//! }
//! let end = line.sample(10.0);
//! let error = (end.x - odometry.posture.x).hypot(end.y - odometry.posture.y);
//! assert!(error < 1e-3, "{error}");
//!
//! // The same robot loaded at run time (the `model` feature), for the same answers.
//! let model = wmr::model::Model::load("robots/differential_drive.yaml")?;
//! let loaded = model.inverse(&Posture::new(0.0, 0.0, 0.0), &forward, &model.initial_angles())?;
//! assert_eq!(loaded.wheels[0].command.phi_dot(), 10.0);
//! # Ok(())
//! # }
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

pub use wmr_runtime::*;

/// Generates a robot's controller from its description; see [`Robot`].
pub use wmr_derive::WmrController;

/// The run-time description model: parse, validate, classify, plan, evaluate.
#[cfg(feature = "model")]
pub use wmr_model as model;

/// The user documentation: the pages of the repository's `docs/`, checked against the
/// code by its tests (`tests/docs.rs`, `wmr-cli/tests/docs.rs`), each link to another
/// page a link to its module here (the build script rewrites `conventions.md` to
/// `crate::docs::conventions`).
pub mod docs {
    #[doc = include_str!(concat!(env!("OUT_DIR"), "/docs/description.md"))]
    pub mod description {}

    #[doc = include_str!(concat!(env!("OUT_DIR"), "/docs/conventions.md"))]
    pub mod conventions {}

    #[doc = include_str!(concat!(env!("OUT_DIR"), "/docs/equations.md"))]
    pub mod equations {}
}
