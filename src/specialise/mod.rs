//! Scene specialisation: a scene's [`SceneFeatures`], the scene shader generated for
//! them ([`scene_wgsl`]), and the CPU plan that does the same work ([`ScenePlan`]).

pub mod batch;
mod bindings;
mod counts;
mod error;
mod features;
mod generate;
mod plan;
pub mod range;

pub use batch::{shade_batch, shade_batch_on};
pub use bindings::{
    BindingData, light_bindings, material_binding, range_bindings, transform_binding,
};
pub use counts::PipelineCounts;
pub use error::SpecialiseError;
pub use features::{LightCount, SceneFeatures, SpotEdge, generic_limits};
pub use generate::{
    COUNT_OVERRIDES, COUNTS_BINDING, RUNTIME_COUNT, Stage, WORKGROUP_SIZE, array_len,
    counts_in_storage, is_storage, lights_in_one_block, scene_wgsl,
};
pub use plan::ScenePlan;
