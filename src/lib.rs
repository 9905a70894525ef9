#![warn(missing_docs)]
//! phongkit: Phong lighting written once in WGSL (`wgsl/phong.wgsl`), translated by naga
//! to GLSL, SPIR-V, MSL and HLSL, and checked against a Rust reference evaluator.
//!
//! The flow of the crate follows the folders:
//! - [`WGSL`]: the single source of the lighting functions;
//! - [`scene`]: host-side scene types, scene files and the model's input domain;
//! - [`reference`]: the f32 reference evaluator (mirrors the WGSL) and the f64 oracle;
//! - [`layout`]: byte-exact mirrors of the WGSL structs for GPU buffers.
//!
//! The model is specified in `docs/model.md`.

pub mod atomic;
pub mod bench;
pub mod cli;
pub mod conformance;
pub mod export;
pub mod fuzzing;
pub mod gpu;
pub mod layout;
pub mod reference;
pub mod render;
pub mod scene;
pub mod specialise;
pub mod variant;

/// The WGSL source of the Phong library: structs and pure functions, no bindings and no
/// entry point. Prepend it to a shader (or concatenate it into one) to call
/// `phong_directional`, `phong_point`, `phong_spot`, `phong_saturate` and the rest.
pub const WGSL: &str = include_str!("../wgsl/phong.wgsl");

/// The public names of the library: every struct, field and function that must appear
/// verbatim in each exported target.
pub const PUBLIC_NAMES: &[&str] = &[
    "PhongMaterial",
    "PhongDirectionalLight",
    "PhongPointLight",
    "PhongSpotLight",
    "ambient",
    "diffuse",
    "specular",
    "shininess",
    "direction",
    "color",
    "position",
    "attenuation",
    "cos_inner",
    "cos_outer",
    "phong_safe_normalize",
    "phong_length",
    "phong_pow",
    "phong_ambient",
    "phong_diffuse",
    "phong_specular",
    "phong_attenuation",
    "phong_spot_theta",
    "phong_spot_cone_hard",
    "phong_spot_cone_smooth",
    "phong_spot_factor",
    "phong_directional",
    "phong_point",
    "phong_spot",
    "phong_saturate",
];
