//! Signals: recorded series, sensor noise, windowed features, spectra and
//! transmissibility, and the check that tells a sensor fault from a
//! suspension fault.

pub mod features;
pub mod noise;
pub mod sensor_check;
pub mod series;
pub mod transmissibility;
