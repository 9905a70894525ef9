//! A renderer's own wgpu program that takes phongkit's lighting as a WGSL include: a UV
//! sphere with interpolated normals, rasterised, lit by one directional and one point
//! light in its own fragment shader, which calls `phong_directional`, `phong_point` and
//! the rest from [`phongkit::WGSL`] (prepended to the shader).
//!
//! `cargo run --example wgsl_include --features gpu -- out.png` writes the image; `tests/examples.rs`
//! renders it too and compares it with `tests/suite/reference/wgsl_include.png`.

use std::borrow::Cow;

use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

/// The example's own shader: everything but the lighting.
const SHADER: &str = r#"
struct Globals {
    view_proj: mat4x4f,
    camera: vec4f,
}
@group(0) @binding(0) var<uniform> globals: Globals;

struct VertexOutput {
    @builtin(position) clip: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
}

@vertex
fn vs_main(@location(0) position: vec3f, @location(1) normal: vec3f) -> VertexOutput {
    return VertexOutput(globals.view_proj * vec4f(position, 1.0), position, normal);
}

@fragment
fn fs_main(in: VertexOutput) -> @location(0) vec4f {
    let m = PhongMaterial(vec3f(0.1, 0.15, 0.4), vec3f(0.2, 0.35, 0.9), vec3f(0.9), 48.0);
    let sun = PhongDirectionalLight(vec3f(-1.0, -1.0, -1.5), vec3f(0.9), vec3f(1.0));
    let lamp = PhongPointLight(vec3f(2.0, -1.0, 2.0), vec3f(1.2, 0.5, 0.1), vec3f(1.0, 0.6, 0.2), vec3f(1.0, 0.2, 0.05));
    let view = globals.camera.xyz - in.world;
    var color = phong_ambient(vec3f(0.15), m);
    color += phong_directional(sun, m, in.normal, view);
    color += phong_point(lamp, m, in.world, in.normal, view);
    return vec4f(phong_saturate(color), 1.0);
}
"#;

/// The camera position (looking at the origin).
pub const CAMERA: Vec3 = Vec3::new(0.0, 0.0, 3.5);

/// Image side in pixels.
pub const SIZE: u32 = 256;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Vertex {
    position: [f32; 3],
    normal: [f32; 3],
}

/// A unit UV sphere: `stacks` x `slices` quads, normals equal to positions.
fn uv_sphere(stacks: u32, slices: u32) -> (Vec<Vertex>, Vec<u32>) {
    let mut vertices = Vec::new();
    for i in 0..=stacks {
        let theta = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..=slices {
            let phi = std::f32::consts::TAU * j as f32 / slices as f32;
            let p = [
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            ];
            vertices.push(Vertex {
                position: p,
                normal: p,
            });
        }
    }
    let mut indices = Vec::new();
    for i in 0..stacks {
        for j in 0..slices {
            let a = i * (slices + 1) + j;
            let b = a + slices + 1;
            indices.extend([a, a + 1, b, a + 1, b + 1, b]);
        }
    }
    (vertices, indices)
}

/// A right-handed view matrix: the camera at `eye` looking at `target`.
fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let f = (target - eye).normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    Mat4::from_cols(
        s.extend(-s.dot(eye)),
        u.extend(-u.dot(eye)),
        (-f).extend(f.dot(eye)),
        glam::Vec4::W,
    )
    .transpose()
}

/// A right-handed perspective projection onto wgpu's depth range [0, 1], square aspect.
fn perspective(fov_y: f32, near: f32, far: f32) -> Mat4 {
    let h = 1.0 / (fov_y / 2.0).tan();
    let r = far / (near - far);
    Mat4::from_cols(
        glam::Vec4::new(h, 0.0, 0.0, 0.0),
        glam::Vec4::new(0.0, h, 0.0, 0.0),
        glam::Vec4::new(0.0, 0.0, r, -1.0),
        glam::Vec4::new(0.0, 0.0, r * near, 0.0),
    )
}

/// Renders the sphere and returns `SIZE` x `SIZE` RGBA8 pixels.
pub fn render() -> Result<Vec<u8>, String> {
    // Any adapter: the machine's GPU where it has one (lavapipe or llvmpipe otherwise).
    let gpu = phongkit_conform::gpu::Gpu::open(phongkit_conform::gpu::Adapter::Any)
        .map_err(|e| e.to_string())?;
    let gpu = &gpu;
    let device = &gpu.device;
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("wgsl_include"),
        source: wgpu::ShaderSource::Wgsl(Cow::Owned(format!("{}\n{SHADER}", phongkit::WGSL))),
    });
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let depth_format = wgpu::TextureFormat::Depth32Float;
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("wgsl_include"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
            })],
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: Some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: depth_format,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        multiview_mask: None,
        cache: None,
    });

    let (vertices, indices) = uv_sphere(48, 96);
    let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("vertices"),
        contents: bytemuck::cast_slice(&vertices),
        usage: wgpu::BufferUsages::VERTEX,
    });
    let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("indices"),
        contents: bytemuck::cast_slice(&indices),
        usage: wgpu::BufferUsages::INDEX,
    });
    let view_proj =
        perspective(40f32.to_radians(), 0.1, 10.0) * look_at(CAMERA, Vec3::ZERO, Vec3::Y);
    let mut globals = view_proj.to_cols_array().to_vec();
    globals.extend(CAMERA.extend(1.0).to_array());
    let globals = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("globals"),
        contents: bytemuck::cast_slice(&globals),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("globals"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: globals.as_entire_binding(),
        }],
    });
    let size = wgpu::Extent3d {
        width: SIZE,
        height: SIZE,
        depth_or_array_layers: 1,
    };
    let texture = |format, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let color = texture(
        format,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let depth = texture(depth_format, wgpu::TextureUsages::RENDER_ATTACHMENT);
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let color_view = color.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("sphere"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: 0.02,
                        g: 0.02,
                        b: 0.03,
                        a: 1.0,
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.set_vertex_buffer(0, vertex_buffer.slice(..));
        pass.set_index_buffer(index_buffer.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..indices.len() as u32, 0, 0..1);
    }
    gpu.queue.submit([encoder.finish()]);
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(format!("wgpu: {e}"));
    }
    phongkit_conform::gpu::read_texture(device, &gpu.queue, &color).map_err(|e| e.to_string())
}

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "wgsl_include.png".into());
    let result = render().and_then(|rgba| {
        phongkit_conform::render::image::write_png(std::path::Path::new(&out), SIZE, SIZE, &rgba)
            .map_err(|e| e.to_string())
    });
    match result {
        Ok(()) => println!("wrote {out} ({SIZE}x{SIZE})"),
        Err(e) => {
            eprintln!("wgsl_include: {e}");
            std::process::exit(1);
        }
    }
}
