//! Per-backend statistics of a conformance run, its table and its JSON report.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::time::Duration;

use serde::Serialize;

use super::run::Options;
use super::verdict::Verdict;

/// Which case: a named catalogue case or random case `i` of the run's seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum CaseId {
    /// A catalogue case, by name.
    Catalogue(&'static str),
    /// A random case, by index.
    Random(u64),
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
#[derive(Clone, Debug, Serialize)]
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

/// The statistics of one backend (or of the f32 reference).
#[derive(Clone, Debug, Serialize)]
pub struct BackendStats {
    /// Backend name.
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
    #[serde(skip)]
    busy: Duration,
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
            busy: Duration::ZERO,
        }
    }

    /// Adds time spent by the backend.
    pub fn add_time(&mut self, t: Duration) {
        self.busy += t;
    }

    /// Records the verdict on one case.
    pub fn record(&mut self, id: CaseId, v: &Verdict, vs_reference: f64) {
        self.cases += 1;
        self.failures += u64::from(!v.passed());
        self.unbounded_cases += u64::from(v.unbounded);
        self.max_abs_error_vs_oracle = self.max_abs_error_vs_oracle.max(v.abs_error);
        self.max_abs_error_vs_reference = self.max_abs_error_vs_reference.max(vs_reference);
        self.max_ratio = self.max_ratio.max(v.ratio);
        let worse_than_kept =
            self.worst.len() < WORST_KEPT || self.worst.last().is_some_and(|w| v.ratio > w.ratio);
        if worse_than_kept {
            self.worst.push(Worst {
                case: id,
                ratio: v.ratio,
                abs_error: v.abs_error,
                failure: v.failure.clone(),
            });
            self.worst.sort_by(|a, b| {
                (b.failure.is_some(), b.ratio)
                    .partial_cmp(&(a.failure.is_some(), a.ratio))
                    .unwrap_or(std::cmp::Ordering::Equal)
            });
            self.worst.truncate(WORST_KEPT);
        }
        self.cases_per_second = self.cases as f64 / self.busy.as_secs_f64().max(1e-9);
    }
}

/// The whole run.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Random cases (the catalogue comes on top).
    pub cases: u64,
    /// Seed of the random cases.
    pub seed: u64,
    /// Whether every backend passed every case.
    pub passed: bool,
    /// The adapter the GPU backends ran on.
    pub adapter: String,
    /// The verdict: `intervals` or `tolerance`.
    pub verdict: &'static str,
    /// The tolerance rule's constants.
    pub tolerance: BTreeMap<&'static str, f64>,
    /// Wall-clock seconds of the whole run.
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
            seed: options.seed,
            passed: stats.iter().all(|s| s.failures == 0),
            adapter,
            verdict: options.verdict.name(),
            tolerance: BTreeMap::from([
                ("atol", options.rule.atol),
                ("rtol", options.rule.rtol),
                ("rtol_per_shininess", options.rule.rtol_per_shininess),
            ]),
            seconds: elapsed.as_secs_f64(),
            peak_memory_mib: peak_memory_mib(),
            backends: stats.into_iter().map(|s| (s.name.clone(), s)).collect(),
        }
    }

    /// The table printed by `phongkit conform`, with the worst cases of each backend.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let rule = match self.verdict {
            "tolerance" => format!(
                "|err| <= {:e} + ({:e} + {:e} shininess) |oracle|",
                self.tolerance["atol"],
                self.tolerance["rtol"],
                self.tolerance["rtol_per_shininess"]
            ),
            _ => "result inside the WGSL accuracy interval".to_string(),
        };
        let _ = writeln!(
            t,
            "{} random cases + catalogue, seed {}, on {}; verdict {}: {rule}",
            self.cases, self.seed, self.adapter, self.verdict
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

/// The process's peak resident set size from `/proc/self/status`, in MiB.
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}
