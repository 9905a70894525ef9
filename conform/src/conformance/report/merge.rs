//! Shard reports merged into the report of the unsharded run.

use super::{Report, Shard};

impl Report {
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
                    m.producer_seconds += r.producer_seconds;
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
