//! The live demo's assets (`phongkit export --demo web/demo`): what the static page
//! `web/demo/index.html` loads, generated on the CPU so that the page packs nothing itself.
//!
//! | file | what |
//! |---|---|
//! | `webgpu.js` | the browser backend's WebGPU code ([`crate::browser`]), which the "check this browser" button runs |
//! | `assets/render-VARIANT.wgsl`, `assets/render-VARIANT-hdr.wgsl` | the generic render shader (every light type, runtime counts) of each variant, clamped and unclamped (the overflow map) |
//! | `assets/SCENE.bin`, `assets/SCENE.json` | a scene's bind group: each binding's bytes, and where the sliders' fields sit in them |
//! | `assets/check.bin`, `assets/check.json` | [`CHECK_CASES`] conformance cases in the kernel's layout and their intervals (f32, widened outward) |
//! | `assets/conformance.wgsl` | the conformance kernel on the library |
//! | `assets/three-VARIANT.wgsl` | the render shader as plain functions for three.js's `wgslFn` (`three.html`): no bindings, no entry points, `phongkit_render_pixel(pixel)` for the fragment |
//!
//! ```
//! let scene = phongkit::scene::file::read("../docs/scenes/four-lights.json").unwrap();
//! let assets = phongkit_conform::demo::assets(&[("four-lights".into(), scene)]).unwrap();
//! assert!(assets.iter().any(|a| a.path == "assets/four-lights.bin"));
//! assert!(assets.iter().any(|a| a.path == "assets/render-blinn-phong-hdr.wgsl"));
//! ```

use phongkit::export::{self, Exported, Target};
use phongkit::layout::{Batch, GpuRenderObject};
use phongkit::reference::interval;
use phongkit::scene::Scene;
use phongkit::specialise::{SceneFeatures, Stage, light_bindings, material_binding};
use phongkit::variant::Variant;

use crate::conformance::cases::{Case, random_case};
use crate::render::{Camera, RenderError};

/// One file of the demo: its path under the demo's directory and its bytes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Asset {
    /// `/`-separated path under the demo directory.
    pub path: String,
    /// Contents.
    pub bytes: Vec<u8>,
}

/// Why the assets could not be made.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    /// A scene shader would not export.
    #[error(transparent)]
    Export(#[from] export::ExportError),
    /// A scene is not renderable.
    #[error("scene {name}: {source}")]
    Scene {
        /// The scene's name.
        name: String,
        /// Why.
        source: RenderError,
    },
}

/// The variants the page switches between (f16 needs `shader-f16`, which browsers on
/// SwiftShader lack).
pub const VARIANTS: [Variant; 5] = [
    Variant::Precise,
    Variant::Stable,
    Variant::Fast,
    Variant::BlinnPhong,
    Variant::PowInt,
];

/// How many conformance cases "check this browser" runs (seed [`CHECK_SEED`]).
pub const CHECK_CASES: u64 = 10_000;
/// Their seed.
pub const CHECK_SEED: u64 = 1;

/// The picture size of a docs scene, as `make images` renders it (640x480 otherwise).
pub fn size(name: &str) -> (u32, u32) {
    match name {
        "exponents" => (1080, 160),
        "low-shininess" => (320, 320),
        _ => (640, 480),
    }
}

fn render_shader(variant: Variant, clamped: bool) -> Result<String, DemoError> {
    let features = SceneFeatures {
        variant,
        clamped,
        ..SceneFeatures::GENERIC
    };
    match export::scene_shader(&features, Target::Wgsl, Stage::Render)? {
        Exported::Text(t) => Ok(t),
        Exported::Spirv(_) => unreachable!("WGSL is text"),
    }
}

/// The render shader of `variant` as plain functions for three.js's `wgslFn`: the bind
/// group's variables dropped (the page declares them as `const`s with the scene's values),
/// the vertex entry point dropped, and the fragment entry point as
/// `fn phongkit_render_pixel(pixel: vec2<f32>) -> vec4<f32>`.
fn three_shader(variant: Variant) -> Result<String, DemoError> {
    let wgsl = render_shader(variant, true)?;
    let mut out = String::from(
        "// phongkit's render shader as functions for three.js's wgslFn (web/demo/three.html):\n\
         // phong_scene, phong_*_lights, render_params and render_objects are the page's consts.\n",
    );
    let (mut dropped, mut entry) = (0, false);
    let mut lines = wgsl.lines();
    while let Some(line) = lines.next() {
        if line.starts_with("@group(0) @binding(") {
            lines.next(); // the `var` line
            dropped += 1;
        } else if line.starts_with("@vertex") {
            for l in lines.by_ref() {
                if l == "}" {
                    break;
                }
            }
        } else if line.starts_with("@fragment") {
        } else if line.starts_with("fn render_fragment_main(") {
            out.push_str("fn phongkit_render_pixel(pixel: vec2<f32>) -> vec4<f32> {\n");
            entry = true;
        } else {
            out.push_str(&line.replace("render_ray(pixel.xy)", "render_ray(pixel)"));
            out.push('\n');
        }
    }
    let unsupported =
        |what: &str| export::ExportError::Unsupported(format!("the three.js shader: {what}"));
    if dropped != 6 || !entry || out.contains("pixel.xy") {
        return Err(
            unsupported("the render shader's shape changed (bindings, entry points)").into(),
        );
    }
    Ok(out)
}

/// The resource bindings of `wgsl` and whether each is a uniform buffer.
fn bindings_of(wgsl: &str) -> Result<Vec<(u32, bool)>, DemoError> {
    let module = naga::front::wgsl::parse_str(wgsl).map_err(|e| {
        export::ExportError::Unsupported(format!("the render shader: {}", e.message()))
    })?;
    let mut out: Vec<(u32, bool)> = module
        .global_variables
        .iter()
        .filter_map(|(_, g)| {
            let b = g.binding.as_ref()?;
            Some((b.binding, g.space == naga::AddressSpace::Uniform))
        })
        .collect();
    out.sort_unstable();
    Ok(out)
}

/// A scene's bind group for the generic render shader, and the offsets of the fields the
/// page's sliders change.
fn scene_assets(
    name: &str,
    scene: &Scene,
    bindings: &[(u32, bool)],
) -> Result<[Asset; 2], DemoError> {
    let (width, height) = size(name);
    let camera = Camera::new(scene, width, height).map_err(|source| DemoError::Scene {
        name: name.to_string(),
        source,
    })?;
    let features = SceneFeatures::GENERIC;
    let mut parts: Vec<(u32, Vec<u8>)> = light_bindings(&features, Stage::Render, &scene.lights)
        .into_iter()
        .map(|b| (b.binding, b.bytes))
        .collect();
    // The render stage reads each object's own material; binding 1 is the scene's.
    let material = scene.objects.first().map(|o| material_binding(&o.material));
    parts.extend(material.map(|m| (1, m.bytes)));
    parts.push((9, bytemuck::bytes_of(&camera.params(scene)).to_vec()));
    let objects: Vec<GpuRenderObject> = scene.objects.iter().map(Into::into).collect();
    parts.push((10, bytemuck::cast_slice(&objects).to_vec()));

    let mut bin = Vec::new();
    let mut table = Vec::new();
    let mut offset_of = std::collections::BTreeMap::new();
    for &(binding, uniform) in bindings {
        let bytes = &parts
            .iter()
            .find(|(b, _)| *b == binding)
            .unwrap_or_else(|| panic!("the render shader's binding {binding} has no bytes"))
            .1;
        offset_of.insert(binding, bin.len());
        table.push(serde_json::json!({
            "binding": binding, "offset": bin.len(), "size": bytes.len(),
            "kind": if uniform { "uniform" } else { "storage" },
        }));
        bin.extend_from_slice(bytes);
    }
    // Field offsets: phongkit::layout's GpuPointLight (64 bytes), GpuSpotLight (96) and
    // GpuRenderObject (80: its material's shininess at 44).
    let at = |binding: u32, index: usize, stride: usize, field: usize| {
        offset_of.get(&binding).map(|o| o + index * stride + field)
    };
    let points: Vec<_> = (0..scene.lights.point.len())
        .map(|i| serde_json::json!({"position": at(3, i, 64, 0), "attenuation": at(3, i, 64, 48)}))
        .collect();
    let spots: Vec<_> = (0..scene.lights.spot.len())
        .map(|i| {
            serde_json::json!({"position": at(4, i, 96, 0), "attenuation": at(4, i, 96, 64),
            "cos_inner": at(4, i, 96, 76), "cos_outer": at(4, i, 96, 80)})
        })
        .collect();
    let objects: Vec<_> = (0..scene.objects.len())
        .map(|i| serde_json::json!({"shininess": at(10, i, 80, 44)}))
        .collect();
    let json = serde_json::json!({
        "name": name, "width": width, "height": height, "bindings": table,
        "points": points, "spots": spots, "objects": objects,
    });
    Ok([
        Asset {
            path: format!("assets/{name}.bin"),
            bytes: bin,
        },
        Asset {
            path: format!("assets/{name}.json"),
            bytes: format!("{json}\n").into_bytes(),
        },
    ])
}

/// `x` as an f32, rounded down (`up`: up) when it is not one.
fn f32_outward(x: f64, up: bool) -> f32 {
    let y = x as f32;
    match (f64::from(y).partial_cmp(&x), up) {
        (Some(std::cmp::Ordering::Less), true) => y.next_up(),
        (Some(std::cmp::Ordering::Greater), false) => y.next_down(),
        _ => y,
    }
}

/// The check's cases and their intervals.
fn check_assets() -> [Asset; 3] {
    let cases: Vec<Case> = (0..CHECK_CASES)
        .map(|i| random_case(CHECK_SEED, i))
        .collect();
    let batch = Batch::from_cases(cases.iter().map(Case::inputs));
    let parts: [Vec<u8>; 4] = [
        bytemuck::cast_slice(&batch.cases).to_vec(),
        bytemuck::cast_slice(&batch.directional).to_vec(),
        bytemuck::cast_slice(&batch.point).to_vec(),
        bytemuck::cast_slice(&batch.spot).to_vec(),
    ];
    let sizes = parts.each_ref().map(Vec::len);
    let mut bin = parts.concat();
    let bounds_offset = bin.len();
    for c in &cases {
        for b in interval::shade_unclamped(&c.lights, &c.fragment).to_array() {
            bin.extend_from_slice(&f32_outward(b.lo, false).to_le_bytes());
            bin.extend_from_slice(&f32_outward(b.hi, true).to_le_bytes());
        }
    }
    let json = serde_json::json!({
        "cases": CHECK_CASES, "seed": CHECK_SEED, "sizes": sizes, "bounds_offset": bounds_offset,
        "bounds": "per case, per channel r g b: lo, hi (f32; an unbounded channel is -inf, inf)",
    });
    [
        Asset {
            path: "assets/check.bin".into(),
            bytes: bin,
        },
        Asset {
            path: "assets/check.json".into(),
            bytes: format!("{json}\n").into_bytes(),
        },
        Asset {
            path: "assets/conformance.wgsl".into(),
            bytes: crate::shaders::kernel_wgsl(phongkit::WGSL).into_bytes(),
        },
    ]
}

/// Every asset of the demo, for `scenes` (name, scene; each must be renderable).
pub fn assets(scenes: &[(String, Scene)]) -> Result<Vec<Asset>, DemoError> {
    let mut out = vec![Asset {
        path: "webgpu.js".into(),
        bytes: crate::browser::WEBGPU_JS.as_bytes().to_vec(),
    }];
    let mut bindings = None;
    for v in VARIANTS {
        for clamped in [true, false] {
            let wgsl = render_shader(v, clamped)?;
            bindings.get_or_insert(bindings_of(&wgsl)?);
            let hdr = if clamped { "" } else { "-hdr" };
            out.push(Asset {
                path: format!("assets/render-{}{hdr}.wgsl", v.name()),
                bytes: wgsl.into_bytes(),
            });
        }
        out.push(Asset {
            path: format!("assets/three-{}.wgsl", v.name()),
            bytes: three_shader(v)?.into_bytes(),
        });
    }
    let bindings = bindings.unwrap_or_default();
    for (name, scene) in scenes {
        out.extend(scene_assets(name, scene, &bindings)?);
    }
    out.extend(check_assets());
    let names: Vec<&str> = scenes.iter().map(|(n, _)| n.as_str()).collect();
    out.push(Asset {
        path: "assets/scenes.json".into(),
        bytes: format!("{}\n", serde_json::json!(names)).into_bytes(),
    });
    Ok(out)
}
