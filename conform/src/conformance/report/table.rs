//! The table `phongkit conform` prints.

use std::fmt::Write as _;

use super::Report;
use crate::conformance::verdict::Kind;

impl Report {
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
        if !self.oracle.is_empty() {
            let shared: Vec<String> = self
                .shares_code_with_oracle
                .iter()
                .map(|(row, what)| format!("{row} ({what})"))
                .collect();
            let shared = if shared.is_empty() {
                "none".to_string()
            } else {
                shared.join(", ")
            };
            let _ = writeln!(
                t,
                "oracle: {}; rows sharing its code: {shared}",
                self.oracle
            );
        }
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
        // Wall time against the rows' busy time: where a run's time goes.
        let busy: f64 = self
            .backends
            .values()
            .filter(|s| s.name != super::REFERENCE && s.name != super::CPU_BATCH)
            .map(super::BackendStats::busy_seconds)
            .sum();
        let _ = writeln!(
            t,
            "{} in {:.1} s{memory} (GPU rows busy {busy:.1} s; the threads drawing cases and computing the CPU answers busy {:.1} s in all beside them); reproduce a case with `phongkit conform --seed {} --case CASE`",
            if self.passed { "PASSED" } else { "FAILED" },
            self.seconds,
            self.producer_seconds,
            self.seed
        );
        t
    }
}
