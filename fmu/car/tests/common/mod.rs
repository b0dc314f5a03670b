//! What the tests of the car's FMI interface share.

#[allow(dead_code)] // not every test binary drives a solver
pub mod rk4;

use fmu_export::Variables;
use suspension::suspension::Suspension;

/// The value reference of the variable `name`.
pub fn vr(name: &str) -> u32 {
    Suspension::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}
