//! Which case a row or a worst case is about.

use serde::{Deserialize, Serialize};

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
            Raw::Name(name) => crate::conformance::cases::catalogue()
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
    pub(super) fn order(&self, other: &CaseId) -> std::cmp::Ordering {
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
