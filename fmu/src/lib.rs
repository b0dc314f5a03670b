//! The paper's nonlinear 7-DOF full-car suspension model packaged as an
//! FMI 2.0 Co-Simulation FMU.
//!
//! - [`model`]: the physics, knowing nothing of FMI, with the ISO 8608 road
//!   roughness of [`roughness`];
//! - [`fmi2`]: the FMI 2.0 glue, knowing nothing of the physics;
//! - [`suspension`]: the variable table that joins the two.

#![deny(unsafe_code)]

pub mod fmi2;
pub mod model;
pub mod roughness;
pub mod suspension;

/// The model the FMU's C symbols export.
pub type Exported = suspension::Suspension;
