//! A renderer that compiles its shaders with WESL (the `wesl` crate) imports phongkit's
//! lighting with `import phongkit::phong::{...};`: `phongkit::wesl_package::PACKAGE`
//! (feature `wesl`) is the package the compiler resolves it from.
//!
//! `cargo run --example wesl_import --features wesl` prints the compiled WGSL, which naga
//! validates; `tests/examples.rs` runs it too, and a compute shader compiled the same way
//! on lavapipe against the reference.

use std::borrow::Cow;

use wesl::syntax::{ModulePath, PathOrigin};
use wesl::{CompileOptions, EscapeMangler, PkgResolver, Router, VirtualResolver};

/// The renderer's own fragment shader: a point and a directional light.
pub const SHADER: &str = "
import phongkit::phong::{PhongMaterial, PhongDirectionalLight, PhongPointLight, phong_ambient, phong_directional, phong_point, phong_saturate};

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
";

/// Compiles `shader` (a WESL module importing `phongkit::phong`) to WGSL: the shader as
/// the root module `package::main` in memory, phongkit's package for every other import.
pub fn compile(shader: &str) -> Result<String, String> {
    let main = ModulePath::new(PathOrigin::Absolute, vec!["main".to_string()]);
    let mut files = VirtualResolver::new();
    files.add_module(main.clone(), Cow::Owned(shader.to_string()));
    let mut packages = PkgResolver::new();
    packages.add_package(&phongkit::wesl_package::PACKAGE);
    let mut router = Router::new();
    router.mount_resolver(ModulePath::new(PathOrigin::Absolute, Vec::new()), files);
    router.mount_fallback_resolver(packages);
    let compiled = wesl::compile(&main, &router, &EscapeMangler, &CompileOptions::default())
        .map_err(|e| e.to_string())?;
    Ok(compiled.to_string())
}

/// [`compile`] on [`SHADER`], validated by naga.
pub fn compile_and_validate() -> Result<String, String> {
    let wgsl = compile(SHADER)?;
    let module = naga::front::wgsl::parse_str(&wgsl).map_err(|e| e.emit_to_string(&wgsl))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| e.to_string())?;
    Ok(wgsl)
}

fn main() {
    match compile_and_validate() {
        Ok(wgsl) => print!("{wgsl}"),
        Err(e) => {
            eprintln!("wesl_import: {e}");
            std::process::exit(1);
        }
    }
}
