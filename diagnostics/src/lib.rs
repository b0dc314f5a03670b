//! The paper's fault diagnosis (Sections 4-6) driven through any FMI 2.0
//! Co-Simulation FMU: simulate, extract windowed features, cluster and
//! classify, and say when a prediction cannot be trusted.
//!
//! The modules form layers, each using only those above it in this list:
//! - leaves: [`atomic`], [`progress`], [`noise`], [`series`], [`features`],
//!   [`health`], [`labels`], [`evaluate`], [`ml`], [`transmissibility`],
//!   [`population`] (the cars a study draws), [`sensor_check`] (sensor
//!   faults told from suspension faults);
//! - [`cosim`], the co-simulation master, then [`scenario`], all that a run
//!   of the paper is configured by;
//! - [`dataset`], [`exposure`] (the driver's exposure study) and [`model`]
//!   (the diagnosis models);
//! - [`system`], systems of FMUs from SSP archives, on the master of
//!   [`cosim`];
//! - [`paper`], the paper run end to end, [`toolchain`], the car with a
//!   controller in the loop, and [`field`], the diagnosis on any road and
//!   at any speed, with [`sensor_study`], its test of the sensor check,
//!   and [`baseline_study`], its test of each car's own baseline;
//! - [`source`], where a recording to judge comes from (a CSV, an FMU or
//!   a system run) and what its start values say of it;
//! - [`report`] and [`recording`], which render a run and know nothing of
//!   how it was computed, and [`output`], the folder they are written to,
//!   its `report.json` last.

#![forbid(unsafe_code)]

pub mod atomic;
pub mod baseline_study;
pub mod cosim;
pub mod dataset;
pub mod evaluate;
pub mod exposure;
pub mod features;
pub mod feedback_study;
pub mod field;
pub mod health;
pub mod labels;
pub mod ml;
pub mod model;
pub mod noise;
pub mod output;
pub mod paper;
pub mod population;
pub mod progress;
pub mod recording;
pub mod report;
pub mod scenario;
pub mod sensor_check;
pub mod sensor_study;
pub mod series;
pub mod source;
pub mod system;
pub mod toolchain;
pub mod transmissibility;
