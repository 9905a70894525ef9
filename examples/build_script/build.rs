//! Writes `$OUT_DIR/scene.frag.glsl` at build time: the scene shader phongkit specialises
//! for `scene.json` (one directional and two point lights), as a GLSL 450 fragment shader.
//! A renderer would ship it, or hand it to its GL/Vulkan shader compiler.

use std::path::PathBuf;

use phongkit::export::{GlslVersion, scene_glsl};
use phongkit::specialise::{SceneFeatures, Stage};

fn main() {
    println!("cargo::rerun-if-changed=scene.json");
    let scene = match phongkit::scene::file::read("scene.json") {
        Ok(scene) => scene,
        Err(e) => {
            // A bad scene fails the build with the field that is wrong.
            println!("cargo::error=scene.json: {e}");
            return;
        }
    };
    let features = SceneFeatures::of_scene(&scene);
    let shader = match scene_glsl(&features, GlslVersion::Core450, Stage::Fragment) {
        Ok(text) => text,
        Err(e) => {
            println!("cargo::error=exporting the scene shader: {e}");
            return;
        }
    };
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    // OUT_DIR is this build's own: cargo reruns the script, so a plain write is safe.
    if let Err(e) = std::fs::write(out.join("scene.frag.glsl"), shader) {
        println!("cargo::error=writing scene.frag.glsl: {e}");
    }
}
