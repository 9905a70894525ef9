//! GPU-vs-CPU conformance: cases (random and a named catalogue), verdicts against the f64
//! oracle, the streaming run over every backend, and its report.

pub mod cases;
#[cfg(feature = "gpu")]
mod explain;
#[cfg(feature = "gpu")]
mod options;
pub mod report;
#[cfg(feature = "gpu")]
pub mod run;
pub mod shard;
pub mod verdict;

#[cfg(feature = "gpu")]
pub use explain::{explain, find};
#[cfg(feature = "gpu")]
pub use options::Options;
