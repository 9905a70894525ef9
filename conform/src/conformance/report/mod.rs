//! A conformance run's JSON report: the whole run or one shard ([`Report`]), its
//! per-backend statistics (`stats`), the merge of shard reports (`merge`) and the printed
//! table (`table`).

mod case_id;
mod merge;
mod stats;
mod table;

use std::collections::BTreeMap;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::options::Options;
use super::shard::Shard;
use super::verdict::Kind;

pub use case_id::CaseId;
pub use merge::MergeError;
pub use stats::{BackendStats, CPU_BATCH, REFERENCE, WORST_KEPT, Worst};

/// The whole run (or one shard of it).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Report {
    /// Random cases of the whole run (the catalogue comes on top).
    pub cases: u64,
    /// Which share of the cases this report holds; absent for a whole run (or a merged
    /// one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// Seed of the random cases.
    pub seed: u64,
    /// Whether every backend passed every case.
    pub passed: bool,
    /// The adapter the GPU backends ran on.
    pub adapter: String,
    /// The verdict: `intervals` or `tolerance`.
    pub verdict: Kind,
    /// The tolerance rule's constants.
    pub tolerance: BTreeMap<String, f64>,
    /// Wall-clock seconds of the whole run (of a merged report: the sum over its shards).
    pub seconds: f64,
    /// Wall-clock seconds the producer threads (one per core: cases, reference, cpu-batch,
    /// oracle, intervals, packing) spent on their batches, summed over the threads, beside
    /// the GPU rows' dispatches (a merged report: the sum over its shards).
    #[serde(default)]
    pub producer_seconds: f64,
    /// Peak resident memory of the process in MiB (Linux `VmHWM`), when known.
    pub peak_memory_mib: Option<f64>,
    /// What both verdicts measure against ([`ORACLE`]).
    #[serde(default)]
    pub oracle: String,
    /// The rows that share code with the oracle, and what they share ([`SHARES_ORACLE`]):
    /// a bug there could pass both the row and the oracle.
    #[serde(default)]
    pub shares_code_with_oracle: BTreeMap<String, String>,
    /// Per backend (and `reference`, the f32 CPU evaluator).
    pub backends: BTreeMap<String, BackendStats>,
}

/// The oracle of every run ([`crate::conformance::oracle`]).
pub const ORACLE: &str = "docs/model.md in f64 (phongkit_conform::conformance::oracle)";

/// The rows that share code with [`ORACLE`], and what they share: none. The `reference`
/// row shares its body with phongkit's f64 twin, which no verdict uses; `cpu-batch`
/// shares `safe_normalize` with the `reference` row; the GPU rows run the WGSL.
pub const SHARES_ORACLE: [(&str, &str); 0] = [];

impl Report {
    pub(super) fn new(
        options: &Options,
        adapter: String,
        stats: Vec<BackendStats>,
        elapsed: Duration,
    ) -> Report {
        Report {
            cases: options.cases,
            shard: options.shard.filter(|s| s.count > 1),
            seed: options.seed,
            passed: stats.iter().all(|s| s.failures == 0),
            adapter,
            verdict: options.verdict,
            tolerance: BTreeMap::from([
                ("atol".to_string(), options.rule.atol),
                ("rtol".to_string(), options.rule.rtol),
                (
                    "rtol_per_shininess".to_string(),
                    options.rule.rtol_per_shininess,
                ),
            ]),
            seconds: elapsed.as_secs_f64(),
            producer_seconds: 0.0,
            peak_memory_mib: peak_memory_mib(),
            oracle: ORACLE.to_string(),
            shares_code_with_oracle: SHARES_ORACLE
                .iter()
                .map(|&(row, what)| (row.to_string(), what.to_string()))
                .collect(),
            backends: stats.into_iter().map(|s| (s.name.clone(), s)).collect(),
        }
    }
}

/// The process's peak resident set size from `/proc/self/status`, in MiB.
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}
