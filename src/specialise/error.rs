//! What the specialisation layer refuses.

use super::features::{LightCount, SpotEdge};

/// Why lights or buffers do not fit a scene shader's features or a batch.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpecialiseError {
    /// A light type has more (or, for an exact count, other) lights than the shader takes.
    #[error("{lights} {kind} lights, the shader takes {takes:?}")]
    LightCount {
        /// `directional`, `point` or `spot`.
        kind: &'static str,
        /// How many the scene has.
        lights: usize,
        /// What the features take.
        takes: LightCount,
    },
    /// A spot light's edge is one the shader does not handle.
    #[error("spot light {index} has an edge the shader ({handles:?}) does not handle")]
    SpotEdge {
        /// Which spot light.
        index: usize,
        /// The edges the features handle.
        handles: SpotEdge,
    },
    /// An output buffer's length is not the number of fragments.
    #[error("out: {colours} colours for {fragments} fragments")]
    OutputLength {
        /// The output's length.
        colours: usize,
        /// The number of fragments.
        fragments: usize,
    },
}
