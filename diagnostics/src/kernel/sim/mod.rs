//! Simulation: the co-simulation master over one FMU, systems of FMUs from
//! SSP archives, and where a recording to judge comes from.

pub mod cosim;
pub mod source;
pub mod system;
