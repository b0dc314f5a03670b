//! The paper's fault diagnosis (Sections 4-6), and the studies beyond it,
//! driven through any FMI 2.0 Co-Simulation FMU: simulate, extract features,
//! cluster and classify, and say when a prediction cannot be trusted.
//!
//! One folder per study over a shared kernel; arrows run from the studies
//! to the kernel, never back, and no module imports one that imports it:
//! - [`kernel`]: signals, the learning stages, the co-simulation master,
//!   configuration and the output folder; it names no study;
//! - [`exposure`]: ISO 2631-1 at the seat, and the driver's exposure study;
//! - [`paper`]: the paper's run, end to end (Tables 2-5);
//! - [`field`]: the diagnosis on any road, at any speed, on a population of
//!   cars, with each car's own baseline and the sensor check;
//! - [`toolchain`]: the car with a road and a controller FMU in the loop.
//!
//! What a study computes is data; its `report` renders it as markdown, and
//! the `diagnostics-rerun` crate draws it.

#![forbid(unsafe_code)]

pub mod exposure;
pub mod field;
pub mod kernel;
pub mod paper;
pub mod toolchain;
