//! The road under a car's four wheels, and that road as an FMI 2.0
//! Co-Simulation FMU.
//!
//! - [`profile`]: the road (sine, step, wheelbase delay) on the ISO 8608
//!   roughness of [`roughness`]; pure physics, also the car's built-in road;
//! - [`fmu`]: the variable table that makes it an FMU.

#![deny(unsafe_code)]

pub mod fmu;
pub mod profile;
pub mod roughness;

pub use profile::{Profile, Road};

fmi2_export::export_fmi2!(fmu::RoadFmu);
