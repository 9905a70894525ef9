//! Shards of a conformance run: `phongkit conform --shard K/N` runs a deterministic share
//! of the cases, and [`super::report::Report::merge`] combines the shard reports into the
//! report of the unsharded run.

use std::ops::Range;

use serde::{Deserialize, Serialize};

/// Shard `index` of `count` (1 <= index <= count). Shard K of N runs the random cases
/// `[total (K-1) / N, total K / N)` and, for K = 1, the catalogue: every case of the
/// unsharded run exactly once, whatever N.
/// A report's `shard` is checked as `--shard` is: `{"index": 0, ...}` is refused when the
/// report is read, so no later step can index out of range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "RawShard")]
pub struct Shard {
    /// Which shard, from 1.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

/// A shard as written in a report, before [`Shard::new`] checks it.
#[derive(Deserialize)]
struct RawShard {
    index: u64,
    count: u64,
}

impl TryFrom<RawShard> for Shard {
    type Error = ShardParseError;

    fn try_from(raw: RawShard) -> Result<Shard, ShardParseError> {
        Shard::new(raw.index, raw.count)
    }
}

/// A `--shard` argument that is not `K/N` with 1 <= K <= N.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0:?}: expected K/N with 1 <= K <= N, e.g. 3/8")]
pub struct ShardParseError(String);

impl std::str::FromStr for Shard {
    type Err = ShardParseError;

    fn from_str(s: &str) -> Result<Shard, ShardParseError> {
        let err = || ShardParseError(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(err)?;
        let (index, count) = (
            k.trim().parse().map_err(|_| err())?,
            n.trim().parse().map_err(|_| err())?,
        );
        Shard::new(index, count).map_err(|_| err())
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// ```
/// use phongkit_conform::conformance::shard::Shard;
///
/// let shard: Shard = "2/3".parse().unwrap();
/// assert_eq!(shard.range(10), 3..6);
/// assert!(!shard.has_catalogue());
/// assert!("4/3".parse::<Shard>().is_err());
/// ```
impl Shard {
    /// The whole run as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`, refused unless 1 <= index <= count.
    pub fn new(index: u64, count: u64) -> Result<Shard, ShardParseError> {
        if index == 0 || index > count {
            return Err(ShardParseError(format!("{index}/{count}")));
        }
        Ok(Shard { index, count })
    }

    /// The random case indices of this shard of a run of `total` random cases.
    pub fn range(self, total: u64) -> Range<u64> {
        let at = |k: u64| (u128::from(total) * u128::from(k) / u128::from(self.count)) as u64;
        at(self.index - 1)..at(self.index)
    }

    /// Whether this shard runs the catalogue (the first does).
    pub fn has_catalogue(self) -> bool {
        self.index == 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_case_once_for_any_count() {
        for total in [0u64, 1, 7, 100, 1_000_003, u64::MAX] {
            for count in [1u64, 2, 3, 7, 64, 1000] {
                let mut next = 0;
                for index in 1..=count {
                    let r = Shard { index, count }.range(total);
                    assert_eq!(r.start, next, "total {total}, shard {index}/{count}");
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
    }

    #[test]
    fn parses_k_of_n_and_rejects_the_rest() {
        assert_eq!("3/8".parse(), Ok(Shard { index: 3, count: 8 }));
        for bad in ["0/4", "5/4", "1", "a/b", "1/0", "-1/4", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
