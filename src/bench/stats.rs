//! Timing statistics shared by the benchmarks.

use std::time::Duration;

/// The median of `v` (the upper one of an even count; zero when empty).
pub fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v.get(v.len() / 2).copied().unwrap_or_default()
}
