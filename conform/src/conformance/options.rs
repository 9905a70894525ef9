//! What a conformance run is asked to do: shared by the run ([`super::run`]) and its
//! report ([`super::report`]).

use glam::Vec3;
use phongkit::scene::{Fragment, Lights};

use super::shard::Shard;
use super::verdict::{Kind, Rule};
use crate::backend::Backend;

/// An evaluator of a fragment's unclamped colour, as the `reference` row runs one.
pub type Evaluator = fn(&Lights, &Fragment) -> Vec3;

/// What to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Number of random cases (the catalogue always runs too).
    pub cases: u64,
    /// Seed of the random cases.
    pub seed: u64,
    /// GPU backends to check.
    pub backends: Vec<Backend>,
    /// Which verdict judges the results.
    pub verdict: Kind,
    /// The tolerance rule (the verdict when `verdict` is `Tolerance`; for the catalogue's
    /// lecture values either way).
    pub rule: Rule,
    /// Cases per GPU batch.
    pub batch_size: usize,
    /// Which share of the cases to run (`None`: all of them).
    pub shard: Option<Shard>,
    /// The `reference` row's evaluator: [`Options::REFERENCE`], or a mutant in a test
    /// that plants a bug in the reference's body (its f64 twin shares that body; the
    /// oracle, [`super::oracle`], does not).
    pub reference: Evaluator,
}

impl Options {
    /// The default batch size: 32768 cases (4 MiB of cases, 1 MiB of results).
    pub const DEFAULT_BATCH: usize = 32768;

    /// phongkit's f32 reference, `phongkit::reference::f32::shade_unclamped`.
    pub const REFERENCE: Evaluator = phongkit::reference::f32::shade_unclamped;
}
