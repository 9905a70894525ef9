//! Benchmark harnesses, above the domain code: `phongkit bench specialisation`
//! ([`specialisation`]), `phongkit bench variants` ([`variants`]) and `phongkit stress`
//! ([`stress`]), their workloads ([`scenes`]) and shared statistics ([`stats`]).

pub mod scenes;
pub mod specialisation;
pub mod stats;
pub mod stress;
pub mod variants;
