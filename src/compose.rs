//! The library as a [naga_oil](https://docs.rs/naga_oil) composable module (feature
//! `naga_oil`), for renderers that compose shaders with `#import` (Bevy and others):
//!
//! ```
//! use naga_oil::compose::{Composer, NagaModuleDescriptor};
//! use phongkit::variant::Variant;
//!
//! let mut composer = Composer::default();
//! phongkit::compose::add_to(&mut composer, Variant::Precise).unwrap();
//! let module = composer
//!     .make_naga_module(NagaModuleDescriptor {
//!         source: r#"
//! #import phongkit::phong::{PhongMaterial, PhongDirectionalLight, phong_directional, phong_saturate}
//!
//! @fragment
//! fn fs_main(@location(0) normal: vec3f) -> @location(0) vec4f {
//!     let m = PhongMaterial(vec3f(0.1), vec3f(0.5), vec3f(0.9), 32.0);
//!     let sun = PhongDirectionalLight(vec3f(0.0, -1.0, 0.0), vec3f(1.0), vec3f(1.0));
//!     return vec4f(phong_saturate(phong_directional(sun, m, normal, vec3f(0.0, 1.0, 0.0))), 1.0);
//! }"#,
//!         file_path: "user.wgsl",
//!         ..Default::default()
//!     })
//!     .unwrap();
//! assert_eq!(module.entry_points[0].name, "fs_main");
//! ```
//!
//! The file as shipped has no `#define_import_path` line (plain naga rejects `#`), so the
//! import path is given here, as `as_name`.

use naga_oil::compose::{ComposableModuleDescriptor, Composer, ComposerError, ShaderLanguage};

use crate::variant::Variant;

/// The import path of the library: `#import phongkit::phong::{phong_point, ...}`.
pub const IMPORT_PATH: &str = "phongkit::phong";

/// The descriptor of the library in `source` (the text of [`crate::WGSL`] or of
/// [`Variant::wgsl`]) as a composable module named [`IMPORT_PATH`].
pub fn module(source: &str) -> ComposableModuleDescriptor<'_> {
    ComposableModuleDescriptor {
        source,
        file_path: "phongkit/phong.wgsl",
        language: ShaderLanguage::Wgsl,
        as_name: Some(IMPORT_PATH.to_string()),
        ..Default::default()
    }
}

/// Adds the library of `variant` to `composer` under [`IMPORT_PATH`].
pub fn add_to(composer: &mut Composer, variant: Variant) -> Result<(), Box<ComposerError>> {
    let source = variant.wgsl();
    composer
        .add_composable_module(module(&source))
        .map(|_| ())
        .map_err(Box::new)
}
