//! `wmr`: kinematic controllers for any wheeled mobile robot, from a YAML description.
//!
//! This facade re-exports the `no_std` runtime (the types every controller shares) and,
//! with the `cli` feature, the run-time description model that the `wmr` command line
//! uses. See the README for the description format and the command line.
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

pub use wmr_runtime::*;

/// Generates a robot's controller from its description; see [`Robot`].
pub use wmr_derive::WmrController;

/// The run-time description model: parse, validate, classify, solve.
#[cfg(feature = "cli")]
pub use wmr_model as model;

#[cfg(feature = "cli")]
pub mod report;
