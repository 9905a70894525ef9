//! A renderer with GLSL shaders of its own that take phongkit's lighting from the
//! exported include `glsl/phong-450.glsl`, run through wgpu's OpenGL backend (on Mesa's
//! llvmpipe through EGL, headless). The fragment shader ray-casts a sphere analytically
//! from `gl_FragCoord` and lights it with `phong_directional` and `phong_point`.
//!
//! `cargo run --example glsl_include --features gpu -- out.png` writes the image; `tests/examples.rs`
//! checks it against the same sphere shaded by the Rust reference.

use std::borrow::Cow;

/// The committed include, as a dependent would vendor it.
const PHONG_450: &str = phongkit::export::GlslVersion::Core450.committed_include();

/// Image side in pixels.
pub const SIZE: u32 = 128;

/// The sphere's radius as a fraction of the half-width (it is centred); the shader and the
/// test's reference share it so both shade the same points.
pub const RADIUS: f32 = 0.9;

const VERTEX: &str = "#version 450 core
void main() {
    // (-1, -1), (3, -1), (-1, 3): one triangle that covers the viewport.
    int i = int(gl_VertexIndex);
    float x = float((i & 1) * 4 - 1);
    float y = float((i >> 1) * 4 - 1);
    gl_Position = vec4(x, y, 0.0, 1.0);
}
";

/// The fragment shader's own part (after `#version` and the include).
const FRAGMENT: &str = "
layout(location = 0) out vec4 frag_color;

void main() {
    // Pixel centre to [-1, 1], y up; the sphere fills RADIUS of the half-width.
    vec2 p = vec2(2.0 * gl_FragCoord.x / SIZE - 1.0, 1.0 - 2.0 * gl_FragCoord.y / SIZE);
    float rr = RADIUS * RADIUS - dot(p, p);
    if (rr < 0.0) {
        frag_color = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    vec3 position = vec3(p, sqrt(rr));
    PhongMaterial m = PhongMaterial(vec3(0.3, 0.1, 0.1), vec3(0.8, 0.3, 0.2), vec3(0.9), 32.0);
    PhongDirectionalLight sun = PhongDirectionalLight(vec3(-1.0, -1.0, -1.0), vec3(0.8), vec3(1.0));
    PhongPointLight lamp = PhongPointLight(vec3(-2.0, 1.0, 2.0), vec3(0.3, 0.5, 1.0), vec3(0.5), vec3(1.0, 0.1, 0.02));
    vec3 view_dir = vec3(0.0, 0.0, 10.0) - position;
    vec3 color = phong_ambient(vec3(0.1), m);
    color += phong_directional(sun, m, position, view_dir);
    color += phong_point(lamp, m, position, position, view_dir);
    frag_color = vec4(phong_saturate(color), 1.0);
}
";

/// The fragment shader: `#version 450 core`, the include, the constants the test shares,
/// then the shader's own part.
pub fn fragment_source() -> String {
    format!(
        "#version 450 core\n{PHONG_450}\nconst float SIZE = {SIZE}.0;\nconst float RADIUS = {RADIUS:?};\n{FRAGMENT}"
    )
}

/// Renders the sphere on wgpu's GL backend and returns `SIZE` x `SIZE` RGBA8 pixels.
pub fn render() -> Result<Vec<u8>, String> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::GL;
    desc.flags = wgpu::InstanceFlags::empty();
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::GL))
        .into_iter()
        .next()
        .ok_or("no OpenGL adapter (EGL): install Mesa's libegl-mesa0 and libgl1-mesa-dri")?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))
        .map_err(|e| format!("GL device: {e}"))?;
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let stage = |label, stage, code: String| {
        device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Glsl {
                shader: Cow::Owned(code),
                stage,
                defines: &[],
            },
        })
    };
    let vertex = stage(
        "vertex",
        wgpu::naga::ShaderStage::Vertex,
        VERTEX.to_string(),
    );
    let fragment = stage(
        "fragment",
        wgpu::naga::ShaderStage::Fragment,
        fragment_source(),
    );
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("glsl_include"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &vertex,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &fragment,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        multiview_mask: None,
        cache: None,
    });
    let size = wgpu::Extent3d {
        width: SIZE,
        height: SIZE,
        depth_or_array_layers: 1,
    };
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("target"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let view = target.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("sphere"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.draw(0..3, 0..1);
    }
    queue.submit([encoder.finish()]);
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(format!("wgpu (GL): {e}"));
    }
    // Rows from the top, tightly packed: phongkit's helper works on any wgpu device.
    phongkit_conform::gpu::read_texture(&device, &queue, &target).map_err(|e| e.to_string())
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "glsl_include.png".into());
    let result = render().and_then(|rgba| {
        phongkit_conform::render::image::write_png(std::path::Path::new(&out), SIZE, SIZE, &rgba)
            .map_err(|e| e.to_string())
    });
    match result {
        Ok(()) => println!("wrote {out} ({SIZE}x{SIZE})"),
        Err(e) => {
            eprintln!("glsl_include: {e}");
            std::process::exit(1);
        }
    }
}
