#![warn(missing_docs)]
//! phongkit: Phong lighting written once in WGSL (`wgsl/phong.wgsl`), translated by naga
//! to GLSL, SPIR-V, MSL and HLSL, and checked against a Rust reference evaluator.
//!
//! The modules follow the flow, from the WGSL source to its checks:
//!
//! | module | what | feature |
//! |---|---|---|
//! | [`WGSL`], [`variant`] | the library's WGSL source and its variants | default |
//! | [`scene`] | scene types, scene files (JSON, TOML), the model's input domain | default |
//! | [`export`] | naga translation to every target; the committed GLSL includes; scene shaders | default |
//! | [`specialise`] | what a scene has, the scene shader for it (and the pipeline constants that fix its light counts), host buffers, the CPU plan and batch evaluator | default |
//! | [`mod@reference`] | the f32 reference (mirrors the WGSL), the f64 oracle, the interval evaluator | default |
//! | [`layout`] | byte-exact `#[repr(C)]` mirrors of the WGSL structs | default |
//! | `compose` | the library as a naga_oil composable module (`#import phongkit::phong::...`) | `naga_oil` |
//! | `wesl_package` | the library as a WESL package (`import phongkit::phong::...`) | `wesl` |
//!
//! The GPU half (a wgpu conformance runner and scene kernels on the caller's device, raw
//! OpenGL, conformance reports, benchmarks and the `phongkit` command) is the crate
//! `phongkit-conform` (conform/ in the repository).
//!
//! The default features are none: a dependent that takes the shader text or the export
//! compiles no wgpu and no command-line crates. The model is specified in
//! `docs/model.md`.
//!
//! Prepend [`WGSL`] to a shader of your own; every library name starts with `phong_` or
//! `Phong`:
//!
//! ```
//! let user = r#"
//! @fragment
//! fn fs_main(@location(0) world: vec3f, @location(1) normal: vec3f) -> @location(0) vec4f {
//!     let m = PhongMaterial(vec3f(0.1), vec3f(0.2, 0.35, 0.9), vec3f(0.9), 48.0);
//!     let sun = PhongDirectionalLight(vec3f(-1.0, -1.0, -1.5), vec3f(0.9), vec3f(1.0));
//!     let c = phong_ambient(vec3f(0.15), m) + phong_directional(sun, m, normal, vec3f(0.0, 0.0, 5.0) - world);
//!     return vec4f(phong_saturate(c), 1.0);
//! }"#;
//! let source = format!("{}\n{user}", phongkit::WGSL);
//! let module = naga::front::wgsl::parse_str(&source).unwrap();
//! naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
//!     .validate(&module)
//!     .unwrap();
//! ```

#[cfg(feature = "naga_oil")]
pub mod compose;
pub mod export;
pub mod layout;
pub mod reference;
pub mod scene;
pub mod specialise;
pub mod variant;
#[cfg(feature = "wesl")]
pub mod wesl_package;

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
