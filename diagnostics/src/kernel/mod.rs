//! What every study uses, naming none of them.

pub mod atomic;
pub mod config;
pub mod markdown;
pub mod ml;
pub mod model_file;
pub mod output;
pub mod progress;
pub mod recording;
pub mod signal;
pub mod sim;
