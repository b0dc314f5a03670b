//! The driver's exposure to vibration: ISO 2631-1 at the seat, and the
//! study of how much harm a worn spring does, road by road.

pub mod iso2631;
pub mod plan;
pub mod report;
pub mod study;
