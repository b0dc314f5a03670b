//! The car in a tool chain: a road FMU and a skyhook controller FMU wired
//! to it in SSP systems, the ride with and without the controller, and the
//! paper model's diagnosis of each.

pub mod report;
pub mod study;
