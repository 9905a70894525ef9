//! Per-backend statistics of a conformance run, its table and its JSON report.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::options::Options;
use super::shard::Shard;
use super::verdict::{Kind, Verdict};

/// Which case: a named catalogue case or random case `i` of the run's seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum CaseId {
    /// A catalogue case, by name.
    Catalogue(&'static str),
    /// A random case, by index.
    Random(u64),
}

impl<'de> Deserialize<'de> for CaseId {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<CaseId, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Index(u64),
            Name(String),
        }
        match Raw::deserialize(d)? {
            Raw::Index(i) => Ok(CaseId::Random(i)),
            Raw::Name(name) => super::cases::catalogue()
                .into_iter()
                .find(|c| c.name == name)
                .map(|c| CaseId::Catalogue(c.name))
                .ok_or_else(|| {
                    serde::de::Error::custom(format!("{name:?} is not a catalogue case"))
                }),
        }
    }
}

impl CaseId {
    /// The run's order of cases: the catalogue (by name) before the random cases (by
    /// index). Breaks ties between equally bad cases, so a merged report keeps the same
    /// worst cases as the unsharded run.
    fn order(&self, other: &CaseId) -> std::cmp::Ordering {
        match (self, other) {
            (CaseId::Catalogue(a), CaseId::Catalogue(b)) => a.cmp(b),
            (CaseId::Catalogue(_), CaseId::Random(_)) => std::cmp::Ordering::Less,
            (CaseId::Random(_), CaseId::Catalogue(_)) => std::cmp::Ordering::Greater,
            (CaseId::Random(a), CaseId::Random(b)) => a.cmp(b),
        }
    }
}

impl std::fmt::Display for CaseId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CaseId::Catalogue(name) => f.write_str(name),
            CaseId::Random(i) => write!(f, "{i}"),
        }
    }
}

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
    /// Backend name (the key of [`Report::backends`]).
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
    fn absorb(&mut self, other: &BackendStats) {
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
    /// Peak resident memory of the process in MiB (Linux `VmHWM`), when known.
    pub peak_memory_mib: Option<f64>,
    /// Per backend (and `reference`, the f32 CPU evaluator).
    pub backends: BTreeMap<String, BackendStats>,
}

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
            peak_memory_mib: peak_memory_mib(),
            backends: stats.into_iter().map(|s| (s.name.clone(), s)).collect(),
        }
    }

    /// Combines the reports of every shard of one run into the report of the unsharded
    /// run: the same cases, failures, maxima and worst cases (`seconds`, the backends'
    /// busy time and `cases_per_second` are sums and rates over the shards; the peak
    /// memory is the largest). The shards must be of one run (seed, case count, verdict,
    /// tolerance, backends, shard count) and each present exactly once.
    pub fn merge(reports: &[Report]) -> Result<Report, MergeError> {
        let first = reports.first().ok_or(MergeError::Empty)?;
        let count = first.shard.map_or(1, |s| s.count);
        let mut seen = vec![false; usize::try_from(count).unwrap_or(usize::MAX).min(1 << 20)];
        if seen.len() as u64 != count {
            return Err(MergeError::Mismatch {
                report: 1,
                field: "shard",
            });
        }
        let mut merged: Option<Report> = None;
        for (i, r) in reports.iter().enumerate() {
            let report = i + 1;
            let shard = r.shard.unwrap_or(Shard::WHOLE);
            let same = [
                ("shard", shard.count == count),
                ("seed", r.seed == first.seed),
                ("cases", r.cases == first.cases),
                ("verdict", r.verdict == first.verdict),
                ("tolerance", r.tolerance == first.tolerance),
                ("backends", r.backends.keys().eq(first.backends.keys())),
            ];
            if let Some((field, _)) = same.iter().find(|(_, ok)| !ok) {
                return Err(MergeError::Mismatch { report, field });
            }
            let slot = &mut seen[(shard.index - 1) as usize];
            if *slot {
                return Err(MergeError::Duplicate { report, shard });
            }
            *slot = true;
            match &mut merged {
                None => {
                    merged = Some(Report {
                        shard: None,
                        ..r.clone()
                    })
                }
                Some(m) => {
                    m.passed &= r.passed;
                    m.seconds += r.seconds;
                    m.peak_memory_mib = match (m.peak_memory_mib, r.peak_memory_mib) {
                        (Some(a), Some(b)) => Some(a.max(b)),
                        (a, b) => a.or(b),
                    };
                    if !m.adapter.split(" + ").any(|a| a == r.adapter) {
                        m.adapter = format!("{} + {}", m.adapter, r.adapter);
                    }
                    for (name, s) in &r.backends {
                        if let Some(t) = m.backends.get_mut(name) {
                            t.absorb(s);
                        }
                    }
                }
            }
        }
        if let Some(missing) = seen.iter().position(|s| !s) {
            return Err(MergeError::Missing(Shard {
                index: missing as u64 + 1,
                count,
            }));
        }
        let mut m = merged.ok_or(MergeError::Empty)?;
        for (name, s) in &mut m.backends {
            s.name = name.clone();
        }
        Ok(m)
    }

    /// The table printed by `phongkit conform`, with the worst cases of each backend.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let rule = match self.verdict {
            Kind::Tolerance => {
                // A report read from a file may lack a key: say so rather than panic.
                let term = |key: &str| {
                    self.tolerance
                        .get(key)
                        .map_or_else(|| format!("({key} missing)"), |v| format!("{v:e}"))
                };
                format!(
                    "|err| <= {} + ({} + {} shininess) |oracle|",
                    term("atol"),
                    term("rtol"),
                    term("rtol_per_shininess")
                )
            }
            Kind::Intervals => "result inside the WGSL accuracy interval".to_string(),
        };
        let shard = self.shard.map_or(String::new(), |s| {
            let r = s.range(self.cases);
            format!(" (shard {s}: {} of them)", r.end - r.start)
        });
        let _ = writeln!(
            t,
            "{} random cases{shard} + catalogue, seed {}, on {}; verdict {}: {rule}",
            self.cases,
            self.seed,
            self.adapter,
            self.verdict.name()
        );
        let _ = writeln!(
            t,
            "{:<10} {:>10} {:>14} {:>14} {:>10} {:>10} {:>9} {:>12}",
            "backend",
            "cases",
            "max|err| orcl",
            "max|err| ref",
            "max ratio",
            "unbounded",
            "failures",
            "cases/s"
        );
        for s in self.backends.values() {
            let _ = writeln!(
                t,
                "{:<10} {:>10} {:>14.3e} {:>14.3e} {:>10.3} {:>10} {:>9} {:>12.0}",
                s.name,
                s.cases,
                s.max_abs_error_vs_oracle,
                s.max_abs_error_vs_reference,
                s.max_ratio,
                s.unbounded_cases,
                s.failures,
                s.cases_per_second
            );
        }
        for s in self.backends.values() {
            let worst: Vec<String> = s
                .worst
                .iter()
                .map(|w| match &w.failure {
                    Some(f) => format!("{} (ratio {:.3}, FAILED: {f})", w.case, w.ratio),
                    None => format!("{} (ratio {:.3})", w.case, w.ratio),
                })
                .collect();
            let _ = writeln!(t, "worst {}: {}", s.name, worst.join(", "));
        }
        let memory = self
            .peak_memory_mib
            .map_or(String::new(), |m| format!(", peak memory {m:.0} MiB"));
        let _ = writeln!(
            t,
            "{} in {:.1} s{memory}; reproduce a case with `phongkit conform --seed {} --case CASE`",
            if self.passed { "PASSED" } else { "FAILED" },
            self.seconds,
            self.seed
        );
        t
    }
}

/// Why shard reports cannot be merged. Reports are counted from 1 in the order given, so
/// a caller can name the file (`phongkit conform merge` does).
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// No report was given.
    #[error("no report to merge")]
    Empty,
    /// Report `report` (from 1) is of another run.
    #[error("report {report} is of another run: its {field} differs from the first report's")]
    Mismatch {
        /// Which report, from 1.
        report: usize,
        /// The field that differs.
        field: &'static str,
    },
    /// Report `report` repeats a shard.
    #[error("report {report} repeats shard {shard}")]
    Duplicate {
        /// Which report, from 1.
        report: usize,
        /// The repeated shard.
        shard: Shard,
    },
    /// A shard is missing.
    #[error("shard {0} is missing")]
    Missing(Shard),
}

/// The process's peak resident set size from `/proc/self/status`, in MiB.
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}
