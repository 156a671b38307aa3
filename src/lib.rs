#![doc = include_str!("../README.md")]
//!
//! ## Crate structure
//!
//! Simulation core of the ELS neuroadaptive-control playground: the paper's
//! two-link arm under five control schemes, with traces and Table 1 metrics.
//!
//! Data flows one way: a [`Scenario`] builds the plant, disturbance and actuator
//! ([`model`]) and one scheme's controller ([`control`]); [`sim`] closes the loop
//! into one ODE, integrates it and returns a [`Run`]; [`report`] and [`plot`] turn
//! runs into tables, CSV and charts. Nothing here touches files or JS except the
//! boundary module `wasm`.

pub mod catalog;
pub mod claims;
pub mod control;
pub mod ensemble;
pub mod lesson;
pub mod model;
pub mod plot;
pub mod rates;
pub mod report;
pub mod scale;
pub mod scenario;
pub mod scheme;
pub mod sim;
pub mod sweep;
pub mod text;

pub use scenario::{Scenario, ScenarioError};
pub use scheme::Scheme;
pub use sim::{simulate, simulate_watched, simulate_with, Run, Status, Watch};
#[cfg(target_arch = "wasm32")]
pub mod wasm;
