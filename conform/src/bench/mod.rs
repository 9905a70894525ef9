//! Benchmark harnesses, above the domain code: `phongkit bench specialisation`
//! ([`specialisation`]), `phongkit bench variants` ([`variants`]), `phongkit bench cpu`
//! ([`cpu`]) and `phongkit stress`
//! ([`stress`]), their workloads ([`scenes`]) and shared statistics ([`stats`]).

pub mod cpu;
pub mod layouts;
pub mod peak;
pub mod scenes;
pub mod specialisation;
pub mod stats;
pub mod stress;
pub mod variants;
