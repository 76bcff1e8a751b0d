//! What runs around a `wmr` controller on a desk rather than on a robot (std): a plant
//! with low-level dynamics and sensor noise ([`sim`]), Table 4 executable and its
//! planned stops ([`analysis`]), stability sweeps, and the run's summary, CSV and SVG
//! ([`report`]). Generic over [`wmr_runtime::Kinematics`]: derived controllers and
//! plans loaded at run time alike.
#![deny(missing_docs)]

pub mod analysis;
pub mod calibrate;
pub mod report;
pub mod sim;
pub mod spec;

pub use sim::{
    Actuators, DriveDynamics, EnvelopeFit, Noise, Plant, Rng, SteerDynamics, Threshold, Trace,
    Verdict, run, sweep,
};
