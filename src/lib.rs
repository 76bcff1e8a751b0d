//! `wmr`: kinematic controllers for any wheeled mobile robot, from a YAML description.
//!
//! This facade re-exports the `no_std` runtime (the types every controller shares, the
//! kinematic plan and its evaluator, the control loop and its safety layer), the
//! derive, and with the `model` feature (default) the run-time description model:
//! robots loaded from their YAML at start-up, evaluated with no allocation per call.
//! See the README for the description format and the command line (`wmr-cli`).
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

pub use wmr_runtime::*;

/// Generates a robot's controller from its description; see [`Robot`].
pub use wmr_derive::WmrController;

/// The run-time description model: parse, validate, classify, plan, evaluate.
#[cfg(feature = "model")]
pub use wmr_model as model;
