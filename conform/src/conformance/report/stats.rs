//! One backend's statistics over a run: counts, maxima, busy time and the worst cases.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::CaseId;
use crate::conformance::verdict::Verdict;

/// One of the worst cases of a backend.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Worst {
    /// The case (`--case` takes it as is).
    pub case: CaseId,
    /// Error / allowed error.
    pub ratio: f64,
    /// Largest clamped error against the oracle.
    pub abs_error: f64,
    /// Why it failed, if it did.
    pub failure: Option<String>,
}

/// How many worst cases each backend keeps.
pub const WORST_KEPT: usize = 5;

impl Worst {
    /// Worst first: failures, then the larger ratio, then the run's case order.
    fn rank(&self, other: &Worst) -> std::cmp::Ordering {
        (other.failure.is_some(), other.ratio)
            .partial_cmp(&(self.failure.is_some(), self.ratio))
            .unwrap_or(std::cmp::Ordering::Equal)
            .then_with(|| self.case.order(&other.case))
    }
}

/// The row of the f32 reference (the scalar CPU evaluator) in a report.
pub const REFERENCE: &str = "reference";

/// The row of the CPU batch evaluator's lanes (`reference::lanes`, pow in the lanes),
/// judged one case at a time.
pub const CPU_BATCH: &str = "cpu-batch";

/// The statistics of one backend (or of the f32 reference).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BackendStats {
    /// Backend name (the key of [`super::Report::backends`]).
    #[serde(skip)]
    pub name: String,
    /// Cases judged.
    pub cases: u64,
    /// Cases rejected.
    pub failures: u64,
    /// Largest |clamped - oracle|.
    pub max_abs_error_vs_oracle: f64,
    /// Largest |clamped - f32 reference| (0 for the reference itself).
    pub max_abs_error_vs_reference: f64,
    /// Largest error / allowed error (tolerance verdict), or |result - oracle| / interval
    /// half-width (interval verdict): how tight the accepted results sit.
    pub max_ratio: f64,
    /// Cases with some channel whose interval is unbounded (any result legal there).
    pub unbounded_cases: u64,
    /// Cases per second of the backend's own work (dispatch + read-back, or CPU time).
    pub cases_per_second: f64,
    /// The worst cases, worst first.
    pub worst: Vec<Worst>,
    /// Seconds of the backend's own work.
    #[serde(with = "seconds")]
    busy_seconds: Duration,
}

impl BackendStats {
    /// Seconds of the backend's own work (dispatch + read-back, or CPU time).
    pub fn busy_seconds(&self) -> f64 {
        self.busy_seconds.as_secs_f64()
    }
}

/// A duration as seconds in JSON.
mod seconds {
    use std::time::Duration;

    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(d.as_secs_f64())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Duration, D::Error> {
        let x = f64::deserialize(d)?;
        Duration::try_from_secs_f64(x).map_err(serde::de::Error::custom)
    }
}

impl BackendStats {
    /// Empty statistics for `name`.
    pub fn new(name: String) -> Self {
        Self {
            name,
            cases: 0,
            failures: 0,
            max_abs_error_vs_oracle: 0.0,
            max_abs_error_vs_reference: 0.0,
            max_ratio: 0.0,
            unbounded_cases: 0,
            cases_per_second: 0.0,
            worst: Vec::new(),
            busy_seconds: Duration::ZERO,
        }
    }

    /// Adds time spent by the backend.
    pub fn add_time(&mut self, t: Duration) {
        self.busy_seconds += t;
    }

    /// Records the verdict on one case.
    pub fn record(&mut self, id: CaseId, v: &Verdict, vs_reference: f64) {
        self.cases += 1;
        self.failures += u64::from(!v.passed());
        self.unbounded_cases += u64::from(v.unbounded);
        self.max_abs_error_vs_oracle = self.max_abs_error_vs_oracle.max(v.abs_error);
        self.max_abs_error_vs_reference = self.max_abs_error_vs_reference.max(vs_reference);
        self.max_ratio = self.max_ratio.max(v.ratio);
        let w = Worst {
            case: id,
            ratio: v.ratio,
            abs_error: v.abs_error,
            failure: v.failure.clone(),
        };
        let worse_than_kept = self.worst.len() < WORST_KEPT
            || self.worst.last().is_some_and(|last| w.rank(last).is_lt());
        if worse_than_kept {
            self.keep(w);
        }
        self.cases_per_second = self.cases as f64 / self.busy_seconds.as_secs_f64().max(1e-9);
    }

    fn keep(&mut self, w: Worst) {
        self.worst.push(w);
        self.worst.sort_by(Worst::rank);
        self.worst.truncate(WORST_KEPT);
    }

    /// Adds the statistics of another share of the same run's cases.
    pub(super) fn absorb(&mut self, other: &BackendStats) {
        // Saturating: a report read from a file may hold any counts and durations.
        self.cases = self.cases.saturating_add(other.cases);
        self.failures = self.failures.saturating_add(other.failures);
        self.unbounded_cases = self.unbounded_cases.saturating_add(other.unbounded_cases);
        self.max_abs_error_vs_oracle = self
            .max_abs_error_vs_oracle
            .max(other.max_abs_error_vs_oracle);
        self.max_abs_error_vs_reference = self
            .max_abs_error_vs_reference
            .max(other.max_abs_error_vs_reference);
        self.max_ratio = self.max_ratio.max(other.max_ratio);
        self.busy_seconds = self.busy_seconds.saturating_add(other.busy_seconds);
        for w in &other.worst {
            self.keep(w.clone());
        }
        self.cases_per_second = self.cases as f64 / self.busy_seconds.as_secs_f64().max(1e-9);
    }
}
