//! The road under a car's four wheels, and that road as an FMI 2.0
//! Co-Simulation FMU.
//!
//! - [`profile`]: the road (sine, step, wheelbase delay) on the ISO 8608
//!   roughness of [`roughness`]; pure physics, also the car's built-in road;
//! - [`travel`]: where the car is along the road as its speed changes;
//! - [`fmu`]: the variable table that makes it an FMU.

#![deny(unsafe_code)]

pub mod fmu;
pub mod profile;
pub mod roughness;
pub mod travel;

pub use profile::{Profile, Reader, Road};
pub use travel::Travel;

fmu_export::export_fmi2!(fmu::RoadFmu);
