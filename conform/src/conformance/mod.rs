//! GPU-vs-CPU conformance: cases (random and a named catalogue), verdicts against the f64
//! oracle, the streaming run over every backend, and its report.

pub mod cases;
mod explain;
mod options;
pub mod oracle;
pub mod report;
pub mod run;
pub mod shard;
pub mod verdict;

pub use explain::{explain, find};
pub use options::{Evaluator, Options};
