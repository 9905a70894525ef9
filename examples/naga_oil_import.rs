//! A renderer that composes its shaders with naga_oil (as Bevy does) imports phongkit's
//! lighting with `#import phongkit::phong::{...}`: `phongkit::compose::add_to` registers
//! the library under that path (feature `naga_oil`).
//!
//! `cargo run --example naga_oil_import --features naga_oil` prints the composed,
//! validated fragment shader as WGSL; `tests/examples.rs` runs it too.

use naga_oil::compose::{Composer, NagaModuleDescriptor};
use phongkit::variant::Variant;

/// The renderer's own fragment shader: a point and a directional light.
pub const SHADER: &str = r#"
#import phongkit::phong::{PhongMaterial, PhongDirectionalLight, PhongPointLight, phong_ambient, phong_directional, phong_point, phong_saturate}

@group(0) @binding(0) var<uniform> camera: vec4f;

@fragment
fn fs_main(@location(0) world: vec3f, @location(1) normal: vec3f) -> @location(0) vec4f {
    let m = PhongMaterial(vec3f(0.1, 0.15, 0.4), vec3f(0.2, 0.35, 0.9), vec3f(0.9), 48.0);
    let sun = PhongDirectionalLight(vec3f(-1.0, -1.0, -1.5), vec3f(0.9), vec3f(1.0));
    let lamp = PhongPointLight(vec3f(2.0, -1.0, 2.0), vec3f(1.2, 0.5, 0.1), vec3f(1.0, 0.6, 0.2), vec3f(1.0, 0.2, 0.05));
    let view = camera.xyz - world;
    var color = phong_ambient(vec3f(0.15), m);
    color += phong_directional(sun, m, normal, view);
    color += phong_point(lamp, m, world, normal, view);
    return vec4f(phong_saturate(color), 1.0);
}
"#;

/// The composed shader, validated by naga, as WGSL.
pub fn compose() -> Result<String, String> {
    let mut composer = Composer::default();
    phongkit::compose::add_to(&mut composer, Variant::Precise)
        .map_err(|e| e.emit_to_string(&composer))?;
    let module = composer
        .make_naga_module(NagaModuleDescriptor {
            source: SHADER,
            file_path: "renderer.wgsl",
            ..Default::default()
        })
        .map_err(|e| e.emit_to_string(&composer))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| e.to_string())?;
    naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
        .map_err(|e| e.to_string())
}

fn main() {
    match compose() {
        Ok(wgsl) => print!("{wgsl}"),
        Err(e) => {
            eprintln!("naga_oil_import: {e}");
            std::process::exit(1);
        }
    }
}
